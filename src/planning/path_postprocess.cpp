#include "tubewatch/planning/path_postprocess.hpp"

#include <algorithm>
#include <cmath>

#include "tubewatch/core/error.hpp"

namespace tubewatch {

double path_length(const std::vector<Vec3>& path) noexcept {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) len += distance(path[i - 1], path[i]);
  return len;
}

std::vector<Vec3> subdivide_path(const std::vector<Vec3>& path, double max_segment) {
  if (!(max_segment > 0) || !std::isfinite(max_segment)) {
    throw SettingError("subdivide_path: max_segment must be > 0 and finite");
  }
  std::vector<Vec3> out;
  if (path.empty()) return out;
  out.push_back(path.front());
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec3 a = path[i - 1], b = path[i];
    const double len = distance(a, b);
    const auto parts = static_cast<std::size_t>(std::ceil(len / max_segment));
    // Points a + k/parts (b - a) lie on the segment (up to rounding of a few
    // ulps, far below any inflation margin); the end b is copied exactly.
    for (std::size_t k = 1; k < parts; ++k) {
      const double t = static_cast<double>(k) / static_cast<double>(parts);
      out.push_back(a + (b - a) * t);
    }
    out.push_back(b);
  }
  return out;
}

namespace {

bool all_segments_free(const std::vector<Vec3>& path, const CollisionChecker& checker) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (!checker.is_free(path[i - 1], path[i])) return false;
  }
  return true;
}

}  // namespace

std::vector<Vec3> shortcut_path(const std::vector<Vec3>& path, const CollisionChecker& checker) {
  if (path.size() < 3 || !all_segments_free(path, checker)) return path;
  std::vector<Vec3> out{path.front()};
  std::size_t i = 0;
  while (i + 1 < path.size()) {
    std::size_t j = path.size() - 1;
    while (j > i + 1 && !checker.is_free(path[i], path[j])) --j;  // j = i + 1 is free (checked above)
    out.push_back(path[j]);
    i = j;
  }
  return out;
}

std::vector<Vec3> tighten_path(const std::vector<Vec3>& path, const CollisionChecker& checker, int max_rounds) {
  if (!all_segments_free(path, checker)) return path;
  std::vector<Vec3> p = shortcut_path(path, checker);
  if (p.size() < 3) return p;
  // Each segment halved: a corner the path wraps may need a way point of its own.
  {
    std::vector<Vec3> q{p.front()};
    for (std::size_t i = 1; i < p.size(); ++i) {
      q.push_back(p[i - 1] + (p[i] - p[i - 1]) * 0.5);
      q.push_back(p[i]);
    }
    p = std::move(q);
  }
  for (int round = 0; round < max_rounds; ++round) {
    const double before = path_length(p);
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
      const Vec3 a = p[i - 1], b = p[i + 1], x = p[i];  // x: the way point before this round's moves
      // The closest point of [a, b] to x: the shortest place for x given its
      // neighbours is on that segment.
      const Vec3 ab = b - a;
      const double len2 = dot(ab, ab);
      const double t = len2 > 0 ? std::clamp(dot(x - a, ab) / len2, 0.0, 1.0) : 0.0;
      const Vec3 target = a + ab * t;
      // Moves towards the target, whole, then along each axis alone: a way point
      // held at an edge of a box (axis-aligned) slides along that edge.
      for (int dir = 0; dir < 4; ++dir) {
        const Vec3 cur = p[i];
        Vec3 step = target - cur;
        if (dir > 0) {
          const double along = step[dir - 1];
          step = {};
          step[dir - 1] = along;
        }
        if (step == Vec3{}) continue;
        const double old_len = distance(a, cur) + distance(cur, b);
        double f = 1.0;
        for (int k = 0; k < 20; ++k, f *= 0.5) {
          const Vec3 y = cur + step * f;
          if (distance(a, y) + distance(y, b) < old_len && checker.is_free(a, y) && checker.is_free(y, b)) {
            p[i] = y;
            break;
          }
        }
      }
    }
    if (!(before - path_length(p) >= 1e-9)) break;
  }
  return shortcut_path(p, checker);
}

}  // namespace tubewatch
