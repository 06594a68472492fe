#include "tubewatch/pipeline/demo.hpp"

#include <chrono>

#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/models/uncertain_model.hpp"
#include "tubewatch/report/monitor_report.hpp"
#include "tubewatch/scene/default_scene.hpp"

namespace tubewatch {
namespace {

void say(const DemoSettings& s, const std::string& line) {
  if (s.progress) s.progress(line);
}

std::vector<TreeEdge> tree_edges(const PlanResult& r) {
  std::vector<TreeEdge> edges;
  edges.reserve(r.tree_nodes.size());
  for (std::size_t i = 0; i < r.tree_nodes.size() && i < r.tree_parents.size(); ++i) {
    const int p = r.tree_parents[i];
    if (p >= 0) edges.push_back({r.tree_nodes[static_cast<std::size_t>(p)], r.tree_nodes[i]});
  }
  return edges;
}

// The closed-loop monitor must enclose the controller that flew: the same PI
// settings as the simulator's (DESIGN.md: one implementation of each law).
ClosedLoopSettings closed_loop_from(const PiSettings& pi) {
  ClosedLoopSettings c;
  c.kp = pi.kp;
  c.ki = pi.ki;
  c.saturation = pi.saturation;
  c.control_rate_hz = pi.rate_hz;
  c.reach_margin = pi.reach_margin;
  c.final_margin = pi.final_margin;
  return c;  // path left empty: the way points the log records, in flight order
}

}  // namespace

DemoResult run_demo(const DemoSettings& s) {
  const auto t0 = std::chrono::steady_clock::now();
  DemoResult r;
  r.scene = u2is_scene();

  // 1. Plan: RRT for the paper's figure 2, RRT* (the path flown) for figure 3.
  say(s, "plan: RRT and RRT* in the U2IS arena");
  PlannerSettings ps;
  ps.seed = s.seed;
  ps.max_iterations = s.planner_iterations;
  r.rrt = make_planner("rrt")->plan(r.scene, ps);
  r.rrt_star = make_planner("rrtstar")->plan(r.scene, ps);
  if (!r.rrt_star.success) {
    throw ValidationError("demo: RRT* found no path in " + std::to_string(r.rrt_star.iterations) +
                          " iterations (seed " + std::to_string(s.seed) + ")");
  }

  // 2. Fly it twice: one flight to identify the model on, one to monitor.
  say(s, "fly: two simulated flights along the RRT* path");
  const PiSettings pi;
  SimulatorSettings sim;
  sim.seed = s.seed;
  r.training = simulate_flight(r.rrt_star.path, pi, sim);
  sim.seed = s.seed + 1;
  r.validation = simulate_flight(r.rrt_star.path, pi, sim);

  // 3. Identify the tightest affine model with c_sub = 1 on the training flight.
  say(s, "identify: the tightest affine model on the training flight");
  IdentifySettings is;
  is.kind = IdentifiedKind::kAffine;
  is.horizon_s = s.identify_horizon_s;
  is.stride = s.stride;
  is.sensor_box_m = s.sensor_box_m;
  r.identified = identify_model({r.training.log}, is);

  // 4. Monitor the other flight with it, open and closed loop.
  MonitorSettings ms;
  ms.horizons_s = s.horizons_s;
  ms.stride = s.stride;
  ms.sensor_box_m = s.sensor_box_m;
  ms.reach_margin_m = pi.reach_margin;
  ms.closed_loop = closed_loop_from(pi);
  ms.mode = MonitorMode::kOpenLoop;
  say(s, "monitor: the validation flight, open loop");
  r.open_loop = monitor_flight(r.validation.log, r.scene, r.identified.model, ms);
  ms.mode = MonitorMode::kClosedLoop;
  say(s, "monitor: the validation flight, closed loop");
  r.closed_loop = monitor_flight(r.validation.log, r.scene, r.identified.model, ms);

  // 6. One report with both modes' tubes and scores, and the planners' trees.
  say(s, "report: " + s.report_dir.string());
  const std::string model_yaml = model_to_yaml(r.identified.model);
  ReportInput in = report_from_monitor(r.open_loop, r.validation.log, r.scene, r.rrt_star.path, false, model_yaml);
  const ReportInput closed =
      report_from_monitor(r.closed_loop, r.validation.log, r.scene, r.rrt_star.path, false, model_yaml);
  in.title = "tubewatch demo: the U2IS arena, simulated flights (seed " + std::to_string(s.seed) + ")";
  in.tube_sets.insert(in.tube_sets.end(), closed.tube_sets.begin(), closed.tube_sets.end());
  in.scores.insert(in.scores.end(), closed.scores.begin(), closed.scores.end());
  if (r.rrt.success || !r.rrt.tree_nodes.empty()) in.trees.push_back({"RRT", tree_edges(r.rrt), r.rrt.path});
  in.trees.push_back({"RRT*", tree_edges(r.rrt_star), r.rrt_star.path});
  in.settings.insert(in.settings.begin(),
                     {{"seed", std::to_string(s.seed)},
                      {"training flight", "simulated, seed " + std::to_string(s.seed)},
                      {"validation flight", "simulated, seed " + std::to_string(s.seed + 1)},
                      {"identified for horizon", std::to_string(s.identify_horizon_s) + " s"}});
  r.report = write_report(s.report_dir, in);

  // 5. A real log in the authors' format: their model and setup, the paper beside.
  if (s.real_log) {
    say(s, "monitor: the real log " + s.real_log->string() + " with the paper's model");
    const FlightLog real = read_flight_log(*s.real_log);
    const Scene paper_scene = u2is_paper_scene();
    MonitorSettings rs;
    rs.horizons_s = s.horizons_s;
    rs.sensor_box_m = 0.1;  // the authors' sensor box (../shared/data/tello-u2is/README.md)
    rs.mode = MonitorMode::kOpenLoop;
    const UncertainModel paper = paper_model();
    r.real = monitor_flight(real, paper_scene, paper, rs);
    ReportInput ri = report_from_monitor(*r.real, real, paper_scene, {}, true, model_to_yaml(paper));
    ri.title = "tubewatch: " + s.real_log->filename().string() + " with the paper's model";
    r.real_report = write_report(s.report_dir / "real", ri);
  }

  r.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace tubewatch
