// `tubewatch identify`: runs the built program, checks its model file, its JSON
// and its error exits.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/shared_data.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/identification/identify.hpp"

namespace tubewatch {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int status;
  std::string out;
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(TUBEWATCH_CLI) + " " + args + " 2>&1";
  CliRun r{0, {}};
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return {-1, "popen failed"};
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  r.status = pclose(p);
  return r;
}

fs::path tmp_dir() {
  const fs::path d = fs::path(TUBEWATCH_BINARY_DIR) / "test-cli-identify";
  fs::create_directories(d);
  return d;
}

// A small log of the per-sample affine model (tubewatch CSV).
fs::path synthetic_log(const std::string& name) {
  FlightLog log;
  Vec3 p{0, 0, 1};
  for (int k = 0; k < 300; ++k) {
    FlightSample s;
    s.t = 0.01 * k;
    s.position = p;
    s.command = {0.5 * std::sin(0.05 * k), 0.3 * std::cos(0.03 * k), 0.1};
    log.samples.push_back(s);
    p += 0.01 * Vec3{0.5 * s.command.x + 0.01 * std::sin(0.7 * k), 0.45 * s.command.y, 0.2 * s.command.z};
  }
  const fs::path f = tmp_dir() / name;
  write_flight_log(f, log);
  return f;
}

TEST(CliIdentify, WritesAModelThatGivesCsubOneAndPrintsJson) {
  const fs::path log = synthetic_log("train.csv"), held = synthetic_log("held.csv");
  const fs::path model = tmp_dir() / "model.yaml";
  fs::remove(model);
  const CliRun r = run("identify --log " + log.string() + " --model-kind affine --horizon 0.5 --sensor-box 0.002 --out " +
                    model.string() + " --validate " + held.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("verified_c_sub_1"), true);
  EXPECT_EQ(j.at("training").at("c_sub"), 1.0);
  EXPECT_EQ(j.at("axes").size(), 3u);
  EXPECT_TRUE(j.contains("held_out"));
  // The file reads back as the model that was identified, and the monitor agrees.
  const UncertainModel m = load_model(model);
  ASSERT_TRUE(m.is_affine());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(m.affine().alpha[i][i].lb(), j["axes"][i]["alpha"][0].get<double>());
    EXPECT_EQ(m.affine().beta[i].ub(), j["axes"][i]["beta"][1].get<double>());
  }
  EXPECT_EQ(open_loop_scores({read_flight_log(log)}, m, 0.5, 0, 0.002).c_sub, 1.0);
}

// The lag model through the command line: the same options, k/tau/beta_v per axis
// in the JSON, the identification's run time, and a model file the monitor's own
// open loop scores with c_sub = 1 (an independent check of the "verified" claim).
TEST(CliIdentify, LagModelKindWritesAVerifiedModel) {
  const fs::path log = synthetic_log("lag-synthetic.csv");
  const fs::path out = tmp_dir() / "lag-model.yaml";
  const CliRun r = run("identify --log " + log.string() + " --model-kind lag --horizon 0.5 --stride 25 --out " +
                       out.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["verified_c_sub_1"].get<bool>());
  EXPECT_GE(j["runtime_s"].get<double>(), 0.0);
  ASSERT_EQ(j["axes"].size(), 3u);
  for (const auto& a : j["axes"]) {
    EXPECT_LE(a["k"][0].get<double>(), a["k"][1].get<double>());
    EXPECT_GT(a["tau"][0].get<double>(), 0.0);
  }
  const UncertainModel m = load_model(out);
  ASSERT_TRUE(m.is_lag());
  const PooledScores s = open_loop_scores({read_flight_log(log)}, m, 0.5, 25, 0.002);
  EXPECT_EQ(s.inclusions, s.comparisons);
  EXPECT_GT(s.comparisons, 0u);
}

