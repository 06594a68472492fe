#pragma once
// Euclidean distances from a point or a box to an axis-aligned box (clearance).
#include "tubewatch/geometry/aligned_box.hpp"
#include "tubewatch/geometry/vec3.hpp"

namespace tubewatch {

/// Distance from p to the closed box (0 when p is inside or on it). Rounded to
/// nearest (a few ulps; not a guaranteed bound): a figure of merit such as a
/// flight's minimal clearance, not a collision decision, which is made with
/// AlignedBox::contains and segment_intersects_box.
double distance_to_box(Vec3 p, const AlignedBox& box) noexcept;

/// Least Euclidean distance between two closed boxes, 0 when they meet. Rounded to
/// nearest, a figure of merit as above (the report's tube clearances); the
/// collision verdicts are the monitor's.
double box_gap(const AlignedBox& a, const AlignedBox& b) noexcept;

}  // namespace tubewatch
