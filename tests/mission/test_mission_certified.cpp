// The certified mission (MissionSettings::certify, mission --certify): in the U2IS
// arena, with a simulated drone inside the model's class (the model's airframe
// exactly, a latency inside its interval, no wind, uniform mocap noise within the
// sensor box), every plan is certified before it is flown and the drone reaches
// the goal without contact and without an alarm, for seeds 1..5; and a scene
// where nothing can be certified holds and lands with the reason.
#include <gtest/gtest.h>

#include <string>

#include "tubewatch/core/error.hpp"
#include "tubewatch/mission/mission.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/scene/default_scene.hpp"

namespace tubewatch {
namespace {

// The drone model identified on command.txt with its airframe at the intervals'
// midpoints, the latency within [0.27, 0.29] s, +-1 mm/s^2 and a 1 mm sensor box.
UncertainModel narrow_model() {
  UncertainModel m = load_model(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml");
  LagVelocityModel& l = std::get<LagVelocityModel>(m.dynamics);
  for (std::size_t i = 0; i < 3; ++i) {
    l.k[i] = Interval(l.k[i].mid());
    l.tau[i] = Interval(l.tau[i].mid());
    l.beta_v[i] = Interval(-0.001, 0.001);
  }
  l.latency = Interval(0.27, 0.29);
  l.heading = Interval(l.heading.mid());
  m.sensor_box_m = 0.001;
  return m;
}

// The simulated drone the model describes: its gains, lags and heading, a
// first-order lag, a latency of 0.28 s, no drag or wind, and the mocap's noise
// uniform within the sensor box, no dropped frame.
MissionSettings inside_the_model(const UncertainModel& m, std::uint64_t seed) {
  MissionSettings st;
  st.seed = seed;
  st.certify = true;
  st.pi.intermediate_spacing = 0.0;
  const LagVelocityModel& l = m.lag();
  for (std::size_t i = 0; i < 3; ++i) {
    st.sim.dynamics.axes[i].gain = l.k[i].lb();
    st.sim.dynamics.axes[i].tau = l.tau[i].lb();
    st.sim.dynamics.axes[i].order = 1;
  }
  st.sim.dynamics.latency_s = 0.28;
  st.sim.dynamics.yaw_offset_rad = l.heading.lb();
  st.sim.dynamics.drag = 0.0;
  st.sim.wind.steady_max = 0.0;
  st.sim.wind.gust_max = 0.0;
  st.sim.mocap.noise = 0.001;
  st.sim.mocap.drop_probability = 0.0;
  st.tree.stop_at_first_solution = true;
  return st;
}

std::size_t count(const MissionResult& r, const std::string& kind) {
  std::size_t n = 0;
  for (const MissionEvent& e : r.events) n += e.kind == kind;
  return n;
}

TEST(MissionCertified, ReachesTheGoalWithoutContactOrAlarmForSeeds1To5) {
  const UncertainModel m = narrow_model();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const MissionResult r = run_mission(u2is_scene(), m, inside_the_model(m, seed));
    std::string log;
    for (const MissionEvent& e : r.events) log += "  " + std::to_string(e.t) + " " + e.kind + ": " + e.detail + "\n";
    EXPECT_TRUE(r.reached_goal) << "seed " << seed << "\n" << log;
    EXPECT_EQ(r.collisions, 0u) << "seed " << seed;
    EXPECT_EQ(r.alarms, 0u) << "seed " << seed << "\n" << log;
    EXPECT_EQ(count(r, "model-failure"), 0u) << "seed " << seed << "\n" << log;
    ASSERT_GE(r.events.size(), 1u);
    EXPECT_EQ(r.events.front().kind, "plan") << log;
    EXPECT_NE(r.events.front().detail.find("certified"), std::string::npos) << log;
    if (seed == 1) std::printf("seed 1:\n%s", log.c_str());
  }
}

TEST(MissionCertified, NothingCertifiedHoldsAndLandsWithTheReason) {
  // The model as identified: its tubes are too wide for any certificate in the
  // U2IS arena (docs/certification.md), so the drone never flies.
  const UncertainModel identified =
      load_model(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml");
  MissionSettings st = inside_the_model(narrow_model(), 1);
  st.tree.max_iterations = 20;
  const MissionResult r = run_mission(u2is_scene(), identified, st);
  EXPECT_FALSE(r.reached_goal);
  EXPECT_TRUE(r.no_safe_plan);
  ASSERT_GE(r.events.size(), 3u);
  EXPECT_EQ(r.events.front().kind, "no-safe-plan");
  EXPECT_NE(r.events.front().detail.find("no certified plan"), std::string::npos) << r.events.front().detail;
  EXPECT_EQ(r.events.back().kind, "land");
  EXPECT_EQ(r.plans.size(), 0u);
}

}  // namespace
}  // namespace tubewatch
