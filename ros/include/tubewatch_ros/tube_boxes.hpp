#pragma once
// Tubes and scenes as plain, coloured boxes for RViz (C++20 half; the messages
// are built by ros_messages.hpp).
#include <vector>

#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/scene/scene.hpp"
#include "tubewatch_ros/plain_types.hpp"

namespace tubewatch::rosbridge {

/// The boxes of one tube (its steps' over-step boxes, or its start box when it
/// kept no steps), each marked: collision possible when it meets an obstacle of
/// `scene` inflated by `inflation_m` (exact test on closed boxes), may leave the
/// arena when not inside it, reach guaranteed for the last box when the tube's
/// reach is guaranteed, safe otherwise. The bounds are the tube's exact doubles.
std::vector<PlainBox> mark_tube(const MonitoredTube& tube, const Scene& scene, double inflation_m);

/// The scene's raw obstacle boxes (kObstacle) and its arena (kArena, last).
std::vector<PlainBox> scene_boxes(const Scene& scene);

}  // namespace tubewatch::rosbridge
