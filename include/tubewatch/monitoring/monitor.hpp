#pragma once
// The guaranteed monitor: tubes along a logged flight, their verdicts and the
// paper's scores (issue 5, parts 2 and 3).
//
// Open loop (the paper's): a tube starts at a measurement at t_s from the box
// measurement +- sensor_box and covers [t_s, t_s + h]; over each logged sample
// interval [t_k, t_{k+1}] the logged command u_k is held, and the box at t_{k+1}
// encloses every position the model allows (the model's enclosure is in
// models/model_flow.hpp). Each later measurement up to the first one at or after
// t_s + h is compared with the tube's box at its time; that measurement starts
// the next tube; `stride` K > 0 also starts a tube at every K-th measurement.
//
// Closed loop (beyond the paper): the PI law runs inside the tube on the
// predicted set (closed_loop_tube.hpp).
//
// Scores (paper eq. 7). Every measurement becomes the box m +- sensor_box.
//   c_cap = (comparisons where tube box and measurement box meet) / comparisons
//   c_sub = (comparisons where the measurement box is inside the tube box) / comparisons
// The paper prints the c_cap denominator as "total number of inclusions"; read
// literally that would make c_cap = intersections / inclusions >= 1 whenever an
// inclusion occurs, which contradicts its own table (c_cap = 0.786 < 1), so it is
// a typo for "comparisons" (see docs/paper-table.md).
// Sharpness: mean and maximum over the compared tube boxes of their largest side.
//
// Everything that decides a verdict is outward-rounded; the boxes are enclosures.
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tubewatch/geometry/vec3.hpp"
#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/models/position_box.hpp"
#include "tubewatch/models/uncertain_model.hpp"
#include "tubewatch/scene/scene.hpp"

