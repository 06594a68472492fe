#pragma once
// The replanning mission (the paper's section V-A loop, issue 6 part 2), in the
// flight simulator:
//   1. plan a path from the current position to the goal (RRT*) around the
//      obstacles, each enlarged by its own planning margin (0 at first);
//   2. fly it with the PI controller; at every measurement the OnlineMonitor
//      (monitoring/online_monitor.hpp) checks the closed-loop tube over the horizon;
//   3. while it says safe, fly on; when a collision becomes possible, enlarge the
//      planning margin of the obstacle concerned by inflation_step_m (up to
//      inflation_limit_m) and go to 1 from the current measured position (then wait
//      replan_cooldown_s before judging the new plan: the drone's motion from the
//      old one cannot be undone at once);
//   4. when no safe plan exists (the planner fails, the margin limit is reached, or
//      the replan budget is spent) say so, hold position for hold_s and land: the
//      mission ends without flying on.
// In certified mode (MissionSettings::certify) steps 1 and 3 plan with the
// certifying tree from the current set instead, and a plan is flown only with
// its certificate.
// Every plan (the first at t = 0 and each replan at time t) is made in
// mission_planning_scene(): a moving obstacle is planned around as the box it
// may sweep over [t, t + plan_lookahead_s] given its velocity bounds
// (outward-rounded), so a path that would cross where it can be in that window
// is never chosen; the monitor checks the swept boxes tick by tick and the loop
// replans when the obstacle comes closer later. The planner keeps the drone's
// centre the scene's arena margin from the arena faces (Scene::planning_arena);
// a drone measured closer than that backs off into the planning arena first.
// The monitor always checks the scene's own obstacles (inflated by the scene's
// inflation): the planning margins only move the path.
//
// Truth (for the report, never seen by the loop): a collision is a true contact, the
// simulated drone's centre within kTelloDiagonal / 2 of a raw obstacle (a moving one
// where it truly is: box moved at the midpoint of its velocity bounds), counted once
// per contact; the clearance is the distance from the true centre to the nearest raw
// obstacle.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tubewatch/certification/certifying_tree.hpp"
#include "tubewatch/control/pi_settings.hpp"
#include "tubewatch/mission/simulated_drone.hpp"
#include "tubewatch/models/uncertain_model.hpp"
#include "tubewatch/planning/planner.hpp"
#include "tubewatch/scene/scene.hpp"
#include "tubewatch/simulation/flight_simulator.hpp"

namespace tubewatch {

struct MissionSettings {
  double horizon_s = 1.0;          ///< the monitor's horizon, s (> 0)
  std::uint64_t seed = 1;          ///< simulator and planner seed
  PiSettings pi;                   ///< the controller (its rate is the sensor rate)
  SimulatorSettings sim;           ///< the simulated drone (its seed is replaced by `seed`)
  std::vector<ScriptedGust> gusts; ///< deterministic gusts added to the wind
  PlannerSettings planner;         ///< RRT* (its seed is replaced by seed + replan number)
  double inflation_step_m = 0.1;   ///< planning margin added to an obstacle per alarm, m (> 0)
  double inflation_limit_m = 0.4;  ///< largest planning margin, m (>= 0)
  std::size_t max_replans = 8;     ///< replans before giving up
  /// After a replan, alarms do not replan again for this long, s (>= 0): the drone
  /// still carries the old plan's motion (latency, lag) that no new plan can undo.
  double replan_cooldown_s = 0.5;
  double max_duration_s = 60.0;    ///< mission time limit, s (> 0)
  double hold_s = 2.0;             ///< hover this long before landing when no safe plan, s
  /// Moving obstacles are planned around as the box they may sweep over
  /// [t, t + plan_lookahead_s] from the plan's time t, s (>= 0; 0: where they
  /// may be at t). 2 s: twice the monitor's default horizon, so the stretch of
  /// the plan flown before the monitor can see a conflict coming is clear of
  /// wherever the obstacle's bounds let it go; a window as long as the whole
  /// flight would sweep a slow obstacle across the hall and wall it off, and the
  /// alarms and replans take care of later times (each replan sweeps from its
  /// own time). The moving-obstacle scenario uses 3 s.
  double plan_lookahead_s = 2.0;
  /// Half-width of the measurement box for the monitor, m; nullopt: the model's
  /// (UncertainModel::sensor_box_m), else the mocap noise.
  std::optional<double> sensor_box_m;
  /// A given first path (start ... goal) instead of the first RRT* plan (replans
  /// still use RRT*). Its segments must be free in the scene.
  std::vector<Vec3> first_path;
  /// Certified mode (issue 15): every plan is the certifying tree's
  /// (certification/certifying_tree.hpp) and is flown only when its closed-loop
  /// tube proves the flight under the model; an alarm replans, certified, from
  /// the online monitor's state at that measurement (its position and velocity
  /// boxes and the commands sent, still acting), with no planning margin; no
  /// certified plan holds and lands. first_path is certified as given.
  bool certify = false;
  CertifyingTreeSettings tree;    ///< the tree's settings (its seed is replaced by seed + replan number)
  bool certify_zonotope = true;   ///< the certificates' set: the zonotope (drone model) or boxes

