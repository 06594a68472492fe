// `tubewatch monitor --online` run as a program: the JSON summary (fields present,
// counts and events equal to the library's replay_online on the same files), the
// text mode's events, the authors' flight, and error exits for options that make no
// sense with --online.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "monitoring/test_online_flight.hpp"
#include "support/cli_runner.hpp"
#include "support/shared_data.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/monitoring/online_replay.hpp"
#include "tubewatch/scene/scene_file.hpp"

namespace tubewatch {
namespace {

namespace fs = std::filesystem;

using test::CliRun;

fs::path temp_dir() { return test::cli_temp_dir("cli_monitor_online"); }

CliRun run_cli(const std::string& args) { return test::run_tubewatch(args, temp_dir()); }

std::string source(const std::string& rel) { return (fs::path(TUBEWATCH_SOURCE_DIR) / rel).string(); }

std::string quoted(const fs::path& p) {
  std::string q(1, '\'');  // built in steps: GCC 12 warns (-Wrestrict, falsely) on "'" + std::string
  q += p.string();
  q += '\'';
  return q;
}

// A closed-loop flight of the test model along +x that crosses a crate, written as
// files: the log, the model and the scene (the inputs the CLI reads).
struct OnlineFiles {
  fs::path log, model, scene;
};

const OnlineFiles& online_files() {
  static const OnlineFiles files = [] {
    OnlineFiles f;
    const fs::path dir = temp_dir();
    const ClosedLoopRoute route = test::online_test_route({{0.5, 2, 1}, {5, 2, 1}});
    const test::OnlineTrueFlight flight = test::fly_model(test::online_test_model(), route, 400, 0.01, 0.002, 5);
    FlightLog log;
    for (const OnlineMeasurement& m : flight.inputs) {
      FlightSample s;
      s.t = m.t;
      s.position = m.position;
      s.command = m.command;
      s.waypoint = m.tracker.target;
      s.waypoint_index = static_cast<int>(m.tracker.planned_index);
      log.samples.push_back(s);
    }
    f.log = dir / "online-flight.csv";
    write_flight_log(f.log, log);
    f.model = dir / "online-model.yaml";
    save_model(test::online_test_model(), f.model);
    Scene scene = test::online_test_scene();
    Obstacle crate;
    crate.name = "crate";
    crate.box = AlignedBox{{1.2, 1.7, 0.7}, {1.4, 2.3, 1.3}};
    scene.obstacles.push_back(crate);
    f.scene = dir / "online-scene.yaml";
    save_scene(scene, f.scene);
    return f;
  }();
  return files;
}

std::string online_args(const std::string& horizons, const std::string& sensor_box = "0.002") {
  const OnlineFiles& f = online_files();
  return "monitor --online --log " + quoted(f.log) + " --model " + quoted(f.model) + " --scene " + quoted(f.scene) +
         " --horizons " + horizons + " --sensor-box" + (sensor_box[0] == '-' ? "=" : " ") + sensor_box;
}

TEST(CliMonitorOnline, JsonSummaryMatchesTheLibrary) {
  const CliRun r = run_cli(online_args("0.5,1") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mode"], "online");
  EXPECT_EQ(j["latency_clock"], "thread-cpu-time");
  for (const char* key : {"model", "log", "samples", "scene", "inflation_m", "sensor_box_m", "control_period_s",
                          "runtime_s"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["samples"].get<std::size_t>(), 400u);
  EXPECT_NEAR(j["control_period_s"].get<double>(), 0.01, 1e-12);

  // The same replay in the library, on the same files.
  const OnlineFiles& f = online_files();
  OnlineReplaySettings st;
  st.horizons_s = {0.5, 1.0};
  st.monitor.sensor_box_m = 0.002;
  const OnlineReplayResult lib = replay_online(read_flight_log(f.log), load_scene(f.scene), load_model(f.model), st);

  ASSERT_EQ(j["horizons"].size(), 2u);
  std::size_t alarms = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& h = j["horizons"][i];
    const OnlineHorizonReplay& l = lib.horizons[i];
    SCOPED_TRACE(l.horizon_s);
    for (const char* key : {"horizon_s", "updates", "alarms", "alarm_updates", "model_failures", "outliers",
                            "dropouts", "latency_clock", "p50_us", "p99_us", "max_us", "events"}) {
      EXPECT_TRUE(h.contains(key)) << key;
    }
    EXPECT_EQ(h["horizon_s"].get<double>(), l.horizon_s);
    EXPECT_EQ(h["latency_clock"], "thread-cpu-time");
    EXPECT_EQ(h["updates"].get<std::size_t>(), 400u);
    EXPECT_EQ(h["updates"].get<std::size_t>(), l.updates);
    EXPECT_EQ(h["alarms"].get<std::size_t>(), l.alarms);
    EXPECT_EQ(h["alarm_updates"].get<std::size_t>(), l.alarm_updates);
    EXPECT_EQ(h["model_failures"].get<std::size_t>(), l.model_failures);
    EXPECT_EQ(h["outliers"].get<std::size_t>(), l.outliers);
    EXPECT_EQ(h["dropouts"].get<std::size_t>(), l.dropouts);
    EXPECT_LE(h["alarms"].get<std::size_t>(), h["alarm_updates"].get<std::size_t>());
    const double p50 = h["p50_us"].get<double>(), p99 = h["p99_us"].get<double>(), mx = h["max_us"].get<double>();
    EXPECT_GE(p50, 0.0);
    EXPECT_LE(p50, p99);
    EXPECT_LE(p99, mx);
    EXPECT_GT(mx, 0.0);
    ASSERT_EQ(h["events"].size(), l.events.size());
    std::size_t alarm_events = 0;
    for (std::size_t k = 0; k < l.events.size(); ++k) {
      const auto& e = h["events"][k];
      EXPECT_EQ(e["type"], to_string(l.events[k].kind));
      EXPECT_EQ(e["t"].get<double>(), l.events[k].t);
      EXPECT_EQ(e["details"], l.events[k].details);
      EXPECT_EQ(e.contains("obstacle"), !l.events[k].obstacle.empty());
      if (e["type"] == "alarm") {
        ++alarm_events;
        EXPECT_EQ(e["obstacle"], "crate");
      }
    }
    EXPECT_EQ(alarm_events, h["alarms"].get<std::size_t>());
    alarms += l.alarms;
  }
  EXPECT_GE(alarms, 1u) << "the flight crosses the crate";
}

TEST(CliMonitorOnline, TextModePrintsTheEventsAndTheCounts) {
  const CliRun r = run_cli(online_args("1") + " --mode closed-loop");  // closed loop is what --online does: allowed
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("--online"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("alarm: collision with crate possible"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 s: 400 updates"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("thread-cpu-time"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("p99"), std::string::npos) << r.out;
}

TEST(CliMonitorOnline, OptionsThatMakeNoSenseOnlineAreErrors) {
  const std::string base = online_args("1");
  for (const auto& [extra, name] : std::initializer_list<std::pair<std::string, std::string>>{
           {"--mode open-loop", "--mode"},
           {"--mode sideways", "--mode"},
           {"--report '" + (temp_dir() / "report").string() + "'", "--report"},
           {"--stride 5", "--stride"},
           {"--authors-loop", "--authors-loop"},
           {"--command-offset 1", "--command-offset"},
           {"--comparison-offset 1", "--comparison-offset"},
           {"--restart-rate 100", "--restart-rate"},
           {"--compare-start", "--compare-start"},
           {"--integrator heun", "--integrator"},
           {"--airframe-splits 2", "--airframe-splits"},
       }) {
    const CliRun r = run_cli(base + " " + extra);
    EXPECT_EQ(r.status, 2) << extra;
    EXPECT_NE(r.err.find(name), std::string::npos) << extra << ": " << r.err;
    EXPECT_NE(r.err.find("--online"), std::string::npos) << extra << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << extra << ": " << r.out;
  }
  EXPECT_FALSE(fs::exists(temp_dir() / "report"));
  // Bad values name their option too.
  CliRun r = run_cli(online_args("1,x"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--horizons"), std::string::npos) << r.err;
  r = run_cli(online_args("1", "-1"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("sensor-box"), std::string::npos) << r.err;
  r = run_cli(online_args("1") + " --control-rate=-3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("control-rate"), std::string::npos) << r.err;
}

// The command of docs/online.md: the authors' flight, the lag model identified on
// it, horizons 1 and 3 s, the paper scene.
TEST(CliMonitorOnline, TheAuthorsFlightWithTheLagModel) {
  TW_REQUIRE_SHARED(log, "data/tello-u2is/command.txt");
  const CliRun r = run_cli("monitor --online --log '" + log.string() + "' --model '" +
                           source("examples/models/tello-u2is-lag.yaml") + "' --sensor-box 0.004 --horizons 1,3 --scene '" +
                           source("examples/scenes/u2is-paper.yaml") + "' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["horizons"].size(), 2u);
  for (const auto& h : j["horizons"]) {
    EXPECT_EQ(h["updates"].get<std::size_t>(), 2394u);
    EXPECT_EQ(h["model_failures"].get<std::size_t>(), 0u);
    EXPECT_EQ(h["outliers"].get<std::size_t>(), 0u);
    EXPECT_EQ(h["dropouts"].get<std::size_t>(), 0u);
  }
  EXPECT_EQ(j["horizons"][0]["alarms"].get<std::size_t>(), 0u);  // docs/online.md: no false alarm at 1 s
  EXPECT_EQ(j["horizons"][0]["alarm_updates"].get<std::size_t>(), 0u);
  EXPECT_EQ(j["model"]["kind"], "lag");
}

}  // namespace
}  // namespace tubewatch
