// `tubewatch monitor` run as a program: the paper's table on the authors' flight,
// the JSON schema, a written synthetic log, and error exits that name the problem.
#include <gtest/gtest.h>

#include "support/cli_runner.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "support/shared_data.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/monitoring/paper_reference.hpp"

namespace tubewatch {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::slurp;

fs::path temp_dir() { return test::cli_temp_dir("cli_monitor"); }

CliRun run_cli(const std::string& args) { return test::run_tubewatch(args, temp_dir()); }

std::string source(const std::string& rel) { return (fs::path(TUBEWATCH_SOURCE_DIR) / rel).string(); }

// A short straight flight in the tubewatch CSV format, written with the library.
fs::path straight_log_file() {
  FlightLog log;
  for (int k = 0; k < 150; ++k) {
    FlightSample s;
    s.t = 0.01 * k;
    s.position = {0.5 * s.t, 0.0, 1.0};
    s.command = {1.0, 0.0, 0.0};
    s.waypoint = {1.0, 0.0, 1.0};
    log.samples.push_back(s);
  }
  const fs::path p = temp_dir() / "straight.csv";
  write_flight_log(p, log);
  return p;
}

TEST(CliMonitor, ThePapersTableOnTheAuthorsFlight) {
  TW_REQUIRE_SHARED(log, "data/tello-u2is/command.txt");
  const CliRun r = run_cli("monitor --log '" + log.string() + "' --scene '" + source("examples/scenes/u2is-paper.yaml") +
                    "' --mode open-loop --model paper --sensor-box 0.1 --horizons 1,3,12,15");
  ASSERT_EQ(r.status, 0) << r.err;
  // The table prints the paper's values beside ours, one row per horizon.
  EXPECT_NE(r.out.find("paper"), std::string::npos);
  for (const char* row : {"\n1 s", "\n3 s", "\n12 s", "\n15 s"}) EXPECT_NE(r.out.find(row), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.786"), std::string::npos);  // the paper's 15 s c_cap is shown
}

TEST(CliMonitor, JsonReplayOfTheAuthorsLoopGivesThePapersNumbers) {
  TW_REQUIRE_SHARED(log, "data/tello-u2is/command.txt");
  const CliRun r = run_cli("monitor --log '" + log.string() + "' --scene '" + source("examples/scenes/u2is-paper.yaml") +
                    "' --model '" + source("examples/models/paper-table.yaml") +
                    "' --authors-loop --sensor-box 0.1 --horizons 1,3,12,15 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["horizons"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& h = j["horizons"][i];
    for (const char* key : {"horizon_s", "mode", "c_cap", "c_sub", "comparisons", "collision", "first_collision_t",
                            "mean_width_m", "max_width_m", "tubes"}) {
      EXPECT_TRUE(h.contains(key)) << key;
    }
    EXPECT_EQ(h["mode"], "open-loop");
    EXPECT_NEAR(h["c_cap"].get<double>(), kPaperTable[i].c_cap, 5e-4);
    EXPECT_NEAR(h["c_sub"].get<double>(), kPaperTable[i].c_sub, 5e-4);
    EXPECT_EQ(h["collision"].get<bool>(), kPaperTable[i].collision);
  }
  EXPECT_EQ(j["model"]["kind"], "affine");
  EXPECT_TRUE(j.contains("runtime_s"));
}

TEST(CliMonitor, ASyntheticLogInTheTubewatchFormat) {
  const fs::path log = straight_log_file();
  const CliRun r = run_cli("monitor --log '" + log.string() + "' --horizons 0.5 --sensor-box 0 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const auto& h = j["horizons"][0];
  // 0.5 m/s with alpha_x*u in [0, 1]: every measurement is inside its tube.
  EXPECT_EQ(h["c_sub"].get<double>(), 1.0);
  EXPECT_EQ(h["comparisons"].get<int>(), 149);
  EXPECT_EQ(h["tubes"].get<int>(), 3);
}

TEST(CliMonitor, ClosedLoopOnASyntheticLog) {
  const fs::path log = straight_log_file();
  const CliRun r = run_cli("monitor --log '" + log.string() +
                           "' --mode closed-loop --horizons 0.5,1 --sensor-box 0.002 --kp 1.8 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["horizons"].size(), 2u);
  EXPECT_EQ(j["horizons"][0]["mode"], "closed-loop");
  EXPECT_EQ(j["horizons"][0]["comparisons"].get<int>(), 149);
}

TEST(CliMonitor, ReportWritesTheHtmlAndTheFigures) {
  const fs::path log = straight_log_file();
  const fs::path dir = temp_dir() / "report";
  fs::remove_all(dir);
  const CliRun r = run_cli("monitor --log '" + log.string() + "' --horizons 0.5 --report '" + dir.string() + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("report"));
  EXPECT_TRUE(fs::exists(j["report"].get<std::string>()));
  const std::string html = slurp(j["report"].get<std::string>());
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "tube-open-loop-0.5s-top.svg") || fs::exists(dir / "flight-top.svg"));
}

TEST(CliMonitor, ErrorsExitNonZeroAndNameTheProblem) {
  const fs::path log = straight_log_file();
  CliRun r = run_cli("monitor --log '" + log.string() + "' --horizons 1,x");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--horizons"), std::string::npos) << r.err;
  r = run_cli("monitor --log '" + log.string() + "' --mode sideways");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--mode"), std::string::npos) << r.err;
  r = run_cli("monitor --log /nonexistent/log.csv");
  EXPECT_NE(r.status, 0);
  const fs::path bad_model = temp_dir() / "bad-model.yaml";
  std::ofstream(bad_model) << "kind: affine\nalpha: [[0, 1], [0, 1]]\nbeta: [0, 0, 0]\n";
  r = run_cli("monitor --log '" + log.string() + "' --model '" + bad_model.string() + "'");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("alpha"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad-model.yaml"), std::string::npos) << r.err;
  r = run_cli("monitor --log '" + log.string() + "' --sensor-box -1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("sensor-box"), std::string::npos) << r.err;
  // The airframe split: only the drone model has one, and 1..16 parts.
  r = run_cli("monitor --log '" + log.string() + "' --model paper --airframe-splits 2");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("airframe-splits"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  r = run_cli("monitor --log '" + log.string() + "' --model sim-drone --airframe-splits 17");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("airframe-splits"), std::string::npos) << r.err;
  r = run_cli("monitor --log '" + log.string() +
              "' --model sim-drone --mode closed-loop --airframe-splits 2 --sampled-flights 4");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--sampled-flights"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  // --sampled-redraw: a period of the sampled flights, so only with them, never negative.
  r = run_cli("monitor --log '" + log.string() + "' --model sim-drone --mode closed-loop --sampled-redraw 0.1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--sampled-redraw"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  r = run_cli("monitor --log '" + log.string() +
              "' --model sim-drone --mode closed-loop --sampled-flights 2 --sampled-redraw -1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--sampled-redraw"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace
}  // namespace tubewatch
