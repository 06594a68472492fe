// libFuzzer target: path CSV (read_path_csv, io/path_csv.hpp). InputError is the
// documented answer to bad input; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "tubewatch/core/error.hpp"
#include "tubewatch/io/path_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    (void)tubewatch::read_path_csv(in, "fuzz.csv");
  } catch (const tubewatch::InputError&) {
  }
  return 0;
}
