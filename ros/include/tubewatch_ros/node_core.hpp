#pragma once
// NodeCore: what tubewatch_node does at each pose, without ROS (so it is tested
// without a master): the PI controller along the plan (PathFollower, the one
// law of the simulator and the monitor), the tube of the next horizon from a
// TubePredictor, and the verdict. The ROS wrapper (apps/tubewatch_node.cpp) only
// converts messages and publishes.
//
// Modes: kControl computes and returns the command; kMonitorOnly watches someone
// else's controller: the command is the latest one seen on cmd_vel
// (on_external_command), and nothing is returned to publish.
// Safety: in kControl with hold_on_alarm, a pose whose tube may hit an obstacle
// (or leave the arena) gets the zero command (the Tello hovers at zero stick)
// instead of the PI command, and the verdict says so. Replanning is the online
// loop's job (issue 6).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tubewatch/control/path_follower.hpp"
#include "tubewatch/control/pi_settings.hpp"
#include "tubewatch_ros/tube_predictor.hpp"

namespace tubewatch::rosbridge {

enum class NodeMode { kControl, kMonitorOnly };

/// "control" / "monitor"; SettingError for another name.
NodeMode parse_node_mode(const std::string& name);

struct NodeSettings {
  NodeMode mode = NodeMode::kControl;
  std::vector<Vec3> path;   ///< the plan, path[0] = start, path.back() = goal (>= 1 point)
  PiSettings pi;            ///< validated by PathFollower
  bool hold_on_alarm = true;
};

struct NodeStep {
  std::optional<Vec3> command;  ///< to publish on cmd_vel (kControl only)
  MonitoredTube tube;                    ///< the predicted tube from this pose
  std::string verdict;          ///< one line, see verdict_line()
  bool finished = false;        ///< goal reached: land
  bool alarm = false;           ///< collision possible or may leave the arena
};

/// The verdict as one parseable line:
///   "t=<s> verdict=<safe|collision-possible|may-leave-arena|goal-reached|no-command>
///    [obstacle=<name> first_t=<s>] reach=<guaranteed|possible|no> wp=<index>
///    width=<m> command=<held|hold-on-alarm|external>"
std::string verdict_line(double t, const MonitoredTube& tube, bool finished, bool have_command,
                         const std::string& command_kind);

class NodeCore {
 public:
  /// Throws SettingError on bad settings, an empty path, a null predictor.
  NodeCore(NodeSettings settings, std::unique_ptr<TubePredictor> predictor);

  /// A new pose at time t (s). Times must increase: an older or repeated pose is
  /// ignored (returns nullopt) rather than fed to the controller twice; a
  /// non-finite pose too.
  std::optional<NodeStep> on_pose(double t, const Vec3& position);
  /// kMonitorOnly: the command the other controller just sent.
  void on_external_command(const Vec3& u) { external_ = u; }

  const NodeSettings& settings() const noexcept { return settings_; }
  bool finished() const noexcept { return follower_.finished(); }

 private:
  NodeSettings settings_;
  std::unique_ptr<TubePredictor> predictor_;
  PathFollower follower_;
  std::optional<Vec3> external_;
  std::optional<double> last_t_;
};

}  // namespace tubewatch::rosbridge
