#pragma once
// PositionBox: a box of R^3 as three Intervals, the set a tube holds at one time.
//
// The monitor keeps its own small 3-box type (std::array of Interval, trivially
// copyable, no allocation) so that it does not depend on the pace of the
// arithmetic layer's vectors; the helpers below are the few set operations the
// verdicts and scores need. Every predicate is exact (comparisons of doubles);
// every construction says whether it is exact or outward-rounded.
#include <array>
#include <cstddef>

#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/geometry/aligned_box.hpp"
#include "tubewatch/geometry/vec3.hpp"

namespace tubewatch {

using PositionBox = std::array<Interval, 3>;

/// The box p +- r on every axis (outward-rounded: contains [p_i - r, p_i + r] exactly).
inline PositionBox box_around(Vec3 p, double r) noexcept {
  return {Interval(p.x).inflate(r), Interval(p.y).inflate(r), Interval(p.z).inflate(r)};
}

/// The closed AlignedBox as a PositionBox (exact).
inline PositionBox to_position_box(const AlignedBox& b) noexcept {
  return {Interval(b.min.x, b.max.x), Interval(b.min.y, b.max.y), Interval(b.min.z, b.max.z)};
}

/// The PositionBox as a closed AlignedBox (exact: the same bounds).
inline AlignedBox to_aligned_box(const PositionBox& b) noexcept {
  return {{b[0].lb(), b[1].lb(), b[2].lb()}, {b[0].ub(), b[1].ub(), b[2].ub()}};
}

/// a and b share a point (exact; closed boxes, so touching faces meet).
inline bool boxes_meet(const PositionBox& a, const PositionBox& b) noexcept {
  return a[0].intersects(b[0]) && a[1].intersects(b[1]) && a[2].intersects(b[2]);
}

/// a is a subset of b (exact).
inline bool box_inside(const PositionBox& a, const PositionBox& b) noexcept {
  return a[0].is_subset(b[0]) && a[1].is_subset(b[1]) && a[2].is_subset(b[2]);
}

/// The point p lies in b (exact).
inline bool box_contains(const PositionBox& b, Vec3 p) noexcept {
  return b[0].contains(p.x) && b[1].contains(p.y) && b[2].contains(p.z);
}

/// Interval hull of a and b (exact: min and max of bounds).
inline PositionBox box_hull(const PositionBox& a, const PositionBox& b) noexcept {
  return {a[0] | b[0], a[1] | b[1], a[2] | b[2]};
}

/// The largest side of b, rounded up (an upper bound of max_i (hi_i - lo_i)).
inline double largest_side(const PositionBox& b) noexcept {
  double w = 0.0;
  for (const Interval& c : b) w = std::max(w, c.diam());
  return w;
}

/// How deep a reaches into b when they meet: the smallest overlap length over the
/// three axes, i.e. how far a must at least move along one axis to leave b
/// (a lower bound of the translation that separates them; rounded down, 0 when
/// they only touch, negative never: 0 when they do not meet).
inline double penetration_depth(const PositionBox& a, const PositionBox& b) noexcept {
  if (!boxes_meet(a, b)) return 0.0;
  double d = rounding::kInf;
  for (std::size_t i = 0; i < 3; ++i) {
    const Interval o = a[i] & b[i];
    d = std::min(d, rounding::sub_down(o.ub(), o.lb()));
  }
  return std::max(d, 0.0);
}

}  // namespace tubewatch
