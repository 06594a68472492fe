// Three ways to a proved plan, compared (issue 15, "honest comparison"): on the
// U2IS arena, the wall-gap world and N random scenes of the U2IS arena's size
// (seeded), each planned
//   plain   RRT* (2000 iterations, shortcut), then certified as it is (today's
//           loop: plan, then let the monitor's tube judge it);
//   repair  the same RRT* plan, then certification/path_repair.hpp;
//   tree    certification/certifying_tree.hpp, first certified plan (at most
//           200 iterations), and with 100 iterations (tree-100).
// For each: the rate of certified plans, the planning time (the RRT* time
// included for plain and repair), the path's length and the proved clearance
// (medians over the certified ones). Every certificate is certify_flight's,
// with the zonotope set.
//
// The model: the drone model identified on command.txt
// (examples/models/tello-u2is-drone.yaml) with its airframe at the intervals'
// midpoints, the latency 0.28125 s, a disturbance of +-1 mm/s^2 and a 1 mm
// sensor box ("narrow"; the tests' model), or with --identified the shipped
// model as identified (its tubes are too wide for any certificate in these
// arenas: docs/certification.md).
//
//   tubewatch_compare_certified_planning [--seed N] [--scenes N] [--identified] [--verbose]
// Times are the process's CPU time (std::clock: the program is one thread), so
// that a loaded machine does not inflate them; "s of one core".
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <unistd.h>
#include <random>
#include <string>
#include <vector>

#include "tubewatch/certification/certifying_tree.hpp"
#include "tubewatch/certification/flight_certificate.hpp"
#include "tubewatch/certification/path_repair.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/planning/path_postprocess.hpp"
#include "tubewatch/planning/planner.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_checker.hpp"

namespace tw = tubewatch;

