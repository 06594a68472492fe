// The node's default tube predictor (see tube_predictor.hpp).
#include "tubewatch_ros/tube_predictor.hpp"

#include <algorithm>
#include <cmath>

#include "tubewatch/core/error.hpp"
#include "tubewatch/models/model_flow.hpp"
#include "tubewatch/models/position_box.hpp"

namespace tubewatch::rosbridge {
namespace {

double effective_inflation(const Scene& scene, const HeldCommandSettings& s) {
  return s.inflation_m < 0.0 ? scene.inflation : s.inflation_m;
}

}  // namespace

void HeldCommandSettings::validate() const {
  const auto ok = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!ok(horizon_s)) throw SettingError("predictor: horizon_s must be > 0");
  if (!ok(step_s)) throw SettingError("predictor: step_s must be > 0");
  if (!(std::isfinite(sensor_box_m) && sensor_box_m >= 0.0)) {
    throw SettingError("predictor: sensor_box_m must be >= 0");
  }
  if (!std::isfinite(inflation_m)) throw SettingError("predictor: inflation_m must be finite");
  if (!ok(reach_margin_m)) throw SettingError("predictor: reach_margin_m must be > 0");
  if (horizon_s / step_s > 1e6) throw SettingError("predictor: more than 10^6 steps per horizon");
}

HeldCommandPredictor::HeldCommandPredictor(UncertainModel model, const Scene& scene,
                                           HeldCommandSettings settings)
    : model_(std::move(model)),
      obstacles_(scene, effective_inflation(scene, settings)),
      settings_(settings) {
  model_.validate();
  settings_.validate();
}

MonitoredTube HeldCommandPredictor::predict(const PredictionRequest& r) {
  MonitoredTube tube;
  tube.t_start = r.t;
  tube.start_box = box_around(r.position, settings_.sensor_box_m);
  tube.waypoint = r.waypoint;
  tube.waypoint_index = r.waypoint_index;
  IntervalVector3 v0{};
  if (model_.is_lag()) {
    const auto& vm = model_.lag().v_max;
    for (std::size_t a = 0; a < 3; ++a) v0[a] = Interval(-vm[a], vm[a]);
  }
  OpenLoopPropagator prop(model_, tube.start_box, v0);
  const std::array<double, 3> u{r.command.x, r.command.y, r.command.z};
  const auto n = static_cast<std::size_t>(std::ceil(settings_.horizon_s / settings_.step_s));
  tube.may_leave_arena = !obstacles_.inside_arena(tube.start_box);
  obstacles_.check(tube.start_box, r.t, r.t, &tube.collision);
  double t0 = r.t;
  for (std::size_t k = 0; k < n; ++k) {
    // The last step ends exactly at the horizon. The step length is known exactly
    // (a double) but t0 + dt may round: the times only label the boxes.
    const double dt = std::min(settings_.step_s, settings_.horizon_s - static_cast<double>(k) * settings_.step_s);
    if (!(dt > 0.0)) break;
    const PositionBox over = prop.step(Interval(dt), u);
    const double t1 = t0 + dt;
    tube.steps.push_back({t0, t1, prop.position(), over});
    obstacles_.check(over, t0, t1, &tube.collision);
    tube.may_leave_arena = tube.may_leave_arena || !obstacles_.inside_arena(over);
    t0 = t1;
  }
  tube.t_end = t0;
  const PositionBox goal_box = box_around(r.waypoint, settings_.reach_margin_m);
  const PositionBox& end = tube.steps.empty() ? tube.start_box : tube.steps.back().at_end;
  tube.reach_guaranteed = box_inside(end, goal_box);
  tube.reach_possible = boxes_meet(end, goal_box);
  return tube;
}

}  // namespace tubewatch::rosbridge
