#pragma once
// Scene files: the YAML form of a Scene (README "Scene files"). The schema is
// the contract of issue 4, extended with an optional per-obstacle velocity:
//
//   arena: {min: [x, y, z], max: [x, y, z]}          # metres
//   obstacles:                                        # may be empty or absent
//     - {name: a, min: [x, y, z], max: [x, y, z]}
//     - {name: b, origin: [x, y, z], size: [dx, dy, dz]}   # the paper's form
//     - {name: c, min: [...], max: [...], velocity: [[vx_lo, vx_hi], [vy_lo, vy_hi], [vz_lo, vz_hi]]}
//   inflation: 0.12168        # optional, default kTelloDiagonal; >= 0
//   arena_margin: 0.12168     # optional, default = inflation; >= 0: the drone's
//                             # centre keeps this from every arena face when
//                             # planning (Scene::planning_arena)
//   start: [x, y, z]
//   goal: [x, y, z]
//
// Every problem throws InputError naming the file, the 1-based line and the
// field (e.g. "obstacles[1].max"): a missing or unknown key (typos must not
// pass silently), a wrong type, a non-finite number, a box with min > max (or
// a negative size), both or neither of min/max and origin/size, a negative
// inflation, a velocity with lo > hi, a duplicated obstacle name, a start or
// goal outside the arena or inside an inflated obstacle (closed boxes: on the
// inflated face counts as inside, at the obstacles' position at t = 0), a
// negative arena_margin, an arena that vanishes once shrunk by the margin
// (field arena_margin, or arena when the margin is the default), a start or
// goal closer than the margin to an arena face (a point at exactly the margin
// is accepted).
#include <filesystem>
#include <string>
#include <string_view>

#include "tubewatch/scene/scene.hpp"

namespace tubewatch {

/// Reads and validates the scene file at `path` (Scene::source = path).
/// Throws InputError (also when the file cannot be opened).
Scene load_scene(const std::filesystem::path& path);

/// Parses and validates scene YAML text; `source_name` is used in error
/// messages and stored in Scene::source.
Scene parse_scene(std::string_view yaml, std::string source_name);

/// The scene as YAML in the schema above (min/max form), numbers written in
/// shortest round-trip form: parse_scene(to_yaml(s)) has the same geometry as s
/// exactly. Does not validate.
std::string to_yaml(const Scene& scene);

/// Writes to_yaml(scene) to `path`; throws InputError when it cannot be written.
void save_scene(const Scene& scene, const std::filesystem::path& path);

/// Checks a Scene built in code with the same rules as the file reader
/// (without lines); throws InputError naming the field.
void validate_scene(const Scene& scene);

}  // namespace tubewatch
