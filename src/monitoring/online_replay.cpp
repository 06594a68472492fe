// A flight log replayed through the online monitor (online_replay.hpp).
#include "tubewatch/monitoring/online_replay.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string>

#include "tubewatch/core/error.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"

namespace tubewatch {
namespace {

// The calling thread's CPU time, us (bench/bench_online.cpp's clock).
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

std::string fmt(double x, int precision = 4) {
  std::ostringstream o;
  o << std::setprecision(precision) << x;
  return o.str();
}

// The element at floor(p (n - 1)) of sorted times (0 when there is none).
double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  return sorted[static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1))];
}

MonitorSettings as_log_monitor_settings(const OnlineReplaySettings& s) {
  MonitorSettings m;
  m.mode = MonitorMode::kClosedLoop;
  m.horizons_s = s.horizons_s;
  m.sensor_box_m = s.monitor.sensor_box_m;
  m.inflation_m = s.monitor.inflation_m;
  m.reach_margin_m = s.monitor.reach_margin_m;
  m.closed_loop = s.closed_loop;
  m.warm_up_s = s.warm_up_s;
  m.keep_steps = false;
  return m;
}

// One replayed horizon: its monitor and what is collected along the way.
struct HorizonRun {
  std::unique_ptr<OnlineMonitor> monitor;
  OnlineHorizonReplay out;
  std::vector<double> cpu_us, wall_us;
  std::vector<OnlineEvent> drained;  // the monitor's events since the last update (drain_events)
  bool have_verdict = false;
  double alarm_since = 0.0;     // time of the update that raised the current alarm
  double anchor_age_sum = 0.0;
};

void translate_monitor_events(HorizonRun& h) {
  // Drained after each update: however long the log, the monitor's event log
  // never fills, so no event is dropped.
  h.drained.clear();
  h.monitor->drain_events(&h.drained);
  for (const OnlineEvent& e : h.drained) {
    OnlineReplayEvent r;
    r.t = e.t;
    r.value = e.value;
    switch (e.kind) {
      case OnlineEventKind::kOutlier:
        r.kind = OnlineReplayEventKind::kOutlier;
        r.details = "measurement box " + fmt(e.value) + " m (max-norm) from the prediction: flagged, not used";
        break;
      case OnlineEventKind::kModelFailure:
        r.kind = OnlineReplayEventKind::kModelFailure;
        r.details = fmt(e.value) + " outliers in a row: the model is falsified by the measurements";
        break;
      case OnlineEventKind::kRecentred:
        r.kind = OnlineReplayEventKind::kRecentred;
        r.details = "anchor re-centred on the measurement (later verdicts rest on the falsified model)";
        break;
      case OnlineEventKind::kReacquired:
        r.kind = OnlineReplayEventKind::kReacquired;
        r.details = "measurement accepted " + fmt(e.value) + " s after the last accepted one";
        break;
      case OnlineEventKind::kRejected:
        r.kind = OnlineReplayEventKind::kRejected;
        r.details = std::string("sample rejected: ") + to_string(static_cast<OnlineStatus>(e.index));
        break;
      case OnlineEventKind::kDropout:  // only missing() logs it; the replay never calls it
      case OnlineEventKind::kStarted:
      case OnlineEventKind::kVerdictChanged:  // alarms: from the verdicts (below)
        continue;
    }
    h.out.events.push_back(std::move(r));
  }
}

// The verdict transitions of one update: alarm, obstacle change, alarm end.
void record_verdict(HorizonRun& h, const OnlineVerdict& previous, const OnlineVerdict& v) {
  const bool was = h.have_verdict && previous.kind == OnlineVerdictKind::kCollisionPossible;
  const bool is = v.kind == OnlineVerdictKind::kCollisionPossible;
  h.have_verdict = true;
  if (is) ++h.out.alarm_updates;
  if (is && (!was || previous.obstacle != v.obstacle)) {
    OnlineReplayEvent r;
    r.kind = was ? OnlineReplayEventKind::kAlarmObstacleChanged : OnlineReplayEventKind::kAlarm;
    r.t = v.t;
    r.obstacle = h.monitor->obstacle_name(v.obstacle);
    r.value = v.collision_t;
    r.details = "collision with " + r.obstacle + " possible from t >= " + fmt(v.collision_t, 6) + " s (horizon " +
                fmt(h.out.horizon_s) + " s, depth " + fmt(v.depth_m, 3) + " m, anchor age " +
                fmt(v.anchor_age_s, 3) + " s)";
    if (!was) {
      ++h.out.alarms;
      h.alarm_since = v.t;
    }
    h.out.events.push_back(std::move(r));
  } else if (was && !is) {
    OnlineReplayEvent r;
    r.kind = OnlineReplayEventKind::kAlarmEnded;
    r.t = v.t;
    r.value = v.t - h.alarm_since;
    r.details = std::string("verdict now ") + to_string(v.kind) + " (after " + fmt(r.value) + " s of alarm)";
    h.out.events.push_back(std::move(r));
  }
}

}  // namespace

const char* to_string(OnlineReplayEventKind k) noexcept {
  switch (k) {
    case OnlineReplayEventKind::kAlarm: return "alarm";
    case OnlineReplayEventKind::kAlarmObstacleChanged: return "alarm-obstacle-changed";
    case OnlineReplayEventKind::kAlarmEnded: return "alarm-ended";
    case OnlineReplayEventKind::kOutlier: return "outlier";
    case OnlineReplayEventKind::kModelFailure: return "model-failure";
    case OnlineReplayEventKind::kRecentred: return "recentred";
    case OnlineReplayEventKind::kDropout: return "dropout";
    case OnlineReplayEventKind::kReacquired: return "reacquired";
    case OnlineReplayEventKind::kRejected: return "rejected";
  }
  return "?";
}

