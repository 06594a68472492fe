#pragma once
// ClosedLoopStepper: the closed-loop tube's incremental core, one control tick at
// a time. This is THE implementation of the closed-loop enclosure (the PI law on
// the predicted set, way point branches, merging); closed_loop_tube.cpp (tubes
// along a log) and online_monitor.hpp (tubes at sensor rate) both drive it. The
// method and its proofs are in closed_loop_tube.hpp; this file only makes the
// loop body reusable: a set of branches, each an OpenLoopPropagator (the model's
// state), its position box, its PI integral (an interval) and its tracker state.
//
// advance(dt), for one control period of length [dt]:
//   1. way point switching on each branch (certainly reached -> switch; possibly
//      -> split into "not switched" and "switched", the integral reset),
//   2. branches with the same tracker state merged (hull: an enclosure),
//   3. one tick per branch: the command from the box +- sensor noise, held, the
//      model's step (enclosure over the tick returned),
//   4. merged again.
// The result encloses every position the model allows over the period, for every
// branch (each branch's set is an enclosure, their hull contains all of them).
//
// Allocation: after reserve() (done by the constructor for 2 * max_branches, the
// most a switch can create from max_branches) advance() allocates nothing: the
// branches are merged in place. A stepper is meant to be reused: reset() starts a
// new tube without allocating.
//
// Speed (issue 5: 2393 tubes of 1 s in < 0.25 s; 64-81 ms now, 315-322 ms on the
// branchless path). The affine model with ki = 0
// and the monotone condition of closed_loop_tube.hpp is the common case; its
// tick (tick_monotone) computes only the bounds the result uses: the lower
// bound of the lower corner's image and the upper bound of the upper corner's,
// each by the same sequence of outward-rounded operations as the Interval
// expression it replaces (so the boxes are the same values, proved operation
// by operation in closed_loop_stepper.cpp and checked against the pre-change
// implementation by tests/monitoring/test_closed_loop_regression.cpp). With
// ki = 0 the integral term never enters the command (pi_controller.hpp leaves it
// out), so that path does not carry it. The switching test decides "possibly"
// and "certainly" from a round-to-nearest estimate of the squared distance when
// it is far (by a proved error bound) from the thresholds, and from the exact
// outward-rounded bounds otherwise; the state a switch leads to is computed
// once per branch. The tick's rounded operations come from the hardware
// where it can (TickRounding below: AVX-512's per-instruction rounding, or the
// SSE rounding mode set upward for the tick), else from round-to-nearest with
// a branch-free one-ulp step (branchless_rounding.hpp; that function and the
// switching test are compiled with and without FMA, chosen at load time); the
// three give the same boxes (docs/monitor-speed.md). Every other case (lag model,
// ki > 0, the non-monotone tick, a finished branch, non-finite bounds) runs the
// general tick, the original code.
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "tubewatch/arithmetic/fma_clones.hpp"
#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/control/pi_controller.hpp"
#include "tubewatch/control/pi_settings.hpp"
#include "tubewatch/control/waypoint_tracker.hpp"
#include "tubewatch/geometry/vec3.hpp"
#include "tubewatch/models/delay_line.hpp"
#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/models/model_flow.hpp"
#include "tubewatch/models/position_box.hpp"
#include "tubewatch/models/uncertain_model.hpp"
#include "tubewatch/monitoring/zonotope_closed_loop.hpp"


