#include "tubewatch/scene/scene_checker.hpp"

namespace tubewatch {

CollisionChecker make_collision_checker(const Scene& scene) {
  std::vector<AlignedBox> boxes;
  boxes.reserve(scene.obstacles.size());
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) boxes.push_back(scene.inflated(i));
  return CollisionChecker(scene.planning_arena(), std::move(boxes));
}

}  // namespace tubewatch
