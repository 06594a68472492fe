// `tubewatch plan` run as a program: outputs (path CSV, tree CSV, JSON) and
// error exits.
#include <gtest/gtest.h>

#include "support/cli_runner.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "tubewatch/io/path_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/planning/path_postprocess.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_checker.hpp"
#include "tubewatch/scene/scene_file.hpp"

namespace tubewatch {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::slurp;

fs::path temp_dir() { return test::cli_temp_dir("cli_plan"); }

// Removes this run's temporary directory after the last test.
class TempCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(temp_dir(), ec);
  }
};
[[maybe_unused]] ::testing::Environment* const kCleanup = ::testing::AddGlobalTestEnvironment(new TempCleanup);

CliRun run_cli(const std::string& args) { return test::run_tubewatch(args, temp_dir()); }

std::string example(const std::string& name) {
  return (fs::path(TUBEWATCH_SOURCE_DIR) / "examples" / "scenes" / name).string();
}

TEST(CliPlan, WritesAFreePathAndAJsonSummary) {
  const fs::path d = temp_dir();
  const fs::path out = d / "path.csv", tree = d / "tree.csv";
  const CliRun r = run_cli("plan --scene '" + example("wall-gap.yaml") + "' --iterations 3000 --seed 4 --out '" +
                    out.string() + "' --tree '" + tree.string() + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"planner", "iterations", "vertices", "cost_m", "time_s", "waypoints"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["planner"], "rrtstar");
  EXPECT_EQ(j["iterations"], 3000);
  const std::vector<Vec3> path = read_path_csv(out);
  EXPECT_EQ(j["waypoints"], path.size());
  EXPECT_NEAR(j["cost_m"].get<double>(), path_length(path), 1e-9);
  const Scene s = load_scene(example("wall-gap.yaml"));
  EXPECT_EQ(path.front(), s.start);
  EXPECT_LE(distance(path.back(), s.goal), 0.1);
  const CollisionChecker c = make_collision_checker(s);
  for (std::size_t i = 1; i < path.size(); ++i) EXPECT_TRUE(c.is_free(path[i - 1], path[i]));
  // One tree edge per vertex but the root.
  std::ifstream tin(tree);
  std::string line;
  std::size_t rows = 0;
  std::getline(tin, line);
  EXPECT_EQ(line, "x0,y0,z0,x1,y1,z1");
  while (std::getline(tin, line)) ++rows;
  EXPECT_EQ(rows + 1, j["vertices"].get<std::size_t>());
  // Progress goes to stderr only on a terminal: here it is a file.
  EXPECT_EQ(r.err, "");
}

TEST(CliPlan, DefaultSceneRrtSubdividedAndSameSeedSameFile) {
  const fs::path d = temp_dir();
  const fs::path a = d / "a.csv", b = d / "b.csv";
  ASSERT_EQ(run_cli("plan --planner rrt --seed 3 --max-segment 0.25 --out '" + a.string() + "'").status, 0);
  ASSERT_EQ(run_cli("plan --planner rrt --seed 3 --max-segment 0.25 --out '" + b.string() + "'").status, 0);
  EXPECT_EQ(slurp(a), slurp(b));
  const std::vector<Vec3> path = read_path_csv(a);
  EXPECT_EQ(path.front(), u2is_scene().start);
  for (std::size_t i = 1; i < path.size(); ++i) EXPECT_LE(distance(path[i - 1], path[i]), 0.25 * (1 + 1e-12));
}

TEST(CliPlan, ErrorsExitNonZeroWithAMessage) {
  const fs::path d = temp_dir();
  const std::string out = "--out '" + (d / "p.csv").string() + "'";
  // A bad scene names its file, line and field.
  const fs::path bad = d / "bad.yaml";
  std::ofstream(bad) << "arena: {min: [0, 0, 0], max: [4, 4, 2]}\nstart: [0.5, 0.5, 1]\ngoal: [3.5, 9, 1]\n";
  CliRun r = run_cli("plan --scene '" + bad.string() + "' " + out);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("bad.yaml:3: goal"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  // Unreachable goal: no path file claimed complete.
  const fs::path walled = d / "walled.yaml";
  std::ofstream(walled) << "arena: {min: [0, 0, 0], max: [4, 4, 2]}\n"
                           "obstacles: [{name: w, min: [1.9, -1, -1], max: [2.1, 5, 3]}]\n"
                           "start: [0.5, 0.5, 1]\ngoal: [3.5, 3.5, 1]\n";
  const fs::path p2 = d / "never.csv";
  r = run_cli("plan --scene '" + walled.string() + "' --iterations 300 --json --out '" + p2.string() + "'");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("no path"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(p2));
  EXPECT_EQ(r.out, "");
  // Bad options.
  EXPECT_NE(run_cli("plan").status, 0);                                   // --out missing
  EXPECT_NE(run_cli("plan --planner prm " + out).status, 0);
  EXPECT_NE(run_cli("plan --step -1 " + out).status, 0);
  EXPECT_NE(run_cli("plan --goal-bias 2 " + out).status, 0);
  EXPECT_NE(run_cli("plan --scene /nonexistent.yaml " + out).status, 0);
  EXPECT_NE(run_cli("plan --iterations abc " + out).status, 0);
  EXPECT_NE(run_cli("plan --out /nonexistent-dir/p.csv").status, 0);
}

}  // namespace
}  // namespace tubewatch

