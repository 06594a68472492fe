#pragma once
// Path post-processing: shortcutting (shorter, still collision-free) and
// intermediate way points (so that the controller's P term does not saturate
// on long segments, as in the authors' driver: at most 0.25 m apart).
#include <vector>

#include "tubewatch/geometry/collision_checker.hpp"
#include "tubewatch/geometry/vec3.hpp"

namespace tubewatch {

/// Length of a polyline (sum of segment lengths, rounded to nearest).
double path_length(const std::vector<Vec3>& path) noexcept;

/// The path with extra way points so that no segment is longer than
/// `max_segment` (m): a segment of length L becomes ceil(L / max_segment) equal
/// parts. Original way points are kept, the geometry is the same polyline.
/// Throws SettingError when max_segment <= 0 or is not finite.
std::vector<Vec3> subdivide_path(const std::vector<Vec3>& path, double max_segment);

/// Greedy shortcutting: from each kept way point, jump to the farthest later
/// way point joined by a free segment (exact check). Keeps the first and last
/// points; every new segment is free for `checker`; the length never
/// increases (triangle inequality). Deterministic. A path whose own segments
/// are not all free is returned unchanged.
std::vector<Vec3> shortcut_path(const std::vector<Vec3>& path, const CollisionChecker& checker);

/// String pulling: the path pulled taut around the obstacles it passes. Rounds of
/// (1) shortcut_path, then (2) each interior way point moved towards the closest
/// point of the segment joining its neighbours (the move halved, up to 20 times,
/// until both its segments are free) when that shortens the path. Stops after
/// `max_rounds` rounds or when a round shortens it by less than 1e-9 m. Keeps
/// the first and last points; every segment is free for `checker` (exact
/// checks); the length never increases (each move is kept only when it
/// shortens). An RRT* path around box corners converges to the locally shortest
/// path through the same corridors (the optimum of its homotopy class, up to the
/// stopping rule). Deterministic. A path whose own segments are not all free is
/// returned unchanged.
std::vector<Vec3> tighten_path(const std::vector<Vec3>& path, const CollisionChecker& checker,
                               int max_rounds = 200);

}  // namespace tubewatch
