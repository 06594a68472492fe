// tubewatch_node's per-pose logic (see node_core.hpp).
#include "tubewatch_ros/node_core.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tubewatch/core/error.hpp"
#include "tubewatch/models/position_box.hpp"

namespace tubewatch::rosbridge {

NodeMode parse_node_mode(const std::string& name) {
  if (name == "control") return NodeMode::kControl;
  if (name == "monitor") return NodeMode::kMonitorOnly;
  throw SettingError("node: mode must be 'control' or 'monitor', got '" + name + "'");
}

std::string verdict_line(double t, const MonitoredTube& tube, bool finished, bool have_command,
                         const std::string& command_kind) {
  std::ostringstream o;
  o.precision(6);
  o << std::fixed << "t=" << t << " verdict=";
  if (!have_command) {
    o << "no-command";
  } else if (tube.collision.possible) {
    o << "collision-possible obstacle=" << tube.collision.obstacle
      << " first_t=" << tube.collision.first_t;
  } else if (tube.may_leave_arena) {
    o << "may-leave-arena";
  } else if (finished) {
    o << "goal-reached";
  } else {
    o << "safe";
  }
  o << " reach=" << (tube.reach_guaranteed ? "guaranteed" : (tube.reach_possible ? "possible" : "no"))
    << " wp=" << tube.waypoint_index;
  double width = largest_side(tube.start_box);
  for (const PositionStep& s : tube.steps) width = std::max(width, largest_side(s.over_step));
  o << " width=" << width << " command=" << command_kind;
  return o.str();
}

NodeCore::NodeCore(NodeSettings settings, std::unique_ptr<TubePredictor> predictor)
    : settings_(std::move(settings)),
      predictor_(std::move(predictor)),
      follower_(settings_.path, settings_.pi) {
  if (!predictor_) throw SettingError("node: no tube predictor");
}

std::optional<NodeStep> NodeCore::on_pose(double t, const Vec3& p) {
  if (!std::isfinite(t) || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
    return std::nullopt;
  }
  if (last_t_ && t <= *last_t_) return std::nullopt;
  last_t_ = t;

  NodeStep out;
  PredictionRequest req;
  req.t = t;
  req.position = p;
  std::string kind;
  bool have_command = true;
  if (settings_.mode == NodeMode::kControl) {
    const FollowerOutput f = follower_.step(p);
    req.command = f.command;
    req.waypoint = f.waypoint;
    req.waypoint_index = f.waypoint_index;
    out.finished = f.finished;
    kind = "held";
  } else {
    // The way point the other controller steers to is not known: track the plan
    // with our own follower, for the reach verdict only.
    const FollowerOutput f = follower_.step(p);
    req.waypoint = f.waypoint;
    req.waypoint_index = f.waypoint_index;
    out.finished = f.finished;
    have_command = external_.has_value();
    req.command = external_.value_or(Vec3{});
    kind = "external";
  }
  out.tube = predictor_->predict(req);
  out.alarm = out.tube.collision.possible || out.tube.may_leave_arena;
  if (settings_.mode == NodeMode::kControl) {
    if (out.alarm && settings_.hold_on_alarm) {
      out.command = Vec3{};
      kind = "hold-on-alarm";
    } else {
      out.command = req.command;
    }
  }
  out.verdict = verdict_line(t, out.tube, out.finished, have_command, kind);
  return out;
}

}  // namespace tubewatch::rosbridge
