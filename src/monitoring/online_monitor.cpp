// The online monitor (online_monitor.hpp: the method and what it guarantees).
#include "tubewatch/monitoring/online_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tubewatch/core/error.hpp"

namespace tubewatch {
namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

IntervalVector3 exact(const Vec3& u) { return {Interval(u.x), Interval(u.y), Interval(u.z)}; }

// The max-norm gap between two boxes, rounded down (0 when they meet): how far
// apart the measurement and the prediction are, for the outlier event.
double box_gap(const PositionBox& a, const PositionBox& b) {
  double g = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    if (a[i].ub() < b[i].lb()) g = std::max(g, rounding::sub_down(b[i].lb(), a[i].ub()));
    if (b[i].ub() < a[i].lb()) g = std::max(g, rounding::sub_down(a[i].lb(), b[i].ub()));
  }
  return g;
}

// The initial velocity enclosure of a tube's very first anchor: the model's a priori bound.
IntervalVector3 a_priori_velocity(const UncertainModel& m) {
  if (!m.is_lag()) return {};
  const LagVelocityModel& l = m.lag();
  return {Interval(-l.v_max[0], l.v_max[0]), Interval(-l.v_max[1], l.v_max[1]),
          Interval(-l.v_max[2], l.v_max[2])};
}

}  // namespace

const char* to_string(OnlineVerdictKind k) noexcept {
  switch (k) {
    case OnlineVerdictKind::kSafe: return "safe";
    case OnlineVerdictKind::kCollisionPossible: return "collision-possible";
    case OnlineVerdictKind::kWaypointReached: return "waypoint-reached";
    case OnlineVerdictKind::kModelFailure: return "model-failure";
  }
  return "?";
}

const char* to_string(OnlineStatus s) noexcept {
  switch (s) {
    case OnlineStatus::kAccepted: return "accepted";
    case OnlineStatus::kOutlier: return "outlier";
    case OnlineStatus::kModelFailure: return "model-failure";
    case OnlineStatus::kNotFinite: return "not-finite";
    case OnlineStatus::kTimeBackwards: return "time-backwards";
    case OnlineStatus::kTimeRepeated: return "time-repeated";
    case OnlineStatus::kFromFuture: return "from-future";
    case OnlineStatus::kNotStarted: return "not-started";
  }
  return "?";
}

const char* to_string(OnlineEventKind k) noexcept {
  switch (k) {
    case OnlineEventKind::kStarted: return "started";
    case OnlineEventKind::kVerdictChanged: return "verdict-changed";
    case OnlineEventKind::kDropout: return "dropout";
    case OnlineEventKind::kReacquired: return "reacquired";
    case OnlineEventKind::kOutlier: return "outlier";
    case OnlineEventKind::kModelFailure: return "model-failure";
    case OnlineEventKind::kRecentred: return "recentred";
    case OnlineEventKind::kRejected: return "rejected";
  }
  return "?";
}

void OnlineMonitorSettings::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0)) throw SettingError(std::string("online monitor setting ") + name + ": must be finite and > 0");
  };
  auto non_negative = [](double v, const char* name) {
    if (!(std::isfinite(v) && v >= 0.0)) throw SettingError(std::string("online monitor setting ") + name + ": must be finite and >= 0");
  };
  positive(horizon_s, "horizon_s");
  positive(control_period_s, "control_period_s");
  if (initial_velocity) {
    for (const Interval& v : *initial_velocity) {
      if (v.is_empty() || !v.is_bounded()) throw SettingError("online monitor setting initial_velocity: must be bounded, not empty");
    }
  }
  for (std::size_t k = 0; k < initial_commands.size(); ++k) {
    bool ok = std::isfinite(initial_commands[k].t) && (k == 0 || initial_commands[k - 1].t <= initial_commands[k].t);
    for (const Interval& u : initial_commands[k].u) ok = ok && !u.is_empty() && u.is_bounded();
    if (!ok) throw SettingError("online monitor setting initial_commands: bounded commands at increasing finite times");
  }
  non_negative(sensor_box_m, "sensor_box_m");
  if (inflation_m) non_negative(*inflation_m, "inflation_m");
  non_negative(reach_margin_m, "reach_margin_m");
  non_negative(outlier_margin_m, "outlier_margin_m");
  non_negative(future_tolerance_s, "future_tolerance_s");
  positive(dropout_periods, "dropout_periods");
  if (outliers_before_failure == 0) throw SettingError("online monitor setting outliers_before_failure: must be >= 1");
  if (max_branches == 0) throw SettingError("online monitor setting max_branches: must be >= 1");
  if (velocity_iterations < 1) throw SettingError("online monitor setting velocity_iterations: must be >= 1");
  if (build_budget < 2) throw SettingError("online monitor setting build_budget: must be >= 2");
  if (catch_up_budget < build_budget) {
    throw SettingError("online monitor setting catch_up_budget: must be >= build_budget");
  }
  if (horizon_s / control_period_s > 1e6) throw SettingError("online monitor setting horizon_s: more than 10^6 control periods");
}

