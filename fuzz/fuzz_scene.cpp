// libFuzzer target: scene YAML (parse_scene, scene/scene_file.hpp). InputError is
// the documented answer to bad input; any other exception, a sanitizer report, a
// hang or a memory excess is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "tubewatch/core/error.hpp"
#include "tubewatch/scene/scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)tubewatch::parse_scene(text, "fuzz.yaml");
  } catch (const tubewatch::InputError&) {
  }
  return 0;
}
