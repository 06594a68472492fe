// NodeFacade over NodeCore (see node_facade.hpp; C++20 half).
#include "tubewatch_ros/node_facade.hpp"

#include "tubewatch/core/error.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/io/path_csv.hpp"
#include "tubewatch/planning/planner.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_file.hpp"
#include "tubewatch_ros/node_core.hpp"
#include "tubewatch_ros/tube_boxes.hpp"

namespace tubewatch::rosbridge {

struct NodeFacade::Impl {
  Scene scene;
  double inflation = 0.0;
  double horizon = 0.0;
  std::vector<Vec3> plan;
  std::unique_ptr<NodeCore> core;
};

namespace {

std::vector<Vec3> load_plan(const NodeFacadeSettings& s, const Scene& scene) {
  if (!s.path_file.empty()) return read_path_csv(s.path_file);
  if (!s.waypoints.empty()) {
    if (s.waypoints.size() % 3 != 0) {
      throw SettingError("node: waypoints must be a flat list x1,y1,z1,x2,... (a multiple of 3)");
    }
    std::vector<Vec3> p;
    for (std::size_t i = 0; i < s.waypoints.size(); i += 3) {
      p.push_back({s.waypoints[i], s.waypoints[i + 1], s.waypoints[i + 2]});
    }
    return p;
  }
  // No plan given: RRT* in the scene from its start to its goal (seeded: reproducible).
  PlannerSettings ps;
  ps.seed = static_cast<std::uint64_t>(s.plan_seed);
  ps.max_iterations = static_cast<std::size_t>(std::max(1, s.plan_iterations));
  const PlanResult r = make_planner("rrtstar")->plan(scene, ps);
  if (!r.success) throw SettingError("node: no plan found from the scene's start to its goal; give a path");
  return r.path;
}

}  // namespace

NodeFacade::NodeFacade(const NodeFacadeSettings& s) : impl_(std::make_unique<Impl>()) {
  impl_->scene = s.scene_file.empty() ? u2is_scene() : load_scene(s.scene_file);
  NodeSettings ns;
  ns.mode = parse_node_mode(s.mode);
  ns.hold_on_alarm = s.hold_on_alarm;
  PiSettings& pi = ns.pi;
  pi.kp = s.kp.value_or(pi.kp);
  pi.ki = s.ki.value_or(pi.ki);
  pi.saturation = s.saturation.value_or(pi.saturation);
  pi.rate_hz = s.control_rate.value_or(pi.rate_hz);
  pi.reach_margin = s.reach_margin.value_or(pi.reach_margin);
  pi.final_margin = s.final_margin.value_or(pi.final_margin);
  pi.intermediate_spacing = s.intermediate_spacing.value_or(pi.intermediate_spacing);
  validate(pi);
  ns.path = load_plan(s, impl_->scene);
  HeldCommandSettings hs;
  hs.horizon_s = s.horizon.value_or(hs.horizon_s);
  hs.sensor_box_m = s.sensor_box.value_or(hs.sensor_box_m);
  hs.inflation_m = s.inflation.value_or(hs.inflation_m);
  hs.reach_margin_m = pi.reach_margin;
  hs.step_s = pi.period();
  impl_->inflation = hs.inflation_m < 0.0 ? impl_->scene.inflation : hs.inflation_m;
  impl_->horizon = hs.horizon_s;
  const auto preset = model_preset(s.model);
  UncertainModel model = preset ? *preset : load_model(s.model);
  impl_->plan = ns.path;
  impl_->core = std::make_unique<NodeCore>(
      ns, std::make_unique<HeldCommandPredictor>(std::move(model), impl_->scene, hs));
}

NodeFacade::~NodeFacade() = default;

bool NodeFacade::on_pose(double t, const PlainPoint& p, bool want_boxes, NodeFacadeStep* out) {
  const auto step = impl_->core->on_pose(t, {p.x, p.y, p.z});
  if (!step) return false;
  out->has_command = step->command.has_value();
  if (step->command) out->command = {step->command->x, step->command->y, step->command->z};
  out->verdict = step->verdict;
  out->finished = step->finished;
  out->alarm = step->alarm;
  out->boxes.clear();
  if (want_boxes) out->boxes = mark_tube(step->tube, impl_->scene, impl_->inflation);
  return true;
}

void NodeFacade::on_external_command(const PlainPoint& u) { impl_->core->on_external_command({u.x, u.y, u.z}); }

bool NodeFacade::monitor_only() const { return impl_->core->settings().mode == NodeMode::kMonitorOnly; }
double NodeFacade::horizon_s() const { return impl_->horizon; }

std::vector<PlainPoint> NodeFacade::plan() const {
  std::vector<PlainPoint> out;
  for (const Vec3& w : impl_->plan) out.push_back({w.x, w.y, w.z});
  return out;
}

std::vector<PlainBox> NodeFacade::scene_boxes() const { return rosbridge::scene_boxes(impl_->scene); }

}  // namespace tubewatch::rosbridge
