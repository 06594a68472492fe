// Soundness by sampling: random true flights of each model (random parameters,
// per sample or constant, random bounded sensor noise, random initial
// velocities for the lag model), simulated by an independent long-double
// integrator (synthetic_flight.hpp), monitored with a tube from every
// measurement (stride 1): the truth must be inside every tube box at every
// compared time and inside the over-step set in the middle of every step.
// An escape is a distance beyond the simulator's own rounding error (1e-12 m
// for the exact affine simulation, 1e-9 m for the RK4 sub-steps of the lag model).
// The default run checks a few thousand tube-trajectories per model; the Long
// suite >= 10^5 per mode and model.
#include <gtest/gtest.h>

#include <random>

#include "synthetic_flight.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/monitor.hpp"

namespace tubewatch {
namespace {

UncertainModel lag_model(ParameterVariation v) {
  UncertainModel m;
  m.name = "lag-test";
  LagVelocityModel l;
  l.k = {Interval(0.4, 0.55), Interval(0.4, 0.55), Interval(0.15, 0.25)};
  l.tau = {Interval(0.3, 0.8), Interval(0.3, 0.8), Interval(0.3, 0.8)};
  l.beta_v = {Interval(-0.1, 0.1), Interval(-0.1, 0.1), Interval(-0.05, 0.05)};
  l.v_max = {1.5, 1.5, 1.5};
  m.dynamics = l;
  m.variation = v;
  return m;
}

UncertainModel coupled_affine(ParameterVariation v) {
  UncertainModel m;
  m.name = "coupled";
  AffineVelocityModel a;
  a.diagonal = false;
  a.alpha = {{{Interval(0.3, 0.6), Interval(-0.1, 0.1), Interval(0.0)},
              {Interval(-0.1, 0.1), Interval(0.3, 0.6), Interval(0.0)},
              {Interval(0.0), Interval(0.0), Interval(0.1, 0.3)}}};
  a.beta = {Interval(-0.05, 0.05), Interval(-0.05, 0.05), Interval(-0.02, 0.03)};
  m.dynamics = a;
  m.variation = v;
  return m;
}

struct Count {
  std::size_t tubes = 0, escapes = 0;
};

Count check_flights(const UncertainModel& m, std::size_t flights, std::size_t samples,
                    double horizon, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Scene scene;
  scene.arena = {{-50, -50, -50}, {50, 50, 50}};
  const double tol = m.is_lag() ? 1e-9 : 1e-12;
  Count c;
  for (std::size_t f = 0; f < flights; ++f) {
    const double r = (f % 2 == 0) ? 0.002 : 0.02;
    const test::TrueFlight fl = test::random_flight(m, samples, r, rng);
    MonitorSettings st;
    st.sensor_box_m = r;
    st.stride = 1;
    const HorizonResult h = monitor_horizon(fl.log, scene, m, st, horizon);
    for (const MonitoredTube& t : h.tubes) {
      ++c.tubes;
      bool escaped = false;
      for (std::size_t k = 0; k < t.steps.size(); ++k) {
        const std::size_t j = t.start_sample + k + 1;  // the step ends at sample j
        for (std::size_t i = 0; i < 3; ++i) {
          const Interval end = t.steps[k].at_end[i].inflate(tol);
          const Interval over = t.steps[k].over_step[i].inflate(tol);
          if (!end.contains(static_cast<double>(fl.truth[j][i]))) escaped = true;
          if (!over.contains(static_cast<double>(fl.truth_mid[j - 1][i]))) escaped = true;
        }
      }
      if (escaped) ++c.escapes;
    }
  }
  return c;
}

struct Case {
  const char* name;
  UncertainModel model;
};

std::vector<Case> cases() {
  UncertainModel paper_const = paper_model();
  paper_const.variation = ParameterVariation::kConstant;
  return {{"paper", paper_model()},
          {"paper-constant", paper_const},
          {"coupled-per-sample", coupled_affine(ParameterVariation::kPerSample)},
          {"coupled-constant", coupled_affine(ParameterVariation::kConstant)},
          {"lag-per-sample", lag_model(ParameterVariation::kPerSample)},
          {"lag-constant", lag_model(ParameterVariation::kConstant)}};
}

TEST(MonitorSoundness, OpenLoopTubesContainSampledTrajectories) {
  std::uint64_t seed = 1000;
  for (const Case& c : cases()) {
    const Count n = check_flights(c.model, 6, 120, 0.4, seed++);
    EXPECT_GE(n.tubes, 600u) << c.name;
    EXPECT_EQ(n.escapes, 0u) << c.name;
  }
}

TEST(MonitorSoundnessLong, OpenLoopTubesContainSampledTrajectories) {
  std::uint64_t seed = 5000;
  for (const Case& c : cases()) {
    const Count n = check_flights(c.model, 500, 220, 0.6, seed++);
    EXPECT_GE(n.tubes, 100000u) << c.name;
    EXPECT_EQ(n.escapes, 0u) << c.name;
  }
}

// Closed loop: the controller flies a random path; tubes from every measurement
// (control ticks at the logged samples). The truth at each tick end must be in
// the tube's box, the truth in the middle of a tick in the set over the tick.
Count check_closed_loop(const UncertainModel& m, double ki, std::size_t flights, std::size_t samples,
                        double horizon, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> P(-1.0, 1.0);
  Scene scene;
  scene.arena = {{-50, -50, -50}, {50, 50, 50}};
  const double tol = m.is_lag() ? 1e-9 : 1e-12;
  PiSettings pi;
  pi.kp = 1.8;
  pi.ki = ki;
  pi.saturation = 0.8;
  pi.reach_margin = 0.2;
  pi.final_margin = 0.2;
  pi.intermediate_spacing = 0.0;
  Count c;
  for (std::size_t f = 0; f < flights; ++f) {
    // Way points 0.25-0.4 m apart so that switches (and branches) happen often.
    std::vector<Vec3> path{{0.0, 0.0, 1.0}};
    for (int i = 0; i < 12; ++i) {
      Vec3 d{P(rng), P(rng), 0.3 * P(rng)};
      d = (0.25 + 0.15 * std::fabs(P(rng))) / norm(d) * d;
      path.push_back(path.back() + d);
    }
    const double r = (f % 2 == 0) ? 0.002 : 0.01;
    const test::TrueFlight fl = test::random_closed_loop_flight(m, path, pi, samples, r, rng);
    MonitorSettings st;
    st.mode = MonitorMode::kClosedLoop;
    st.sensor_box_m = r;
    st.stride = 1;
    st.closed_loop.kp = pi.kp;
    st.closed_loop.ki = pi.ki;
    st.closed_loop.saturation = pi.saturation;
    st.closed_loop.reach_margin = pi.reach_margin;
    st.closed_loop.final_margin = pi.final_margin;
    st.closed_loop.control_rate_hz = 0.0;
    if (fl.log.samples.size() < 3) continue;
    const HorizonResult h = monitor_horizon(fl.log, scene, m, st, horizon);
    for (const MonitoredTube& t : h.tubes) {
      ++c.tubes;
      bool escaped = false;
      for (std::size_t k = 0; k < t.steps.size(); ++k) {
        const std::size_t j = t.start_sample + k + 1;
        for (std::size_t i = 0; i < 3; ++i) {
          if (!t.steps[k].at_end[i].inflate(tol).contains(static_cast<double>(fl.truth[j][i]))) escaped = true;
          if (!t.steps[k].over_step[i].inflate(tol).contains(static_cast<double>(fl.truth_mid[j - 1][i]))) {
            escaped = true;
          }
        }
      }
      if (escaped) ++c.escapes;
    }
  }
  return c;
}

TEST(MonitorSoundness, ClosedLoopTubesContainSampledTrajectories) {
  std::uint64_t seed = 2000;
  for (const Case& c : cases()) {
    for (double ki : {0.0, 0.02}) {
      const Count n = check_closed_loop(c.model, ki, 4, 150, 0.4, seed++);
      EXPECT_GE(n.tubes, 400u) << c.name << " ki " << ki;
      EXPECT_EQ(n.escapes, 0u) << c.name << " ki " << ki;
    }
  }
}

TEST(MonitorSoundnessLong, ClosedLoopTubesContainSampledTrajectories) {
  std::uint64_t seed = 9000;
  for (const Case& c : cases()) {
    for (double ki : {0.0, 0.02}) {
      const Count n = check_closed_loop(c.model, ki, 250, 220, 0.5, seed++);
      EXPECT_GE(n.tubes, 50000u) << c.name << " ki " << ki;
      EXPECT_EQ(n.escapes, 0u) << c.name << " ki " << ki;
    }
  }
}

// A branch that switches way point is cut to the box the switch test leaves:
// the measurement was within the margin of the old target, the position within
// the sensor box of the measurement. The branch that did not switch keeps its
// box. (The sampled flights above check that the cut keeps every trajectory.)
TEST(MonitorSoundness, ASwitchedBranchIsCutToTheReachBox) {
  for (const Case& c : cases()) {
    ClosedLoopRoute route;
    route.path = {{0.0, 0.0, 1.0}, {1.0, 0.0, 1.0}, {2.0, 0.0, 1.0}};
    route.pi.kp = 1.8;
    route.pi.saturation = 0.8;
    route.pi.reach_margin = 0.2;
    route.pi.final_margin = 0.2;
    route.pi.intermediate_spacing = 0.0;
    const double r = 0.005;
    ClosedLoopStepper stepper(c.model, route, r, 8);
    const PositionBox start{Interval(0.6, 1.4), Interval(-0.001, 0.001), Interval(0.999, 1.001)};
    const TrackerState at_wp1 = initial_tracker_state(route.path, route.pi);
    ASSERT_EQ(at_wp1.planned_index, 1u) << c.name;
    stepper.reset(OpenLoopPropagator(c.model, start, {Interval(0.0), Interval(0.0), Interval(0.0)}),
                  PiState<Interval>{}, at_wp1);
    stepper.advance(Interval(0.01), true);
    ASSERT_EQ(stepper.branches(), 2u) << c.name;
    bool saw_switched = false;
    for (std::size_t b = 0; b < stepper.branches(); ++b) {
      const PositionBox w = stepper.branch_position(b);
      if (stepper.branch_tracker(b).planned_index == 2) {
        saw_switched = true;
        // 0.2 m margin + 5 mm noise, plus what one 10 ms tick can move (< 0.03 m).
        EXPECT_GT(w[0].lb(), 1.0 - 0.2 - r - 0.03) << c.name;
        EXPECT_LT(w[0].ub(), 1.0 + 0.2 + r + 0.03) << c.name;
      } else {
        EXPECT_LT(w[0].lb(), 0.65) << c.name;
        EXPECT_GT(w[0].ub(), 1.35) << c.name;
      }
    }
    EXPECT_TRUE(saw_switched) << c.name;
  }
}

TEST(MonitorSoundness, AWrongModelIsCaught) {
  // The oracle can fail: trajectories of a faster model escape the paper tube.
  std::mt19937_64 rng(77);
  UncertainModel fast = paper_model();
  std::get<AffineVelocityModel>(fast.dynamics).alpha[0][0] = Interval(1.5, 2.0);
  const test::TrueFlight fl = test::random_flight(fast, 200, 0.002, rng);
  Scene scene;
  scene.arena = {{-50, -50, -50}, {50, 50, 50}};
  MonitorSettings st;
  st.sensor_box_m = 0.002;
  const HorizonResult h = monitor_horizon(fl.log, scene, paper_model(), st, 1.0);
  EXPECT_LT(h.scores.c_sub, 1.0);
}

}  // namespace
}  // namespace tubewatch
