#pragma once
// Test oracle: the closed-loop tube as it was computed before it was made fast
// (commit 518415e, src/monitoring/closed_loop_stepper.cpp and
// closed_loop_tube.cpp), kept here unchanged but for the names, so that the
// fast implementation in the library can be compared with it box by box.
//
// Straightforward on purpose: the whole PI law on Intervals three times per
// tick, both bounds of every interval, the integral carried even when ki = 0,
// a new stepper for every tube. Do not optimise this file: its value is that
// it is the slow, obviously-transcribed version of closed_loop_tube.hpp.
#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/control/pi_controller.hpp"
#include "tubewatch/control/waypoint_tracker.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/monitoring/obstacle_sets.hpp"
#include "tubewatch/models/model_flow.hpp"
#include "tubewatch/models/velocity_contractor.hpp"
#include "tubewatch/models/position_box.hpp"
#include "tubewatch/monitoring/tube_windows.hpp"
#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch::test::reference {

inline Interval squared_distance(const PositionBox& b, Vec3 p) {
  Interval lo(0.0), hi(0.0);
  for (std::size_t i = 0; i < 3; ++i) {
    const Interval d = b[i] - Interval(p[static_cast<int>(i)]);
    lo += sqr(Interval(d.mig()));
    hi += sqr(Interval(d.mag()));
  }
  return Interval(lo.lb(), hi.ub());
}

inline PositionBox with_noise(const PositionBox& b, double r) {
  return {b[0].inflate(r), b[1].inflate(r), b[2].inflate(r)};
}

inline std::array<Interval, 3> as_array(const PositionBox& b) { return {b[0], b[1], b[2]}; }

/// The pre-change ClosedLoopStepper.
class Stepper {
 public:
  Stepper(const UncertainModel& model, const ClosedLoopRoute& route, double sensor_box_m,
          std::size_t max_branches)
      : model_(&model), route_(&route), sensor_r_(sensor_box_m), max_branches_(max_branches) {
    branches_.reserve(2 * max_branches + 2);
  }

  void reset(const OpenLoopPropagator& start, const PiState<Interval>& pi, const TrackerState& tracker) {
    branches_.clear();
    branches_.push_back({start, start.position(), pi, tracker});
  }

  PositionBox advance(const Interval& dt, bool allow_switch = true) {
    if (allow_switch) {
      switch_waypoints();
      merge_equal_trackers();
    }
    PositionBox over{};
    bool first = true;
    for (Branch& b : branches_) {
      const PositionBox o = tick(b, dt);
      over = first ? o : box_hull(over, o);
      first = false;
    }
    merge_equal_trackers();
    return over;
  }

  PositionBox hull() const {
    PositionBox h = branches_.front().position;
    for (const Branch& b : branches_) h = box_hull(h, b.position);
    return h;
  }
  std::size_t branches() const noexcept { return branches_.size(); }
  bool all_finished() const noexcept {
    return std::all_of(branches_.begin(), branches_.end(), [](const Branch& b) { return b.tracker.finished; });
  }

 private:
  struct Branch {
    OpenLoopPropagator prop;
    PositionBox position;
    PiState<Interval> pi;
    TrackerState tracker;
  };