OnlineMonitor::OnlineMonitor(const Scene& scene, const UncertainModel& model, const ClosedLoopRoute& route,
                             const OnlineMonitorSettings& settings)
    : scene_(scene),
      model_(model),
      route_(route),
      settings_((settings.validate(), settings)),
      obstacles_(scene_, settings.inflation_m.value_or(scene.inflation)),
      active_(model_, route_, obstacles_, settings.sensor_box_m, settings.max_branches, settings.control_period_s,
              4 * static_cast<std::size_t>(settings.horizon_s / settings.control_period_s) + 64),
      building_(model_, route_, obstacles_, settings.sensor_box_m, settings.max_branches, settings.control_period_s,
                4 * static_cast<std::size_t>(settings.horizon_s / settings.control_period_s) + 64),
      anchor_(model_, PositionBox{}) {
  model_.validate();
  validate(route_.pi);
  if (route_.path.empty()) throw SettingError("online monitor: the route has no way points");
  for (const Obstacle& o : scene_.obstacles) obstacle_names_.push_back(o.name);
  events_.reserve(settings_.event_capacity);
  delayed_ = model_.is_lag() && model_.lag().delayed();
}

IntervalVector3 OnlineMonitor::acting(double t0, double t1) const {
  if (!delayed_) return held_command_;
  return acting_command(sent_, model_.lag(), t0, t1);
}

void OnlineMonitor::record_sent(double t, const IntervalVector3& u) {
  if (!delayed_) return;
  // Keep what the velocity history's newest interval and a tube started now need.
  const double from = history_.size() > 0 ? std::min(history_.t(0), t) : t;
  sent_.push(t, t, u, (Interval(from) - Interval(model_.lag().latency.ub())).lb());
}

std::span<const SentCommand> OnlineMonitor::sent_commands() {
  if (!delayed_) return {};
  return {sent_scratch_.data(), sent_.export_to(sent_scratch_)};
}

void OnlineMonitor::log(OnlineEventKind kind, double t, double value, std::size_t index) {
  // Past twice the reserve the log stops growing (counted in events_dropped()), so
  // that a monitor left running for days cannot exhaust memory.
  if (events_.size() >= 2 * std::max<std::size_t>(settings_.event_capacity, 1)) {
    ++events_dropped_;
    return;
  }
  events_.push_back({kind, t, value, index});
}

void OnlineMonitor::drain_events(std::vector<OnlineEvent>* out) {
  out->insert(out->end(), events_.begin(), events_.end());
  events_.clear();
}

OnlineUpdate OnlineMonitor::reject(OnlineStatus s, double t) {
  log(OnlineEventKind::kRejected, t_, t, static_cast<std::size_t>(s));
  return {s, verdict_};
}

void OnlineMonitor::set_verdict(const OnlineVerdict& v) {
  const bool changed = !have_verdict_ || v.kind != verdict_.kind ||
                       (v.kind == OnlineVerdictKind::kCollisionPossible && v.obstacle != verdict_.obstacle);
  verdict_ = v;
  have_verdict_ = true;
  if (changed) {
    const double obstacle = v.kind == OnlineVerdictKind::kCollisionPossible ? static_cast<double>(v.obstacle) : -1.0;
    log(OnlineEventKind::kVerdictChanged, v.t, obstacle, static_cast<std::size_t>(v.kind));
  }
}

