// `tubewatch fly`: fly a path (or a freshly planned one) with the PI controller in the
// flight simulator and write the flight log (CSV with truth).
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "command.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/io/path_csv.hpp"
#include "tubewatch/planning/planner.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_checker.hpp"
#include "tubewatch/scene/scene_file.hpp"
#include "tubewatch/simulation/domain_randomization.hpp"
#include "tubewatch/simulation/flight_simulator.hpp"
#include "tubewatch/simulation/flight_summary.hpp"

namespace tubewatch::cli {
namespace {

struct FlyOptions {
  std::string scene;
  std::string path;
  std::uint64_t seed = 1;
  std::string out;
  bool json = false;
  bool randomize = false;
  std::string planner = "rrtstar";
  std::size_t iterations = PlannerSettings{}.max_iterations;
  PiSettings pi;
  SimulatorSettings sim;
  std::optional<double> wind, gusts, noise, latency, drop;
};

void run_fly(const FlyOptions& o) {
  const Scene scene = o.scene.empty() ? u2is_scene() : load_scene(o.scene);
  std::vector<Vec3> path;
  bool planned = false;
  if (!o.path.empty()) {
    path = read_path_csv(o.path);
  } else {
    PlannerSettings ps;
    ps.seed = o.seed;
    ps.max_iterations = o.iterations;
    const PlanResult r = make_planner(o.planner)->plan(scene, ps);
    if (!r.success) {
      throw std::runtime_error("planning failed: no path in " + std::to_string(r.iterations) +
                               " iterations; give a path with --path or more --iterations");
    }
    path = r.path;
    planned = true;
  }
  // A given path must be flyable in the scene: every segment collision-free.
  const CollisionChecker checker = make_collision_checker(scene);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const bool free = i == 0 ? checker.is_free(path[0]) : checker.is_free(path[i - 1], path[i]);
    if (!free) {
      throw InputError({o.path.empty() ? "planned path" : o.path, i + 2, "x,y,z"},
                       i == 0 ? "the path starts inside an inflated obstacle or outside the arena"
                              : "the segment to this way point is not collision-free in " + scene.source);
    }
  }

  SimulatorSettings sim = o.sim;
  sim.seed = o.seed;
  // Domain randomisation draws this flight's dynamics, wind bounds and noise from the
  // seed; an explicit --wind, --gusts, --noise or --latency below still fixes its value.
  if (o.randomize) sim = randomize_settings(sim, o.seed);
  if (o.wind) sim.wind.steady_max = *o.wind;
  if (o.gusts) sim.wind.gust_max = *o.gusts;
  if (o.noise) sim.mocap.noise = *o.noise;
  if (o.latency) sim.dynamics.latency_s = *o.latency;
  if (o.drop) sim.mocap.drop_probability = *o.drop;

