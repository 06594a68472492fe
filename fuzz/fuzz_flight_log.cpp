// libFuzzer target: flight log CSV (read_flight_log, io/flight_log_csv.hpp), both
// formats: the reader tells the tubewatch CSV (a header line) from the authors'
// headerless 11-column command.txt by the first non-blank line, so one target
// reaches both. InputError is the documented answer to bad input; anything else is
// a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    (void)tubewatch::read_flight_log(in, "fuzz.csv");
  } catch (const tubewatch::InputError&) {
  }
  return 0;
}
