// The shipped mission scenarios (examples/missions/*.yaml) run end to end in the
// simulator, each asserting the outcome its `expect:` block states, plus the loop's
// invariants: no flight on without a safe plan, every alarm in the events.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tubewatch/core/error.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/mission/mission.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_file.hpp"

namespace tubewatch {
namespace {

std::filesystem::path missions() { return std::filesystem::path(TUBEWATCH_SOURCE_DIR) / "examples/missions"; }

MissionResult run(const std::string& name) {
  const MissionFile mf = load_mission_file(missions() / name);
  EXPECT_TRUE(mf.scene.has_value());
  const Scene scene = load_scene(*mf.scene);
  const UncertainModel model = model_preset(*mf.model) ? *model_preset(*mf.model) : load_model(*mf.model);
  return run_mission(scene, model, mf.settings);
}

std::size_t count(const MissionResult& r, const std::string& kind) {
  std::size_t n = 0;
  for (const MissionEvent& e : r.events) n += e.kind == kind;
  return n;
}

// The outcome the scenario file promises.
void check_expectations(const std::string& name, const MissionResult& r) {
  const YAML::Node e = YAML::LoadFile((missions() / name).string())["expect"];
  ASSERT_TRUE(e) << name << " has no expect block";
  if (e["reached_goal"]) {
    EXPECT_EQ(r.reached_goal, e["reached_goal"].as<bool>()) << name;
  }
  if (e["no_safe_plan"]) {
    EXPECT_EQ(r.no_safe_plan, e["no_safe_plan"].as<bool>()) << name;
  }
  if (e["collisions"]) {
    EXPECT_EQ(r.collisions, e["collisions"].as<std::size_t>()) << name;
  }
  if (e["min_replans"]) {
    EXPECT_GE(r.replans, e["min_replans"].as<std::size_t>()) << name;
  }
  if (e["alarms"]) {
    EXPECT_EQ(r.alarms, e["alarms"].as<std::size_t>()) << name;
  }
  if (e["min_alarms"]) {
    EXPECT_GE(r.alarms, e["min_alarms"].as<std::size_t>()) << name;
  }
  // Invariants of the loop.
  EXPECT_EQ(count(r, "alarm"), r.alarms);
  EXPECT_EQ(count(r, "replan"), r.replans);
  EXPECT_EQ(count(r, "contact"), r.collisions);
  if (r.no_safe_plan) {
    EXPECT_FALSE(r.reached_goal);
    EXPECT_GE(count(r, "no-safe-plan"), 1u);
    EXPECT_EQ(count(r, "hold"), 1u);
    EXPECT_EQ(r.events.back().kind, "land");  // held, then landed: never flew on
  }
  if (r.reached_goal) {
    EXPECT_EQ(r.events.back().kind, "goal");
  }
  EXPECT_GE(r.min_clearance_m, 0.0);
}

TEST(MissionScenario, FirstPlanUnsafeIsRepaired) {
  const MissionResult r = run("repair.yaml");
  check_expectations("repair.yaml", r);
  EXPECT_GE(r.plans.size(), 2u);
}

TEST(MissionScenario, GustTowardsWallIsCaught) { check_expectations("gust.yaml", run("gust.yaml")); }

TEST(MissionScenario, NoSafePathHoldsAndLands) { check_expectations("no-safe-path.yaml", run("no-safe-path.yaml")); }

TEST(MissionScenario, MovingObstacleIsAvoided) { check_expectations("moving-obstacle.yaml", run("moving-obstacle.yaml")); }

// The loop is deterministic for a seed (simulator, wind, noise and planner seeded).
TEST(MissionScenario, CertifiedFliesItsFirstPlanWithItsCertificate) {
  const MissionResult r = run("certified.yaml");
  check_expectations("certified.yaml", r);
  EXPECT_EQ(r.replans, 0u);
}

TEST(MissionScenario, CertifiedModeHoldsWhenAGustLeavesTheModel) {
  const MissionResult r = run("certified-gust.yaml");
  check_expectations("certified-gust.yaml", r);
  EXPECT_EQ(r.plans.size(), 1u);  // the replan found nothing to certify: nothing else flown
}

TEST(MissionScenario, DeterministicForASeed) {
  const MissionResult a = run("moving-obstacle.yaml"), b = run("moving-obstacle.yaml");
  EXPECT_EQ(a.events.size(), b.events.size());
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.min_clearance_m, b.min_clearance_m);
}

// Issue 12's target: `tubewatch mission --seed N` (the built-in U2IS arena, the
// default model sim-drone, identified on simulated flights of seeds 101 and 102, not
// on these) reaches the goal with no contact for N = 1..5.
TEST(MissionDefault, ReachesTheGoalWithoutContactForSeeds1To5) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    MissionSettings st;
    st.seed = seed;
    const MissionResult r = run_mission(u2is_scene(), sim_drone_model(), st);
    EXPECT_TRUE(r.reached_goal) << "seed " << seed;
    EXPECT_EQ(r.collisions, 0u) << "seed " << seed;
    EXPECT_FALSE(r.no_safe_plan) << "seed " << seed;
    EXPECT_EQ(count(r, "model-failure"), 0u) << "seed " << seed;
  }
}

TEST(MissionFile, UnknownKeysAndBadValuesAreInputErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "tw_mission_test";
  std::filesystem::create_directories(dir);
  const auto bad = dir / "bad.yaml";
  {
    std::ofstream(bad) << "horizon: 1\nhorizn: 2\n";
  }
  EXPECT_THROW(load_mission_file(bad), InputError);
  {
    std::ofstream(bad) << "horizon: -1\n";
  }
  EXPECT_THROW(load_mission_file(bad), InputError);
  {
    std::ofstream(bad) << "gusts: [{t0: 1, velocity: [0, 1, 0]}]\n";
  }
  EXPECT_THROW(load_mission_file(bad), InputError);
  EXPECT_THROW(load_mission_file(dir / "missing.yaml"), InputError);
}

}  // namespace
}  // namespace tubewatch
