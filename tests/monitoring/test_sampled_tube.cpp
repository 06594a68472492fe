// Sampled closed-loop flights (monitoring/sampled_tube.hpp) on the authors' real
// flights, with the model identified on command.txt: every sampled position lies in
// the closed-loop tube (an oracle on real start sets), also when the latency and the
// disturbance change during the tube, the sampled hull is narrower than the tube, a
// model the tube was not computed with escapes it, and the figures are a function of
// the seed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "support/shared_data.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/identification/identify.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/monitoring/sampled_tube.hpp"
#include "tubewatch/scene/scene_file.hpp"

namespace tubewatch {
namespace {

const std::string kSource = TUBEWATCH_SOURCE_DIR;

UncertainModel drone() { return load_model(kSource + "/examples/models/tello-u2is-drone.yaml"); }

MonitorSettings closed_loop() {
  MonitorSettings s;
  s.mode = MonitorMode::kClosedLoop;
  s.sensor_box_m = 0.005;
  s.keep_steps = true;
  return s;
}

Scene paper_scene() { return load_scene(kSource + "/examples/scenes/u2is-paper.yaml"); }

// A real flight without its take-off climb (its first second).
FlightLog flight(const std::filesystem::path& path) { return drop_first_seconds(read_flight_log(path), 1.0); }

// data1.txt is held out (the model was identified on command.txt only).
TEST(SampledTube, FlightsOfTheModelStayInsideTheTubesOfAHeldOutFlight) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/data1.txt");
  const FlightLog log = flight(path);
  const UncertainModel m = drone();
  const MonitorSettings st = closed_loop();
  for (const double h : {1.0, 3.0}) {
    const HorizonResult r = monitor_horizon(log, paper_scene(), m, st, h);
    const TubeTightness t = measure_tightness(log, m, st, r.tubes, {24, 7});
    EXPECT_GT(t.tubes, 5u) << h;
    EXPECT_GT(t.checked, 3000u) << h;
    EXPECT_EQ(t.checked, t.comparisons) << h;
    EXPECT_EQ(t.escapes, 0u) << h;
    EXPECT_GT(t.sampled_mean_width_m, 0.02) << h;  // the flights differ: the model is not a point
    EXPECT_LT(t.sampled_mean_width_m, t.tube_mean_width_m) << h;
    EXPECT_NEAR(t.tube_mean_width_m, r.scores.mean_width_m, 1e-9) << h;  // every comparison sampled
  }
}

// The model lets the latency and the disturbance change at any time (the acting
// command is any command in force at some time of t - [L]; d is per sample), so
// flights that draw both again every 50 ms (5 control periods: a latency that
// jumps back brings an earlier command back into force) must stay inside the
// tubes of both closed-loop engines, on the held-out flight.
TEST(SampledTube, FlightsWhoseLatencyAndDisturbanceChangeStayInsideTheTubes) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/data1.txt");
  const FlightLog log = flight(path);
  const UncertainModel m = drone();
  for (const bool zonotope : {false, true}) {
    MonitorSettings st = closed_loop();
    st.closed_loop.zonotope = zonotope;
    for (const double h : {1.0, 3.0}) {
      const HorizonResult r = monitor_horizon(log, paper_scene(), m, st, h);
      SampledTubeSettings sampling{12, 5};
      sampling.redraw_s = 0.05;
      const TubeTightness t = measure_tightness(log, m, st, r.tubes, sampling);
      EXPECT_GT(t.checked, 3000u) << h << " s, zonotope " << zonotope;
      EXPECT_EQ(t.escapes, 0u) << h << " s, zonotope " << zonotope;
      EXPECT_GT(t.sampled_mean_width_m, 0.02) << h;
    }
  }
}