// The verdict over [t, t + horizon] (online_monitor.hpp, step 4): the active tube
// extended to the window's end, a newer tube advanced by the budget (and swapped in
// when it covers the window), then the stored tick verdicts over the window.
void OnlineMonitor::refresh(double t, bool restart) {
  const double t_end = t + settings_.horizon_s;
  if (restart || !active_.started()) {
    active_.start(anchor_, t, acting(t, t + settings_.control_period_s), pi_, tracker_, sent_commands());
    active_.extend(t_end, std::numeric_limits<std::size_t>::max());
    building_.clear();
    active_from_restart_ = true;
  } else {
    active_.extend(t_end, std::numeric_limits<std::size_t>::max());
    if (!building_.started()) {
      building_.start(anchor_, t, acting(t, t + settings_.control_period_s), pi_, tracker_, sent_commands());
    }
    const bool stale = active_from_restart_ ||
                       (have_verdict_ && verdict_.kind == OnlineVerdictKind::kCollisionPossible);
    if (building_.extend(t_end, stale ? settings_.catch_up_budget : settings_.build_budget)) {
      std::swap(active_, building_);
      building_.clear();
      active_from_restart_ = false;
    }
  }
  active_.drop_before(t);

  OnlineVerdict v;
  v.t = t;
  v.horizon_end = t_end;
  v.now = anchor_.position();
  v.end = active_.end_box();
  v.branches = active_.branches();
  v.blind_s = t - t_measured_;
  v.anchor_age_s = t - active_.anchor_time();
  bool hit = false;
  for (const OnlineTick* k = active_.begin(); k != active_.end(); ++k) {
    if (!(k->t1 > t) || k->t0 > t_end) continue;  // outside the window
    v.may_leave_arena = v.may_leave_arena || k->leaves_arena;
    if (k->hit) {
      v.depth_m = std::max(v.depth_m, k->depth_m);
      if (!hit) {
        hit = true;
        v.obstacle = k->obstacle;
        v.collision_t = std::max(k->t0, t);  // a lower bound of the first contact time
      }
    }
  }
  const PositionBox target = box_around(tracker_.target, settings_.reach_margin_m);
  v.reach_possible = boxes_meet(v.end, target);
  if (hit) {
    v.kind = OnlineVerdictKind::kCollisionPossible;
  } else if (box_inside(v.end, target)) {
    v.kind = OnlineVerdictKind::kWaypointReached;
  }
  set_verdict(v);
}

IntervalVector3 OnlineMonitor::anchor_velocity(const OpenLoopPropagator& predicted, const std::array<double, 3>& p,
                                               const OnlineMeasurement& m) {
  // A delayed model: the newest entry's interval ends now, so its acting command
  // is known (what acts from a measurement to the next is not what was sent then).
  if (delayed_ && history_.size() > 0) history_.set_last_command(acting(history_.t(0), m.t));
  history_.push(m.t, p, exact(m.command));
  if (!model_.is_lag()) return predicted.velocity();
  bool contradicted = false;
  const IntervalVector3 fd = lag_velocity_enclosure(history_, settings_.sensor_box_m, model_.lag(),
                                                    settings_.velocity_iterations, &contradicted);
  IntervalVector3 v = predicted.velocity();
  for (std::size_t i = 0; i < 3; ++i) {
    const Interval both = v[i] & fd[i];
    // Both enclose v(m.t) under the model: an empty intersection means the data
    // contradict it; keep the hull then (an enclosure if either one is).
    v[i] = both.is_empty() ? (v[i] | fd[i]) : both;
    contradicted = contradicted || both.is_empty();
  }
  if (contradicted) ++velocity_contradictions_;
  return v;
}