namespace tubewatch {
namespace {

// `plan --certify` (issue 15): the summary's fields, the certificate file, and
// `monitor --certificate` re-checking it under the model it was made with (confirmed)
// and under another one (refused, non-zero exit).
// The model identified on command.txt with its airframe (k, tau, latency,
// heading) at the intervals' midpoints.
UncertainModel airframe_at_midpoints() {
  UncertainModel m = load_model(fs::path(TUBEWATCH_SOURCE_DIR) / "examples/models/tello-u2is-drone.yaml");
  LagVelocityModel& l = std::get<LagVelocityModel>(m.dynamics);
  for (std::size_t i = 0; i < 3; ++i) {
    l.k[i] = Interval(l.k[i].mid());
    l.tau[i] = Interval(l.tau[i].mid());
  }
  l.latency = Interval(l.latency.mid());
  l.heading = Interval(l.heading.mid());
  return m;
}

TEST(CliPlan, CertifiesAndTheMonitorReChecksTheCertificate) {
  const fs::path d = temp_dir();
  const fs::path scene = d / "hall.yaml", model = d / "midpoints.yaml", out = d / "certified.csv",
                 cert = d / "certificate.json";
  std::ofstream(scene) << "arena: {min: [-5, -5, 0], max: [5, 5, 3]}\n"
                          "obstacles: [{name: pillar, min: [1.5, 1.0, 0], max: [2.0, 1.5, 3]}]\n"
                          "inflation: 0.12168\nstart: [0, 0, 1]\ngoal: [1.2, 0, 1]\n";
  save_model(airframe_at_midpoints(), model);
  const std::string plan = "plan --scene '" + scene.string() + "' --seed 1 --shortcut --spacing 0 --out '" +
                           out.string() + "' --json --certify --zonotope --model '" + model.string() + "'";
  CliRun r = run_cli(plan + " --certificate '" + cert.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"certified", "time_s", "cost_m", "clearance_m", "flight_time_s", "certify_time_s"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_GT(j["clearance_m"].get<double>(), 0.2);
  ASSERT_TRUE(fs::exists(cert));
  const std::string check = "monitor --certificate '" + cert.string() + "' --scene '" + scene.string() + "'";
  r = run_cli(check + " --model '" + model.string() + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("certificate confirmed"), std::string::npos) << r.out;
  r = run_cli(check + " --model sim-drone --json");
  EXPECT_NE(r.status, 0);
  EXPECT_FALSE(nlohmann::json::parse(r.out)["confirmed"].get<bool>());
  EXPECT_NE(r.err.find("not confirmed"), std::string::npos) << r.err;

  // The identified intervals themselves: no certificate, with the reason.
  r = run_cli("plan --scene '" + scene.string() + "' --seed 1 --shortcut --spacing 0 --out '" + out.string() +
              "' --json --certify --zonotope --model '" + TUBEWATCH_SOURCE_DIR + "/examples/models/tello-u2is-drone.yaml'");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["certified"].get<bool>());
  EXPECT_NE(j["reason"].get<std::string>().find("tube"), std::string::npos);
  // --path certifies a given path instead of a new plan: the straight flight.
  const fs::path straight = d / "straight.csv";
  std::ofstream(straight) << "x,y,z\n0,0,1\n1.2,0,1\n";
  r = run_cli("plan --scene '" + scene.string() + "' --path '" + straight.string() + "' --spacing 0 --out '" +
              out.string() + "' --json --certify --zonotope --model '" + model.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_EQ(j["waypoints"], 2);
  EXPECT_EQ(read_path_csv(out).size(), 2u);
  // --certify without a model is an error.
  EXPECT_NE(run_cli("plan --certify --out '" + out.string() + "'").status, 0);
}

TEST(CliPlan, RepairsAFlightBesideAPostAndTheMonitorConfirmsIt) {
  // certification/path_repair.hpp through the CLI: a post 8 mm beside the straight
  // flight (inflated), a narrow model (the midpoint airframe, +-1 mm/s^2, 1 mm).
  const fs::path d = temp_dir();
  const fs::path scene = d / "hall-post.yaml", model = d / "narrow.yaml", out = d / "repaired.csv",
                 cert = d / "repaired.json", straight = d / "straight.csv";
  std::ofstream(scene) << "arena: {min: [-5, -5, 0], max: [5, 5, 3]}\n"
                          "obstacles: [{name: pillar, min: [1.5, 1.0, 0], max: [2.0, 1.5, 3]},\n"
                          "            {name: post, min: [0.5, 0.13, 0], max: [0.7, 0.33, 3]}]\n"
                          "inflation: 0.12168\nstart: [0, 0, 1]\ngoal: [1.2, 0, 1]\n";
  UncertainModel m = airframe_at_midpoints();
  for (Interval& b : std::get<LagVelocityModel>(m.dynamics).beta_v) b = Interval(-0.001, 0.001);
  m.sensor_box_m = 0.001;
  save_model(m, model);
  std::ofstream(straight) << "x,y,z\n0,0,1\n1.2,0,1\n";
  const std::string base = "plan --scene '" + scene.string() + "' --path '" + straight.string() +
                           "' --spacing 0 --out '" + out.string() + "' --json --certify --zonotope --model '" +
                           model.string() + "'";
  CliRun r = run_cli(base);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out)["certified"].get<bool>());
  r = run_cli(base + " --repair --certificate '" + cert.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["certified"].get<bool>()) << r.out;
  EXPECT_GE(j["repair_edits"].get<int>(), 1);
  EXPECT_GT(j["certifications"].get<int>(), 1);
  EXPECT_GT(j["clearance_m"].get<double>(), 0.0);
  EXPECT_EQ(read_path_csv(out).size(), j["waypoints"].get<std::size_t>());
  EXPECT_GT(read_path_csv(out).size(), 2u);
  // The re-check recomputes the repaired flight's tube from the file alone.
  r = run_cli("monitor --certificate '" + cert.string() + "' --scene '" + scene.string() + "' --model '" +
              model.string() + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("certificate confirmed"), std::string::npos) << r.out;
  // --repair without --certify is an error.
  EXPECT_NE(run_cli("plan --repair --out '" + out.string() + "'").status, 0);
}

TEST(CliPlan, TheCertifyingTreePlansAroundAPostAndTheMonitorConfirmsItsCertificate) {
  // certification/certifying_tree.hpp through the CLI: a post on the straight
  // flight in an arena of the U2IS lab's size, the shipped narrow model.
  const fs::path d = temp_dir();
  const fs::path model = fs::path(TUBEWATCH_SOURCE_DIR) / "examples/models/tello-u2is-narrow.yaml";
  const fs::path scene = d / "post.yaml", gap = d / "gap.yaml", out = d / "tree.csv",
                 cert = d / "tree.json", none = d / "none.csv";
  std::ofstream(scene) << "arena: {min: [-1, -1.5, 0], max: [2.2, 1.5, 2]}\n"
                          "obstacles: [{name: post, min: [0.5, -0.1, 0], max: [0.7, 0.1, 2]}]\n"
                          "inflation: 0.12168\nstart: [0, 0, 1]\ngoal: [1.2, 0, 1]\n";
  // A wall with a 0.26 m gap: 16.7 mm left for the drone's centre once inflated.
  std::ofstream(gap) << "arena: {min: [-1, -1.5, 0], max: [2.2, 1.5, 2]}\n"
                        "obstacles: [{name: wall-left, min: [0.5, -1.5, 0], max: [0.7, -0.13, 2]},\n"
                        "            {name: wall-right, min: [0.5, 0.13, 0], max: [0.7, 1.5, 2]}]\n"
                        "inflation: 0.12168\nstart: [0, 0, 1]\ngoal: [1.2, 0, 1]\n";
  const std::string args = " --planner certifying --certify --zonotope --model '" + model.string() +
                           "' --spacing 0 --first-solution --seed 2 --json";
  CliRun r = run_cli("plan --scene '" + scene.string() + "' --out '" + out.string() + "' --certificate '" +
                     cert.string() + "'" + args);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["planner"], "certifying");
  EXPECT_TRUE(j["certified"].get<bool>()) << r.out;
  EXPECT_GT(j["clearance_m"].get<double>(), 0.0);
  EXPECT_GT(j["cost_m"].get<double>(), 1.2);  // a detour around the post
  EXPECT_GT(j["time_s"].get<double>(), 0.0);
  EXPECT_EQ(read_path_csv(out).size(), j["waypoints"].get<std::size_t>());
  r = run_cli("monitor --certificate '" + cert.string() + "' --scene '" + scene.string() + "' --model '" +
              model.string() + "'");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("certificate confirmed"), std::string::npos) << r.out;
  // The same seed, the same plan.
  const fs::path again = d / "again.csv";
  ASSERT_EQ(run_cli("plan --scene '" + scene.string() + "' --out '" + again.string() + "'" + args).status, 0);
  EXPECT_EQ(read_path_csv(again), read_path_csv(out));
  // The narrow gap: no certified plan, the reason, a non-zero exit, and no file.
  r = run_cli("plan --scene '" + gap.string() + "' --out '" + none.string() + "' --iterations 20" + args);
  EXPECT_NE(r.status, 0);
  const nlohmann::json g = nlohmann::json::parse(r.out);
  EXPECT_FALSE(g["certified"].get<bool>());
  EXPECT_NE(g["reason"].get<std::string>().find("no certified plan"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("no certified plan"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(none));
  // The tree needs --certify.
  EXPECT_NE(run_cli("plan --planner certifying --out '" + none.string() + "'").status, 0);
}

}  // namespace
}  // namespace tubewatch
