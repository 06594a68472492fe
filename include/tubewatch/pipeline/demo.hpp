#pragma once
// The demo pipeline (`tubewatch demo`, the README's main job): every layer once,
// on the built-in U2IS scene and nothing outside the project:
//   1. plan in the U2IS arena with RRT (for its tree) and RRT* (the flown path);
//   2. fly the path twice in the flight simulator (two seeds): a training flight
//      and a validation flight;
//   3. identify the tightest affine model with c_sub = 1 on the training flight;
//   4. monitor the validation flight with that model at each horizon, in open
//      loop and in closed loop (the PI law inside the tube);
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

#include "tubewatch/identification/identify.hpp"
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
  double sensor_box_m = 0.002;                  ///< motion capture accuracy (paper II-B)
  std::optional<std::filesystem::path> real_log;  ///< e.g. ../shared/data/tello-u2is/command.txt
  /// Called with a short line at the start of each stage (progress output).
  std::function<void(const std::string&)> progress;
};

struct DemoResult {
  Scene scene;
  PlanResult rrt, rrt_star;
  SimulatedFlight training, validation;
  Identification identified;
  MonitorResult open_loop, closed_loop;   ///< the validation flight, identified model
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
