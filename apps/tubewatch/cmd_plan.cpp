// `tubewatch plan`: plan a path in a scene with RRT or RRT* and write it as CSV.
#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "command.hpp"
#include "tubewatch/certification/certificate_file.hpp"
#include "tubewatch/certification/certifying_tree.hpp"
#include "tubewatch/certification/flight_certificate.hpp"
#include "tubewatch/certification/path_repair.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/io/path_csv.hpp"
#include "tubewatch/planning/path_postprocess.hpp"
#include "tubewatch/planning/planner.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_checker.hpp"
#include "tubewatch/scene/scene_file.hpp"

namespace tubewatch::cli {
namespace {

struct PlanOptions {
  std::string scene;
  std::string planner = "rrtstar";
  PlannerSettings settings;
  std::optional<double> time_budget;
  double max_segment = 0.0;
  bool shortcut = false;
  bool tighten = false;
  std::string out;
  std::string path;
  std::string tree;
  bool json = false;
  // Certified planning (issue 15).
  bool certify = false;
  std::string model;
  std::string certificate;
  std::optional<double> sensor_box;
  bool zonotope = false;
  bool repair = false;
  RepairSettings repair_settings;
  PiSettings pi;
  // The certifying tree (--planner certifying): its own defaults unless these
  // options are given.
  CertifyingTreeSettings tree_settings;
  bool first_solution = false;
  CLI::Option* iterations_opt = nullptr;
  CLI::Option* step_opt = nullptr;
  CLI::Option* goal_bias_opt = nullptr;
};

// `plan --planner certifying`: the certifying tree (certifying_tree.hpp) plans
// and proves at once; its plan is written only when it is certified.
void run_certifying_tree(const PlanOptions& o, const Scene& scene) {
  if (!o.certify) throw SettingError("plan --planner certifying needs --certify (and --model)");
  if (o.repair) throw SettingError("plan --planner certifying proves its own plan: --repair does not apply");
  if (!o.path.empty()) throw SettingError("plan --planner certifying plans: --path does not apply");
  if (o.model.empty()) throw SettingError("plan --certify needs --model (a preset or a model YAML)");
  const UncertainModel model = model_by_name(o.model);
  const std::string model_name = model.name.empty() ? o.model : model.name;
  CertificateSettings cs;
  cs.sensor_box_m = o.sensor_box;
  cs.zonotope = o.zonotope;
  CertifyingTreeSettings t = o.tree_settings;
  t.seed = o.settings.seed;
  if (o.iterations_opt->count() > 0) t.max_iterations = o.settings.max_iterations;
  if (o.step_opt->count() > 0) t.step = o.settings.step;
  if (o.goal_bias_opt->count() > 0) t.goal_bias = o.settings.goal_bias;
  if (o.time_budget) t.time_budget_s = *o.time_budget;
  t.stop_at_first_solution = o.first_solution;
  CertifyingTreeObserver progress;
  if (stderr_is_terminal()) {
    progress = [](std::size_t it, double best) {
      if (it % 10 == 0) std::cerr << "\riteration " << it << "  best certified cost " << best << " m   " << std::flush;
    };
  }
  const CertifyingTreeResult r = CertifyingTree().plan(scene, model, o.pi, cs, t, progress);
  if (progress) std::cerr << '\n';
  if (r.certified) {
    write_path_csv(o.out, r.path);
    if (!o.tree.empty()) write_tree_csv(o.tree, r.tree_nodes, r.tree_parents);
    if (!o.certificate.empty()) write_certificate(o.certificate, r.certificate, o.pi, cs, model_name, scene.source);
  }
  if (o.json) {
    nlohmann::json j;
    j["planner"] = "certifying";
    j["scene"] = scene.source;
    j["seed"] = t.seed;
    j["step_m"] = t.step;
    j["goal_bias"] = t.goal_bias;
    j["iterations"] = r.iterations;
    j["vertices"] = r.nodes;
    j["extensions_tried"] = r.extensions_tried;
    j["extensions_proved"] = r.extensions_proved;
    j["rewires"] = r.rewires;
    j["solutions"] = r.solutions;
    j["time_s"] = r.time_s;
    j["certified"] = r.certified;
    if (r.certified) {
      j["cost_m"] = r.cost_m;
      j["waypoints"] = r.path.size();
      j["flight_time_s"] = r.certificate.flight_time_s;
      j["clearance_m"] = r.certificate.clearance_m;
      j["max_branches"] = r.certificate.max_branches_seen;
      j["out"] = o.out;
      if (!o.certificate.empty()) j["certificate"] = o.certificate;
    } else {
      j["reason"] = r.reason;
    }
    std::cout << j.dump(2) << '\n';
  }
  if (!r.certified) throw std::runtime_error(r.reason + " (nothing written to " + o.out + ")");
}

void run_plan(const PlanOptions& o) {
  const Scene scene = o.scene.empty() ? u2is_scene() : load_scene(o.scene);
  if (o.planner == "certifying") {
    run_certifying_tree(o, scene);
    return;
  }
  PlannerSettings s = o.settings;
  if (o.time_budget) s.time_budget_s = *o.time_budget;
  const auto planner = make_planner(o.planner);
  PlanObserver progress;
  if (stderr_is_terminal()) {
    progress = [](std::size_t it, double best) {
      if (it % 1000 == 0) std::cerr << "\riteration " << it << "  best cost " << best << " m   " << std::flush;
    };
  }
  PlanResult r;
  if (!o.path.empty()) {
    // A given path (with --certify: certify it instead of a new plan).
    r.path = read_path_csv(o.path);
    r.success = true;
    r.cost = path_length(r.path);
  } else {
    r = planner->plan(scene, s, progress);
    if (progress) std::cerr << '\n';
  }
  if (!r.success) {
    throw std::runtime_error("no path found in " + std::to_string(r.iterations) + " iterations (" +
                             std::to_string(r.vertices) + " vertices); try more --iterations or a larger --step");
  }
  std::vector<Vec3> path = r.path;
  const auto post_t0 = std::chrono::steady_clock::now();
  if (o.tighten) {
    path = tighten_path(path, make_collision_checker(scene));
  } else if (o.shortcut) {
    path = shortcut_path(path, make_collision_checker(scene));
  }
  const double post_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - post_t0).count();
  if (o.max_segment > 0) path = subdivide_path(path, o.max_segment);
  std::optional<FlightCertificate> cert;
  CertificateSettings cs;
  const PiSettings pi = o.pi;
  std::string model_name;
  std::size_t repair_edits = 0, certifications = 1;
  double repair_s = 0.0;
  if (o.repair && !o.certify) throw SettingError("plan --repair needs --certify");
  if (o.certify) {
    if (o.model.empty()) throw SettingError("plan --certify needs --model (a preset or a model YAML)");
    const UncertainModel model = model_by_name(o.model);
    model_name = model.name.empty() ? o.model : model.name;
    cs.sensor_box_m = o.sensor_box;
    cs.zonotope = o.zonotope;
    if (o.repair) {
      const auto repair_t0 = std::chrono::steady_clock::now();
      RepairResult rr = repair_and_certify(scene, model, pi, path, cs, o.repair_settings);
      repair_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - repair_t0).count();
      path = std::move(rr.path);
      cert = std::move(rr.certificate);
      repair_edits = rr.edits;
      certifications = rr.certifications;
    } else {
      cert = certify_flight(scene, model, pi, path, cs);
    }
  }
  write_path_csv(o.out, path);
  if (!o.tree.empty()) write_tree_csv(o.tree, r.tree_nodes, r.tree_parents);
  if (cert && !o.certificate.empty()) write_certificate(o.certificate, *cert, pi, cs, model_name, scene.source);
  if (o.json) {
    nlohmann::json j;
    j["planner"] = planner->name();
    j["scene"] = scene.source;
    j["seed"] = s.seed;
    j["step_m"] = s.step;
    j["goal_bias"] = s.goal_bias;
    j["iterations"] = r.iterations;
    j["vertices"] = r.vertices;
    j["cost_m"] = path_length(path);
    j["tree_cost_m"] = r.cost;
    j["time_s"] = r.time_s;
    j["postprocess_time_s"] = post_s;
    j["waypoints"] = path.size();
    j["out"] = o.out;
    if (cert) {
      j["certified"] = cert->certified;
      if (!cert->certified) j["reason"] = cert->reason;
      j["certify_time_s"] = cert->compute_s;
      if (cert->certified) j["flight_time_s"] = cert->flight_time_s;
      if (std::isfinite(cert->clearance_m)) j["clearance_m"] = cert->clearance_m;
      j["max_branches"] = cert->max_branches_seen;
      if (o.repair) {
        j["repair_edits"] = repair_edits;
        j["certifications"] = certifications;
        j["repair_time_s"] = repair_s;
      }
      if (!o.certificate.empty()) j["certificate"] = o.certificate;
    }
    std::cout << j.dump(2) << '\n';
  }
}

