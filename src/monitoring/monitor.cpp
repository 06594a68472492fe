// The monitor's driver: tube starts, propagation, verdicts and scores (monitor.hpp).
#include "tubewatch/monitoring/monitor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "tubewatch/core/error.hpp"
#include "tubewatch/monitoring/airframe_split.hpp"
#include "tubewatch/monitoring/closed_loop_tube.hpp"
#include "tubewatch/monitoring/obstacle_sets.hpp"
#include "tubewatch/models/model_flow.hpp"
#include "tubewatch/models/acting_commands.hpp"
#include "tubewatch/models/velocity_contractor.hpp"
#include "tubewatch/monitoring/tube_windows.hpp"
#include "tubewatch/monitoring/validated_propagator.hpp"

namespace tubewatch {

const char* to_string(MonitorMode m) noexcept {
  return m == MonitorMode::kOpenLoop ? "open-loop" : "closed-loop";
}

void MonitorSettings::validate() const {
  if (horizons_s.empty()) throw SettingError("horizons: at least one horizon is needed");
  for (double h : horizons_s) {
    if (!(h > 0.0) || !std::isfinite(h)) {
      throw SettingError("horizons: every horizon must be a finite number of seconds > 0, got " +
                         std::to_string(h));
    }
  }
  if (!(sensor_box_m >= 0.0) || !std::isfinite(sensor_box_m)) {
    throw SettingError("sensor-box: must be a finite half-width >= 0 m");
  }
  if (warm_up_s && (!(*warm_up_s >= 0.0) || !std::isfinite(*warm_up_s))) {
    throw SettingError("warm-up: must be a finite number of seconds >= 0");
  }
  if (inflation_m && (!(*inflation_m >= 0.0) || !std::isfinite(*inflation_m))) {
    throw SettingError("inflation: must be a finite length >= 0 m");
  }
  if (!(reach_margin_m >= 0.0) || !std::isfinite(reach_margin_m)) {
    throw SettingError("reach-margin: must be a finite length >= 0 m");
  }
  if (variant.nominal_rate_hz < 0.0 || variant.nominal_dt_hz < 0.0) {
    throw SettingError("replay variant: rates must be >= 0");
  }
  const ClosedLoopSettings& c = closed_loop;
  if (mode == MonitorMode::kClosedLoop) {
    if (!(c.kp >= 0.0) || !std::isfinite(c.kp)) throw SettingError("kp: must be finite and >= 0");
    if (!(c.ki >= 0.0) || !std::isfinite(c.ki)) throw SettingError("ki: must be finite and >= 0");
    if (!(c.saturation > 0.0)) throw SettingError("saturation: must be > 0");
    if (!(c.control_rate_hz >= 0.0) || !std::isfinite(c.control_rate_hz)) {
      throw SettingError("control-rate: must be a finite rate >= 0 Hz (0: the log's samples)");
    }
    if (!(c.reach_margin >= 0.0) || !(c.final_margin >= 0.0)) {
      throw SettingError("reach-margin: must be >= 0 m");
    }
    if (c.max_branches < 1) throw SettingError("max_branches: must be >= 1");
  }
  if (airframe_splits < 1 || airframe_splits > 16) {
    throw SettingError("airframe-splits: must be between 1 and 16");
  }
  if (parse_propagator(integrator)) {  // throws SettingError on an unknown name
    if (mode != MonitorMode::kOpenLoop) {
      throw SettingError("integrator: a validated method (" + integrator +
                         ") is only supported in open loop; use --integrator exact for closed loop");
    }
    if (variant.nominal_dt_hz > 0.0) {
      throw SettingError("integrator: a validated method needs the logged sample times (nominal_dt_hz must be 0)");
    }
  }
}

double warm_up_for(const UncertainModel& model) noexcept {
  if (model.is_lag() && model.lag().delayed()) return model.lag().latency.ub() + 0.25;
  return 0.0;
}

Scores score(const std::vector<MonitoredTube>& tubes) {
  Scores s;
  double width_sum = 0.0;
  for (const MonitoredTube& t : tubes) {
    for (const Comparison& c : t.comparisons) {
      ++s.comparisons;
      if (c.meets) ++s.intersections;
      if (c.inside) ++s.inclusions;
      width_sum += c.box_width_m;
      s.max_width_m = std::max(s.max_width_m, c.box_width_m);
    }
  }
  if (s.comparisons == 0) {
    s.c_cap = s.c_sub = s.mean_width_m = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  const double n = static_cast<double>(s.comparisons);
  s.c_cap = static_cast<double>(s.intersections) / n;
  s.c_sub = static_cast<double>(s.inclusions) / n;
  s.mean_width_m = width_sum / n;
  return s;
}

namespace {

Interval step_length(const FlightLog& log, std::size_t k, const ReplayVariant& v) {
  if (v.nominal_dt_hz > 0.0) return Interval(1.0) / Interval(v.nominal_dt_hz);
  return Interval(log.samples[k + 1].t) - Interval(log.samples[k].t);
}

std::array<double, 3> command_of(const FlightLog& log, std::size_t k, int offset) {
  const auto n = static_cast<long long>(log.samples.size());
  long long j = static_cast<long long>(k) + offset;
  j = std::clamp(j, 0LL, n - 1);
  const Vec3& u = log.samples[static_cast<std::size_t>(j)].command;
  return {u.x, u.y, u.z};
}

// A tube whose start box comes from measurement `box_sample` and whose steps run
// from sample s to sample e (box_sample == s except in the authors' loop).
// `acting`: the log's acting commands for a delayed lag model (acting_commands), else empty.
MonitoredTube open_loop_tube(const FlightLog& log, const ObstacleSets& obstacles,
                    const UncertainModel& model, const MonitorSettings& st,
                    const std::vector<IntervalVector3>& acting, std::size_t box_sample,
                    std::size_t s, std::size_t e, bool truncated) {
  MonitoredTube tube;
  const std::size_t n = log.samples.size();
  tube.start_sample = s;
  tube.end_sample = e;
  tube.truncated = truncated;
  tube.t_start = log.samples[s].t;
  tube.t_end = log.samples[tube.end_sample].t;
  tube.start_box = box_around(log.samples[box_sample].position, st.sensor_box_m);
  tube.waypoint = log.samples[s].waypoint;
  tube.waypoint_index = log.samples[s].waypoint_index;

  IntervalVector3 v0{};
  if (model.is_lag()) {
    v0 = acting.empty()
             ? lag_initial_velocity(log, box_sample, st.sensor_box_m, model.lag(), &tube.model_contradicted)
             : lag_initial_velocity(log, acting, box_sample, st.sensor_box_m, model.lag(), &tube.model_contradicted);
  }
  OpenLoopPropagator prop(model, tube.start_box, v0);
  // A validated method integrates the whole tube at once; the loop below then reads its boxes.
  std::vector<PropagatedSample> validated;
  if (const auto method = parse_propagator(st.integrator); method && s < e) {
    std::vector<double> times;
    std::vector<std::array<double, 3>> commands;
    for (std::size_t k = s; k <= e; ++k) times.push_back(log.samples[k].t);
    for (std::size_t k = s; k < e; ++k) commands.push_back(command_of(log, k, st.variant.command_offset));
    validated = validated_open_loop_tube(model, tube.start_box, v0, times, commands,
                                         monitor_integrator_settings(*method));
  }
  PositionBox end_box = tube.start_box;

  auto compare = [&](std::size_t box_sample, const PositionBox& box) {
    const long long j = static_cast<long long>(box_sample) + st.variant.comparison_offset;
    if (j < 0 || j >= static_cast<long long>(n)) return;
    const FlightSample& m = log.samples[static_cast<std::size_t>(j)];
    const PositionBox mb = box_around(m.position, st.sensor_box_m);
    tube.comparisons.push_back(compare_measurement(model.observation, tube.model_contradicted,
                                                   static_cast<std::size_t>(j), m.t, mb, m.position, box));
  };
  if (st.variant.compare_start) compare(s, tube.start_box);

  if (st.keep_steps) tube.steps.reserve(tube.end_sample - s);
  for (std::size_t k = s; k < tube.end_sample; ++k) {
    PositionBox over;
    if (!acting.empty()) {
      over = prop.step(step_length(log, k, st.variant), acting[k]);
      end_box = prop.position();
    } else if (validated.empty()) {
      over = prop.step(step_length(log, k, st.variant), command_of(log, k, st.variant.command_offset));
      end_box = prop.position();
    } else {
      over = validated[k - s].over_step;
      end_box = validated[k - s].at_end;
    }
    const double t0 = log.samples[k].t, t1 = log.samples[k + 1].t;
    // The authors check only the box at the end of each step.
    const PositionBox& checked = st.variant.authors_loop ? end_box : over;
    obstacles.check(checked, st.variant.authors_loop ? t1 : t0, t1, &tube.collision);
    if (!tube.may_leave_arena && !obstacles.inside_arena(checked)) tube.may_leave_arena = true;
    compare(k + 1, end_box);
    if (st.keep_steps) tube.steps.push_back({t0, t1, end_box, over});
  }
  const PositionBox target = box_around(tube.waypoint, st.reach_margin_m);
  tube.reach_guaranteed = box_inside(end_box, target);
  tube.reach_possible = boxes_meet(end_box, target);
  return tube;
}

/// The horizon's scores and verdicts from its tubes.
void summarise(HorizonResult& r) {
  r.scores = score(r.tubes);
  for (const MonitoredTube& t : r.tubes) {
    if (t.collision.possible) {
      r.collision = true;
      if (t.collision.first_t < r.first_collision_t) {
        r.first_collision_t = t.collision.first_t;
        r.first_collision_obstacle = t.collision.obstacle;
      }
      r.max_depth_m = std::max(r.max_depth_m, t.collision.depth_m);
    }
    r.may_leave_arena = r.may_leave_arena || t.may_leave_arena;
  }
}

}  // namespace

HorizonResult monitor_horizon(const FlightLog& log, const Scene& scene, const UncertainModel& model,
                              const MonitorSettings& settings, double horizon_s) {
  settings.validate();
  model.validate();
  if (settings.airframe_splits > 1) {
    // The union of the sub-models' tubes (airframe_split.hpp: why it encloses the
    // model's flights). Each sub-model keeps the warm-up of the whole model, whose
    // latency it shares, so the tubes start at the same samples.
    MonitorSettings one = settings;
    one.airframe_splits = 1;
    one.warm_up_s = settings.warm_up_s.value_or(warm_up_for(model));
    std::vector<std::vector<MonitoredTube>> per_model;
    for (const UncertainModel& m : split_airframe(model, settings.airframe_splits)) {
      per_model.push_back(monitor_horizon(log, scene, m, one, horizon_s).tubes);
    }
    HorizonResult r;
    r.horizon_s = horizon_s;
    r.mode = settings.mode;
    r.tubes = unite_tubes(per_model);
    summarise(r);
    return r;
  }
  if (!(horizon_s > 0.0) || !std::isfinite(horizon_s)) {
    throw SettingError("horizon: must be a finite number of seconds > 0");
  }
  const std::size_t n = log.samples.size();
  if (n < 2) {
    throw InputError({log.source, 0, "samples"}, "a flight log needs at least two samples to monitor");
  }
  const ObstacleSets obstacles(scene, settings.inflation_m.value_or(scene.inflation));

  std::vector<IntervalVector3> acting;
  if (model.is_lag() && model.lag().delayed()) {
    if (parse_propagator(settings.integrator)) {
      throw SettingError("integrator: a validated method does not support a model with latency or heading; use --integrator exact");
    }
    acting = acting_commands(log, model.lag());
  }
  HorizonResult r;
  r.horizon_s = horizon_s;
  r.mode = settings.mode;
  if (settings.mode == MonitorMode::kClosedLoop) {
    r.tubes = closed_loop_tubes(log, obstacles, model, settings, horizon_s);
  } else {
    if (settings.variant.authors_loop) {
      const double rate = settings.variant.nominal_rate_hz > 0.0 ? settings.variant.nominal_rate_hz : 100.0;
      const auto R = static_cast<std::size_t>(std::llround(std::max(1.0, horizon_s * rate)));
      std::size_t simulations = 0;
      for (std::size_t index = 0; index + 1 < n; ++index) {
        const bool last = index + R > n - 1;
        if (index % R != 0 && !last) continue;
        const std::size_t first = simulations * R;
        const std::size_t end = last ? n - 1 : index + R;
        if (first < end) r.tubes.push_back(open_loop_tube(log, obstacles, model, settings, acting, index, first, end, last));
        ++simulations;
        if (last) break;
      }
    } else {
      for (const std::size_t s : tube_starts(log, horizon_s, settings, settings.warm_up_s.value_or(warm_up_for(model)))) {
        bool truncated = false;
        const std::size_t e = tube_end(log, s, horizon_s, settings.variant, &truncated);
        r.tubes.push_back(open_loop_tube(log, obstacles, model, settings, acting, s, s, e, truncated));
      }
    }
  }

  summarise(r);
  return r;
}

MonitorResult monitor_flight(const FlightLog& log, const Scene& scene, const UncertainModel& model,
                             const MonitorSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  settings.validate();
  MonitorResult res;
  res.model = model;
  res.settings = settings;
  for (double h : settings.horizons_s) res.horizons.push_back(monitor_horizon(log, scene, model, settings, h));
  res.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace tubewatch