TEST(CliIdentify, TextOutputAndSplit) {
  const fs::path log = synthetic_log("split.csv");
  const fs::path model = tmp_dir() / "split.yaml";
  const CliRun r = run("identify --log " + log.string() + " --model-kind affine --horizon 0.3 --split --parameters constant --out " +
                    model.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("c_sub = 1 proved"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("held out"), std::string::npos) << r.out;
  EXPECT_EQ(load_model(model).variation, ParameterVariation::kConstant);
}

TEST(CliIdentify, ErrorsExitNonZeroWithAMessage) {
  const fs::path log = synthetic_log("err.csv");
  const fs::path model = tmp_dir() / "err.yaml";
  CliRun r = run("identify --log " + log.string() + " --model-kind quadratic --out " + model.string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("--model-kind"), std::string::npos) << r.out;
  r = run("identify --log " + log.string() + " --horizon -1 --out " + model.string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("horizon"), std::string::npos) << r.out;
  r = run("identify --log /nonexistent/flight.csv --out " + model.string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("/nonexistent/flight.csv"), std::string::npos) << r.out;
  r = run("identify --log " + log.string());  // --out missing
  EXPECT_NE(r.status, 0);
  // Only the drone model has an airframe to split; and 1..16 parts.
  r = run("identify --log " + log.string() + " --model-kind affine --airframe-splits 2 --out " + model.string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("--airframe-splits"), std::string::npos) << r.out;
  r = run("identify --log " + log.string() + " --airframe-splits 0 --out " + model.string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("airframe-splits"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(model));
}

TEST(CliIdentify, RealFlightSplitInHalves) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const fs::path model = tmp_dir() / "real.yaml";
  const CliRun r = run("identify --log " + path.string() + " --model-kind affine --horizon 1 --sensor-box 0.1 --stride 10 --split --json --out " +
                    model.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("training").at("c_sub"), 1.0);
  EXPECT_GT(j.at("held_out").at("comparisons").get<int>(), 0);
}

}  // namespace
}  // namespace tubewatch

namespace tubewatch {
namespace {

// The default kind, the drone model, on the real flight: physical parameters,
// c_sub = 1 proved on the training flight, the cross-validation reported, and
// the written model read back by the monitor (data1.txt, first second dropped, held out).
TEST(CliIdentify, DroneModelOnTheRealFlightIsPhysicalAndProved) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  TW_REQUIRE_SHARED(held, "data/tello-u2is/data1.txt");
  const fs::path model = tmp_dir() / "drone.yaml";
  const CliRun r = run("identify --log " + path.string() + " --horizon 1 --sensor-box 0.005 --skip 1 --validate " +
                       held.string() + " --json --out " + model.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("model_kind"), "drone");
  EXPECT_EQ(j.at("airframe"), "folds");
  EXPECT_TRUE(j.at("verified_c_sub_1").get<bool>());
  EXPECT_EQ(j.at("proved").at("c_sub"), 1.0);
  EXPECT_EQ(j.at("folds").size(), 5u);
  EXPECT_GT(j.at("estimated_cross_validated").at("comparisons").get<int>(), 10000);
  // The least-squares latency (0.29 s) and heading (0.29 rad) inside the intervals.
  EXPECT_LE(j.at("latency_s")[0].get<double>(), 0.29);
  EXPECT_GE(j.at("latency_s")[1].get<double>(), 0.29);
  EXPECT_LE(j.at("heading_rad")[0].get<double>(), 0.2945);
  EXPECT_GE(j.at("heading_rad")[1].get<double>(), 0.2945);
  for (const auto& a : j.at("axes")) {
    // A lag, not 0.03 s (z's lower end is 0.18 s: the drone barely climbs, so the
    // fits without a block spread from 0.2 to 0.45 s).
    EXPECT_GT(a.at("tau")[0].get<double>(), 0.15) << a;
    EXPECT_LT(a.at("d")[1].get<double>(), 1.0) << a;    // not +-8 m/s^2
  }
  EXPECT_GT(j.at("held_out").at("comparisons").get<int>(), 10000);
  EXPECT_EQ(j.at("held_out").at("c_sub").get<double>(), 1.0);  // measured: 1 over 32k comparisons
  const UncertainModel m = load_model(model);
  ASSERT_TRUE(m.is_lag());
  EXPECT_TRUE(m.lag().delayed());
  EXPECT_EQ(m.observation, Observation::kNoisy);
  // The monitor reads the file and confirms c_sub = 1 on the training flight.
  const CliRun mon = run("monitor --log " + path.string() + " --model " + model.string() +
                         " --sensor-box 0.005 --stride 10 --horizons 1 --json");
  ASSERT_EQ(mon.status, 0) << mon.out;
  const auto mj = nlohmann::json::parse(mon.out);
  EXPECT_EQ(mj.at("horizons")[0].at("c_sub"), 1.0) << mon.out;
}

}  // namespace
}  // namespace tubewatch
