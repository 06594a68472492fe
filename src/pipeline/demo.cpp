#include "tubewatch/pipeline/demo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "tubewatch/core/error.hpp"
#include "tubewatch/geometry/box_distance.hpp"
#include "tubewatch/geometry/segment_box.hpp"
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

// The flown (true, else measured) centre's least distance to a raw obstacle.
double least_clearance(const FlightLog& log, const AlignedBox& box) {
  double d = std::numeric_limits<double>::infinity();
  for (const FlightSample& f : log.samples) d = std::min(d, distance_to_box(f.truth.value_or(f.position), box));
  return d;
}

// The unsafe path of stage 4b: the planned path with one way point added at a tenth
// of the inflation from a raw obstacle (inside its inflated margin, where the planner
// never goes), beside the segment that passes closest to an obstacle. Each new
// segment must miss every raw obstacle (the flight may touch, not go through) and
// the way point lie in the arena; the closest such candidate is taken.
std::optional<UnsafeFlight> unsafe_path(const Scene& scene, const std::vector<Vec3>& path) {
  std::optional<UnsafeFlight> best;
  double best_gap = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Vec3 a = path[k], b = path[k + 1];
    for (const Obstacle& o : scene.obstacles) {
      // The point of the segment nearest the raw box (sampled: any point would do).
      Vec3 p = a;
      double gap = std::numeric_limits<double>::infinity();
      for (int j = 0; j <= 200; ++j) {
        const double u = j / 200.0;
        const Vec3 q{a.x + u * (b.x - a.x), a.y + u * (b.y - a.y), a.z + u * (b.z - a.z)};
        const double d = distance_to_box(q, o.box);
        if (d < gap) {
          gap = d;
          p = q;
        }
      }
      if (!(gap > 0.0) || gap >= best_gap) continue;
      const Vec3 c{std::clamp(p.x, o.box.min.x, o.box.max.x), std::clamp(p.y, o.box.min.y, o.box.max.y),
                   std::clamp(p.z, o.box.min.z, o.box.max.z)};
      const double h = 0.1 * scene.inflation;  // deep in the margin: the flight enters it
      const Vec3 w{c.x + (p.x - c.x) / gap * h, c.y + (p.y - c.y) / gap * h, c.z + (p.z - c.z) / gap * h};
      if (!scene.arena.contains(w)) continue;
      bool clear = true;
      for (const Obstacle& other : scene.obstacles) {
        clear = clear && !segment_intersects_box(a, w, other.box) && !segment_intersects_box(w, b, other.box);
      }
      if (!clear) continue;
      UnsafeFlight u;
      u.obstacle = o.name;
      u.obstacle_index = static_cast<std::size_t>(&o - scene.obstacles.data());
      u.waypoint = w;
      u.waypoint_clearance_m = distance_to_box(w, o.box);
      u.path = path;
      u.path.insert(u.path.begin() + static_cast<std::ptrdiff_t>(k + 1), w);
      best = std::move(u);
      best_gap = gap;
    }
  }
  return best;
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

  // 3. Identify the drone model on the training flight alone, in blocks of at
  // least 200 samples for the cross-validation (fewer of them on a short flight).
  // One model for every horizon: identified for 1 s (a model per horizon, tried,
  // scored no better on the validation flight at 3 s, c_sub 0.79 against 0.95).
  say(s, "identify: the drone model on the training flight");
  DroneIdentifySettings is;
  is.horizon_s = s.identify_horizon_s;
  is.stride = s.stride;
  is.sensor_box_m = s.sensor_box_m;
  is.blocks = std::clamp<std::size_t>(r.training.log.samples.size() / 200, 2, 5);
  r.identified = identify_drone({r.training.log}, is);
  const UncertainModel& model = r.identified.model;

  // 4. Monitor the other flight (held out) with it, open and closed loop.
  MonitorSettings ms;
  ms.horizons_s = s.horizons_s;
  ms.stride = s.stride;
  ms.sensor_box_m = s.sensor_box_m;
  ms.reach_margin_m = pi.reach_margin;
  ms.closed_loop = closed_loop_from(pi);
  ms.mode = MonitorMode::kOpenLoop;
  say(s, "monitor: the validation flight, open loop");
  r.open_loop = monitor_flight(r.validation.log, r.scene, model, ms);
  ms.mode = MonitorMode::kClosedLoop;
  say(s, "monitor: the validation flight, closed loop");
  r.closed_loop = monitor_flight(r.validation.log, r.scene, model, ms);

  r.validation_clearance_m = std::numeric_limits<double>::infinity();
  for (const Obstacle& o : r.scene.obstacles) {
    const double d = least_clearance(r.validation.log, o.box);
    if (d < r.validation_clearance_m) {
      r.validation_clearance_m = d;
      r.validation_closest = o.name;
    }
  }

  // 4b. A deliberately unsafe flight: it must be flagged, with the obstacle and the time.
  if (std::optional<UnsafeFlight> u = unsafe_path(r.scene, r.rrt_star.path)) {
    say(s, "fly and monitor: an unsafe path through the inflated margin of '" + u->obstacle + "'");
    sim.seed = s.seed + 2;
    u->flight = simulate_flight(u->path, pi, sim);
    u->true_clearance_m = least_clearance(u->flight.log, r.scene.obstacles[u->obstacle_index].box);
    MonitorSettings us = ms;
    us.horizons_s.clear();
    for (double h : s.horizons_s) {
      if (h <= 3.0) us.horizons_s.push_back(h);
    }
    if (us.horizons_s.empty()) us.horizons_s = {1.0};
    // Both modes: the open loop replays the commands it was sent (was this flight
    // safe?), the closed loop predicts them from the law (would it be?).
    us.mode = MonitorMode::kOpenLoop;
    u->monitored = monitor_flight(u->flight.log, r.scene, model, us);
    us.mode = MonitorMode::kClosedLoop;
    MonitorResult closed_u = monitor_flight(u->flight.log, r.scene, model, us);
    for (HorizonResult& h : closed_u.horizons) u->monitored.horizons.push_back(std::move(h));
    u->monitored.runtime_s += closed_u.runtime_s;
    r.unsafe = std::move(u);
  }

  // 6. One report with both modes' tubes and scores, and the planners' trees.
  say(s, "report: " + s.report_dir.string());
  const std::string model_yaml = model_to_yaml(model);
  ReportInput in = report_from_monitor(r.open_loop, r.validation.log, r.scene, r.rrt_star.path, false, model_yaml);
  const ReportInput closed =
      report_from_monitor(r.closed_loop, r.validation.log, r.scene, r.rrt_star.path, false, model_yaml);
  in.title = "tubewatch demo: the U2IS arena, simulated flights (seed " + std::to_string(s.seed) + ")";
  in.tube_sets.insert(in.tube_sets.end(), closed.tube_sets.begin(), closed.tube_sets.end());
  in.scores.insert(in.scores.end(), closed.scores.begin(), closed.scores.end());
  in.viewer.sets.insert(in.viewer.sets.end(), closed.viewer.sets.begin(), closed.viewer.sets.end());
  if (r.unsafe) {
    const ReportInput u = report_from_monitor(r.unsafe->monitored, r.unsafe->flight.log, r.scene, r.unsafe->path,
                                              false, model_yaml);
    for (ReportScoreRow row : u.scores) {
      row.mode += " (unsafe path)";
      in.scores.push_back(row);
    }
    in.settings.push_back({"unsafe path", "the RRT* path with a way point " +
                                              std::to_string(r.unsafe->waypoint_clearance_m) + " m from '" +
                                              r.unsafe->obstacle + "' (inside its inflated margin), simulated, seed " +
                                              std::to_string(s.seed + 2)});
  }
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
