#pragma once
// OnlineMonitor: the closed-loop monitor at sensor rate (issue 6, part 1).
//
// Fed one measurement at a time (time, measured position, the command just sent,
// the controller's state after this loop), it keeps an enclosure of the drone's
// state "now" and, at every update, the closed-loop tube over [t, t + horizon],
// and answers with a verdict: safe over the horizon, collision possible (which
// obstacle, from when), way point reached, or model failure.
//
// What it guarantees (under the model, i.e. when the drone's motion is one the
// UncertainModel allows, the measurement error is within +-sensor_box_m per axis,
// and the controller is the PI law of the route run every control_period_s):
//   * the anchor box at the last update's time contains the true position;
//   * the tube contains every position the drone can take over the horizon, so a
//     "safe" verdict proves that no inflated obstacle (static, or swept by its
//     velocity bounds over each tick) is met before t + horizon.
// How (each step an enclosure):
//   1. The anchor. A new measurement m at t gives the box m +- r (contains the
//      truth by the sensor bound). The previous anchor is first propagated to t with
//      the command actually sent at the previous update, held (OpenLoopPropagator:
//      an enclosure); if the measurement box does not meet that prediction (inflated
//      by outlier_margin_m), the model and the measurement cannot both be right: the
//      sample is flagged as an outlier and the anchor stays the prediction (no
//      re-centring on a measurement the model excludes). After
//      outliers_before_failure such samples in a row the model is declared failed
//      (event kModelFailure, verdict kModelFailure) and the monitor re-centres on the
//      measurement with an explicit kRecentred event: from then on its verdicts are
//      again conditional on the model, which the log says was just falsified.
//      For the lag model the velocity enclosure is carried by the propagation and,
//      at every accepted measurement, intersected with lag_velocity_enclosure
//      (models/velocity_contractor.hpp: a contractor on finite differences of the recent
//      accepted measurements, kept in a fixed ring, VelocityHistory); both are
//      enclosures of the velocity at that time, so is their intersection. The very
//      first anchor, and the first after a re-centring, take |v_i| <= v_max (the
//      model's a priori bound): the history then restarts.
//   2. The horizon. A tube (online_tube.hpp) starts from an anchor: over the first
//      control period the command is the one just sent (exact, held); then the
//      ClosedLoopStepper (closed_loop_stepper.hpp, the same code as the log
//      monitor's closed-loop tubes) computes each tick's command from the predicted
//      box with the PI law, with way point branches.
//   3. Obstacles: each tick's set over [t_k, t_{k+1}] is checked against every
//      inflated obstacle swept over [t_k, t_{k+1}] (ObstacleSets: outward-rounded).
//   4. Incremental, for latency (a whole horizon is 95-290 ticks, too slow to redo
//      at every sample). Two tubes: the ACTIVE one answers; at every update it is
//      extended to t + horizon (about one tick: the window moves by one sample).
//      Meanwhile a NEWER one, started from the latest anchor, is built with at most
//      build_budget branch-ticks per update (catch_up_budget while the active one is
//      stale: from a restart, or alarming); when it reaches t + horizon it becomes
//      the active one and a newer one is started. The verdict at t is taken from the
//      active tube's ticks that overlap [t, t + horizon]. Sound because a tube from
//      any earlier anchor still encloses the true trajectory over all the time it
//      covers (online_tube.hpp: the truth was in its anchor box); the price is
//      sharpness, the active anchor being up to a few tenths of a second old. The
//      first update, and a re-centring after a model failure (the old tubes rest on
//      the falsified model), build the tube at once.
//   Missing measurements (missing()): the anchor is propagated with the last
//   command held when the caller says it kept sending it, otherwise with any
//   saturated command (every command the controller can send: sound without
//   knowing it); the tube grows, and the verdict says for how long the monitor has
//   been blind. A measurement after a gap is checked against the propagated anchor
//   as above.
// Not guaranteed: the timing. The tube assumes the controller's ticks are
// control_period_s apart from the update's time; the first tick is always exact
// (the sent command until the next measurement), the assumption only affects the
// later ticks of the prediction.
//
// Bad samples (NaN or infinite fields, time not after the last update's, a sample
// time after `now` + future_tolerance_s) are rejected with a typed status and an
// event; the monitor's state (anchor, clocks, verdict, counters) is unchanged.
//
// Allocation: the constructor reserves every buffer (branches, events up to
// event_capacity); update() and missing() then allocate nothing (except when the
// event log outgrows its reserve, which only a very long run does; see
// events_dropped()).
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tubewatch/control/pi_controller.hpp"
#include "tubewatch/control/waypoint_tracker.hpp"
#include "tubewatch/geometry/vec3.hpp"
#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/models/delay_line.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/monitoring/obstacle_sets.hpp"
#include "tubewatch/monitoring/online_tube.hpp"
#include "tubewatch/models/model_flow.hpp"
#include "tubewatch/models/acting_commands.hpp"
#include "tubewatch/models/velocity_contractor.hpp"
#include "tubewatch/models/position_box.hpp"
#include "tubewatch/models/uncertain_model.hpp"
#include "tubewatch/scene/scene.hpp"

