#pragma once
// The demo pipeline (`tubewatch demo`, the README's main job): every layer once,
// on the built-in U2IS scene and nothing outside the project:
//   1. plan in the U2IS arena with RRT (for its tree) and RRT* (the flown path);
//   2. fly the path twice in the flight simulator (two seeds): a training flight
//      and a validation flight;
//   3. identify the drone model (identify_drone.hpp: a velocity lag with the
//      command latency, a heading offset, a bounded disturbance and noisy
//      measurements, its margin from blocked cross-validation) on the training
//      flight alone;
//   4. monitor the validation flight (held out) with it at each horizon, in open
//      loop and in closed loop (the PI law inside the tube);
//   4b. fly a deliberately unsafe path, the planned one with a way point inside an
//      obstacle's inflated margin (the drone's body may touch it), and monitor it:
//      the monitor must flag it, naming the obstacle and the time;
//   5. optionally, monitor a real log in the authors' format with the paper's
//      model and their setup (the paper's table beside ours);
//   6. write the HTML report with the figures.
// Deterministic for a seed.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tubewatch/identification/identify_drone.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/planning/planner.hpp"
#include "tubewatch/report/html_report.hpp"
#include "tubewatch/simulation/flight_simulator.hpp"

namespace tubewatch {

struct DemoSettings {
  std::uint64_t seed = 1;                       ///< planner and first flight; the second uses seed + 1
  std::filesystem::path report_dir = "tubewatch-demo";  ///< where report.html and the SVGs go
  std::vector<double> horizons_s{1.0, 3.0, 12.0, 15.0};  ///< the paper's horizons
  std::size_t planner_iterations = 3000;        ///< RRT* budget (RRT stops at its first solution)
  double identify_horizon_s = 1.0;              ///< the horizon the model is identified for
  /// Tubes from every K-th measurement as well as the restart chain, for
  /// identification and monitoring of the simulated flights (more comparisons
  /// than the chain alone; see docs/identification.md on over-fitting).
  std::size_t stride = 10;
  /// The measurement half-width the model is identified and monitored with: the
  /// simulated motion capture's 2 mm (paper II-B) plus its repeated frames, as for
  /// the sim-drone preset (examples/models/sim-drone.yaml).
  double sensor_box_m = 0.005;
  std::optional<std::filesystem::path> real_log;  ///< e.g. ../shared/data/tello-u2is/command.txt
  /// Called with a short line at the start of each stage (progress output).
  std::function<void(const std::string&)> progress;
};

/// The deliberately unsafe flight (stage 4b).
struct UnsafeFlight {
  std::string obstacle;         ///< the obstacle whose inflated margin the path enters
  std::size_t obstacle_index = 0;  ///< its index in the scene's obstacles
  Vec3 waypoint;                ///< the way point inside that margin
  double waypoint_clearance_m = 0.0;  ///< its distance to the raw obstacle (< the inflation)
  std::vector<Vec3> path;
  SimulatedFlight flight;
  double true_clearance_m = 0.0;      ///< the flown (true) centre's least distance to that raw obstacle
  MonitorResult monitored;            ///< open loop, then closed loop, at the demo's 1 s and 3 s horizons
};

struct DemoResult {
  Scene scene;
  PlanResult rrt, rrt_star;
  SimulatedFlight training, validation;
  DroneIdentification identified;        ///< for identify_horizon_s, used at every horizon
  MonitorResult open_loop, closed_loop;   ///< the validation flight, identified model
  /// The validation flight's true centre: its least distance to a raw obstacle, and
  /// which. Below the inflation the drone's body may have touched it, so a flagged
  /// collision is the truth, not a false alarm.
  double validation_clearance_m = 0.0;
  std::string validation_closest;
  std::optional<UnsafeFlight> unsafe;     ///< none when no way point could be placed
  std::optional<MonitorResult> real;      ///< the real log with the paper model, if given
  ReportFiles report;                     ///< the simulated flights' report
  std::optional<ReportFiles> real_report; ///< DIR/real/, if a real log was given
  double runtime_s = 0.0;
};

/// Runs the whole pipeline. Throws what the layers throw (InputError for a bad
/// real log, ValidationError if a guarantee cannot be kept) and
/// ValidationError when planning finds no path.
DemoResult run_demo(const DemoSettings& settings);

}  // namespace tubewatch