// The same flights against tubes computed with a latency pinned to [0.28, 0.30] s
// (the shipped [0.24, 0.34] s narrowed): a latency that moves over the model's
// whole interval leaves them, in both engines. The check above can fail.
TEST(SampledTube, ALatencyThatMovesWiderThanTheTubesAllowEscapes) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = flight(path);
  const UncertainModel m = drone();
  UncertainModel pinned = m;
  std::get<LagVelocityModel>(pinned.dynamics).latency = Interval(0.28, 0.30);
  for (const bool zonotope : {false, true}) {
    MonitorSettings st = closed_loop();
    st.closed_loop.zonotope = zonotope;
    const HorizonResult r = monitor_horizon(log, paper_scene(), pinned, st, 1.0);
    SampledTubeSettings sampling{12, 5};
    sampling.redraw_s = 0.05;
    const TubeTightness t = measure_tightness(log, m, st, r.tubes, sampling);
    EXPECT_GT(t.escapes, 0u) << "zonotope " << zonotope;
  }
}

// A drone 40 % faster than the model says leaves the model's tubes: the check can fail.
TEST(SampledTube, AFasterDroneThanTheModelEscapesTheTubes) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = flight(path);
  const UncertainModel m = drone();
  const HorizonResult r = monitor_horizon(log, paper_scene(), m, closed_loop(), 3.0);
  UncertainModel fast = m;
  LagVelocityModel& l = std::get<LagVelocityModel>(fast.dynamics);
  for (Interval& k : l.k) k = Interval(k.ub() * 1.4, k.ub() * 1.5);
  const TubeTightness t = measure_tightness(log, fast, closed_loop(), r.tubes, {16, 3});
  EXPECT_GT(t.escapes, 0u);
}

// Every hull of `x` equals `y`'s (bit for bit); returns whether some bound of `x`
// differs from `other`'s.
bool expect_same_and_differs(const SampledTube& x, const SampledTube& y, const SampledTube& other) {
  EXPECT_EQ(x.hull.size(), y.hull.size());
  EXPECT_EQ(x.hull.size(), other.hull.size());
  bool differs = false;
  for (std::size_t i = 0; i < x.hull.size() && i < y.hull.size() && i < other.hull.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(x.hull[i][k].lb(), y.hull[i][k].lb());
      EXPECT_EQ(x.hull[i][k].ub(), y.hull[i][k].ub());
      differs = differs || x.hull[i][k].lb() != other.hull[i][k].lb() || x.hull[i][k].ub() != other.hull[i][k].ub();
    }
  }
  return differs;
}

TEST(SampledTube, TheSameSeedGivesTheSameFigures) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = flight(path);
  const UncertainModel m = drone();
  const MonitorSettings st = closed_loop();
  const SampledTube a = sample_closed_loop_tube(log, m, st, 500, 600, 8, 11);
  const SampledTube b = sample_closed_loop_tube(log, m, st, 500, 600, 8, 11);
  const SampledTube c = sample_closed_loop_tube(log, m, st, 500, 600, 8, 12);
  ASSERT_EQ(a.hull.size(), 100u);
  EXPECT_TRUE(expect_same_and_differs(a, b, c));
  // With the latency and the disturbance redrawn: the same seed and period give
  // the same hulls, and they differ from the constant flights'.
  const SampledTube d = sample_closed_loop_tube(log, m, st, 500, 600, 8, 11, 0.05);
  const SampledTube e = sample_closed_loop_tube(log, m, st, 500, 600, 8, 11, 0.05);
  EXPECT_TRUE(expect_same_and_differs(d, e, a));
}

TEST(SampledTube, RefusesWhatItCannotSample) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = flight(path);
  MonitorSettings st = closed_loop();
  EXPECT_THROW(sample_closed_loop_tube(log, model_by_name("paper"), st, 500, 600, 8, 1), SettingError);
  EXPECT_THROW(sample_closed_loop_tube(log, drone(), st, 500, 600, 0, 1), SettingError);
  EXPECT_THROW(sample_closed_loop_tube(log, drone(), st, 600, 500, 8, 1), SettingError);
  EXPECT_THROW(sample_closed_loop_tube(log, drone(), st, 500, 600, 8, 1, -0.1), SettingError);
  EXPECT_THROW(sample_closed_loop_tube(log, drone(), st, 500, 600, 8, 1, std::nan("")), SettingError);
  st.closed_loop.ki = 0.1;
  EXPECT_THROW(sample_closed_loop_tube(log, drone(), st, 500, 600, 8, 1), SettingError);
}

}  // namespace
}  // namespace tubewatch