namespace tubewatch {

struct OnlineMonitorSettings {
  double horizon_s = 1.0;              ///< length of the predicted tube, s (> 0)
  double control_period_s = 1.0 / 95;  ///< the controller's period inside the tube, s (> 0)
  double sensor_box_m = 0.002;         ///< measurement half-width per axis, m (>= 0)
  std::optional<double> inflation_m;   ///< obstacle inflation, m; nullopt: the scene's
  double reach_margin_m = 0.2;         ///< way point box half-width for kWaypointReached, m
  /// A measurement whose box misses the predicted anchor inflated by this is an outlier, m (>= 0).
  double outlier_margin_m = 0.0;
  /// Outliers in a row that declare the model failed (and re-centre, with an event); >= 1.
  std::size_t outliers_before_failure = 3;
  /// A sample with t > now + this is from the future (a clock error), s (>= 0).
  double future_tolerance_s = 1e-3;
  /// A gap between measurements longer than this many control periods is a dropout event.
  double dropout_periods = 1.5;
  std::size_t max_branches = 64;       ///< way point branches inside one tube
  /// Work per update on the newer tube, in branch-ticks (>= 2: it must outpace the
  /// window, which moves about one tick per update).
  std::size_t build_budget = 24;
  /// The same while the answering tube is stale: it came from a restart (the first
  /// measurement or a re-centring, where a lag model's velocity is only bounded a
  /// priori) and has not been replaced yet, or its last verdict was "collision
  /// possible" (a fresher anchor may clear it). Sharpness only: every tube is sound
  /// whatever the budget. >= build_budget. On the authors' flight with the lag model
  /// this removes the cold-start alarms of budget 24 at the cost of 96 only for the
  /// few updates concerned (docs/online.md).
  std::size_t catch_up_budget = 96;
  std::size_t event_capacity = 1 << 16;  ///< events reserved up front
  /// Lag model: passes of the velocity contractor at each accepted measurement (>= 1).
  /// 2: on the authors' flight 4 % (x) to 11 % (z) wider than 4 passes, for a third
  /// less time per update; the propagated velocity is intersected in as well
  /// (docs/online.md). The log monitor makes 4.
  int velocity_iterations = 2;
  /// What is known of the drone before the first measurement, when it is (a
  /// mission that starts from a hover, as its certificates assume): the first
  /// anchor's velocity box, and (a delayed lag model) the commands sent before,
  /// at their times. nullopt and empty: the model's a priori velocity bound, and
  /// any command within the model's bound before the first one sent. A wrong
  /// prior makes the tubes unsound: set it only when it holds.
  std::optional<IntervalVector3> initial_velocity;
  std::vector<SentCommand> initial_commands;