OnlineUpdate OnlineMonitor::update(const OnlineMeasurement& m, double now) {
  // Validation first: a rejected sample changes nothing but the log.
  if (!std::isfinite(m.t) || !finite(m.position) || !finite(m.command) || !finite(m.tracker.target) ||
      !std::isfinite(m.pi.integral[0]) || !std::isfinite(m.pi.integral[1]) || !std::isfinite(m.pi.integral[2])) {
    return reject(OnlineStatus::kNotFinite, m.t);
  }
  if (started_ && m.t < t_) return reject(OnlineStatus::kTimeBackwards, m.t);
  if (started_ && m.t == t_) return reject(OnlineStatus::kTimeRepeated, m.t);
  if (std::isfinite(now) && m.t > now + settings_.future_tolerance_s) return reject(OnlineStatus::kFromFuture, m.t);

  const PositionBox measured = box_around(m.position, settings_.sensor_box_m);
  OnlineStatus status = OnlineStatus::kAccepted;
  const std::array<double, 3> p{m.position.x, m.position.y, m.position.z};
  if (!started_) {
    history_.clear();
    history_.push(m.t, p, exact(m.command));
    anchor_ = OpenLoopPropagator(model_, measured, settings_.initial_velocity.value_or(a_priori_velocity(model_)));
    if (delayed_) {
      for (const SentCommand& c : settings_.initial_commands) {
        if (c.t < m.t) record_sent(c.t, c.u);
      }
    }
    started_ = true;
    t_measured_ = m.t;
    log(OnlineEventKind::kStarted, m.t, settings_.sensor_box_m, 0);
  } else {
    // The prediction at m.t from the last anchor with the command held since then.
    OpenLoopPropagator predicted = anchor_;
    predicted.step(Interval(m.t) - Interval(t_), acting(t_, m.t));
    PositionBox tolerance = predicted.position();
    for (Interval& c : tolerance) c = c.inflate(settings_.outlier_margin_m);
    if (boxes_meet(measured, tolerance)) {
      const double gap = m.t - t_measured_;
      if (blind_since_ || gap > settings_.dropout_periods * settings_.control_period_s) {
        log(OnlineEventKind::kReacquired, m.t, gap, 0);
      }
      // The measurement box contains the truth (sensor bound): it is the new anchor,
      // as a log monitor's tube starts from it. The lag model's velocity: the
      // prediction's (an enclosure of the velocity at m.t) intersected with the
      // finite-difference contractor on the recent accepted measurements (another
      // enclosure, lag_velocity_enclosure); their intersection encloses it too.
      anchor_ = OpenLoopPropagator(model_, measured, anchor_velocity(predicted, p, m));
      t_measured_ = m.t;
      consecutive_outliers_ = 0;
      blind_since_.reset();
    } else {
      ++consecutive_outliers_;
      ++outliers_total_;
      log(OnlineEventKind::kOutlier, m.t, box_gap(measured, predicted.position()), 0);
      if (consecutive_outliers_ >= settings_.outliers_before_failure) {
        log(OnlineEventKind::kModelFailure, m.t, static_cast<double>(consecutive_outliers_), 0);
        log(OnlineEventKind::kRecentred, m.t, 0.0, 0);
        // The history rests on the falsified model's acceptances: start it again.
        history_.clear();
        history_.push(m.t, p, exact(m.command));
        anchor_ = OpenLoopPropagator(model_, measured, a_priori_velocity(model_));
        t_measured_ = m.t;
        consecutive_outliers_ = 0;
        blind_since_.reset();
        status = OnlineStatus::kModelFailure;
      } else {
        // Not re-centred: the model's prediction stays the anchor (blind since the
        // last accepted measurement).
        anchor_ = predicted;
        // The command sent with the rejected sample also acts before the next
        // accepted one: the history's last interval must include it.
        if (!delayed_) history_.widen_last_command(exact(m.command));
        if (!blind_since_) blind_since_ = t_measured_;
        status = OnlineStatus::kOutlier;
      }
    }
  }
  t_ = m.t;
  held_command_ = exact(m.command);
  record_sent(m.t, held_command_);
  tracker_ = m.tracker;
  for (std::size_t i = 0; i < 3; ++i) pi_.integral[i] = Interval(m.pi.integral[i]);
  refresh(m.t, status == OnlineStatus::kModelFailure);
  if (status == OnlineStatus::kModelFailure) {
    OnlineVerdict v = verdict_;
    v.kind = OnlineVerdictKind::kModelFailure;
    set_verdict(v);
  }
  return {status, verdict_};
}

OnlineUpdate OnlineMonitor::missing(double t, const std::optional<Vec3>& command_sent) {
  if (!std::isfinite(t) || (command_sent && !finite(*command_sent))) return reject(OnlineStatus::kNotFinite, t);
  if (!started_) return reject(OnlineStatus::kNotStarted, t);
  if (t < t_) return reject(OnlineStatus::kTimeBackwards, t);
  if (t == t_) return reject(OnlineStatus::kTimeRepeated, t);
  anchor_.step(Interval(t) - Interval(t_), acting(t_, t));
  if (!blind_since_) {
    blind_since_ = t_measured_;
    log(OnlineEventKind::kDropout, t, t_measured_, 0);
  }
  t_ = t;
  if (command_sent) {
    held_command_ = exact(*command_sent);
  } else {
    // Unknown command: any command the saturated controller can send.
    const Interval any(-route_.pi.saturation, route_.pi.saturation);
    held_command_ = {any, any, any};
  }
  record_sent(t, held_command_);
  if (!delayed_) history_.widen_last_command(held_command_);
  refresh(t, false);
  return {OnlineStatus::kAccepted, verdict_};
}

std::vector<OnlineMeasurement> online_inputs(const FlightLog& log, const ClosedLoopRoute& route) {
  std::vector<OnlineMeasurement> out;
  out.reserve(log.samples.size());
  PiState<double> pi;
  for (std::size_t s = 0; s < log.samples.size(); ++s) {
    const FlightSample& f = log.samples[s];
    OnlineMeasurement m;
    m.t = f.t;
    m.position = f.position;
    m.command = f.command;
    m.tracker = closed_loop_tracker_at(route, log, s);
    if (s == 0 || !(f.waypoint == log.samples[s - 1].waypoint)) pi = PiState<double>{};
    pi = pi_step(route.pi, pi, f.position, f.waypoint).state;
    m.pi = pi;
    out.push_back(m);
  }
  return out;
}

}  // namespace tubewatch
