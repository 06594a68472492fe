// The authors' real flight replayed sample by sample through the online monitor
// (issue 6, part 4).
//  * Affine model identified on that flight (c_sub = 1 over 1 s from every sample):
//    no outlier, no model failure; its "collision possible" count is printed (its
//    tubes are ~0.6 m wide, so it raises false alarms near the wall).
//  * The lag model identified on that flight (examples/models/tello-u2is-lag.yaml):
//    ZERO false alarms at 1 s in both U2IS scenes, where an alarm is false when the
//    measured flight (each measurement box p +- r) stays clear of the obstacle
//    concerned (inflated as the scene says) over the alarm's window [t, t + h];
//    no outlier, no model failure, every anchor contains the measurement.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "support/shared_data.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/identification/identify.hpp"
#include "tubewatch/monitoring/online_monitor.hpp"
#include "tubewatch/monitoring/online_replay.hpp"
#include "tubewatch/scene/default_scene.hpp"

namespace tubewatch {
namespace {

// The shipped lag model's setting (its header comment): a sensor box of 4 mm, since
// the log has stale motion-capture rows (a position repeated) up to 3.4 mm off the
// interpolated one, beyond the 2 mm default.
constexpr double kLagSensorBox = 0.004;
// Work per update on the newer tube: the default (24 branch-ticks, and the catch-up
// budget, 96, while the answering tube is stale: the cold start, an alarm).
const std::size_t kLagBuildBudget = OnlineMonitorSettings{}.build_budget;

struct ReplayCounts {
  std::size_t updates = 0, accepted = 0, outliers = 0, failures = 0, anchor_misses = 0;
  std::size_t alarms = 0, false_alarms = 0, velocity_contradictions = 0;
};

ReplayCounts replay(const FlightLog& log, const Scene& scene, const UncertainModel& model, double horizon_s,
                    double sensor_box_m, std::size_t build_budget) {
  const ClosedLoopRoute route = closed_loop_route(log, MonitorSettings{});
  OnlineMonitorSettings st;
  st.horizon_s = horizon_s;
  st.sensor_box_m = sensor_box_m;
  st.build_budget = build_budget;
  st.control_period_s = online_control_period(log);  // the log's mean sample interval, as replay_online
  OnlineMonitor mon(scene, model, route, st);
  ReplayCounts c;
  const std::vector<OnlineMeasurement> inputs = online_inputs(log, route);
  for (std::size_t s = 0; s < inputs.size(); ++s) {
    const OnlineMeasurement& m = inputs[s];
    const OnlineUpdate u = mon.update(m);
    ++c.updates;
    c.accepted += u.status == OnlineStatus::kAccepted;
    c.outliers += u.status == OnlineStatus::kOutlier;
    c.failures += u.status == OnlineStatus::kModelFailure;
    c.anchor_misses += !box_contains(u.verdict.now, m.position);
    if (u.verdict.kind != OnlineVerdictKind::kCollisionPossible) continue;
    ++c.alarms;
    // The ground truth from the log: does any measurement box over [t, t + h] meet
    // the obstacle the monitor names? If none does, the flight stayed clear: false alarm.
    const PositionBox obstacle = to_position_box(scene.inflated(u.verdict.obstacle));
    bool touched = false;
    for (std::size_t j = s; j < log.samples.size() && log.samples[j].t <= m.t + horizon_s; ++j) {
      touched = touched || boxes_meet(box_around(log.samples[j].position, sensor_box_m), obstacle);
    }
    c.false_alarms += !touched;
  }
  c.velocity_contradictions = mon.velocity_contradictions();
  EXPECT_EQ(mon.events_dropped(), 0u);
  return c;
}

void print(const char* what, const ReplayCounts& c) {
  std::printf("%s: collision-possible %zu of %zu updates (false: %zu); accepted %zu, outliers %zu, model failures %zu, "
              "anchor misses %zu, velocity contradictions %zu\n",
              what, c.alarms, c.updates, c.false_alarms, c.accepted, c.outliers, c.failures, c.anchor_misses,
              c.velocity_contradictions);
}

UncertainModel shipped_lag_model() {
  return load_model(test::source_dir() / "examples/models/tello-u2is-lag.yaml");
}

TEST(OnlineReplay, AuthorsFlightWithIdentifiedModelRaisesNoFaultAlarm) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  IdentifySettings is;
  is.kind = IdentifiedKind::kAffine;
  is.horizon_s = 1.0;
  is.stride = 1;  // every sample starts a tube: the one-step predictions are covered too
  is.sensor_box_m = 0.002;
  const Identification id = identify_model({log}, is);
  ASSERT_TRUE(id.verified);
  for (const bool paper_scene : {true, false}) {
    const ReplayCounts c = replay(log, paper_scene ? u2is_paper_scene() : u2is_scene(), id.model, 1.0,
                                  is.sensor_box_m, OnlineMonitorSettings{}.build_budget);
    print(paper_scene ? "affine, 1 s, u2is-paper" : "affine, 1 s, u2is", c);
    EXPECT_EQ(c.accepted, log.samples.size());
    EXPECT_EQ(c.outliers, 0u);
    EXPECT_EQ(c.failures, 0u);
    EXPECT_EQ(c.anchor_misses, 0u);
    // The affine model's alarms are the model's verdicts, not faults (none fired);
    // they are all false on this flight (the lag case below shows the count).
    EXPECT_LT(c.alarms, log.samples.size() / 4);
  }
}

// The shipped lag model is what `tubewatch identify` gives (its header's command):
// it proves c_sub = 1 on the real flight under the monitor's own open loop. The Long
// case re-identifies it and compares parameter by parameter.
TEST(OnlineReplay, ShippedLagModelHasCsubOneOnTheFlight) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  const UncertainModel model = shipped_lag_model();
  ASSERT_TRUE(model.is_lag());
  const PooledScores s = open_loop_scores({log}, model, 1.0, 10, kLagSensorBox);
  EXPECT_GT(s.comparisons, 20000u);
  EXPECT_EQ(s.inclusions, s.comparisons);
}

