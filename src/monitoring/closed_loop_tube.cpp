// Closed-loop tubes (the method and its proofs are in closed_loop_tube.hpp).
#include "tubewatch/monitoring/closed_loop_tube.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tubewatch/control/pi_controller.hpp"
#include "tubewatch/control/waypoint_tracker.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/obstacle_sets.hpp"
#include "tubewatch/models/model_flow.hpp"
#include "tubewatch/models/acting_commands.hpp"
#include "tubewatch/models/velocity_contractor.hpp"
#include "tubewatch/monitoring/tube_windows.hpp"

namespace tubewatch {

// The way point sequence and the tracker settings the tubes follow.
using Route = ClosedLoopRoute;

Route closed_loop_route(const FlightLog& log, const MonitorSettings& st) {
  Route r;
  r.pi.kp = st.closed_loop.kp;
  r.pi.ki = st.closed_loop.ki;
  r.pi.saturation = st.closed_loop.saturation;
  r.pi.reach_margin = st.closed_loop.reach_margin;
  r.pi.final_margin = st.closed_loop.final_margin;
  if (st.closed_loop.path.empty()) {
    // The log's own way points, in flight order, after the start: they already
    // include the intermediate targets, so none are added.
    r.pi.intermediate_spacing = 0.0;
    r.path.push_back(log.samples.front().position);
    for (const FlightSample& s : log.samples) {
      if (r.path.size() == 1 || !(s.waypoint == r.path.back())) r.path.push_back(s.waypoint);
    }
  } else {
    r.path = st.closed_loop.path;
  }
  return r;
}

// The tracker state at sample s: the log's current way point, located on the route.
TrackerState closed_loop_tracker_at(const Route& r, const FlightLog& log, std::size_t s) {
  const Vec3 w = log.samples[s].waypoint;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    if (r.path[i] == w) return {i, w, true, false};
  }
  // An intermediate target on the segment path[i-1] -> path[i].
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const Vec3 a = r.path[i - 1], b = r.path[i];
    const Vec3 ab = b - a, aw = w - a;
    const double len2 = dot(ab, ab);
    if (len2 == 0.0) continue;
    const double t = dot(aw, ab) / len2;
    if (t < 0.0 || t > 1.0) continue;
    if (distance(a + t * ab, w) <= 1e-6) return {i, w, false, false};
  }
  throw SettingError("closed loop: the log's way point at t = " + std::to_string(log.samples[s].t) +
                     " s is not on the path given with --path");
}

// The PI law inside the tube, way point switching and branch merging are the
// ClosedLoopStepper's (closed_loop_stepper.hpp), shared with the online monitor.