namespace tubewatch {

enum class MonitorMode { kOpenLoop, kClosedLoop };

/// "open-loop" / "closed-loop".
const char* to_string(MonitorMode m) noexcept;

/// Ways the authors' DynIbex replay may differ from the exact open-loop
/// semantics (docs/paper-table.md tests each). The defaults are the exact
/// computation; none of them is sound for the real timing except the defaults.
struct ReplayVariant {
  /// The command of sample k + command_offset is held over [t_k, t_{k+1}]
  /// (0: the command sent at t_k, the exact reading of the log).
  int command_offset = 0;
  /// The measurement of sample j + comparison_offset is compared with the tube
  /// box at t_j (0: same time, exact; +1: the box lags one sample behind).
  int comparison_offset = 0;
  /// When > 0, a tube covers exactly round(h * nominal_rate_hz) samples (the
  /// authors' "rate" restart: 100 samples for 1 s) instead of stopping at the
  /// first measurement at or after t_s + h.
  double nominal_rate_hz = 0.0;
  /// Also count the tube's start measurement against its own start box.
  bool compare_start = false;
  /// Assume every sample lasts exactly 1 / nominal_dt_hz seconds (0: the logged times).
  double nominal_dt_hz = 0.0;
  /// Replay the authors' loop (dynibex_post_data.cpp of their repository) exactly:
  /// R = round(h * nominal_rate_hz) (100 Hz when nominal_rate_hz is 0); tubes start
  /// at samples 0, R, 2R, ...; the last one is triggered at the first index
  /// i >= N - R, takes its start box from measurement i but integrates the commands
  /// and compares the measurements from sample (number of tubes so far) * R on
  /// (a start box that does not belong to its start time); verdicts from the end
  /// boxes only. Not sound; for docs/paper-table.md.
  bool authors_loop = false;
};

/// The PI law and way point logic the closed-loop monitor encloses. The
/// defaults are what the authors' log shows (../shared/data/tello-u2is/README.md).
struct ClosedLoopSettings {
  double kp = 1.8;               ///< 1/s (command units per metre)
  double ki = 0.0;               ///< 1/s per sample of the error sum (paper eq. 3)
  double saturation = 0.8;       ///< |u_i| <= saturation, command units
  /// The command is recomputed every 1/rate s and held in between; 0 (default):
  /// at every logged sample, the log's own control loop (about 95 Hz for the
  /// authors' flight).
  double control_rate_hz = 0.0;
  double reach_margin = 0.2;     ///< m, way point switch distance
  double final_margin = 0.18;    ///< m, for the last way point
  std::vector<Vec3> path;        ///< way points in flight order; empty: the log's
  /// Way point branches (distinct tracker states) a tube may carry; branches
  /// with the same tracker state are always merged (hull). More is a ValidationError.
  std::size_t max_branches = 64;
  /// The drone model's experimental zonotope tube (zonotope_closed_loop.hpp)
  /// instead of boxes. Sound; off by default (under way point switching it still
  /// grows along the path: docs/identification.md, "Pending switches").
  bool zonotope = false;
};

struct MonitorSettings {
  MonitorMode mode = MonitorMode::kOpenLoop;
  std::vector<double> horizons_s{1.0};  ///< each > 0, seconds
  std::size_t stride = 0;               ///< 0: only the restart chain
  /// Seconds at the log's start used only as history (no tube starts there, no
  /// comparison is scored): what a monitor needs to know the state before it can
  /// predict. nullopt (default): warm_up_for(model) (0 except for a model with a
  /// latency, whose first tubes would depend on commands sent before the log).
  std::optional<double> warm_up_s;
  double sensor_box_m = 0.002;          ///< half-width of a measurement box, m (>= 0)
  /// Obstacle inflation (m); nullopt: the scene's.
  std::optional<double> inflation_m;
  /// Margin of the way point box for the reach verdict (m).
  double reach_margin_m = 0.2;
  ReplayVariant variant;
  ClosedLoopSettings closed_loop;
  /// Keep every step's boxes in MonitoredTube::steps (for figures); false keeps only the verdicts.
  bool keep_steps = true;
  /// How open-loop tubes are propagated: "exact" (default: the closed forms of
  /// models/model_flow.hpp) or a validated integration method, "heun", "euler",
  /// "rk4" or "taylor" (validated_propagator.hpp). A method is supported in open
  /// loop with the logged sample times only (not with closed loop or
  /// variant.nominal_dt_hz: SettingError).
  std::string integrator = "exact";
  /// Drone model with constant parameters: each axis' [tau] is cut into this many
  /// parts and the tube is the union of the parts^3 sub-models' tubes
  /// (airframe_split.hpp: why sound; tighter, parts^3 times the work). 1: off.
  std::size_t airframe_splits = 1;