  PositionBox tick(Branch& br, const Interval& dt) const {
    const UncertainModel& model = *model_;
    const ClosedLoopRoute& route = *route_;
    const double sensor_r = sensor_r_;
    const PositionBox measured = with_noise(br.position, sensor_r);
    const bool finished = br.tracker.finished;
    PiStep<Interval> whole{};
    if (finished) {
      const Interval any(-route.pi.saturation, route.pi.saturation);
      whole.command = {any, any, any};
      whole.state = br.pi;
    } else {
      whole = pi_step<Interval>(route.pi, br.pi, as_array(measured), br.tracker.target);
    }
    const IntervalVector3 u_box{whole.command[0], whole.command[1], whole.command[2]};

    if (model.is_affine() && route.pi.ki == 0.0 && !finished) {
      const AffineVelocityModel& a = model.affine();
      bool monotone = true;
      for (std::size_t i = 0; i < 3; ++i) {
        if ((Interval(dt.ub()) * a.alpha[i][i].mag() * route.pi.kp).ub() > 1.0) monotone = false;
      }
      if (monotone) {
        PositionBox lo_corner{}, hi_corner{};
        for (std::size_t i = 0; i < 3; ++i) {
          lo_corner[i] = Interval(br.position[i].lb()).inflate(sensor_r);
          hi_corner[i] = Interval(br.position[i].ub()).inflate(sensor_r);
        }
        const auto u_lo = pi_step<Interval>(route.pi, br.pi, as_array(lo_corner), br.tracker.target).command;
        const auto u_hi = pi_step<Interval>(route.pi, br.pi, as_array(hi_corner), br.tracker.target).command;
        PositionBox next{};
        for (std::size_t i = 0; i < 3; ++i) {
          Interval cross(0.0);
          if (!a.diagonal) {
            for (std::size_t j = 0; j < 3; ++j) {
              if (j != i) cross += a.alpha[i][j] * u_box[j];
            }
          }
          const Interval f_lo =
              Interval(br.position[i].lb()) + dt * (a.alpha[i][i] * u_lo[i] + a.beta[i] + cross);
          const Interval f_hi =
              Interval(br.position[i].ub()) + dt * (a.alpha[i][i] * u_hi[i] + a.beta[i] + cross);
          next[i] = Interval(f_lo.lb(), std::max(f_lo.lb(), f_hi.ub()));
        }
        const PositionBox over = box_hull(br.position, next);
        br.position = next;
        br.pi = whole.state;
        return over;
      }
    }
    if (model.is_affine()) {
      const IntervalVector3 v = model.affine().velocity(u_box);
      PositionBox next{};
      for (std::size_t i = 0; i < 3; ++i) next[i] = br.position[i] + dt * v[i];
      const PositionBox over = box_hull(br.position, next);
      br.position = next;
      br.pi = whole.state;
      return over;
    }
    const PositionBox over = br.prop.step(dt, u_box);
    br.position = br.prop.position();
    br.pi = whole.state;
    return over;
  }

  void switch_waypoints() {
    const ClosedLoopRoute& route = *route_;
    const std::size_t n = branches_.size();
    for (std::size_t b = 0; b < n; ++b) {
      if (branches_[b].tracker.finished) continue;
      const double margin = target_margin(route.path, route.pi, branches_[b].tracker);
      const Interval m2 = sqr(Interval(margin));
      const Interval d2 =
          squared_distance(with_noise(branches_[b].position, sensor_r_), branches_[b].tracker.target);
      const double slack = 1e-12;
      const bool certainly = d2.ub() < m2.lb() * (1.0 - slack);
      const bool possibly = d2.lb() < m2.ub() * (1.0 + slack);
      if (!possibly) continue;
      Branch switched = branches_[b];
      // The switch test's box: the measurement within the margin of the target,
      // the position within the sensor box of it (closed_loop_stepper.cpp).
      const double rad = (sqrt(Interval(m2.ub() * (1.0 + slack))) + Interval(sensor_r_)).ub();
      PositionBox reach{};
      bool empty = false;
      for (std::size_t i = 0; i < 3; ++i) {
        const Interval c(branches_[b].tracker.target[static_cast<int>(i)]);
        reach[i] = Interval((c - Interval(rad)).lb(), (c + Interval(rad)).ub());
        empty = empty || (switched.position[i] & reach[i]).is_empty();
      }
      if (!empty) {
        for (std::size_t i = 0; i < 3; ++i) switched.position[i] &= reach[i];
        if (!model_->is_affine()) switched.prop.restrict_position(reach);
      }
      switched.tracker = tubewatch::advance(route.path, route.pi, branches_[b].tracker);
      switched.pi = PiState<Interval>{};
      if (certainly) {
        branches_[b] = switched;
      } else {
        branches_.push_back(switched);
      }
    }
  }