void OnlineReplaySettings::validate() const {
  // The fields shared with the log monitor, under the same (the CLI's) names.
  as_log_monitor_settings(*this).validate();
  // The rest of the online settings; the control period is checked per log in replay_online.
  OnlineMonitorSettings probe = monitor;
  probe.horizon_s = *std::max_element(horizons_s.begin(), horizons_s.end());
  probe.control_period_s = closed_loop.control_rate_hz > 0.0 ? 1.0 / closed_loop.control_rate_hz : probe.horizon_s;
  probe.validate();
}

double online_control_period(const FlightLog& log) {
  if (log.samples.size() < 2) {
    throw InputError({log.source, 0, "samples"}, "a flight log needs at least two samples to replay");
  }
  return (log.samples.back().t - log.samples.front().t) / static_cast<double>(log.samples.size() - 1);
}

OnlineReplayResult replay_online(const FlightLog& log, const Scene& scene, const UncertainModel& model,
                                 const OnlineReplaySettings& settings) {
  const auto started = std::chrono::steady_clock::now();
  settings.validate();
  model.validate();
  OnlineReplayResult result;
  result.samples = log.samples.size();
  const double mean_period = online_control_period(log);  // InputError for fewer than two samples
  result.control_period_s =
      settings.closed_loop.control_rate_hz > 0.0 ? 1.0 / settings.closed_loop.control_rate_hz : mean_period;
  result.inflation_m = settings.monitor.inflation_m.value_or(scene.inflation);

  MonitorSettings route_settings;
  route_settings.closed_loop = settings.closed_loop;
  const ClosedLoopRoute route = closed_loop_route(log, route_settings);
  const std::vector<OnlineMeasurement> inputs = online_inputs(log, route);  // throws before any work

  std::vector<HorizonRun> runs(settings.horizons_s.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    OnlineMonitorSettings st = settings.monitor;
    st.horizon_s = settings.horizons_s[i];
    st.control_period_s = result.control_period_s;
    runs[i].monitor = std::make_unique<OnlineMonitor>(scene, model, route, st);
    runs[i].out.horizon_s = st.horizon_s;
    runs[i].cpu_us.reserve(inputs.size());
    runs[i].wall_us.reserve(inputs.size());
  }

  const double dropout_gap = settings.monitor.dropout_periods * result.control_period_s;
  const double warm_up = settings.warm_up_s.value_or(warm_up_for(model));
  for (HorizonRun& h : runs) h.out.warm_up_s = warm_up;
  for (std::size_t s = 0; s < inputs.size(); ++s) {
    const OnlineMeasurement& m = inputs[s];
    const double gap = s == 0 ? 0.0 : m.t - inputs[s - 1].t;
    for (HorizonRun& h : runs) {
      if (gap > dropout_gap) {
        ++h.out.dropouts;
        OnlineReplayEvent r;
        r.kind = OnlineReplayEventKind::kDropout;
        r.t = inputs[s - 1].t;
        r.value = gap;
        r.details = "no sample for " + fmt(gap) + " s (" + fmt(gap / result.control_period_s, 3) + " control periods)";
        h.out.events.push_back(std::move(r));
      }
      const OnlineVerdict previous = h.monitor->verdict();

      const auto w0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_us();
      const OnlineUpdate u = h.monitor->update(m);
      const double c1 = thread_cpu_us();
      const auto w1 = std::chrono::steady_clock::now();
      h.cpu_us.push_back(c1 - c0);
      h.wall_us.push_back(std::chrono::duration<double, std::micro>(w1 - w0).count());

      ++h.out.updates;
      h.out.accepted += u.status == OnlineStatus::kAccepted;
      // Every measurement outside the prediction, the one that declares the model failed too.
      h.out.outliers += u.status == OnlineStatus::kOutlier || u.status == OnlineStatus::kModelFailure;
      h.out.model_failures += u.status == OnlineStatus::kModelFailure;
      h.out.rejected += is_rejection(u.status);
      translate_monitor_events(h);
      if (!is_rejection(u.status)) {
        if (m.t - inputs.front().t < warm_up) {
          h.out.warm_up_alarm_updates += u.verdict.kind == OnlineVerdictKind::kCollisionPossible;
        } else {
          // An alarm that began in the warm-up and goes on is counted at the first
          // update after it.
          record_verdict(h, previous, u.verdict);  // the first has no previous one (have_verdict)
        }
        h.anchor_age_sum += u.verdict.anchor_age_s;
      }
    }
  }

  for (HorizonRun& h : runs) {
    OnlineHorizonReplay& o = h.out;
    for (const OnlineReplayEvent& e : o.events) o.reacquired += e.kind == OnlineReplayEventKind::kReacquired;
    o.velocity_contradictions = h.monitor->velocity_contradictions();
    o.events_dropped = h.monitor->events_dropped();
    o.last_verdict = h.monitor->verdict();
    const std::size_t judged = o.updates - o.rejected;
    o.mean_anchor_age_s = judged == 0 ? 0.0 : h.anchor_age_sum / static_cast<double>(judged);
    std::sort(h.cpu_us.begin(), h.cpu_us.end());
    std::sort(h.wall_us.begin(), h.wall_us.end());
    o.p50_us = percentile(h.cpu_us, 0.50);
    o.p99_us = percentile(h.cpu_us, 0.99);
    o.max_us = h.cpu_us.empty() ? 0.0 : h.cpu_us.back();
    o.wall_p50_us = percentile(h.wall_us, 0.50);
    o.wall_p99_us = percentile(h.wall_us, 0.99);
    o.wall_max_us = h.wall_us.empty() ? 0.0 : h.wall_us.back();
    result.horizons.push_back(std::move(o));
  }
  result.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace tubewatch