  /// Throws SettingError naming the bad field.
  void validate() const;
};

/// One sensor sample and what the controller did with it.
struct OnlineMeasurement {
  double t = 0.0;          ///< s, strictly increasing
  Vec3 position;           ///< measured position, m
  Vec3 command;            ///< the command sent at t, held until the next one
  TrackerState tracker;    ///< the controller's target after this loop's switch
  PiState<double> pi;      ///< the controller's integral after this loop
};

enum class OnlineStatus {
  kAccepted,           ///< used as the new anchor
  kOutlier,            ///< outside the prediction: flagged, not used as the anchor
  kModelFailure,       ///< the last outliers_before_failure samples were outliers: re-centred
  kNotFinite,          ///< rejected: NaN or infinite field
  kTimeBackwards,      ///< rejected: t < the last update's time
  kTimeRepeated,       ///< rejected: t == the last update's time
  kFromFuture,         ///< rejected: t > now + future_tolerance_s
  kNotStarted,         ///< rejected: missing() before any measurement
};

/// True for the statuses that leave the monitor unchanged.
constexpr bool is_rejection(OnlineStatus s) noexcept {
  return s == OnlineStatus::kNotFinite || s == OnlineStatus::kTimeBackwards || s == OnlineStatus::kTimeRepeated ||
         s == OnlineStatus::kFromFuture || s == OnlineStatus::kNotStarted;
}

enum class OnlineVerdictKind {
  kSafe,               ///< no obstacle met over the horizon (proved under the model)
  kCollisionPossible,  ///< some tick's set meets an inflated obstacle
  kWaypointReached,    ///< safe, and the tube ends inside the target's margin box
  kModelFailure,       ///< the model was falsified by the measurements (see status)
};

const char* to_string(OnlineVerdictKind k) noexcept;
const char* to_string(OnlineStatus s) noexcept;

struct OnlineVerdict {
  OnlineVerdictKind kind = OnlineVerdictKind::kSafe;
  double t = 0.0;               ///< time of the update, s
  double horizon_end = 0.0;     ///< t + horizon, s
  std::size_t obstacle = 0;     ///< kCollisionPossible: index in the scene (first by time)
  /// kCollisionPossible: a lower bound of the first time the tube may meet it, s.
  double collision_t = std::numeric_limits<double>::infinity();
  double depth_m = 0.0;         ///< largest penetration of a tick's set into an obstacle, m
  double blind_s = 0.0;         ///< time since the last accepted measurement, s
  bool may_leave_arena = false; ///< some tick's set is not inside the arena
  bool reach_possible = false;  ///< the tube's end meets the target's margin box
  std::size_t branches = 1;     ///< way point branches at the end of the tube
  PositionBox now{};            ///< the anchor: an enclosure of the position at t
  PositionBox end{};            ///< the enclosure at the tube's end (>= t + horizon, within a tick)
  double anchor_age_s = 0.0;    ///< t minus the anchor time of the tube that answered, s
};

struct OnlineUpdate {
  OnlineStatus status = OnlineStatus::kAccepted;
  OnlineVerdict verdict;  ///< for a rejection: the previous verdict, unchanged
};

enum class OnlineEventKind {
  kStarted,            ///< first measurement (value: sensor box)
  kVerdictChanged,     ///< index: the new OnlineVerdictKind; value: the obstacle or -1
  kDropout,            ///< blind from `t` (value: the last measurement's time)
  kReacquired,         ///< measurement after a gap (value: gap length, s)
  kOutlier,            ///< value: distance from the measurement box to the prediction, m (max-norm)
  kModelFailure,       ///< value: number of consecutive outliers
  kRecentred,          ///< the anchor was re-centred on the measurement after a model failure
  kRejected,           ///< index: the OnlineStatus; value: the sample's time (may be NaN)
};

const char* to_string(OnlineEventKind k) noexcept;

/// One entry of the monitor's log (trivially copyable: logging allocates nothing).
struct OnlineEvent {
  OnlineEventKind kind = OnlineEventKind::kStarted;
  double t = 0.0;            ///< the monitor's time of the event, s
  double value = 0.0;        ///< see OnlineEventKind
  std::size_t index = 0;     ///< see OnlineEventKind
};

class OnlineMonitor {
 public:
  /// Throws SettingError on bad settings, model or route. The scene, model and route
  /// are copied.
  OnlineMonitor(const Scene& scene, const UncertainModel& model, const ClosedLoopRoute& route,
                const OnlineMonitorSettings& settings);
  OnlineMonitor(const OnlineMonitor&) = delete;  // the stepper points into this object
  OnlineMonitor& operator=(const OnlineMonitor&) = delete;

  /// A new measurement, received at the caller's clock time `now` (the sample's own
  /// time when omitted: no future check). Never throws on bad samples (typed status).
  OnlineUpdate update(const OnlineMeasurement& m, double now);
  OnlineUpdate update(const OnlineMeasurement& m) { return update(m, m.t); }

  /// No measurement arrived for time t (> the last update's time): integrate on from
  /// the last enclosure. `command_sent`: the command the controller sent at t (the
  /// last one held when it kept it); nullopt: unknown, any saturated command.
  OnlineUpdate missing(double t, const std::optional<Vec3>& command_sent);

