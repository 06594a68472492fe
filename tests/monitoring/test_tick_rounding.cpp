// The closed-loop stepper's choice of rounding path (TickRounding,
// closed_loop_stepper.hpp): what each request resolves to on this CPU, and
// that a stepper built after a change uses the new choice with the same tube.
// (That every path gives the reference tubes is test_closed_loop_regression,
// run once per path by ctest.)
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "synthetic_flight.hpp"
#include "tubewatch/arithmetic/embedded_rounding.hpp"
#include "tubewatch/arithmetic/upward_window.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/closed_loop_tube.hpp"
#include "tubewatch/monitoring/obstacle_sets.hpp"

namespace tubewatch {
namespace {

struct RestoreChoice {
  TickRounding saved = tick_rounding_in_use();
  ~RestoreChoice() { set_tick_rounding(saved); }
};

TEST(TickRounding, EachRequestResolvesToAPathThisCpuHas) {
  RestoreChoice restore;
  const bool evex = EmbeddedRounding::kCompiled && EmbeddedRounding::available();
  const bool window = UpwardWindow::kCompiled;

  set_tick_rounding(TickRounding::kBranchless);
  EXPECT_EQ(tick_rounding_in_use(), TickRounding::kBranchless);
  set_tick_rounding(TickRounding::kUpwardWindow);
  EXPECT_EQ(tick_rounding_in_use(), window ? TickRounding::kUpwardWindow : TickRounding::kBranchless);
  set_tick_rounding(TickRounding::kEmbedded);
  EXPECT_EQ(tick_rounding_in_use(), evex ? TickRounding::kEmbedded : TickRounding::kBranchless);
  set_tick_rounding(TickRounding::kAuto);
  EXPECT_EQ(tick_rounding_in_use(), evex     ? TickRounding::kEmbedded
                                    : window ? TickRounding::kUpwardWindow
                                             : TickRounding::kBranchless);
  EXPECT_EQ(std::string(to_string(TickRounding::kEmbedded)), "avx512");
  EXPECT_EQ(std::string(to_string(TickRounding::kUpwardWindow)), "mxcsr");
  EXPECT_EQ(std::string(to_string(TickRounding::kBranchless)), "branchless");
  EXPECT_EQ(std::string(to_string(TickRounding::kAuto)), "auto");
}

// The same closed-loop tubes whichever path the steppers were built with.
TEST(TickRounding, EveryPathGivesTheSameTubesOnASimulatedFlight) {
  RestoreChoice restore;
  std::mt19937_64 rng(11);
  std::vector<Vec3> path{{0.0, 0.0, 1.0}};
  for (int i = 0; i < 8; ++i) path.push_back(path.back() + Vec3{0.3, 0.1 * (i % 3) - 0.1, 0.02});
  PiSettings pi;
  pi.kp = 1.8;
  pi.saturation = 0.8;
  pi.reach_margin = 0.2;
  pi.final_margin = 0.15;
  pi.intermediate_spacing = 0.0;
  const FlightLog log = test::random_closed_loop_flight(paper_model(), path, pi, 300, 0.01, rng).log;
  Scene scene;
  scene.arena = {{-3, -3, 0}, {4, 3, 2.5}};
  scene.inflation = 0.05;
  MonitorSettings st;
  st.mode = MonitorMode::kClosedLoop;
  st.sensor_box_m = 0.01;
  st.stride = 3;
  st.keep_steps = true;
  st.closed_loop.kp = pi.kp;
  st.closed_loop.saturation = pi.saturation;
  st.closed_loop.reach_margin = pi.reach_margin;
  st.closed_loop.final_margin = pi.final_margin;
  const ObstacleSets obstacles(scene, scene.inflation);
  std::vector<std::vector<MonitoredTube>> runs;
  for (TickRounding r : {TickRounding::kBranchless, TickRounding::kUpwardWindow, TickRounding::kEmbedded}) {
    set_tick_rounding(r);
    runs.push_back(closed_loop_tubes(log, obstacles, paper_model(), st, 1.0));
  }
  ASSERT_FALSE(runs[0].empty());
  std::size_t boxes = 0;
  for (std::size_t k = 1; k < runs.size(); ++k) {
    ASSERT_EQ(runs[k].size(), runs[0].size());
    for (std::size_t t = 0; t < runs[0].size(); ++t) {
      ASSERT_EQ(runs[k][t].steps.size(), runs[0][t].steps.size());
      for (std::size_t i = 0; i < runs[0][t].steps.size(); ++i) {
        for (std::size_t a = 0; a < 3; ++a) {
          const Interval& x = runs[k][t].steps[i].at_end[a];
          const Interval& y = runs[0][t].steps[i].at_end[a];
          ASSERT_EQ(x.lb(), y.lb()) << "path " << k << " tube " << t << " step " << i;
          ASSERT_EQ(x.ub(), y.ub()) << "path " << k << " tube " << t << " step " << i;
          ++boxes;
        }
      }
    }
  }
  EXPECT_GT(boxes, 1000u);
}

}  // namespace
}  // namespace tubewatch