  const SimulatedFlight flight = simulate_flight(path, o.pi, sim);
  write_flight_log(o.out, flight.log);
  const FlightSummary s = summarize_flight(flight, scene, path.back());
  if (!s.reached_goal) {
    std::cerr << "tubewatch fly: warning: the goal was not reached within " << sim.max_duration_s
              << " s (the log holds the whole attempt)\n";
  }
  if (o.json) {
    nlohmann::json j;
    j["duration_s"] = s.duration_s;
    j["samples"] = s.samples;
    j["reached_goal"] = s.reached_goal;
    j["min_clearance_m"] = std::isfinite(s.min_clearance_m) ? nlohmann::json(s.min_clearance_m)
                                                            : nlohmann::json(nullptr);
    j["left_arena"] = s.left_arena;
    j["goal_distance_m"] = s.goal_distance_m;
    j["waypoints"] = path.size();
    j["planned"] = planned;
    j["scene"] = scene.source;
    j["seed"] = o.seed;
    j["out"] = o.out;
    j["wind_bound_mps"] = {sim.wind.steady_max + sim.wind.gust_max,
                           sim.wind.steady_max + sim.wind.gust_max,
                           sim.wind.vertical_scale * (sim.wind.steady_max + sim.wind.gust_max)};
    j["mocap_noise_m"] = sim.mocap.noise;
    j["latency_s"] = sim.dynamics.latency_s;
    if (o.randomize) {
      const DrawnParameters p = drawn_parameters(sim);
      j["randomized"] = {{"gains", p.gain},
                         {"taus_s", p.tau},
                         {"latency_s", p.latency_s},
                         {"yaw_offset_deg", p.yaw_offset_deg},
                         {"wind_steady_max_mps", p.wind_steady_max_mps},
                         {"wind_gust_max_mps", p.wind_gust_max_mps},
                         {"mocap_noise_m", p.mocap_noise_m}};
    }
    std::cout << j.dump(2) << '\n';
  }
}

const Registration register_fly{
    {30, "fly", "Fly a path in the flight simulator with the PI controller (writes a flight log CSV)",
     [](CLI::App& sub) {
       auto o = std::make_shared<FlyOptions>();
       sub.add_option("--scene", o->scene, "Scene YAML (default: the built-in U2IS arena)")
           ->check(CLI::ExistingFile);
       sub.add_option("--path", o->path, "Path CSV (x,y,z) to fly; default: plan one first")
           ->check(CLI::ExistingFile);
       sub.add_option("--seed", o->seed, "Seed of the simulation (and of the planner)")->capture_default_str();
       sub.add_option("--out", o->out, "Flight log CSV to write")->required();
       sub.add_flag("--json", o->json, "Print a JSON summary on stdout");
       sub.add_flag("--randomize", o->randomize,
                    "Domain randomisation: draw the gains, taus, latency, yaw offset, wind bounds and "
                    "mocap noise from --seed (docs/simulator.md); --wind, --gusts, --noise, --latency "
                    "still fix theirs");
       sub.add_option("--planner", o->planner, "Planner when no --path: rrt or rrtstar")
           ->check(CLI::IsMember({"rrt", "rrtstar"}))
           ->capture_default_str();
       sub.add_option("--iterations", o->iterations, "Planner iterations when no --path")
           ->check(CLI::PositiveNumber)
           ->capture_default_str();
       sub.add_option("--wind", o->wind, "Bound of the steady wind per axis (m/s; default 0.10)")
           ->check(CLI::NonNegativeNumber);
       sub.add_option("--gusts", o->gusts, "Bound of the gusts per axis (m/s; default 0.16)")
           ->check(CLI::NonNegativeNumber);
       sub.add_option("--noise", o->noise, "Motion capture noise half-width (m; default 0.002)")
           ->check(CLI::NonNegativeNumber);
       sub.add_option("--latency", o->latency, "Command latency (s; default 0.29, fitted)")
           ->check(CLI::NonNegativeNumber);
       sub.add_option("--drop", o->drop, "Probability of a dropped mocap frame (default 0.0033)")
           ->check(CLI::Range(0.0, 0.999));
       sub.add_option("--kp", o->pi.kp, "Proportional gain")->check(CLI::NonNegativeNumber)->capture_default_str();
       sub.add_option("--ki", o->pi.ki, "Integral gain (per control loop)")
           ->check(CLI::NonNegativeNumber)
           ->capture_default_str();
       sub.add_option("--saturation", o->pi.saturation, "Per-axis command saturation")
           ->check(CLI::PositiveNumber)
           ->capture_default_str();
       sub.add_option("--control-rate", o->pi.rate_hz, "Control rate (Hz)")
           ->check(CLI::PositiveNumber)
           ->capture_default_str();
       sub.add_option("--reach-margin", o->pi.reach_margin, "Way point reach margin (m)")
           ->check(CLI::PositiveNumber)
           ->capture_default_str();
       sub.add_option("--final-margin", o->pi.final_margin, "Landing margin (m)")
           ->check(CLI::PositiveNumber)
           ->capture_default_str();
       sub.add_option("--spacing", o->pi.intermediate_spacing,
                      "Intermediate way point spacing (m; 0: none)")
           ->check(CLI::NonNegativeNumber)
           ->capture_default_str();
       sub.add_option("--max-duration", o->sim.max_duration_s, "Give up after this long (s)")
           ->check(CLI::PositiveNumber)
           ->capture_default_str();
       sub.callback([o] { run_fly(*o); });
     }}};

}  // namespace
}  // namespace tubewatch::cli