  /// True after the first accepted measurement.
  bool started() const noexcept { return started_; }
  /// Time of the last update (measurement or missing), s.
  double time() const noexcept { return t_; }
  /// Time of the last measurement used as an anchor (accepted or re-centred), s.
  double last_measurement_time() const noexcept { return t_measured_; }
  const OnlineVerdict& verdict() const noexcept { return verdict_; }
  /// The state the tubes start from: the enclosure of the drone's state at
  /// last_measurement_time() (its position() and velocity(): the measurement's
  /// box, and the velocity the contractor and the propagation left). A certified
  /// replan starts from it (mission --certify).
  const OpenLoopPropagator& anchor() const noexcept { return anchor_; }
  /// A delayed lag model: the commands sent up to time(), oldest first, that may
  /// still act (empty for other models).
  std::vector<SentCommand> commands_sent() const {
    std::vector<SentCommand> out(sent_.size());
    out.resize(sent_.export_to(out));
    return out;
  }
  const std::vector<OnlineEvent>& events() const noexcept { return events_; }
  /// Appends the events logged since the last drain to `out` and empties the log
  /// (its reserve kept, no allocation in the monitor). A consumer that drains
  /// after each update (a node publishing them, a soak test counting them) never
  /// fills the log, so none is dropped however long the monitor runs; without
  /// draining the log stops at twice event_capacity (events_dropped()).
  void drain_events(std::vector<OnlineEvent>* out);
  /// Events not stored because the log reached its reserve twice over (never silently: counted).
  std::size_t events_dropped() const noexcept { return events_dropped_; }
  std::size_t outliers() const noexcept { return outliers_total_; }
  /// Lag model: accepted measurements at which the velocity contractor and the
  /// propagated velocity disagreed (the data contradict the model; the hull was kept).
  std::size_t velocity_contradictions() const noexcept { return velocity_contradictions_; }
  const std::string& obstacle_name(std::size_t i) const { return obstacle_names_.at(i); }
  const OnlineMonitorSettings& settings() const noexcept { return settings_; }
  const ClosedLoopRoute& route() const noexcept { return route_; }

 private:
  void log(OnlineEventKind kind, double t, double value, std::size_t index);
  OnlineUpdate reject(OnlineStatus s, double t);
  void refresh(double t, bool restart);
  void set_verdict(const OnlineVerdict& v);
  // Records the accepted measurement in history_ and returns the anchor's velocity.
  IntervalVector3 anchor_velocity(const OpenLoopPropagator& predicted, const std::array<double, 3>& p,
                                  const OnlineMeasurement& m);
  // The command acting on the drone over [t0, t1] from t_ on: held_command_, or,
  // for a delayed lag model, the hull of the commands sent in force at t - [L],
  // turned by the heading (DelayLine, rotate_command).
  IntervalVector3 acting(double t0, double t1) const;
  // A delayed lag model: records a command sent at t in sent_.
  void record_sent(double t, const IntervalVector3& u);
  // The commands in sent_, exported for a tube's stepper (sent_scratch_).
  std::span<const SentCommand> sent_commands();

  Scene scene_;
  UncertainModel model_;
  ClosedLoopRoute route_;
  OnlineMonitorSettings settings_;
  ObstacleSets obstacles_;
  std::vector<std::string> obstacle_names_;
  OnlineTube active_, building_;

  bool started_ = false;
  double t_ = 0.0, t_measured_ = 0.0;
  std::optional<double> blind_since_;
  OpenLoopPropagator anchor_;
  IntervalVector3 held_command_{};   // the command acting from t_ on (exact when known)
  TrackerState tracker_{};
  PiState<Interval> pi_{};
  std::size_t consecutive_outliers_ = 0, outliers_total_ = 0, velocity_contradictions_ = 0;
  VelocityHistory history_;  // the accepted measurements of the recent past
  bool delayed_ = false;     // a lag model with latency or heading
  DelayLine sent_;           // delayed: the commands sent, with their times
  std::array<SentCommand, DelayLine::kCapacity> sent_scratch_{};
  OnlineVerdict verdict_;
  bool have_verdict_ = false;
  bool active_from_restart_ = false;  // the answering tube started at a restart, not yet replaced
  std::vector<OnlineEvent> events_;
  std::size_t events_dropped_ = 0;
};

/// The online monitor's inputs for a logged flight, one per sample: the log's
/// position, command and way point (located on `route`, as the closed-loop log
/// monitor does), and the PI integral recomputed with the double law (the sum of
/// the errors since the last way point change). Throws SettingError when a way
/// point is not on the route.
std::vector<OnlineMeasurement> online_inputs(const FlightLog& log, const ClosedLoopRoute& route);

}  // namespace tubewatch