  /// Throws SettingError naming the bad field.
  void validate() const;
};

struct MissionEvent {
  double t = 0.0;
  std::string kind;    ///< plan, alarm, replan, no-safe-plan, hold, land, goal, contact, model-failure, outlier, timeout
  std::string detail;
};

struct MissionResult {
  bool reached_goal = false;
  std::size_t replans = 0;          ///< plans after the first one
  std::size_t collisions = 0;       ///< true contacts (simulator truth)
  std::size_t alarms = 0;           ///< times the monitor's verdict became "collision possible"
  double min_clearance_m = std::numeric_limits<double>::infinity();
  double duration_s = 0.0;
  bool no_safe_plan = false;        ///< the mission stopped because no safe plan exists
  std::vector<MissionEvent> events;
  std::vector<std::vector<Vec3>> plans;  ///< every path flown (or attempted), in order
  std::vector<Vec3> truth;          ///< the true trajectory, one point per control loop
  std::size_t monitor_outliers = 0;
};

/// The scene a (re)plan at time t is made in: obstacle i enlarged by margin[i]
/// (m, the loop's planning margin; margin.size() must be the obstacle count),
/// and a moving obstacle replaced by the static box box + [t, t + lookahead] *
/// [velocity] per axis, in outward-rounded interval arithmetic: an enclosure of
/// every position the obstacle's bounds allow over the window (velocities
/// constant or not, as long as they stay in their bounds). Arena, arena margin,
/// inflation, start and goal are the scene's. Throws SettingError when
/// margin.size() differs from the obstacle count or t, lookahead are not finite
/// and >= 0.
Scene mission_planning_scene(const Scene& scene, const std::vector<double>& margin, double t, double lookahead);

/// Runs the mission in `scene` from scene.start to scene.goal with `model` as the
/// monitor's model. Throws SettingError on bad settings or model.
MissionResult run_mission(const Scene& scene, const UncertainModel& model, const MissionSettings& settings);

/// A mission file (examples/missions/*.yaml): what a scenario needs besides the CLI
/// options. Keys (all optional, unknown keys are an InputError):
///   scene: FILE (relative to the mission file), model: FILE or preset name,
///   horizon, seed, max_duration, hold, plan_lookahead, sensor_box,
///   replan: {inflation_step, inflation_limit, max_replans, cooldown},
///   planner: {iterations, step},
///   wind: {steady_max, gust_max, gust_rate_hz, gust_duration_s},
///   mocap: {noise, drop_probability},
///   gusts: [{t0, t1, velocity: [x, y, z]}],
///   first_path: [[x, y, z], ...],
///   certify: true|false, tree: {iterations, step, first_solution},
///   controller: {spacing},
///   drone: {gain: [x, y, z], tau: [x, y, z], order: [x, y, z], latency, yaw, drag},
///   expect: {...}  (ignored here: the scenario's expected outcome, read by the tests)
struct MissionFile {
  MissionSettings settings;
  std::optional<std::filesystem::path> scene;
  std::optional<std::string> model;  ///< a file path (resolved) or a preset name
};
MissionFile load_mission_file(const std::filesystem::path& path);

/// Parses mission YAML text as if read from `path` (which names the file in
/// messages; relative scene and model files are resolved against its folder).
/// Throws InputError like load_mission_file.
MissionFile parse_mission_file(std::string_view yaml, const std::filesystem::path& path);

}  // namespace tubewatch
