// `tubewatch mission` end to end: the certified scenario (examples/missions/
// certified.yaml, mission --certify) reaches the goal with its first certified
// plan and no alarm, and the mission file's new keys are checked like the others.
#include <gtest/gtest.h>

#include "support/cli_runner.hpp"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace tubewatch {
namespace {

namespace fs = std::filesystem;
using test::CliRun;

fs::path temp_dir() { return test::cli_temp_dir("cli_mission"); }
CliRun run_cli(const std::string& args) { return test::run_tubewatch(args, temp_dir()); }

std::string missions() { return std::string(TUBEWATCH_SOURCE_DIR) + "/examples/missions/"; }

TEST(CliMission, TheCertifiedScenarioFliesItsFirstCertifiedPlanToTheGoal) {
  const CliRun r = run_cli("mission --mission '" + missions() + "certified.yaml' --certify --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["reached_goal"].get<bool>()) << r.out;
  EXPECT_EQ(j["alarms"].get<int>(), 0) << r.out;
  EXPECT_EQ(j["replans"].get<int>(), 0) << r.out;
  EXPECT_EQ(j["collisions"].get<int>(), 0) << r.out;
  ASSERT_FALSE(j["events"].empty());
  EXPECT_EQ(j["events"][0]["kind"], "plan");
  EXPECT_NE(j["events"][0]["detail"].get<std::string>().find("certified"), std::string::npos) << r.out;
}

TEST(CliMission, BadCertifiedKeysNameTheFieldAndFail) {
  const fs::path d = temp_dir();
  const std::pair<const char*, const char*> cases[] = {
      {"certify: maybe\n", "certify"},
      {"tree: {iterations: -3}\n", "tree.iterations"},
      {"tree: {first_solution: 2}\n", "tree.first_solution"},
      {"drone: {order: [1, 3, 1]}\n", "drone.order"},
      {"drone: {gain: [1, 2]}\n", "drone.gain"},
      {"controller: {spacing: .nan}\n", "controller.spacing"},
      {"drone: {wings: 2}\n", "wings"},
      {"drone: {tau: [0.5, -1, 0.5]}\n", "tau"},
      {"drone: {latency: -0.1}\n", "latency"},
  };
  for (const auto& [yaml, field] : cases) {
    const fs::path f = d / "bad.yaml";
    std::ofstream(f) << yaml;
    const CliRun r = run_cli("mission --mission '" + f.string() + "' --json");
    EXPECT_NE(r.status, 0) << yaml;
    EXPECT_NE(r.err.find(field), std::string::npos) << yaml << r.err;
    EXPECT_EQ(r.out, "") << yaml;
  }
}

}  // namespace
}  // namespace tubewatch