namespace tubewatch {

/// How the monotone tick (below) gets its outward-rounded operations. Every
/// choice gives the same boxes (closed_loop_stepper.cpp; the regression test
/// runs each); they differ in speed and in what the CPU must have.
enum class TickRounding {
  kAuto,          ///< the fastest the CPU has: kEmbedded, else kUpwardWindow, else kBranchless
  kEmbedded,      ///< AVX-512 per-instruction rounding (arithmetic/embedded_rounding.hpp)
  kUpwardWindow,  ///< MXCSR set upward around the tick (arithmetic/upward_window.hpp), x86-64
  kBranchless,    ///< round to nearest and a one-ulp step (arithmetic/branchless_rounding.hpp)
};

/// The process-wide choice for steppers constructed from now on. The default
/// is kAuto, or the environment variable TUBEWATCH_TICK_ROUNDING (avx512,
/// mxcsr or branchless) when it is set. Thread-safe.
void set_tick_rounding(TickRounding choice) noexcept;
/// What a stepper constructed now uses (kAuto resolved; a choice the CPU or the
/// build lacks resolved to kBranchless). A model with a full 3x3 alpha uses
/// kBranchless in place of kUpwardWindow (its cross terms are Interval sums).
TickRounding tick_rounding_in_use() noexcept;
/// "avx512", "mxcsr", "branchless" ("auto" for kAuto).
const char* to_string(TickRounding r) noexcept;

/// The way point sequence and the controller settings a closed-loop tube follows.
struct ClosedLoopRoute {
  std::vector<Vec3> path;  ///< path[0] the start, path.back() the goal
  PiSettings pi;
};

/// The route of a logged flight (defined in closed_loop_tube.cpp): settings.closed_loop.path,
/// or without it the log's own way points in flight order after its first position
/// (intermediate spacing 0: the log's targets already are the intermediate ones).
ClosedLoopRoute closed_loop_route(const FlightLog& log, const MonitorSettings& settings);

/// The tracker state at sample s of the log: its current way point located on the
/// route (a planned way point or an intermediate target on a segment). Throws
/// SettingError when the log's way point is not on the route.
TrackerState closed_loop_tracker_at(const ClosedLoopRoute& route, const FlightLog& log, std::size_t s);

class ClosedLoopStepper {
 public:
  /// `model` and `route` must outlive the stepper (they are held by reference)
  /// and must not change while it is used (it reads its fixed settings once).
  /// sensor_box_m: the half-width of the measurement noise the controller sees.
  /// max_branches: more distinct tracker states after a merge is a ValidationError.
  /// With `zonotope` set, for the drone model (a lag model with latency or
  /// heading) with ki = 0, the tube is a zonotope (zonotope_closed_loop.hpp:
  /// experimental, off by default: sound, tighter while the way point is certain,
  /// but it diverges once switching is uncertain).
  /// zonotope_hull_factor: ZonotopeClosedLoop's hull_factor (>= 1; its default,
  /// ZonotopeClosedLoop::kDefaultHullFactor, says why).
  ClosedLoopStepper(const UncertainModel& model, const ClosedLoopRoute& route, double sensor_box_m,
                    std::size_t max_branches, bool zonotope = false,
                    double zonotope_hull_factor = ZonotopeClosedLoop::kDefaultHullFactor);
  ClosedLoopStepper(const ClosedLoopStepper& o);
  ClosedLoopStepper& operator=(const ClosedLoopStepper& o);
  ClosedLoopStepper(ClosedLoopStepper&&) noexcept = default;
  ClosedLoopStepper& operator=(ClosedLoopStepper&&) noexcept = default;
  ~ClosedLoopStepper();
  /// True when the zonotope propagation is in use.
  bool zonotope() const noexcept { return zono_ != nullptr; }

  /// Follows `route` from now on, in place of the route given so far: for a
  /// route that extends the old one beyond the way points flown to yet (the
  /// certifying tree, certification/certifying_tree.hpp, continues a node's
  /// tube towards each child). The tube is a function of the route only
  /// through the way points at or before every branch's planned index (the
  /// targets, the intermediate targets placed towards them, and the switches
  /// made so far) and through the thresholds of the current targets, which
  /// are recomputed here (a way point's margin depends on whether it is the
  /// last one before the goal), with the cached next states cleared. So the
  /// stepper then computes exactly the tube it would have computed from its
  /// reset on `route` itself. Throws SettingError when the PI settings differ
  /// or a way point at or before some branch's planned index differs.
  /// `route` must outlive the stepper, as in the constructor.
  void rebind(const ClosedLoopRoute& route);

  /// One branch: the model's state `start` (its position() is the box), the PI
  /// integral enclosure and the tracker state. Replaces every branch.
  /// For a lag model with latency or heading (LagVelocityModel::delayed()), t0 is
  /// the time of `start` and `sent` the commands sent before (in time order, the
  /// last one at most at t0, the earliest in force at t0 - latency.ub()): each
  /// tick's acting command is the hull of the commands in force at t - [L]
  /// (DelayLine), turned by R([psi]). A command sent exactly at t0 (the one the
  /// controller sent at the tube's start) is used as that tick's command instead
  /// of the PI law on the box. Commands the line does not know count as any
  /// command within +-u_max (sound, wide).
  void reset(const OpenLoopPropagator& start, const PiState<Interval>& pi, const TrackerState& tracker,
             double t0 = 0.0, std::span<const SentCommand> sent = {});

  /// One control period of length [dt] (steps 1-4 of the file comment). Returns an
  /// enclosure of the positions over the whole period; hull() is then the
  /// enclosure at its end. Throws ValidationError when the branches exceed
  /// max_branches. No allocation with boxes (the zonotope allocates; with it each
  /// box branch is met with the zonotope's, couple_with_zonotope). allow_switch =
  /// false skips steps 1-2: for the
  /// first tick of a tube started from a logged sample, whose way point is the
  /// one the controller already chose at that loop (at most one switch per loop).
  PositionBox advance(const Interval& dt, bool allow_switch = true);

