// libFuzzer target: the certificate file of `plan --certify` (parse_certificate,
// certification/certificate_file.hpp), JSON read by nlohmann-json and checked
// field by field. InputError is the documented answer to bad input; anything else
// is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tubewatch/certification/certificate_file.hpp"
#include "tubewatch/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)tubewatch::parse_certificate(text, "fuzz.json");
  } catch (const tubewatch::InputError&) {
  }
  return 0;
}