namespace {

// The controller's error sum before loop s (paper eq. 3): the sum of
// waypoint - measured position over the loops since the current way point
// became the target, up to s - 1. The log holds exactly the positions the
// controller used, so this is known; outward-rounded sums enclose it.
PiState<Interval> integral_before(const FlightLog& log, std::size_t s) {
  PiState<Interval> st;
  const Vec3 w = log.samples[s].waypoint;
  for (std::size_t i = s; i-- > 0;) {
    const FlightSample& f = log.samples[i];
    if (!(f.waypoint == w)) break;
    for (std::size_t a = 0; a < 3; ++a) {
      const int ai = static_cast<int>(a);
      st.integral[a] += Interval(w[ai]) - Interval(f.position[ai]);
    }
  }
  return st;
}

// One tube from sample s, with the horizon's stepper (reset here: one stepper
// serves every tube, so that no tube allocates its branches).
// `acting`: the log's acting commands for a delayed lag model (acting_commands), else empty;
// `sent`: scratch for the commands sent before the tube.
MonitoredTube closed_loop_tube(const FlightLog& log, const ObstacleSets& obstacles, const UncertainModel& model,
                      const MonitorSettings& st, const Route& route, ClosedLoopStepper& stepper,
                      const std::vector<PositionBox>& measured, const std::vector<IntervalVector3>& acting,
                      std::vector<SentCommand>& sent, std::size_t s, double h) {
  MonitoredTube tube;
  tube.start_sample = s;
  tube.end_sample = tube_end(log, s, h, st.variant, &tube.truncated);
  tube.t_start = log.samples[s].t;
  tube.t_end = log.samples[tube.end_sample].t;
  tube.start_box = box_around(log.samples[s].position, st.sensor_box_m);
  tube.waypoint = log.samples[s].waypoint;
  tube.waypoint_index = log.samples[s].waypoint_index;

  IntervalVector3 v0{};
  if (model.is_lag()) {
    v0 = acting.empty()
             ? lag_initial_velocity(log, s, st.sensor_box_m, model.lag(), &tube.model_contradicted)
             : lag_initial_velocity(log, acting, s, st.sensor_box_m, model.lag(), &tube.model_contradicted);
  }
  // With ki = 0 the integral never enters the law (pi_controller.hpp leaves the
  // term out), so its value at the start is not needed.
  const PiState<Interval> integral = route.pi.ki == 0.0 ? PiState<Interval>{} : integral_before(log, s);
  // The drone model: the commands the controller sent up to this loop (the log's,
  // exact) from the one in force at t_s - L_hi on; later ones come from the PI law.
  sent.clear();
  if (!acting.empty()) {
    const double earliest = (Interval(log.samples[s].t) - Interval(model.lag().latency.ub())).lb();
    std::size_t j = s;
    while (j > 0 && log.samples[j].t > earliest) --j;
    for (; j <= s; ++j) {
      const Vec3& u = log.samples[j].command;
      sent.push_back({log.samples[j].t, {Interval(u.x), Interval(u.y), Interval(u.z)}});
    }
  }
  stepper.reset(OpenLoopPropagator(model, tube.start_box, v0), integral, closed_loop_tracker_at(route, log, s),
                log.samples[s].t, sent);
  tube.comparisons.reserve(tube.end_sample - s);
  if (st.keep_steps) tube.steps.reserve(tube.end_sample - s);

  auto compare = [&](std::size_t j, const PositionBox& box) {
    const PositionBox& mb = measured[j];
    tube.comparisons.push_back(compare_measurement(model.observation, tube.model_contradicted, j, log.samples[j].t,
                                                   mb, log.samples[j].position, box));
  };

  const double period = st.closed_loop.control_rate_hz > 0.0 ? 1.0 / st.closed_loop.control_rate_hz : 0.0;
  std::size_t next_sample = s + 1;
  double t = tube.t_start;
  std::size_t tick_index = 0;
  bool first_tick = true;
  while (next_sample <= tube.end_sample) {
    // The end of this control period: the next logged sample, or the next tick.
    double t_next = log.samples[next_sample].t;
    if (period > 0.0) {
      ++tick_index;
      t_next = std::min(tube.t_end, tube.t_start + static_cast<double>(tick_index) * period);
      if (!(t_next > t)) t_next = log.samples[next_sample].t;
    }
    const Interval dt = Interval(t_next) - Interval(t);
    // The first tick's way point is the logged one, chosen by the controller at
    // that very loop (after its own switch decision): no second switch there.
    const PositionBox over = stepper.advance(dt, /*allow_switch=*/!first_tick);
    first_tick = false;
    obstacles.check(over, t, t_next, &tube.collision);
    if (!tube.may_leave_arena && !obstacles.inside_arena(over)) tube.may_leave_arena = true;
    const PositionBox at_end = stepper.hull();
    // Every logged measurement in (t, t_next] is compared: with the box at its
    // time when it ends the period, else with the set over the period.
    while (next_sample <= tube.end_sample && log.samples[next_sample].t <= t_next) {
      compare(next_sample, log.samples[next_sample].t == t_next ? at_end : over);
      ++next_sample;
    }
    if (st.keep_steps) tube.steps.push_back({t, t_next, at_end, over});
    t = t_next;
  }
  const PositionBox end = stepper.hull();
  const PositionBox target = box_around(tube.waypoint, st.reach_margin_m);
  tube.reach_guaranteed = box_inside(end, target);
  tube.reach_possible = boxes_meet(end, target);
  tube.branches = stepper.branches();
  return tube;
}

}  // namespace

std::vector<MonitoredTube> closed_loop_tubes(const FlightLog& log, const ObstacleSets& obstacles, const UncertainModel& model,
                                    const MonitorSettings& settings, double horizon_s) {
  const Route route = closed_loop_route(log, settings);
  validate(route.pi);
  ClosedLoopStepper stepper(model, route, settings.sensor_box_m, settings.closed_loop.max_branches,
                            settings.closed_loop.zonotope);
  // Each measurement box is compared with ~h * rate tubes: made once.
  std::vector<PositionBox> measured;
  measured.reserve(log.samples.size());
  for (const FlightSample& m : log.samples) measured.push_back(box_around(m.position, settings.sensor_box_m));
  const std::vector<std::size_t> starts =
      tube_starts(log, horizon_s, settings, settings.warm_up_s.value_or(warm_up_for(model)));
  std::vector<IntervalVector3> acting;
  if (model.is_lag() && model.lag().delayed()) acting = acting_commands(log, model.lag());
  std::vector<SentCommand> sent;
  std::vector<MonitoredTube> tubes;
  tubes.reserve(starts.size());
  for (const std::size_t s : starts) {
    tubes.push_back(closed_loop_tube(log, obstacles, model, settings, route, stepper, measured, acting, sent, s,
                                     horizon_s));
  }
  return tubes;
}

}  // namespace tubewatch
