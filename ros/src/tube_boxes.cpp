// Tubes and scenes as plain coloured boxes (see tube_boxes.hpp).
#include "tubewatch_ros/tube_boxes.hpp"

#include "tubewatch/models/position_box.hpp"

namespace tubewatch::rosbridge {
namespace {

PlainBox plain_box(const PositionBox& b, BoxVerdict v) {
  return {{b[0].lb(), b[1].lb(), b[2].lb()}, {b[0].ub(), b[1].ub(), b[2].ub()}, v};
}

}  // namespace

std::vector<PlainBox> mark_tube(const MonitoredTube& tube, const Scene& scene, double inflation_m) {
  std::vector<PositionBox> boxes;
  for (const PositionStep& s : tube.steps) boxes.push_back(s.over_step);
  if (boxes.empty()) boxes.push_back(tube.start_box);
  std::vector<PositionBox> obstacles;
  for (const Obstacle& o : scene.obstacles) {
    PositionBox b = to_position_box(o.box);
    for (Interval& c : b) c = c.inflate(inflation_m);  // outward: never misses a contact
    obstacles.push_back(b);
  }
  const PositionBox arena = to_position_box(scene.arena);
  std::vector<PlainBox> out;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    BoxVerdict v = BoxVerdict::kSafe;
    bool hit = false;
    for (const PositionBox& o : obstacles) hit = hit || boxes_meet(boxes[i], o);
    if (hit) {
      v = BoxVerdict::kCollisionPossible;
    } else if (!box_inside(boxes[i], arena)) {
      v = BoxVerdict::kMayLeaveArena;
    } else if (i + 1 == boxes.size() && tube.reach_guaranteed) {
      v = BoxVerdict::kReachGuaranteed;
    }
    out.push_back(plain_box(boxes[i], v));
  }
  return out;
}

std::vector<PlainBox> scene_boxes(const Scene& scene) {
  std::vector<PlainBox> out;
  for (const Obstacle& o : scene.obstacles) out.push_back(plain_box(to_position_box(o.box), BoxVerdict::kObstacle));
  out.push_back(plain_box(to_position_box(scene.arena), BoxVerdict::kArena));
  return out;
}

}  // namespace tubewatch::rosbridge
