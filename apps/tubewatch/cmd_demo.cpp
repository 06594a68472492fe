// `tubewatch demo`: the README's main job. Plans, flies, identifies, monitors
// and reports on the built-in U2IS scenario (pipeline/demo.hpp does the work).
#include <iomanip>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "tubewatch/pipeline/demo.hpp"
#include "tubewatch/report/score_table.hpp"
#include "tubewatch/version.hpp"

namespace tubewatch::cli {
namespace {

struct DemoOptions {
  DemoSettings settings;
  std::string log;
  std::string out = "tubewatch-demo";
};

void print_model(const DroneIdentification& id) {
  const LagVelocityModel& l = id.model.lag();
  const char* axis = "xyz";
  std::cout << "identified drone model (v' = ([k] R([psi]) u(t - [L]) - v) / [tau] + [d]; c_sub = 1 proved on the "
               "training flight, "
            << id.training.comparisons << " comparisons):\n";
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    std::cout << "  " << axis[i] << ": k = [" << l.k[k].lb() << ", " << l.k[k].ub() << "], tau = [" << l.tau[k].lb()
              << ", " << l.tau[k].ub() << "] s, d = [" << l.beta_v[k].lb() << ", " << l.beta_v[k].ub() << "] m/s^2\n";
  }
  std::cout << "  latency L = [" << l.latency.lb() << ", " << l.latency.ub() << "] s, heading psi = ["
            << l.heading.lb() << ", " << l.heading.ub() << "] rad\n";
}

void run_demo_command(DemoOptions& o) {
  DemoSettings& s = o.settings;
  s.report_dir = o.out;
  if (!o.log.empty()) s.real_log = o.log;
  if (stderr_is_terminal()) s.progress = [](const std::string& line) { std::cerr << "demo: " << line << '\n'; };

  std::cout << "tubewatch " << kVersion << " demo (seed " << s.seed << ")\n";
  const DemoResult r = run_demo(s);

  std::cout << std::fixed << std::setprecision(3);
  std::cout << "scene: " << r.scene.source << ", " << r.scene.obstacles.size() << " obstacles inflated by "
            << r.scene.inflation << " m\n";
  std::cout << "plan: RRT cost " << r.rrt.cost << " m (" << r.rrt.iterations << " iterations), RRT* cost "
            << r.rrt_star.cost << " m (" << r.rrt_star.iterations << " iterations, " << r.rrt_star.path.size()
            << " way points)\n";
  std::cout << "fly: training flight " << r.training.duration_s << " s (" << r.training.log.samples.size()
            << " samples, goal " << (r.training.reached_goal ? "reached" : "NOT reached") << "), validation flight "
            << r.validation.duration_s << " s (" << r.validation.log.samples.size() << " samples, goal "
            << (r.validation.reached_goal ? "reached" : "NOT reached") << ")\n";
  std::cout << std::defaultfloat << std::setprecision(6);
  print_model(r.identified);
  std::cout << "monitor: the validation flight with the identified model, sensor box +-" << s.sensor_box_m
            << " m, stride " << s.stride << "\n";
  std::vector<HorizonResult> rows = r.open_loop.horizons;
  rows.insert(rows.end(), r.closed_loop.horizons.begin(), r.closed_loop.horizons.end());
  std::cout << format_score_table(rows, false);
  std::cout << "validation flight, true centre: " << r.validation_clearance_m << " m from '" << r.validation_closest
            << "' at the closest (inflated margin " << r.scene.inflation << " m: "
            << (r.validation_clearance_m < r.scene.inflation ? "inside it, the body may have touched"
                                                             : "never inside it")
            << ")\n";
  if (r.unsafe) {
    const UnsafeFlight& u = *r.unsafe;
    std::cout << "unsafe flight: the RRT* path with a way point " << u.waypoint_clearance_m << " m from '" << u.obstacle
              << "' (inside its " << r.scene.inflation << " m inflated margin); flown, the drone's centre came "
              << u.true_clearance_m << " m from it\n"
              << format_score_table(u.monitored.horizons, false);
    for (const HorizonResult& h : u.monitored.horizons) {
      std::cout << "  " << h.horizon_s << " s, " << to_string(h.mode) << ": "
                << (h.collision ? "flagged: obstacle '" + h.first_collision_obstacle + "' from t >= " +
                                      std::to_string(h.first_collision_t) + " s"
                                : std::string("NOT flagged"))
                << '\n';
    }
  }
  if (r.real) {
    std::cout << "monitor: " << s.real_log->string()
              << " with the paper's model, the authors' boxes and sensor box +-0.1 m (open loop):\n"
              << format_score_table(r.real->horizons, true);
  }
  std::cout << "report: " << r.report.html.string() << '\n';
  if (r.real_report) std::cout << "report (real log): " << r.real_report->html.string() << '\n';
  std::cout << std::setprecision(3) << "runtime " << r.runtime_s << " s\n";
}

const Registration register_demo{
    {100, "demo", "Plan, fly, identify, monitor and report on the built-in U2IS scenario",
     [](CLI::App& sub) {
       auto o = std::make_shared<DemoOptions>();
       sub.add_option("--seed", o->settings.seed, "Seed of the planner and the simulated flights")
           ->capture_default_str();
       sub.add_option("--log", o->log, "Also monitor a real log in the authors' format (e.g. "
                                       "../shared/data/tello-u2is/command.txt)")
           ->check(CLI::ExistingFile);
       sub.add_option("--out", o->out, "Folder for the report")->capture_default_str();
       sub.add_option("--iterations", o->settings.planner_iterations, "RRT* iterations")
           ->check(CLI::PositiveNumber)
           ->capture_default_str();
       sub.callback([o] { run_demo_command(*o); });
     }}};

}  // namespace
}  // namespace tubewatch::cli