TEST(OnlineReplayLong, ShippedLagModelIsReproducedByIdentify) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  IdentifySettings is;
  is.kind = IdentifiedKind::kLag;
  is.horizon_s = 1.0;
  is.stride = 10;
  is.sensor_box_m = kLagSensorBox;
  const Identification id = identify_model({log}, is);
  const LagVelocityModel& a = id.model.lag();
  const LagVelocityModel b = shipped_lag_model().lag();
  for (std::size_t i = 0; i < 3; ++i) {
    for (const auto& [x, y] : {std::pair{a.k[i], b.k[i]}, std::pair{a.tau[i], b.tau[i]},
                               std::pair{a.beta_v[i], b.beta_v[i]}}) {
      EXPECT_NEAR(x.lb(), y.lb(), 1e-9 * (1 + std::fabs(x.lb())));
      EXPECT_NEAR(x.ub(), y.ub(), 1e-9 * (1 + std::fabs(x.ub())));
    }
  }
}

TEST(OnlineReplay, AuthorsFlightWithLagModelRaisesNoFalseAlarm) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  const UncertainModel model = shipped_lag_model();
  for (const bool paper_scene : {true, false}) {
    const ReplayCounts c =
        replay(log, paper_scene ? u2is_paper_scene() : u2is_scene(), model, 1.0, kLagSensorBox, kLagBuildBudget);
    print(paper_scene ? "lag, 1 s, u2is-paper" : "lag, 1 s, u2is", c);
    EXPECT_EQ(c.false_alarms, 0u);
    EXPECT_EQ(c.accepted, log.samples.size());
    EXPECT_EQ(c.outliers, 0u);
    EXPECT_EQ(c.failures, 0u);
    EXPECT_EQ(c.anchor_misses, 0u);
    EXPECT_EQ(c.velocity_contradictions, 0u);
  }
}

// The 3 s horizon with the lag model: printed (docs/online.md), and still no fault.
TEST(OnlineReplay, AuthorsFlightWithLagModelAtThreeSeconds) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  const UncertainModel model = shipped_lag_model();
  for (const bool paper_scene : {true, false}) {
    const ReplayCounts c =
        replay(log, paper_scene ? u2is_paper_scene() : u2is_scene(), model, 3.0, kLagSensorBox, kLagBuildBudget);
    print(paper_scene ? "lag, 3 s, u2is-paper" : "lag, 3 s, u2is", c);
    EXPECT_EQ(c.outliers, 0u);
    EXPECT_EQ(c.failures, 0u);
    EXPECT_EQ(c.anchor_misses, 0u);
  }
}

// The paper's own model on the same flight, 1 s: the paper reports no collision at
// 1 s (its table); the online closed-loop monitor must not contradict the data
// either: no measurement outside its predictions.
TEST(OnlineReplay, AuthorsFlightWithPaperModelHasNoOutlier) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  const ClosedLoopRoute route = closed_loop_route(log, MonitorSettings{});
  OnlineMonitorSettings st;
  st.horizon_s = 1.0;
  st.sensor_box_m = 0.1;  // the authors' sensor box
  OnlineMonitor mon(u2is_paper_scene(), paper_model(), route, st);
  for (const OnlineMeasurement& m : online_inputs(log, route)) {
    const OnlineUpdate u = mon.update(m);
    ASSERT_EQ(u.status, OnlineStatus::kAccepted) << "t = " << m.t;
  }
}

}  // namespace
}  // namespace tubewatch
