#pragma once
// ObstacleSets: a scene's obstacles inflated for the collision verdict, and its
// arena, as PositionBoxes ready to be met by tube boxes.
//
// The inflation is outward-rounded (each inflated bound is rounded away from
// the obstacle), so "a tube box does not meet an inflated obstacle" is a proof
// that no enclosed position comes within `inflation` of the raw obstacle on
// each axis. A moving obstacle (Scene velocity bounds [lo, hi] per axis) lies,
// at times t in [t0, t1], in box + [t0, t1] * [velocity]: an interval
// evaluation, outward-rounded, so an enclosure of where it may be.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/models/position_box.hpp"
#include "tubewatch/scene/scene.hpp"

namespace tubewatch {

class ObstacleSets {
 public:
  ObstacleSets(const Scene& scene, double inflation_m);

  /// Updates `verdict` with the obstacles `box` (the tube's set over [t0, t1])
  /// may meet: first obstacle by time, first time (t0 of the first such step),
  /// largest depth (exact decisions on outward-rounded sets).
  void check(const PositionBox& box, double t0, double t1, CollisionVerdict* verdict) const;
  /// True when `box` is inside the arena (exact).
  bool inside_arena(const PositionBox& box) const noexcept { return box_inside(box, arena_); }

  std::size_t size() const noexcept { return boxes_.size(); }
  const PositionBox& inflated(std::size_t i) const { return boxes_.at(i); }
  /// Where inflated obstacle i may be at some time of [t0, t1] (its box for a
  /// static one; outward-rounded, see the file comment).
  PositionBox swept(std::size_t i, double t0, double t1) const;

 private:
  PositionBox arena_{};
  std::vector<PositionBox> boxes_;
  std::vector<std::optional<std::array<Interval, 3>>> velocity_;
  std::vector<std::string> names_;
};

}  // namespace tubewatch