  /// Throws SettingError naming the bad field.
  void validate() const;
};

// The monitor's tube (MonitoredTube, its PositionStep boxes, comparisons and
// verdicts) is a different thing from the integration layer's validated Tube
// (integration/tube.hpp: enclosures of an ODE's state); each has its own name.

/// One step of a tube: over [t0, t1] the position lies in `over_step`, at t1 in `at_end`.
struct PositionStep {
  double t0 = 0.0, t1 = 0.0;
  PositionBox at_end{};
  PositionBox over_step{};
};

/// One measurement compared with a tube box.
struct Comparison {
  std::size_t sample = 0;   ///< index in the log of the measurement
  double t = 0.0;
  bool meets = false;       ///< measurement box and tube box share a point
  bool inside = false;      ///< measurement box inside the tube box
  double box_width_m = 0.0; ///< the tube box's largest side
  PositionBox box{};        ///< the tube box compared with
};

struct CollisionVerdict {
  bool possible = false;         ///< some box of the tube meets an inflated obstacle
  std::string obstacle;          ///< the first obstacle met (by time)
  std::size_t obstacle_index = 0;
  /// A lower bound of the first time a collision may happen (start of the first
  /// step whose set meets an obstacle), s; +inf when none.
  double first_t = std::numeric_limits<double>::infinity();
  /// Largest penetration_depth over the tube's boxes and obstacles, m.
  double depth_m = 0.0;
};

struct MonitoredTube {
  std::size_t start_sample = 0, end_sample = 0;  ///< log indices of first/last covered measurement
  double t_start = 0.0, t_end = 0.0;
  bool truncated = false;        ///< the log ended before t_start + h
  PositionBox start_box{};
  std::vector<PositionStep> steps;   ///< empty unless keep_steps
  std::vector<Comparison> comparisons;
  CollisionVerdict collision;
  int waypoint_index = 0;        ///< the way point current at the start
  Vec3 waypoint;
  bool reach_guaranteed = false; ///< the end box is inside the way point margin box
  bool reach_possible = false;   ///< the end box meets the way point margin box
  bool may_leave_arena = false;  ///< some box is not inside the arena
  std::size_t branches = 1;      ///< closed loop: way point branches at the end
  /// Lag model: the measurements before the start contradict the model (the
  /// velocity contractor's intersection is empty). The tube's boxes (from the a
  /// priori velocity) still serve the verdicts; with the kNoisy observation its
  /// comparisons count as neither intersections nor inclusions: the model could not
  /// explain the flight up to its start.
  bool model_contradicted = false;
};

/// Whether a measurement counts as inside a tube box (Comparison::inside) under the
/// model's observation (uncertain_model.hpp): kPaper, the measurement box inside the
/// tube box; kNoisy, the measured point inside the tube box (equivalently its box
/// inside the tube box grown by the sensor box: the predicted measurement). Exact.
inline bool measurement_inside(Observation o, const PositionBox& measurement_box, Vec3 measured,
                               const PositionBox& tube_box) noexcept {
  return o == Observation::kNoisy ? box_contains(tube_box, measured) : box_inside(measurement_box, tube_box);
}

/// The comparison of measurement `sample` (time t, point p, box mb = p +- r) with a
/// tube box: meets and inside as the model's observation says (measurement_inside);
/// with the kNoisy observation, a tube whose start contradicts the model
/// (MonitoredTube::model_contradicted) has neither. Exact.
inline Comparison compare_measurement(Observation o, bool contradicted, std::size_t sample, double t,
                                      const PositionBox& mb, Vec3 p, const PositionBox& box) noexcept {
  const bool falsified = contradicted && o == Observation::kNoisy;
  return {sample, t, !falsified && boxes_meet(mb, box), !falsified && measurement_inside(o, mb, p, box),
          largest_side(box), box};
}


struct Scores {
  std::size_t comparisons = 0, intersections = 0, inclusions = 0;
  double c_cap = 0.0, c_sub = 0.0;   ///< NaN when there is no comparison
  double mean_width_m = 0.0, max_width_m = 0.0;
};

/// The default warm-up of a model (MonitorSettings::warm_up_s): 0 for the affine
/// and the undelayed lag models (the paper's semantics: a tube from the first
/// sample), latency.ub() + 0.25 s for a lag model with latency or heading: the
/// commands acting in its first tubes are then the log's, and the velocity
/// contractor has 0.25 s of measurements (about 24 samples at 95 Hz).
double warm_up_for(const UncertainModel& model) noexcept;

/// c_cap, c_sub and sharpness of a set of comparisons (exact counts; the
/// fractions are plain double quotients, not guaranteed quantities).
Scores score(const std::vector<MonitoredTube>& tubes);

struct HorizonResult {
  double horizon_s = 0.0;
  MonitorMode mode = MonitorMode::kOpenLoop;
  std::vector<MonitoredTube> tubes;
  Scores scores;
  bool collision = false;
  double first_collision_t = std::numeric_limits<double>::infinity();
  std::string first_collision_obstacle;
  double max_depth_m = 0.0;
  bool may_leave_arena = false;
};

struct MonitorResult {
  UncertainModel model;
  MonitorSettings settings;
  std::vector<HorizonResult> horizons;
  double runtime_s = 0.0;  ///< wall time of monitor_flight
};

/// Monitor one horizon. Throws SettingError on bad settings, InputError on a log
/// with fewer than two samples, ValidationError when an enclosure cannot be kept.
HorizonResult monitor_horizon(const FlightLog& log, const Scene& scene, const UncertainModel& model,
                              const MonitorSettings& settings, double horizon_s);

/// Monitor every horizon of settings.horizons_s.
MonitorResult monitor_flight(const FlightLog& log, const Scene& scene, const UncertainModel& model,
                             const MonitorSettings& settings);

}  // namespace tubewatch
