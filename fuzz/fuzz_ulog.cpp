// libFuzzer target: PX4 ULog (parse_ulog, io/ulog.hpp) and, on a file that
// parses, its flight (px4_flight_log, io/px4_flight_log.hpp). InputError is the
// documented answer to bad input; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tubewatch/core/error.hpp"
#include "tubewatch/io/px4_flight_log.hpp"
#include "tubewatch/io/ulog.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  try {
    const tubewatch::UlogFile u = tubewatch::parse_ulog(bytes, "fuzz.ulg");
    (void)tubewatch::px4_flight_log(u);
  } catch (const tubewatch::InputError&) {
  }
  return 0;
}