const Registration register_plan{{20, "plan", "Plan a collision-free path with RRT or RRT* (writes x,y,z CSV)",
                        [](CLI::App& sub) {
                          auto o = std::make_shared<PlanOptions>();
                          sub.add_option("--scene", o->scene, "Scene YAML (default: the built-in U2IS arena)")
                              ->check(CLI::ExistingFile);
                          sub.add_option("--planner", o->planner,
                                         "rrt, rrtstar, or certifying (the certifying tree, with --certify: plans "
                                         "and proves at once; certification/certifying_tree.hpp)")
                              ->check(CLI::IsMember({"rrt", "rrtstar", "certifying"}))
                              ->capture_default_str();
                          o->iterations_opt =
                              sub.add_option("--iterations", o->settings.max_iterations,
                                             "Iteration budget (certifying: default 200)")
                                  ->check(CLI::PositiveNumber)
                                  ->capture_default_str();
                          sub.add_flag("--first-solution", o->first_solution,
                                       "certifying: stop at the first certified plan");
                          sub.add_option("--time-budget", o->time_budget, "Wall-clock budget (s)")
                              ->check(CLI::PositiveNumber);
                          o->step_opt = sub.add_option("--step", o->settings.step, "Step eta (m; certifying: default 1.2)")
                                            ->check(CLI::PositiveNumber)
                                            ->capture_default_str();
                          o->goal_bias_opt =
                              sub.add_option("--goal-bias", o->settings.goal_bias,
                                             "Rate of sampling the goal itself (certifying: default 0.1)")
                                  ->check(CLI::Range(0.0, 1.0))
                                  ->capture_default_str();
                          sub.add_option("--seed", o->settings.seed, "Random seed")->capture_default_str();
                          sub.add_option("--goal-tolerance", o->settings.goal_tolerance, "Goal tolerance (m)")
                              ->check(CLI::NonNegativeNumber)
                              ->capture_default_str();
                          sub.add_option("--max-segment", o->max_segment,
                                         "Add way points so that no segment is longer (m; 0.25 like the authors)")
                              ->check(CLI::NonNegativeNumber);
                          sub.add_flag("--shortcut", o->shortcut, "Shortcut the path (keeps it collision-free)");
                          sub.add_flag("--tighten", o->tighten,
                                       "Pull the path taut around the obstacles (shortcuts, then moves way points; "
                                       "keeps it collision-free; path_postprocess.hpp)");
                          sub.add_option("--out", o->out, "Path CSV to write (x,y,z)")->required();
                          sub.add_option("--path", o->path,
                                         "Take this path (x,y,z CSV) instead of planning one (with --certify: "
                                         "certify it)")
                              ->check(CLI::ExistingFile);
                          sub.add_option("--tree", o->tree, "Tree CSV to write (x0,y0,z0,x1,y1,z1 per edge)");
                          sub.add_flag("--json", o->json, "Print a JSON summary on stdout");
                          sub.add_flag("--certify", o->certify,
                                       "Certify the plan: the closed-loop tube of the whole flight under --model");
                          sub.add_option("--model", o->model, "Model for --certify: a preset or a model YAML");
                          sub.add_option("--certificate", o->certificate, "Certificate JSON to write (with --certify)");
                          sub.add_option("--sensor-box", o->sensor_box,
                                         "Measurement half-width (m) for --certify (default: the model's)")
                              ->check(CLI::NonNegativeNumber);
                          sub.add_option("--kp", o->pi.kp, "PI gain kp for --certify")->capture_default_str();
                          sub.add_option("--saturation", o->pi.saturation, "Command saturation for --certify")
                              ->capture_default_str();
                          sub.add_option("--reach-margin", o->pi.reach_margin, "Way point reach margin (m)")
                              ->capture_default_str();
                          sub.add_option("--final-margin", o->pi.final_margin, "Goal reach margin (m)")
                              ->capture_default_str();
                          sub.add_option("--spacing", o->pi.intermediate_spacing,
                                         "Intermediate target spacing (m, 0: none) for --certify")
                              ->capture_default_str();
                          sub.add_flag("--repair", o->repair,
                                       "With --certify: where the certificate fails on an obstacle, move or add way "
                                       "points locally until it passes (certification/path_repair.hpp)");
                          sub.add_option("--repair-edits", o->repair_settings.max_edits,
                                         "Edits the repair keeps at most")
                              ->capture_default_str();
                          sub.add_flag("--zonotope", o->zonotope,
                                       "Certify with the zonotope closed-loop set (drone model, ki = 0)");
                          sub.callback([o] { run_plan(*o); });
                        }}};

}  // namespace
}  // namespace tubewatch::cli
