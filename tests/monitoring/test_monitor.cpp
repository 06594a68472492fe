// The monitor's driver on hand-built logs whose right answers are known without
// running it: restart chain and stride, comparison counts, scores, collision,
// reach and arena verdicts, settings errors.
#include <gtest/gtest.h>

#include <cmath>

#include "tubewatch/core/error.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/monitoring/obstacle_sets.hpp"

namespace tubewatch {
namespace {

// A straight flight along +x at 0.5 m/s, sampled every 0.01 s, command u = 1
// (so with alpha_x = [0, 1] the true motion is allowed), n samples.
FlightLog straight_log(std::size_t n, double speed = 0.5) {
  FlightLog log;
  for (std::size_t k = 0; k < n; ++k) {
    FlightSample s;
    s.t = 0.01 * static_cast<double>(k);
    s.position = {speed * s.t, 0.0, 1.0};
    s.command = {1.0, 0.0, 0.0};
    s.waypoint = {2.0, 0.0, 1.0};
    s.waypoint_index = 3;
    log.samples.push_back(s);
  }
  log.source = "straight";
  return log;
}

Scene open_scene() {
  Scene s;
  s.arena = {{-5, -5, 0}, {5, 5, 3}};
  s.inflation = 0.0;
  return s;
}

TEST(Monitor, RestartChainCoversEveryMeasurementOnce) {
  const FlightLog log = straight_log(251);  // t = 0 .. 2.5 s
  MonitorSettings st;
  st.sensor_box_m = 0.01;
  const HorizonResult r = monitor_horizon(log, open_scene(), paper_model(), st, 1.0);
  // Tubes at t = 0, 1, 2 (the last truncated at 2.5 s): 100 + 100 + 50 comparisons.
  ASSERT_EQ(r.tubes.size(), 3u);
  EXPECT_EQ(r.tubes[0].start_sample, 0u);
  EXPECT_EQ(r.tubes[1].start_sample, r.tubes[0].end_sample);
  EXPECT_NEAR(r.tubes[1].t_start, 1.0, 0.011);
  EXPECT_TRUE(r.tubes[2].truncated);
  EXPECT_FALSE(r.tubes[0].truncated);
  EXPECT_EQ(r.scores.comparisons, 250u);
  // Every measurement after the first is compared exactly once, in time order.
  std::size_t expect = 1;
  for (const MonitoredTube& t : r.tubes) {
    for (const Comparison& c : t.comparisons) EXPECT_EQ(c.sample, expect++);
  }
}

TEST(Monitor, StrideAddsTubesAtEveryKthMeasurement) {
  const FlightLog log = straight_log(101);
  MonitorSettings st;
  st.stride = 10;
  const HorizonResult r = monitor_horizon(log, open_scene(), paper_model(), st, 0.5);
  // Starts: chain {0, 50} and every 10th {0, 10, ..., 90}: 10 distinct starts.
  ASSERT_EQ(r.tubes.size(), 10u);
  for (std::size_t i = 0; i < r.tubes.size(); ++i) EXPECT_EQ(r.tubes[i].start_sample, 10 * i);
}

TEST(Monitor, ScoresCountMeetsAndInclusions) {
  // The truth moves at 0.5 m/s, inside alpha_x*u = [0, 1]: every measurement box
  // meets its tube box. With a sensor box of 0 the measurement is a point, so
  // meeting and inclusion coincide: c_cap = c_sub = 1.
  MonitorSettings st;
  st.sensor_box_m = 0.0;
  HorizonResult r = monitor_horizon(straight_log(201), open_scene(), paper_model(), st, 1.0);
  EXPECT_DOUBLE_EQ(r.scores.c_cap, 1.0);
  EXPECT_DOUBLE_EQ(r.scores.c_sub, 1.0);
  // Faster than the model allows (2 m/s with alpha_x <= 1, u = 1, beta_x <= 0.1):
  // after the start every measurement is outside the tube.
  r = monitor_horizon(straight_log(201, 2.0), open_scene(), paper_model(), st, 1.0);
  EXPECT_EQ(r.scores.intersections, 0u);
  EXPECT_EQ(r.scores.inclusions, 0u);
  EXPECT_DOUBLE_EQ(r.scores.c_cap, 0.0);
  // Sharpness: the box at the end of a 1 s tube along x is 0 + 1 * (1 + 0.2) wide
  // (alpha_x u + beta_x in [-0.1, 1.1]); y grows by 0.2 m/s, z by 0.1 m/s.
  EXPECT_NEAR(r.scores.max_width_m, 1.2, 0.02);
  for (const MonitoredTube& t : r.tubes) {
    for (const Comparison& c : t.comparisons) EXPECT_LE(c.box_width_m, r.scores.max_width_m);
  }
}

TEST(Monitor, CollisionNamesTheObstacleAndABoundOnTheTime) {
  Scene scene = open_scene();
  // An obstacle ahead on the path at x in [0.6, 0.7]: the truth reaches it at
  // t = 1.2 s; the tube (upper x bound 1.1 t) at t >= 0.6/1.1 = 0.545 s.
  scene.obstacles.push_back({"block", {{0.6, -0.1, 0.9}, {0.7, 0.1, 1.1}}, std::nullopt});
  scene.obstacles.push_back({"far", {{-4, -4, 0}, {-3.5, -3.5, 1}}, std::nullopt});
  MonitorSettings st;
  st.sensor_box_m = 0.0;
  const HorizonResult r = monitor_horizon(straight_log(201), scene, paper_model(), st, 2.0);
  ASSERT_TRUE(r.collision);
  EXPECT_EQ(r.first_collision_obstacle, "block");
  EXPECT_LE(r.first_collision_t, 0.6 / 1.1);
  EXPECT_GE(r.first_collision_t, 0.6 / 1.1 - 0.011);
  EXPECT_GT(r.max_depth_m, 0.0);
  EXPECT_LE(r.max_depth_m, 0.2 + 1e-12);  // never deeper than the obstacle's smallest side
  // The inflation matters: with u_y = 0 the tube's y half-width after 1 s is
  // beta_y * 1 s = 0.1 m, so an obstacle from y = 0.45 is missed without
  // inflation and met when inflated by 0.36 m (0.45 - 0.36 = 0.09 < 0.1).
  Scene side = open_scene();
  side.obstacles.push_back({"side", {{0.2, 0.45, 0.9}, {0.4, 0.6, 1.1}}, std::nullopt});
  EXPECT_FALSE(monitor_horizon(straight_log(201), side, paper_model(), st, 1.0).collision);
  st.inflation_m = 0.36;
  EXPECT_TRUE(monitor_horizon(straight_log(201), side, paper_model(), st, 1.0).collision);
}

TEST(Monitor, MovingObstacleIsMetWhereItWillBe) {
  Scene scene = open_scene();
  // Starts far on +y, moves towards the path at exactly 1 m/s: at t in [1.5, 2]
  // it covers y in [-0.5, 0.5] - a collision, which a static check would miss.
  Obstacle o{"mover", {{0.0, 2.0, 0.0}, {1.5, 2.5, 2.0}}, std::array<std::array<double, 2>, 3>{{{0, 0}, {-1.0, -1.0}, {0, 0}}}};
  scene.obstacles.push_back(o);
  MonitorSettings st;
  st.sensor_box_m = 0.0;
  const HorizonResult moving = monitor_horizon(straight_log(201), scene, paper_model(), st, 2.0);
  EXPECT_TRUE(moving.collision);
  EXPECT_GE(moving.first_collision_t, 1.0);
  scene.obstacles[0].velocity.reset();
  EXPECT_FALSE(monitor_horizon(straight_log(201), scene, paper_model(), st, 2.0).collision);
}

TEST(Monitor, ReachAndArenaVerdicts) {
  FlightLog log = straight_log(101);
  for (auto& s : log.samples) s.waypoint = {0.5, 0.0, 1.0};  // reached at t = 1 s
  MonitorSettings st;
  st.sensor_box_m = 0.0;
  st.reach_margin_m = 2.0;  // a huge margin: the end box is inside
  HorizonResult r = monitor_horizon(log, open_scene(), paper_model(), st, 1.0);
  EXPECT_TRUE(r.tubes[0].reach_guaranteed);
  st.reach_margin_m = 0.05;  // the end box (x in [-0.1, 1.1]) is wider than the margin box
  r = monitor_horizon(log, open_scene(), paper_model(), st, 1.0);
  EXPECT_FALSE(r.tubes[0].reach_guaranteed);
  EXPECT_TRUE(r.tubes[0].reach_possible);
  EXPECT_FALSE(r.may_leave_arena);
  Scene small = open_scene();
  small.arena = {{-0.05, -5, 0}, {0.8, 5, 3}};  // x may exceed 0.8 within 1 s
  EXPECT_TRUE(monitor_horizon(log, small, paper_model(), st, 1.0).may_leave_arena);
}

TEST(Monitor, AuthorsLoopStartsTheLastTubeFromTheWrongMeasurement) {
  // dynibex_post_data.cpp: with R samples per tube the last tube is triggered at
  // i = N - R and integrates from (tubes so far) * R. With N = 251, R = 100:
  // tubes at 0, 100, then the one started from measurement 151 covering 200..250.
  const FlightLog log = straight_log(251);
  MonitorSettings st;
  st.variant.authors_loop = true;
  const HorizonResult r = monitor_horizon(log, open_scene(), paper_model(), st, 1.0);
  ASSERT_EQ(r.tubes.size(), 3u);
  EXPECT_EQ(r.tubes[2].start_sample, 200u);
  EXPECT_EQ(r.tubes[2].end_sample, 250u);
  EXPECT_DOUBLE_EQ(r.tubes[2].start_box[0].mid(), log.samples[151].position.x);
  EXPECT_EQ(r.scores.comparisons, 250u);
}

TEST(Monitor, BadSettingsAndInputsThrow) {
  const FlightLog log = straight_log(20);
  MonitorSettings st;
  EXPECT_THROW(monitor_horizon(log, open_scene(), paper_model(), st, 0.0), SettingError);
  EXPECT_THROW(monitor_horizon(log, open_scene(), paper_model(), st, std::nan("")), SettingError);
  st.sensor_box_m = -1.0;
  EXPECT_THROW(monitor_horizon(log, open_scene(), paper_model(), st, 1.0), SettingError);
  st = MonitorSettings{};
  st.horizons_s.clear();
  EXPECT_THROW(monitor_flight(log, open_scene(), paper_model(), st), SettingError);
  st = MonitorSettings{};
  FlightLog one = straight_log(1);
  EXPECT_THROW(monitor_horizon(one, open_scene(), paper_model(), st, 1.0), InputError);
}

TEST(ObstacleSets, InflationIsOutwardRounded) {
  Scene s = open_scene();
  s.obstacles.push_back({"o", {{0.1, 0.2, 0.3}, {0.4, 0.5, 0.6}}, std::nullopt});
  const ObstacleSets sets(s, 0.1);
  const PositionBox b = sets.inflated(0);
  // The exact real bounds 0.1 - 0.1 (of the doubles) etc. are inside.
  EXPECT_LE(b[0].lb(), 0.0);
  EXPECT_GE(static_cast<long double>(b[2].ub()), static_cast<long double>(0.6) + static_cast<long double>(0.1));
  EXPECT_LE(static_cast<long double>(b[1].lb()), static_cast<long double>(0.2) - static_cast<long double>(0.1));
}

}  // namespace
}  // namespace tubewatch