  void merge_equal_trackers() {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < branches_.size(); ++i) {
      std::size_t j = 0;
      while (j < kept && !(branches_[j].tracker == branches_[i].tracker)) ++j;
      if (j == kept) {
        if (i != kept) branches_[kept] = branches_[i];
        ++kept;
        continue;
      }
      Branch& into = branches_[j];
      const Branch& b = branches_[i];
      into.position = box_hull(into.position, b.position);
      into.prop.hull_with(b.prop);
      for (std::size_t a = 0; a < 3; ++a) into.pi.integral[a] |= b.pi.integral[a];
    }
    branches_.erase(branches_.begin() + static_cast<std::ptrdiff_t>(kept), branches_.end());
    if (branches_.size() > max_branches_) {
      throw ValidationError("closed loop: more than " + std::to_string(max_branches_) +
                            " way point branches in one tube; raise max_branches or shorten the horizon");
    }
  }

  const UncertainModel* model_;
  const ClosedLoopRoute* route_;
  double sensor_r_;
  std::size_t max_branches_;
  std::vector<Branch> branches_;
};

inline PiState<Interval> integral_before(const FlightLog& log, std::size_t s) {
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

/// The pre-change closed_loop_tube (one tube from sample s).
inline MonitoredTube closed_loop_tube(const FlightLog& log, const ObstacleSets& obstacles, const UncertainModel& model,
                             const MonitorSettings& st, const ClosedLoopRoute& route, std::size_t s, double h) {
  MonitoredTube tube;
  tube.start_sample = s;
  tube.end_sample = tube_end(log, s, h, st.variant, &tube.truncated);
  tube.t_start = log.samples[s].t;
  tube.t_end = log.samples[tube.end_sample].t;
  tube.start_box = box_around(log.samples[s].position, st.sensor_box_m);
  tube.waypoint = log.samples[s].waypoint;
  tube.waypoint_index = log.samples[s].waypoint_index;

  IntervalVector3 v0{};
  if (model.is_lag()) v0 = lag_initial_velocity(log, s, st.sensor_box_m, model.lag());
  Stepper stepper(model, route, st.sensor_box_m, st.closed_loop.max_branches);
  stepper.reset(OpenLoopPropagator(model, tube.start_box, v0), integral_before(log, s),
                closed_loop_tracker_at(route, log, s));

  auto compare = [&](std::size_t j, const PositionBox& box) {
    const FlightSample& m = log.samples[j];
    const PositionBox mb = box_around(m.position, st.sensor_box_m);
    tube.comparisons.push_back({j, m.t, boxes_meet(mb, box), box_inside(mb, box), largest_side(box)});
  };

  const double period = st.closed_loop.control_rate_hz > 0.0 ? 1.0 / st.closed_loop.control_rate_hz : 0.0;
  std::size_t next_sample = s + 1;
  double t = tube.t_start;
  std::size_t tick_index = 0;
  bool first_tick = true;
  while (next_sample <= tube.end_sample) {
    double t_next = log.samples[next_sample].t;
    if (period > 0.0) {
      ++tick_index;
      t_next = std::min(tube.t_end, tube.t_start + static_cast<double>(tick_index) * period);
      if (!(t_next > t)) t_next = log.samples[next_sample].t;
    }
    const Interval dt = Interval(t_next) - Interval(t);
    const PositionBox over = stepper.advance(dt, /*allow_switch=*/!first_tick);
    first_tick = false;
    obstacles.check(over, t, t_next, &tube.collision);
    if (!tube.may_leave_arena && !obstacles.inside_arena(over)) tube.may_leave_arena = true;
    const PositionBox at_end = stepper.hull();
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

/// The pre-change closed_loop_tubes: every closed-loop tube of one horizon.
inline std::vector<MonitoredTube> closed_loop_tubes(const FlightLog& log, const ObstacleSets& obstacles,
                                           const UncertainModel& model, const MonitorSettings& settings,
                                           double horizon_s) {
  const ClosedLoopRoute route = closed_loop_route(log, settings);
  validate(route.pi);
  std::vector<MonitoredTube> tubes;
  for (const std::size_t s : tube_starts(log, horizon_s, settings)) {
    tubes.push_back(closed_loop_tube(log, obstacles, model, settings, route, s, horizon_s));
  }
  return tubes;
}

}  // namespace tubewatch::test::reference
