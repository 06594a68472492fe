// The certified mission (MissionSettings::certify, mission --certify): in the U2IS
// arena, with a simulated drone inside the model's class (the model's airframe
// exactly, a latency inside its interval, no wind, uniform mocap noise within the
// sensor box), every plan is certified before it is flown and the drone reaches
// the goal without contact and without an alarm, for seeds 1..5; and a scene
// where nothing can be certified holds and lands with the reason.
#include <gtest/gtest.h>

#include <string>

#include "tubewatch/certification/flight_certificate.hpp"
#include "tubewatch/control/path_follower.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/mission/simulated_drone.hpp"
#include "tubewatch/monitoring/online_monitor.hpp"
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

// The start set of a certified replan (mission --certify): the online monitor's
// state in flight. The simulated drone (inside the model) flies a first path with
// the monitor fed at every period; at t = 1.5 s, moving, the monitor's anchor (its
// position and velocity boxes) and the commands it has seen sent are the start set
// of a certificate for a new path from there; the same drone then flies that path,
// and every true position at a period must lie in the new certificate's box.
TEST(MissionCertified, AReplanFromTheMonitorsStateInFlightHolds) {
  const UncertainModel m = narrow_model();
  const MissionSettings st = inside_the_model(m, 7);
  const Scene scene = u2is_scene();
  SimulatorSettings sim = st.sim;
  sim.seed = st.seed;
  SimulatedDrone drone(sim, scene.start, {});
  const double period = st.pi.period();
  OnlineMonitorSettings ms;
  ms.horizon_s = 1.0;
  ms.control_period_s = period;
  ms.sensor_box_m = 0.001;
  const Interval hover(-0.05, 0.05);
  ms.initial_velocity = IntervalVector3{hover, hover, hover};
  ms.initial_commands.push_back({(Interval(0.0) - Interval(m.lag().latency.ub())).lb(), {Interval(0.0), Interval(0.0), Interval(0.0)}});
  const std::vector<Vec3> first{scene.start, {0.4, 0.8, 1.0}};
  const ClosedLoopRoute route{first, st.pi};
  OnlineMonitor monitor(scene, m, route, ms);
  auto follower = std::make_unique<PathFollower>(first, st.pi);
  long long n = 0;
  double t = 0.0;
  Vec3 measured;
  for (; t < 1.5; ++n) {
    t = static_cast<double>(n) * period;
    drone.advance_to(t);
    measured = drone.measure();
    const FollowerOutput o = follower->step(measured);
    drone.send(t, o.command);
    OnlineMeasurement meas{t, measured, o.command, follower->tracker().state(), follower->pi_state()};
    ASSERT_EQ(monitor.update(meas).status, OnlineStatus::kAccepted) << t;
  }
  ASSERT_EQ(monitor.last_measurement_time(), t);
  EXPECT_GT(norm(drone.truth().velocity), 0.2);  // taken over while flying
  CertificateSettings cs;
  cs.zonotope = true;
  cs.sensor_box_m = 0.001;
  cs.start_time_s = t;
  cs.start_box = monitor.anchor().position();
  cs.start_velocity = monitor.anchor().velocity();
  cs.sent_before = monitor.commands_sent();
  const std::vector<Vec3> second{measured, {0.2, 0.1, 1.0}};
  const FlightCertificate c = certify_flight(scene, m, st.pi, second, cs);
  ASSERT_TRUE(c.certified) << c.reason;
  // The same drone flies the new path from the next period on (the command sent at
  // t was the first path's: the certificate's first period uses it).
  follower = std::make_unique<PathFollower>(second, st.pi);
  std::size_t outside = 0, k = 0;
  for (; k < c.steps.size(); ++k) {
    const Vec3 w = drone.truth().position;
    for (int i = 0; i < 3; ++i) outside += !c.steps[k].over[static_cast<std::size_t>(i)].contains(w[i]);
    ++n;
    t = static_cast<double>(n) * period;
    drone.advance_to(t);
    measured = drone.measure();
    const FollowerOutput o = follower->step(measured);
    if (o.finished) break;
    drone.send(t, o.command);
  }
  std::printf("replan at 1.5 s: certified, %zu periods, flight over by %.2f s, %zu coordinates outside\n",
              c.steps.size(), c.flight_time_s, outside);
  EXPECT_EQ(outside, 0u);
  EXPECT_LT(k, c.steps.size());  // the goal reached within the certified flight
  // The hovering drone's start set (|v| <= 0.05 m/s, zero commands) at that state
  // is wrong, and the oracle says so: the truth leaves its tube.
  CertificateSettings wrong = cs;
  wrong.start_velocity.reset();
  wrong.sent_before.reset();
  const FlightCertificate h = certify_flight(scene, m, st.pi, second, wrong);
  std::size_t escaped = 0;
  {
    SimulatedDrone again(sim, scene.start, {});
    PathFollower f1(first, st.pi);
    long long j = 0;
    double tt = 0.0;
    for (; tt < 1.5; ++j) {
      tt = static_cast<double>(j) * period;
      again.advance_to(tt);
      again.send(tt, f1.step(again.measure()).command);
    }
    PathFollower f2(second, st.pi);
    for (std::size_t q = 0; q < h.steps.size(); ++q) {
      const Vec3 w = again.truth().position;
      for (int i = 0; i < 3; ++i) escaped += !h.steps[q].over[static_cast<std::size_t>(i)].contains(w[i]);
      ++j;
      tt = static_cast<double>(j) * period;
      again.advance_to(tt);
      const FollowerOutput o = f2.step(again.measure());
      if (o.finished) break;
      again.send(tt, o.command);
    }
  }
  std::printf("the hovering start set instead: %zu coordinates outside\n", escaped);
  EXPECT_GT(escaped, 0u);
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
