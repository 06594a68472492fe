// libFuzzer target: model YAML (parse_model, io/model_file.hpp). InputError is the
// documented answer to bad input; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tubewatch/core/error.hpp"
#include "tubewatch/models/model_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)tubewatch::parse_model(text, "fuzz.yaml");
  } catch (const tubewatch::InputError&) {
  }
  return 0;
}
