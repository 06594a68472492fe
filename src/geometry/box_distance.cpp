#include "tubewatch/geometry/box_distance.hpp"

#include <algorithm>
#include <cmath>

namespace tubewatch {

double distance_to_box(Vec3 p, const AlignedBox& box) noexcept {
  double s = 0.0;
  for (int i = 0; i < 3; ++i) {
    // Per axis the gap to the slab [min, max] (0 inside it).
    const double g = std::max({box.min[i] - p[i], 0.0, p[i] - box.max[i]});
    s += g * g;
  }
  return std::sqrt(s);
}

double box_gap(const AlignedBox& a, const AlignedBox& b) noexcept {
  double s = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double g = std::max({0.0, a.min[i] - b.max[i], b.min[i] - a.max[i]});
    s += g * g;
  }
  return std::sqrt(s);
}

}  // namespace tubewatch
