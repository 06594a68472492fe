// libFuzzer target: the Tello SDK 2.0 state datagram (parse_tello_state,
// tello/tello_state.hpp). InputError is the documented answer to bad input;
// anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tubewatch/core/error.hpp"
#include "tubewatch/tello/tello_state.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)tubewatch::parse_tello_state(text);
  } catch (const tubewatch::InputError&) {
  }
  return 0;
}