  /// The hull of every branch's position box (an enclosure of the position now).
  PositionBox hull() const;
  std::size_t branches() const noexcept { return branches_.size(); }
  /// Branch b's position box and tracker state (b < branches(); with the
  /// zonotope, the box met with the zonotope's branch of the same state).
  PositionBox branch_position(std::size_t b) const { return branches_.at(b).position; }
  TrackerState branch_tracker(std::size_t b) const;
  /// True when every branch has reached the goal (the flight is over in all of them).
  bool all_finished() const noexcept;
  /// Removes the branches that have reached the goal, unless every branch has
  /// (then none is removed): for a certificate of the flight up to the goal
  /// (certification/flight_certificate.hpp), whose claim ends for a trajectory
  /// when it reaches the goal; what the drone does after (landing: any command
  /// within the saturation) is not part of it. Returns how many were removed.
  std::size_t drop_finished_branches();

 private:
  struct Branch {
    OpenLoopPropagator prop;  // the lag model's state (unused for the affine model)
    PositionBox position;
    PiState<Interval> pi;     // not carried by tick_monotone (ki = 0: never used)
    TrackerState tracker;
    DelayLine line;           // delayed lag model: the commands sent (else empty)
    // The switch thresholds of `tracker` (set_tracker): a squared distance below
    // possibly_below may reach the target, one below certainly_below does.
    double possibly_below = 0.0;
    double certainly_below = 0.0;
    // The state a switch leads to, with its thresholds, once computed
    // (has_next): advance() is a function of the state, and a branch near its
    // target asks for it at every tick.
    bool has_next = false;
    TrackerState next{};
    double next_possibly_below = 0.0;
    double next_certainly_below = 0.0;
  };
  void set_tracker(Branch& br, const TrackerState& tracker) const;
  void thresholds(const TrackerState& tracker, double* possibly_below, double* certainly_below) const;
  /// A branch that switched away from target p (possibly_below of p: reach_sq):
  /// its position intersected with the box the switch test leaves (.cpp).
  void restrict_to_reach(Branch& br, const Vec3& p, double reach_sq) const;
  /// The general tick: the command box from the PI law on the noisy box, held.
  TUBEWATCH_FMA_CLONES PositionBox tick(Branch& br, const Interval& dt) const;
  /// The monotone affine tick with ki = 0 (preconditions in the .cpp). Compiled
  /// twice, for CPUs with and without the FMA instruction, chosen at load time
  /// (GCC function multi-versioning): std::fma, which decides the side of every
  /// product's rounding error, is then one instruction instead of a call into
  /// libm. Both give the same doubles (fma is correctly rounded either way).
  TUBEWATCH_FMA_CLONES PositionBox tick_monotone(Branch& br, const Interval& dt) const;
  /// The same tick with AVX-512's per-instruction directed rounding
  /// (arithmetic/embedded_rounding.hpp).
  PositionBox tick_monotone_evex(Branch& br, const Interval& dt) const;
  /// The same tick in an UpwardWindow (arithmetic/upward_window.hpp); per-axis
  /// alpha only.
  PositionBox tick_monotone_window(Branch& br, const Interval& dt) const;
  /// The monotone tick's body over a set `ops` of rounded operations.
  template <class R>
  PositionBox tick_monotone_with(R& ops, Branch& br, const Interval& dt) const;
  /// True when tick_monotone applies to this period (all branches alike).
  bool monotone_period(const Interval& dt) const;
  TUBEWATCH_FMA_CLONES void switch_waypoints();
  /// The box engine's tick (every branch), without the zonotope.
  PositionBox advance_boxes(const Interval& dt, bool allow_switch);
  /// With the zonotope: each engine's branches met with the other's (.cpp: why sound).
  void couple_with_zonotope();
  /// a & b per axis, or a when that is empty on some axis.
  static PositionBox meet_or_first(const PositionBox& a, const PositionBox& b);
  void merge_equal_trackers();

  const UncertainModel* model_;
  const ClosedLoopRoute* route_;
  double sensor_r_;
  std::size_t max_branches_;
  /// Affine model, ki = 0, finite settings: tick_monotone may be used.
  bool proportional_affine_ = false;
  /// Which monotone tick runs (tick_rounding_in_use() at construction).
  TickRounding rounding_ = TickRounding::kBranchless;
  /// A lag model with latency or heading: the ticks use the branches' delay lines.
  bool delayed_ = false;
  /// The time of the current tick's start, enclosed: [t_lo_, t_hi_] (reset's t0
  /// plus the ticks' [dt], outward-rounded).
  double t_lo_ = 0.0, t_hi_ = 0.0;
  std::vector<Branch> branches_;
  std::unique_ptr<ZonotopeClosedLoop> zono_;  // the drone model's zonotope, when used
};

}  // namespace tubewatch
