// Inflated obstacles and the arena for the collision verdicts (obstacle_sets.hpp).
#include "tubewatch/monitoring/obstacle_sets.hpp"

#include <algorithm>

namespace tubewatch {

ObstacleSets::ObstacleSets(const Scene& scene, double inflation_m) {
  arena_ = to_position_box(scene.arena);
  for (const Obstacle& o : scene.obstacles) {
    PositionBox b = to_position_box(o.box);
    for (Interval& c : b) c = c.inflate(inflation_m);
    boxes_.push_back(b);
    names_.push_back(o.name);
    if (o.velocity) {
      std::array<Interval, 3> v;
      for (std::size_t i = 0; i < 3; ++i) v[i] = Interval((*o.velocity)[i][0], (*o.velocity)[i][1]);
      velocity_.emplace_back(v);
    } else {
      velocity_.emplace_back(std::nullopt);
    }
  }
}

PositionBox ObstacleSets::swept(std::size_t i, double t0, double t1) const {
  PositionBox ob = boxes_.at(i);
  if (velocity_[i]) {
    const Interval t(std::min(t0, t1), std::max(t0, t1));
    for (std::size_t a = 0; a < 3; ++a) ob[a] = ob[a] + t * (*velocity_[i])[a];
  }
  return ob;
}

void ObstacleSets::check(const PositionBox& box, double t0, double t1, CollisionVerdict* verdict) const {
  for (std::size_t i = 0; i < boxes_.size(); ++i) {
    const PositionBox ob = swept(i, t0, t1);
    if (!boxes_meet(box, ob)) continue;
    if (!verdict->possible || t0 < verdict->first_t) {
      verdict->possible = true;
      verdict->first_t = t0;
      verdict->obstacle = names_[i];
      verdict->obstacle_index = i;
    }
    verdict->depth_m = std::max(verdict->depth_m, penetration_depth(box, ob));
  }
}

}  // namespace tubewatch
