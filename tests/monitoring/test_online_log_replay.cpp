// replay_online (monitoring/online_replay.hpp): a flight log replayed through the
// online monitor sample by sample, as `tubewatch monitor --online` does.
//  * counts on a closed-loop flight of the model itself (the truth is known: no
//    outlier, no model failure, every sample an update);
//  * a flight that crosses an obstacle raises an alarm that names it, before the
//    drone gets there;
//  * injected faults (a gap, a 1 m outlier, a persistent offset) are counted and
//    logged as dropout, reacquired, outlier, model-failure and recentred;
//  * the replay is deterministic (everything but the latencies);
//  * the authors' real flight (TW_REQUIRE_SHARED): the same counts as the plain
//    update loop of test_online_replay.cpp, 0 alarms at 1 s with the lag model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "support/shared_data.hpp"
#include "test_online_flight.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/monitoring/online_replay.hpp"
#include "tubewatch/scene/scene_file.hpp"

namespace tubewatch {
namespace {

using test::online_test_model;
using test::online_test_route;
using test::online_test_scene;

constexpr double kDt = 0.01;
constexpr double kNoise = 0.002;  // the measurement noise of the flight = the monitor's sensor box
constexpr std::size_t kSamples = 400;

// A flight of the model itself along +x at y = 2, z = 1, written as a log (the
// controller's way point is the log's way point; its state is what replay_online
// reconstructs).
FlightLog model_flight_log(std::uint64_t seed = 7) {
  const ClosedLoopRoute route = online_test_route({{0.5, 2, 1}, {5, 2, 1}});
  const test::OnlineTrueFlight f = test::fly_model(online_test_model(), route, kSamples, kDt, kNoise, seed);
  FlightLog log;
  log.source = "synthetic flight";
  for (const OnlineMeasurement& m : f.inputs) {
    FlightSample s;
    s.t = m.t;
    s.position = m.position;
    s.command = m.command;
    s.waypoint = m.tracker.target;
    s.waypoint_index = static_cast<int>(m.tracker.planned_index);
    log.samples.push_back(s);
  }
  return log;
}

// A crate on the flight's line (the model's flight goes through it: nothing stops it).
Scene crate_scene() {
  Scene s = online_test_scene();
  Obstacle o;
  o.name = "crate";
  o.box = AlignedBox{{1.2, 1.7, 0.7}, {1.4, 2.3, 1.3}};
  s.obstacles.push_back(o);
  return s;
}

OnlineReplaySettings replay_settings(std::vector<double> horizons) {
  OnlineReplaySettings st;
  st.horizons_s = std::move(horizons);
  st.monitor.sensor_box_m = kNoise;
  return st;
}

void expect_latency_sane(const OnlineHorizonReplay& h) {
  for (const double x : {h.p50_us, h.p99_us, h.max_us, h.wall_p50_us, h.wall_p99_us, h.wall_max_us}) {
    EXPECT_TRUE(std::isfinite(x));
    EXPECT_GE(x, 0.0);
  }
  EXPECT_LE(h.p50_us, h.p99_us);
  EXPECT_LE(h.p99_us, h.max_us);
  EXPECT_LE(h.wall_p50_us, h.wall_p99_us);
  EXPECT_LE(h.wall_p99_us, h.wall_max_us);
  EXPECT_GT(h.max_us, 0.0);  // the first update builds a whole horizon: never 0
}

std::size_t count_events(const OnlineHorizonReplay& h, OnlineReplayEventKind k) {
  std::size_t n = 0;
  for (const OnlineReplayEvent& e : h.events) n += e.kind == k;
  return n;
}

TEST(OnlineLogReplay, CountsOnAFlightOfTheModel) {
  const FlightLog log = model_flight_log();
  const OnlineReplayResult r = replay_online(log, online_test_scene(), online_test_model(), replay_settings({0.5, 1}));
  EXPECT_EQ(r.samples, kSamples);
  EXPECT_NEAR(r.control_period_s, kDt, 1e-12);  // the log's mean sample interval
  EXPECT_EQ(r.inflation_m, online_test_scene().inflation);
  EXPECT_STREQ(r.latency_clock, "thread-cpu-time");
  ASSERT_EQ(r.horizons.size(), 2u);
  for (const OnlineHorizonReplay& h : r.horizons) {
    SCOPED_TRACE(h.horizon_s);
    EXPECT_EQ(h.updates, kSamples);
    EXPECT_EQ(h.accepted, kSamples);  // the flight is one the model allows: sound, so no outlier
    EXPECT_EQ(h.outliers, 0u);
    EXPECT_EQ(h.model_failures, 0u);
    EXPECT_EQ(h.dropouts, 0u);
    EXPECT_EQ(h.reacquired, 0u);
    EXPECT_EQ(h.rejected, 0u);
    EXPECT_EQ(h.alarms, 0u);  // no obstacle in the scene
    EXPECT_EQ(h.alarm_updates, 0u);
    EXPECT_EQ(h.events_dropped, 0u);
    EXPECT_TRUE(h.events.empty());
    EXPECT_GE(h.mean_anchor_age_s, 0.0);
    expect_latency_sane(h);
  }
  EXPECT_EQ(r.horizons[0].horizon_s, 0.5);
  EXPECT_EQ(r.horizons[1].horizon_s, 1.0);
}

TEST(OnlineLogReplay, CrossingAnObstacleRaisesAnAlarmNamingIt) {
  const FlightLog log = model_flight_log();
  const Scene scene = crate_scene();
  // When the measured flight first enters the inflated crate.
  const PositionBox crate = to_position_box(scene.inflated(0));
  double t_enter = -1.0;
  for (const FlightSample& s : log.samples) {
    if (box_contains(crate, s.position)) {
      t_enter = s.t;
      break;
    }
  }
  ASSERT_GT(t_enter, 1.0) << "the synthetic flight must reach the crate after a while";

  const OnlineReplayResult r = replay_online(log, scene, online_test_model(), replay_settings({1.0}));
  const OnlineHorizonReplay& h = r.horizons.at(0);
  EXPECT_EQ(h.outliers, 0u);
  EXPECT_EQ(h.model_failures, 0u);
  ASSERT_GE(h.alarms, 1u);
  EXPECT_GE(h.alarm_updates, h.alarms);
  EXPECT_EQ(count_events(h, OnlineReplayEventKind::kAlarm), h.alarms);
  const OnlineReplayEvent* first = nullptr;
  for (const OnlineReplayEvent& e : h.events) {
    if (e.kind == OnlineReplayEventKind::kAlarm) {
      first = &e;
      break;
    }
  }
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->obstacle, "crate");
  EXPECT_NE(first->details.find("crate"), std::string::npos) << first->details;
  // Seen ahead, before the flight gets there.
  EXPECT_LT(first->t, t_enter);
  // The lower bound of the contact time is in the alarm's window [t, t + h] and not
  // after the contact (up to the measurement noise: the truth may enter a sample later).
  EXPECT_GE(first->value, first->t);
  EXPECT_LE(first->value, first->t + 1.0);
  EXPECT_LE(first->value, t_enter + 2 * kDt);
  expect_latency_sane(h);
}

TEST(OnlineLogReplay, FaultsAreCountedAndLogged) {
  FlightLog full = model_flight_log(11);
  FlightLog log;
  log.source = "synthetic flight with faults";
  for (std::size_t s = 0; s < full.samples.size(); ++s) {
    if (s >= 100 && s < 130) continue;  // a 0.31 s gap: a dropout
    FlightSample f = full.samples[s];
    if (s == 200) f.position.y += 1.0;   // a 1 m outlier
    if (s >= 300) f.position.y += 0.3;   // a persistent offset: a model failure, then consistent
    log.samples.push_back(f);
  }
  const OnlineReplayResult r = replay_online(log, online_test_scene(), online_test_model(), replay_settings({1.0}));
  const OnlineHorizonReplay& h = r.horizons.at(0);
  EXPECT_EQ(h.updates, log.samples.size());
  EXPECT_EQ(h.dropouts, 1u);
  EXPECT_EQ(h.outliers, 1u + 3u);  // the 1 m one, then the offset's first three
  EXPECT_EQ(h.model_failures, 1u); // at the offset's third: re-centred
  EXPECT_EQ(h.accepted, log.samples.size() - 4u);
  EXPECT_EQ(count_events(h, OnlineReplayEventKind::kDropout), 1u);
  EXPECT_EQ(count_events(h, OnlineReplayEventKind::kOutlier), 4u);
  EXPECT_EQ(count_events(h, OnlineReplayEventKind::kModelFailure), 1u);
  EXPECT_EQ(count_events(h, OnlineReplayEventKind::kRecentred), 1u);
  EXPECT_EQ(h.reacquired, count_events(h, OnlineReplayEventKind::kReacquired));
  EXPECT_EQ(h.reacquired, 2u);  // after the gap, after the 1 m outlier
  // The dropout starts at the last sample before the gap; the reacquired event follows at the first after it.
  for (std::size_t i = 0; i < h.events.size(); ++i) {
    if (h.events[i].kind != OnlineReplayEventKind::kDropout) continue;
    EXPECT_DOUBLE_EQ(h.events[i].t, full.samples[99].t);
    EXPECT_NEAR(h.events[i].value, full.samples[130].t - full.samples[99].t, 1e-12);
    ASSERT_LT(i + 1, h.events.size());
    EXPECT_EQ(h.events[i + 1].kind, OnlineReplayEventKind::kReacquired);
    EXPECT_DOUBLE_EQ(h.events[i + 1].t, full.samples[130].t);
  }
  for (std::size_t i = 1; i < h.events.size(); ++i) EXPECT_LE(h.events[i - 1].t, h.events[i].t);
  EXPECT_NE(h.last_verdict.kind, OnlineVerdictKind::kModelFailure);  // carries on after the re-centring
}

TEST(OnlineLogReplay, IsDeterministic) {
  const FlightLog log = model_flight_log();
  const OnlineReplaySettings st = replay_settings({0.5, 1.0});
  const OnlineReplayResult a = replay_online(log, crate_scene(), online_test_model(), st);
  const OnlineReplayResult b = replay_online(log, crate_scene(), online_test_model(), st);
  ASSERT_EQ(a.horizons.size(), b.horizons.size());
  EXPECT_EQ(a.control_period_s, b.control_period_s);
  for (std::size_t i = 0; i < a.horizons.size(); ++i) {
    const OnlineHorizonReplay &x = a.horizons[i], &y = b.horizons[i];
    EXPECT_EQ(x.updates, y.updates);
    EXPECT_EQ(x.alarms, y.alarms);
    EXPECT_EQ(x.alarm_updates, y.alarm_updates);
    EXPECT_EQ(x.outliers, y.outliers);
    EXPECT_EQ(x.model_failures, y.model_failures);
    EXPECT_EQ(x.mean_anchor_age_s, y.mean_anchor_age_s);
    ASSERT_EQ(x.events.size(), y.events.size());
    for (std::size_t k = 0; k < x.events.size(); ++k) {
      EXPECT_EQ(x.events[k].kind, y.events[k].kind);
      EXPECT_EQ(x.events[k].t, y.events[k].t);
      EXPECT_EQ(x.events[k].obstacle, y.events[k].obstacle);
      EXPECT_EQ(x.events[k].value, y.events[k].value);
      EXPECT_EQ(x.events[k].details, y.events[k].details);
    }
  }
  EXPECT_GE(a.horizons[1].alarms, 1u);  // the comparison covers alarm events too
}

TEST(OnlineLogReplay, BadSettingsAndLogsAreErrorsNamingTheField) {
  const FlightLog log = model_flight_log();
  auto message = [&](const OnlineReplaySettings& st, const FlightLog& l) -> std::string {
    try {
      replay_online(l, online_test_scene(), online_test_model(), st);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(replay_settings({}), log).find("horizons"), std::string::npos);
  EXPECT_NE(message(replay_settings({1.0, -2.0}), log).find("horizons"), std::string::npos);
  OnlineReplaySettings st = replay_settings({1.0});
  st.monitor.sensor_box_m = -1.0;
  EXPECT_NE(message(st, log).find("sensor-box"), std::string::npos);
  st = replay_settings({1.0});
  st.closed_loop.control_rate_hz = -5.0;
  EXPECT_NE(message(st, log).find("control-rate"), std::string::npos);
  st = replay_settings({1.0});
  st.monitor.build_budget = 1;
  EXPECT_NE(message(st, log).find("build_budget"), std::string::npos);
  FlightLog one = log;
  one.samples.resize(1);
  EXPECT_THROW(replay_online(one, online_test_scene(), online_test_model(), replay_settings({1.0})), InputError);
  EXPECT_THROW(online_control_period(one), InputError);
  // A route that does not hold the log's way points.
  st = replay_settings({1.0});
  st.closed_loop.path = {{0, 0, 0}, {1, 0, 0}};
  EXPECT_THROW(replay_online(log, online_test_scene(), online_test_model(), st), SettingError);
}

TEST(OnlineLogReplay, ControlRateSetsTheControllerPeriod) {
  const FlightLog log = model_flight_log();
  OnlineReplaySettings st = replay_settings({0.5});
  st.closed_loop.control_rate_hz = 50.0;
  const OnlineReplayResult r = replay_online(log, online_test_scene(), online_test_model(), st);
  EXPECT_EQ(r.control_period_s, 1.0 / 50.0);
  EXPECT_EQ(r.horizons.at(0).updates, kSamples);
}

// The authors' real flight, the lag model identified on it, the paper scene:
// replay_online gives the plain update loop's counts (test_online_replay.cpp),
// 0 alarms at 1 s (docs/online.md), and prints its figures.
TEST(OnlineLogReplay, AuthorsFlightWithTheLagModel) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  const UncertainModel model = load_model(test::source_dir() / "examples/models/tello-u2is-lag.yaml");
  const Scene scene = load_scene(test::source_dir() / "examples/scenes/u2is-paper.yaml");
  OnlineReplaySettings st;
  st.horizons_s = {1.0, 3.0};
  st.monitor.sensor_box_m = 0.004;
  const OnlineReplayResult r = replay_online(log, scene, model, st);
  ASSERT_EQ(r.horizons.size(), 2u);
  const ClosedLoopRoute route = closed_loop_route(log, MonitorSettings{});
  const std::vector<OnlineMeasurement> inputs = online_inputs(log, route);
  for (const OnlineHorizonReplay& h : r.horizons) {
    std::printf("lag, %g s, u2is-paper: %zu updates, %zu alarms (%zu updates collision-possible), %zu model failures, "
                "%zu outliers, %zu dropouts; thread CPU p50 %.1f us, p99 %.1f us, max %.1f us\n",
                h.horizon_s, h.updates, h.alarms, h.alarm_updates, h.model_failures, h.outliers, h.dropouts, h.p50_us,
                h.p99_us, h.max_us);
    EXPECT_EQ(h.updates, log.samples.size());
    EXPECT_EQ(h.accepted, log.samples.size());
    EXPECT_EQ(h.outliers, 0u);
    EXPECT_EQ(h.model_failures, 0u);
    EXPECT_EQ(h.dropouts, 0u);
    expect_latency_sane(h);
    // The plain loop, one monitor: the same verdicts.
    OnlineMonitorSettings ms = st.monitor;
    ms.horizon_s = h.horizon_s;
    ms.control_period_s = online_control_period(log);
    OnlineMonitor mon(scene, model, route, ms);
    std::size_t alarm_updates = 0, alarms = 0;
    bool was = false;
    for (const OnlineMeasurement& m : inputs) {
      const bool is = mon.update(m).verdict.kind == OnlineVerdictKind::kCollisionPossible;
      alarm_updates += is;
      alarms += is && !was;
      was = is;
    }
    EXPECT_EQ(h.alarm_updates, alarm_updates);
    EXPECT_EQ(h.alarms, alarms);
  }
  EXPECT_EQ(r.horizons[0].alarms, 0u);
  EXPECT_EQ(r.horizons[0].alarm_updates, 0u);
}

}  // namespace
}  // namespace tubewatch
