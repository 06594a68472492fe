#pragma once
// Scene: the arena, its box obstacles, the inflation that turns the drone
// into a point, and the mission's start and goal. Read from YAML
// (scene_file.hpp, schema in README "Scene files"); the built-in default is
// the U2IS arena of the paper's real flight.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "tubewatch/arithmetic/rounding.hpp"
#include "tubewatch/geometry/aligned_box.hpp"

namespace tubewatch {

/// Tello EDU longest diagonal (paper, section II-B): 121.68 mm.
inline constexpr double kTelloDiagonal = 0.12168;

struct Obstacle {
  std::string name;
  AlignedBox box;  ///< raw (not inflated), metres
  /// Velocity bounds [lo, hi] per axis (m/s) for a moving obstacle; absent for a static one.
  /// The obstacle at time t (s from the scene's epoch) lies in box + t * [velocity].
  std::optional<std::array<std::array<double, 2>, 3>> velocity;

  friend bool operator==(const Obstacle&, const Obstacle&) = default;
};

struct Scene {
  AlignedBox arena;
  std::vector<Obstacle> obstacles;
  double inflation = kTelloDiagonal;  ///< metres added on every side of every obstacle
  /// Distance (m) the drone's centre keeps from every arena face when planning;
  /// nullopt (the default, and the file key `arena_margin` left out): `inflation`,
  /// the same margin as the obstacles get, so that the drone as a whole stays in
  /// the arena. See planning_arena().
  std::optional<double> arena_margin;
  Vec3 start;
  Vec3 goal;
  std::string source;  ///< file it was read from, or "built-in:u2is"

  /// Obstacle i inflated by `inflation` (the drone is then a point).
  AlignedBox inflated(std::size_t i) const { return obstacles.at(i).box.inflated(inflation); }

  /// The arena margin in effect: arena_margin, or inflation when it is not given.
  double effective_arena_margin() const noexcept { return arena_margin.value_or(inflation); }

  /// The free space's bounding box for planning: the arena shrunk by
  /// effective_arena_margin() on every side, rounded inward (exact when the
  /// bounds are representable): each bound is min + m rounded up and max - m
  /// rounded down (arithmetic/rounding.hpp: the tightest directed sums, from
  /// the exact TwoSum error), so every point of the result keeps at least the margin
  /// from every face of the arena. Invalid (min > max on an axis) when the
  /// margin exceeds half the arena's extent there: the scene reader rejects
  /// that (field arena_margin). The raw `arena` stays what the monitor checks.
  AlignedBox planning_arena() const noexcept {
    const double m = effective_arena_margin();
    AlignedBox b = arena;
    for (int a = 0; a < 3; ++a) {
      b.min[a] = rounding::add_up(arena.min[a], m);
      b.max[a] = rounding::add_down(arena.max[a], -m);
    }
    return b;
  }

  /// Same arena, arena margin, obstacles, inflation, start and goal (exact
  /// comparison; `source` ignored).
  bool same_geometry(const Scene& o) const {
    return arena == o.arena && effective_arena_margin() == o.effective_arena_margin() &&
           obstacles == o.obstacles && inflation == o.inflation && start == o.start && goal == o.goal;
  }

};

}  // namespace tubewatch
