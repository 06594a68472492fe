// libFuzzer target: mission YAML (parse_mission_file, mission/mission.hpp; the text
// of load_mission_file). InputError is the documented answer to bad input; anything
// else is a finding. Only the file is parsed: the scene and model it names are not
// opened (their readers have their own targets).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tubewatch/core/error.hpp"
#include "tubewatch/mission/mission.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)tubewatch::parse_mission_file(text, "fuzz/mission.yaml");
  } catch (const tubewatch::InputError&) {
  }
  return 0;
}
