// `tubewatch fly --randomize` run as a program: the drawn parameters in the JSON
// summary are the library's draw for the seed and lie in the default ranges, the same
// seed gives the same flight, explicit options still fix their value, and without
// --randomize the flight is the default drone's.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_runner.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/io/path_csv.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_checker.hpp"
#include "tubewatch/simulation/domain_randomization.hpp"

namespace tubewatch {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::slurp;

fs::path temp_dir() { return test::cli_temp_dir("cli_fly_randomize"); }

CliRun run(const std::string& args) { return test::run_tubewatch(args, temp_dir()); }

// A collision-free path in the built-in U2IS scene (as in test_cli_fly.cpp).
fs::path write_u2is_path() {
  const Scene s = u2is_scene();
  const std::vector<Vec3> path{s.start, {0.6, 0.75, 1.3}, {0.6, -0.9, 1.3}, s.goal};
  const CollisionChecker c = make_collision_checker(s);
  for (std::size_t i = 1; i < path.size(); ++i) EXPECT_TRUE(c.is_free(path[i - 1], path[i])) << i;
  const fs::path p = temp_dir() / "path.csv";
  write_path_csv(p, path);
  return p;
}

std::string fly(const fs::path& out, const std::string& extra) {
  return "fly --path '" + write_u2is_path().string() + "' --out '" + out.string() + "' --json " + extra;
}

TEST(CliFlyRandomize, ReportsTheLibrarysDrawForTheSeedInsideTheRanges) {
  const fs::path out = temp_dir() / "r5.csv";
  const CliRun r = run(fly(out, "--randomize --seed 5"));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("randomized")) << r.out;
  const nlohmann::json& d = j["randomized"];
  const DrawnParameters p = drawn_parameters(randomize_settings(SimulatorSettings{}, 5));
  for (std::size_t a = 0; a < 3; ++a) {
    EXPECT_EQ(d["gains"][a].get<double>(), p.gain[a]) << a;  // JSON doubles round-trip
    EXPECT_EQ(d["taus_s"][a].get<double>(), p.tau[a]) << a;
  }
  EXPECT_EQ(d["latency_s"].get<double>(), p.latency_s);
  EXPECT_EQ(d["yaw_offset_deg"].get<double>(), p.yaw_offset_deg);
  EXPECT_EQ(d["wind_steady_max_mps"].get<double>(), p.wind_steady_max_mps);
  EXPECT_EQ(d["wind_gust_max_mps"].get<double>(), p.wind_gust_max_mps);
  EXPECT_EQ(d["mocap_noise_m"].get<double>(), p.mocap_noise_m);
  // In the default ranges, around the fitted drone.
  EXPECT_GE(p.latency_s, 0.20);
  EXPECT_LE(p.latency_s, 0.40);
  EXPECT_GE(p.yaw_offset_deg, 16.87 - 10.01);
  EXPECT_LE(p.yaw_offset_deg, 16.87 + 10.01);
  EXPECT_GE(p.mocap_noise_m, 0.001);
  EXPECT_LE(p.mocap_noise_m, 0.003);
  // The summary's own fields are the flown values.
  EXPECT_EQ(j["latency_s"].get<double>(), p.latency_s);
  EXPECT_EQ(j["mocap_noise_m"].get<double>(), p.mocap_noise_m);
  EXPECT_NEAR(j["wind_bound_mps"][0].get<double>(), p.wind_steady_max_mps + p.wind_gust_max_mps, 1e-15);
  EXPECT_TRUE(j["reached_goal"].get<bool>());
  EXPECT_EQ(j["samples"].get<std::size_t>(), read_flight_log(out).samples.size());
}

TEST(CliFlyRandomize, SameSeedSameFlightOtherSeedOtherDrone) {
  const fs::path d = temp_dir();
  const CliRun a = run(fly(d / "a.csv", "--randomize --seed 9"));
  const CliRun b = run(fly(d / "b.csv", "--randomize --seed 9"));
  const CliRun c = run(fly(d / "c.csv", "--randomize --seed 10"));
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(slurp(d / "a.csv"), slurp(d / "b.csv"));
  EXPECT_NE(slurp(d / "a.csv"), slurp(d / "c.csv"));
  const nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out),
                       jc = nlohmann::json::parse(c.out);
  EXPECT_EQ(ja["randomized"], jb["randomized"]);
  EXPECT_NE(ja["randomized"], jc["randomized"]);
}

TEST(CliFlyRandomize, WithoutTheFlagTheDefaultDroneFliesAndNothingIsReported) {
  const fs::path d = temp_dir();
  const CliRun plain = run(fly(d / "plain.csv", "--seed 9"));
  const CliRun drawn = run(fly(d / "drawn.csv", "--randomize --seed 9"));
  ASSERT_EQ(plain.status, 0) << plain.err;
  ASSERT_EQ(drawn.status, 0) << drawn.err;
  const nlohmann::json j = nlohmann::json::parse(plain.out);
  EXPECT_FALSE(j.contains("randomized"));
  EXPECT_EQ(j["latency_s"].get<double>(), 0.29);
  EXPECT_EQ(j["mocap_noise_m"].get<double>(), 0.002);
  EXPECT_NE(slurp(d / "plain.csv"), slurp(d / "drawn.csv"));
}

TEST(CliFlyRandomize, ExplicitOptionsStillFixTheirValue) {
  const fs::path d = temp_dir();
  const CliRun fixed =
      run(fly(d / "fixed.csv", "--randomize --seed 5 --latency 0.1 --noise 0 --drop 0 --wind 0 --gusts 0"));
  const CliRun unfixed = run(fly(d / "free.csv", "--randomize --seed 5"));
  ASSERT_EQ(fixed.status, 0) << fixed.err;
  ASSERT_EQ(unfixed.status, 0) << unfixed.err;
  const nlohmann::json jf = nlohmann::json::parse(fixed.out), jd = nlohmann::json::parse(unfixed.out);
  EXPECT_EQ(jf["randomized"]["latency_s"].get<double>(), 0.1);
  EXPECT_EQ(jf["randomized"]["mocap_noise_m"].get<double>(), 0.0);
  EXPECT_EQ(jf["randomized"]["wind_steady_max_mps"].get<double>(), 0.0);
  EXPECT_EQ(jf["randomized"]["wind_gust_max_mps"].get<double>(), 0.0);
  // The other parameters are the seed's draw, whatever was fixed.
  EXPECT_EQ(jf["randomized"]["gains"], jd["randomized"]["gains"]);
  EXPECT_EQ(jf["randomized"]["taus_s"], jd["randomized"]["taus_s"]);
  EXPECT_EQ(jf["randomized"]["yaw_offset_deg"], jd["randomized"]["yaw_offset_deg"]);
  // Noise 0 and no dropped frame: the measured positions are the true ones.
  for (const FlightSample& x : read_flight_log(d / "fixed.csv").samples) ASSERT_EQ(x.position, *x.truth);
}

TEST(CliFlyRandomize, HelpMentionsTheFlag) {
  const CliRun r = run("fly --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--randomize"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace tubewatch
