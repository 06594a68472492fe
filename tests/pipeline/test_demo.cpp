// The demo tells the truth both ways (issue 12, item 6), as far as it holds
// today: on the held-out validation flight the drone model identified on the
// training flight keeps its 1 s guarantee (c_cap = c_sub = 1); the true flight
// never enters an inflated margin; and the deliberately unsafe path, with a way
// point inside an obstacle's inflated margin, is flagged at 1 s with that
// obstacle. What does not hold yet is asserted as it is, so that a change is
// noticed: the 1 s tube of the safe flight still touches the inflated wall.
#include <gtest/gtest.h>

#include <filesystem>

#include "tubewatch/pipeline/demo.hpp"

namespace tubewatch {
namespace {

TEST(Demo, TheSafeFlightHoldsAt1sAndTheUnsafeOneIsFlagged) {
  DemoSettings s;
  s.seed = 1;
  s.horizons_s = {1.0, 3.0};
  s.report_dir = std::filesystem::temp_directory_path() / "tubewatch_test_demo";
  const DemoResult r = run_demo(s);

  EXPECT_EQ(r.identified.training.c_sub, 1.0);  // proved on the training flight
  ASSERT_EQ(r.open_loop.horizons.size(), 2u);
  const HorizonResult& open1 = r.open_loop.horizons[0];
  const HorizonResult& closed1 = r.closed_loop.horizons[0];
  EXPECT_GT(open1.scores.comparisons, 10000u);
  EXPECT_EQ(open1.scores.c_cap, 1.0);  // held out: the validation flight
  EXPECT_EQ(open1.scores.c_sub, 1.0);
  EXPECT_EQ(closed1.scores.c_sub, 1.0);
  EXPECT_LT(open1.scores.mean_width_m, 0.2);
  // Held out at 3 s too, in both modes (the airframe intervals span the fits
  // without each block; fitted on the whole flight alone they missed 4.7 % here).
  EXPECT_EQ(r.open_loop.horizons[1].scores.c_sub, 1.0);
  EXPECT_EQ(r.closed_loop.horizons[1].scores.c_sub, 1.0);
  // The true flight stays out of every inflated margin...
  EXPECT_GT(r.validation_clearance_m, r.scene.inflation);

  // ...and the unsafe one is flagged at 1 s, open loop on the obstacle whose
  // margin it enters, closed loop on some obstacle.
  ASSERT_TRUE(r.unsafe.has_value());
  EXPECT_LT(r.unsafe->waypoint_clearance_m, r.scene.inflation);
  ASSERT_EQ(r.unsafe->monitored.horizons.size(), 4u);
  const HorizonResult& u1 = r.unsafe->monitored.horizons[0];
  EXPECT_EQ(u1.horizon_s, 1.0);
  EXPECT_EQ(u1.mode, MonitorMode::kOpenLoop);
  EXPECT_TRUE(u1.collision);
  EXPECT_EQ(u1.first_collision_obstacle, r.unsafe->obstacle);
  EXPECT_EQ(u1.scores.c_sub, 1.0);
  const HorizonResult& uc1 = r.unsafe->monitored.horizons[2];
  EXPECT_EQ(uc1.mode, MonitorMode::kClosedLoop);
  EXPECT_TRUE(uc1.collision);

  // Not yet the truth: the safe flight's 1 s open-loop tubes touch the inflated
  // wall by a few centimetres, and the closed loop's (0.5 m wide: the latency
  // spans 0.26-0.54 s on this short flight) enter the operator box (issue 12:
  // tighter tubes). When this starts failing, the demo got better: turn it into
  // EXPECT_FALSE.
  EXPECT_TRUE(open1.collision);
  EXPECT_LT(open1.max_depth_m, 0.06);
  EXPECT_TRUE(closed1.collision);
}

}  // namespace
}  // namespace tubewatch