namespace {

struct Outcome {
  bool certified = false;
  double time_s = 0.0, cost_m = 0.0, clearance_m = 0.0;
};

struct Column {
  std::string name;
  std::vector<Outcome> runs;
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

tw::UncertainModel narrow_model() {
  tw::UncertainModel m = tw::load_model(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml");
  tw::LagVelocityModel& l = std::get<tw::LagVelocityModel>(m.dynamics);
  for (std::size_t i = 0; i < 3; ++i) {
    l.k[i] = tw::Interval(l.k[i].mid());
    l.tau[i] = tw::Interval(l.tau[i].mid());
    l.beta_v[i] = tw::Interval(-0.001, 0.001);
  }
  l.latency = tw::Interval(0.28125);
  l.heading = tw::Interval(l.heading.mid());
  m.sensor_box_m = 0.001;
  return m;
}

// The U2IS arena with 2 to 4 random boxes (pillars or low blocks), a start and a
// goal at least 1.5 m apart, both free, with a collision-free line between them
// blocked by some box or not (RRT* decides whether a path exists).
tw::Scene random_scene(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const tw::Scene base = tw::u2is_scene();
  for (;;) {
    tw::Scene s = base;
    s.obstacles.clear();
    s.source = "random";
    const tw::AlignedBox a = s.arena;
    const int n = 2 + static_cast<int>(u(rng) * 3.0);
    for (int k = 0; k < n; ++k) {
      const double w = 0.2 + 0.5 * u(rng), d = 0.2 + 0.5 * u(rng);
      const double x = a.min.x + (a.max.x - a.min.x - w) * u(rng), y = a.min.y + (a.max.y - a.min.y - d) * u(rng);
      const double top = u(rng) < 0.7 ? a.max.z : 0.5 + 0.8 * u(rng);
      s.obstacles.push_back({"box-" + std::to_string(k), {{x, y, a.min.z}, {x + w, y + d, top}}, std::nullopt});
    }
    const tw::AlignedBox p = s.planning_arena();
    auto draw = [&] {
      return tw::Vec3{p.min.x + (p.max.x - p.min.x) * u(rng), p.min.y + (p.max.y - p.min.y) * u(rng), 1.0};
    };
    s.start = draw();
    s.goal = draw();
    const tw::CollisionChecker free = tw::make_collision_checker(s);
    if (tw::distance(s.start, s.goal) >= 1.5 && free.is_free(s.start) && free.is_free(s.goal)) return s;
  }
}

void run_scene(const tw::Scene& scene, const tw::UncertainModel& model, std::uint64_t seed, std::vector<Column>& cols,
               bool verbose) {
  tw::PiSettings pi;
  pi.intermediate_spacing = 0.0;
  tw::CertificateSettings cs;
  cs.zonotope = true;
  cs.keep_boxes = false;
  using Clock = std::clock_t;
  auto now = [] { return std::clock(); };
  auto secs = [](Clock t0) { return static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC; };

  const auto t0 = now();
  tw::PlannerSettings ps;
  ps.seed = seed;
  ps.max_iterations = 2000;
  const tw::PlanResult plan = tw::make_planner("rrtstar")->plan(scene, ps);
  std::vector<tw::Vec3> path;
  if (plan.success) path = tw::shortcut_path(plan.path, tw::make_collision_checker(scene));
  const double plan_s = secs(t0);
  auto from_cert = [](const tw::FlightCertificate& c, const std::vector<tw::Vec3>& p, double t) {
    Outcome o;
    o.certified = c.certified;
    o.time_s = t;
    o.cost_m = tw::path_length(p);
    o.clearance_m = c.certified ? c.clearance_m : 0.0;
    return o;
  };
  // plain
  Outcome plain, repair;
  if (plan.success) {
    const auto t1 = now();
    const tw::FlightCertificate c = tw::certify_flight(scene, model, pi, path, cs);
    plain = from_cert(c, path, plan_s + secs(t1));
    const auto t2 = now();
    tw::CertificateSettings rs = cs;
    const tw::RepairResult r = tw::repair_and_certify(scene, model, pi, path, rs);
    repair = from_cert(r.certificate, r.path, plan_s + secs(t2));
  }
  cols[0].runs.push_back(plain);
  cols[1].runs.push_back(repair);
  // tree
  for (const bool first : {true, false}) {
    tw::CertifyingTreeSettings t;
    t.seed = seed;
    t.stop_at_first_solution = first;
    t.max_iterations = first ? 200 : 100;
    const auto t3 = now();
    const tw::CertifyingTreeResult r = tw::CertifyingTree().plan(scene, model, pi, cs, t);
    Outcome o;
    o.certified = r.certified;
    o.time_s = secs(t3);
    o.cost_m = r.certified ? r.cost_m : 0.0;
    o.clearance_m = r.certified ? r.certificate.clearance_m : 0.0;
    cols[first ? 2 : 3].runs.push_back(o);
    if (verbose && !r.certified) std::fprintf(stderr, "  tree%s: %s\n", first ? "" : "-100", r.reason.c_str());
  }
  if (verbose) {
    std::fprintf(stderr, "%-10s", scene.source.c_str());
    for (const Column& c : cols) {
      const Outcome& o = c.runs.back();
      std::fprintf(stderr, "  %s %s %.2fs %.2fm %.3fm", c.name.c_str(), o.certified ? "yes" : "no ", o.time_s, o.cost_m,
                   o.clearance_m);
    }
    std::fprintf(stderr, "\n");
  }
}

void print_table(const char* title, const std::vector<Column>& cols, std::size_t from, std::size_t to) {
  std::printf("\n%s (%zu scene%s)\n\n", title, to - from, to - from == 1 ? "" : "s");
  std::printf("| method | certified | median CPU time | median cost | median clearance |\n|---|---|---|---|---|\n");
  for (const Column& c : cols) {
    std::vector<double> t, cost, cl;
    std::size_t ok = 0;
    for (std::size_t k = from; k < to; ++k) {
      const Outcome& o = c.runs[k];
      t.push_back(o.time_s);
      if (!o.certified) continue;
      ++ok;
      cost.push_back(o.cost_m);
      cl.push_back(o.clearance_m);
    }
    std::printf("| %s | %zu / %zu | %.2f s | %s | %s |\n", c.name.c_str(), ok, to - from, median(t),
                ok ? (std::to_string(median(cost)).substr(0, 5) + " m").c_str() : "-",
                ok ? (std::to_string(median(cl)).substr(0, 5) + " m").c_str() : "-");
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t seed = 1;
  std::size_t scenes = 20;
  bool identified = false, verbose = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--scenes" && i + 1 < argc) {
      scenes = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--identified") {
      identified = true;
    } else if (a == "--verbose") {
      verbose = true;
    } else {
      std::fprintf(stderr, "usage: %s [--seed N] [--scenes N] [--identified] [--verbose]\n", argv[0]);
      return 2;
    }
  }
  const tw::UncertainModel model =
      identified ? tw::load_model(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml")
                 : narrow_model();
  std::vector<Column> cols{{"plain RRT* + certify", {}}, {"RRT* + repair", {}}, {"tree (first plan)", {}},
                           {"tree (100 iterations)", {}}};
  std::mt19937_64 rng(seed);
  std::printf("compare_certified_planning --seed %llu --scenes %zu%s (model: %s)\n",
              static_cast<unsigned long long>(seed), scenes, identified ? " --identified" : "",
              identified ? "tello-u2is-drone.yaml as identified" : "narrow: midpoint airframe, +-1 mm/s^2, 1 mm");
  run_scene(tw::u2is_scene(), model, seed, cols, verbose);
  run_scene(tw::wall_gap_scene(), model, seed, cols, verbose);
  for (std::size_t k = 0; k < scenes; ++k) {
    tw::Scene s = random_scene(rng);
    s.source = "random-" + std::to_string(k + 1);
    run_scene(s, model, seed + k, cols, verbose);
    if (!verbose && isatty(2)) std::fprintf(stderr, "\rscene %zu / %zu", k + 1, scenes);
  }
  if (!verbose && isatty(2)) std::fprintf(stderr, "\n");
  print_table("U2IS arena", cols, 0, 1);
  print_table("wall-gap world", cols, 1, 2);
  print_table("random scenes", cols, 2, 2 + scenes);
  return 0;
}
