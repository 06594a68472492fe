#pragma once
// replay_online: a flight log replayed through the OnlineMonitor sample by sample,
// as a ROS node would see it (issue 12, item 5; `tubewatch monitor --online`).
//
// One OnlineMonitor per horizon. Each logged sample s becomes one update() of every
// monitor (in sample order; at each sample the monitors in horizon order), with
//   * the sample's time, measured position and logged command;
//   * the controller's state after that loop, reconstructed from the log by
//     online_inputs (online_monitor.hpp): the log's way point located on the route
//     (closed_loop_route: `closed_loop.path`, or the log's own way points), and the
//     PI integral recomputed with the double law since the last way point change.
// The controller period inside the tubes is 1 / closed_loop.control_rate_hz, or,
// when that is 0, the log's mean sample interval (online_control_period), as
// tests/monitoring/test_online_replay.cpp and bench/bench_online.cpp do.
// Nothing is fed between samples (no missing() calls): a gap in the log is a
// dropout event (from the log's times) and the monitor's own reacquired event.
//
// Counted per horizon (over the updates):
//   alarms          transitions into "collision possible" (the verdict was another
//                   one, or there was none, before this update);
//   alarm_updates   updates whose verdict is "collision possible";
//   model_failures  updates with status model-failure (each also re-centres);
//   outliers        measurements outside the prediction (status outlier, and the
//                   one with status model-failure: OnlineMonitor::outliers());
//   dropouts        sample intervals longer than monitor.dropout_periods control periods.
// Latency: the time of each update() call alone (reading the inputs, the events
// and the bookkeeping are outside the timed region), on the calling thread's CPU
// clock (CLOCK_THREAD_CPUTIME_ID: on a shared machine a wall clock measures the
// other jobs' preemptions too) and, beside it, on the steady clock. Percentiles are
// the element at floor(p (n - 1)) of the sorted times (as bench/bench_online.cpp).
//
// Deterministic: everything but the latencies and runtime_s depends on the inputs only.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/monitoring/online_monitor.hpp"
#include "tubewatch/models/uncertain_model.hpp"
#include "tubewatch/scene/scene.hpp"

namespace tubewatch {

struct OnlineReplaySettings {
  std::vector<double> horizons_s{1.0};  ///< one monitor per horizon, each > 0, s
  /// Every other setting of the monitors (sensor box, inflation, reach margin,
  /// budgets, outlier rules, ...). horizon_s and control_period_s are replaced by
  /// each horizon and by the control period (see the file comment).
  OnlineMonitorSettings monitor;
  /// The PI law and route the monitors enclose (kp, ki, saturation, reach_margin,
  /// final_margin, path; closed_loop_route), and control_rate_hz (0: the log's
  /// mean sample interval). max_branches is not used (monitor.max_branches is).
  ClosedLoopSettings closed_loop;
  /// Seconds at the log's start during which the monitors are fed but their
  /// verdicts are not counted (alarms, alarm updates; outliers and model failures
  /// still are): what a monitor needs to know the state. nullopt: warm_up_for(model)
  /// (monitor.hpp: the latency + 0.25 s for the drone model, else 0).
  std::optional<double> warm_up_s;

  /// Throws SettingError naming the bad field (the CLI's names: horizons,
  /// sensor-box, inflation, reach-margin, kp, ki, saturation, control-rate).
  void validate() const;
};

enum class OnlineReplayEventKind {
  kAlarm,                 ///< the verdict became "collision possible"
  kAlarmObstacleChanged,  ///< still "collision possible", the first obstacle met changed
  kAlarmEnded,            ///< the verdict left "collision possible"
  kOutlier,               ///< a measurement outside the prediction (flagged, not used)
  kModelFailure,          ///< outliers in a row: the model is falsified
  kRecentred,             ///< the anchor re-centred on the measurement after a model failure
  kDropout,               ///< no sample for longer than dropout_periods control periods
  kReacquired,            ///< the monitor accepted a measurement after a gap or outliers
  kRejected,              ///< a sample the monitor refused (not finite, time order)
};

/// "alarm", "alarm-obstacle-changed", "alarm-ended", "outlier", "model-failure",
/// "recentred", "dropout", "reacquired", "rejected".
const char* to_string(OnlineReplayEventKind k) noexcept;

struct OnlineReplayEvent {
  OnlineReplayEventKind kind = OnlineReplayEventKind::kAlarm;
  double t = 0.0;         ///< the update's time (a dropout: the last sample before the gap), s
  std::string obstacle;   ///< alarms: the obstacle named by the verdict; empty otherwise
  /// alarm, alarm-obstacle-changed: a lower bound of the first contact time, s;
  /// outlier: the max-norm distance from the measurement box to the prediction, m;
  /// model-failure: outliers in a row; dropout, reacquired: the gap, s;
  /// alarm-ended: how long the alarm lasted (from the update that raised it), s;
  /// rejected: the sample's time (may be NaN).
  double value = 0.0;
  std::string details;    ///< one human-readable line
};

struct OnlineHorizonReplay {
  double horizon_s = 0.0;
  std::size_t updates = 0;          ///< update() calls (= the log's samples)
  std::size_t accepted = 0;         ///< updates with status accepted
  std::size_t alarms = 0;           ///< transitions into "collision possible"
  std::size_t alarm_updates = 0;    ///< updates with the verdict "collision possible"
  std::size_t warm_up_alarm_updates = 0;  ///< the same during the warm-up (not in the two above)
  double warm_up_s = 0.0;                 ///< the warm-up used
  std::size_t model_failures = 0;
  std::size_t outliers = 0;
  std::size_t dropouts = 0;
  std::size_t reacquired = 0;
  std::size_t rejected = 0;
  std::size_t velocity_contradictions = 0;  ///< the monitor's (lag model)
  std::size_t events_dropped = 0;           ///< the monitor's event log overflowed (never silently)
  double p50_us = 0.0, p99_us = 0.0, max_us = 0.0;  ///< per update, thread CPU time
  double wall_p50_us = 0.0, wall_p99_us = 0.0, wall_max_us = 0.0;  ///< the same on the steady clock
  double mean_anchor_age_s = 0.0;   ///< mean over the updates of the answering tube's anchor age
  OnlineVerdict last_verdict;
  std::vector<OnlineReplayEvent> events;  ///< in time order
};

struct OnlineReplayResult {
  std::vector<OnlineHorizonReplay> horizons;  ///< in the order of settings.horizons_s
  std::size_t samples = 0;
  double control_period_s = 0.0;   ///< the controller period the monitors used, s
  double inflation_m = 0.0;        ///< the obstacle inflation the monitors used, m
  /// The clock of p50_us, p99_us, max_us: "thread-cpu-time" (the wall_* fields: the steady clock).
  const char* latency_clock = "thread-cpu-time";
  double runtime_s = 0.0;          ///< wall time of the whole replay
};

/// The log's mean sample interval, (t_last - t_first) / (samples - 1), s.
/// Throws InputError for a log with fewer than two samples.
double online_control_period(const FlightLog& log);

/// Replays `log` (see the file comment). Throws SettingError on bad settings, a bad
/// model or a way point not on closed_loop.path; InputError on a log with fewer
/// than two samples; ValidationError when an enclosure cannot be kept.
OnlineReplayResult replay_online(const FlightLog& log, const Scene& scene, const UncertainModel& model,
                                 const OnlineReplaySettings& settings);

}  // namespace tubewatch
