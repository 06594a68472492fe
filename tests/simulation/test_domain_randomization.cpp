// Domain randomisation: the same seed gives the same draw, other seeds other draws,
// every draw stays inside its range, bad ranges are refused by name, and a randomised
// flight is another flight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "tubewatch/core/error.hpp"
#include "tubewatch/simulation/domain_randomization.hpp"
#include "tubewatch/simulation/flight_simulator.hpp"

namespace tubewatch {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<double> as_vector(const DrawnParameters& p) {
  return {p.gain[0], p.gain[1], p.gain[2], p.tau[0],  p.tau[1], p.tau[2],
          p.latency_s, p.yaw_offset_deg, p.wind_steady_max_mps, p.wind_gust_max_mps, p.mocap_noise_m};
}

TEST(DomainRandomization, TheSameSeedGivesTheSameDraw) {
  const SimulatorSettings base;
  for (std::uint64_t seed : {0ull, 1ull, 7ull, 123456789ull, ~0ull}) {
    const DrawnParameters a = drawn_parameters(randomize_settings(base, seed));
    const DrawnParameters b = drawn_parameters(randomize_settings(base, seed));
    EXPECT_EQ(as_vector(a), as_vector(b)) << seed;  // bit for bit
  }
}

TEST(DomainRandomization, OtherSeedsGiveOtherDrawsInEveryParameter) {
  const SimulatorSettings base;
  std::vector<std::set<double>> values(11);
  const int n = 200;
  for (int seed = 1; seed <= n; ++seed) {
    const std::vector<double> v =
        as_vector(drawn_parameters(randomize_settings(base, static_cast<std::uint64_t>(seed))));
    for (std::size_t i = 0; i < v.size(); ++i) values[i].insert(v[i]);
  }
  // Every parameter takes a distinct value for each seed (continuous draws).
  for (std::size_t i = 0; i < values.size(); ++i) EXPECT_EQ(values[i].size(), static_cast<std::size_t>(n)) << i;
}

TEST(DomainRandomization, DrawsAreIndependentOfEachOther) {
  // Per-axis factors come from separate streams: the three gain factors are not equal,
  // nor are the gain and the tau factor of one axis.
  const SimulatorSettings base;
  const SimulatorSettings s = randomize_settings(base, 5);
  double g[3], t[3];
  for (std::size_t a = 0; a < 3; ++a) {
    g[a] = s.dynamics.axes[a].gain / base.dynamics.axes[a].gain;
    t[a] = s.dynamics.axes[a].tau / base.dynamics.axes[a].tau;
  }
  EXPECT_NE(g[0], g[1]);
  EXPECT_NE(g[1], g[2]);
  EXPECT_NE(g[0], t[0]);
  EXPECT_NE(s.wind.steady_max / base.wind.steady_max, s.wind.gust_max / base.wind.gust_max);
}

TEST(DomainRandomization, EveryDrawLiesInItsRangeOverManySeeds) {
  const SimulatorSettings base;
  const DomainRandomization r;
  // The sample covers each range: its extremes come near both ends.
  std::vector<double> lo(11, 1e300), hi(11, -1e300);
  const int n = 5000;
  for (int seed = 0; seed < n; ++seed) {
    const SimulatorSettings s = randomize_settings(base, static_cast<std::uint64_t>(seed), r);
    ASSERT_NO_THROW(validate(s));
    std::vector<double> u;  // each draw as a fraction of its range
    for (std::size_t a = 0; a < 3; ++a) {
      const AxisDynamics& b = base.dynamics.axes[a];
      const AxisDynamics& x = s.dynamics.axes[a];
      ASSERT_GE(x.gain, b.gain * r.gain_scale.min);
      ASSERT_LE(x.gain, b.gain * r.gain_scale.max);
      ASSERT_GE(x.tau, b.tau * r.tau_scale.min);
      ASSERT_LE(x.tau, b.tau * r.tau_scale.max);
      ASSERT_EQ(x.order, b.order);
      ASSERT_EQ(x.zeta, b.zeta);
      u.push_back((x.gain / b.gain - r.gain_scale.min) / (r.gain_scale.max - r.gain_scale.min));
      u.push_back((x.tau / b.tau - r.tau_scale.min) / (r.tau_scale.max - r.tau_scale.min));
    }
    ASSERT_GE(s.dynamics.latency_s, r.latency_s.min);
    ASSERT_LE(s.dynamics.latency_s, r.latency_s.max);
    const double dyaw = (s.dynamics.yaw_offset_rad - base.dynamics.yaw_offset_rad) / kDeg;
    ASSERT_GE(dyaw, r.yaw_offset_delta_deg.min - 1e-9);
    ASSERT_LE(dyaw, r.yaw_offset_delta_deg.max + 1e-9);
    ASSERT_GE(s.wind.steady_max, base.wind.steady_max * r.wind_steady_scale.min);
    ASSERT_LE(s.wind.steady_max, base.wind.steady_max * r.wind_steady_scale.max);
    ASSERT_GE(s.wind.gust_max, base.wind.gust_max * r.wind_gust_scale.min);
    ASSERT_LE(s.wind.gust_max, base.wind.gust_max * r.wind_gust_scale.max);
    ASSERT_GE(s.mocap.noise, r.mocap_noise_m.min);
    ASSERT_LE(s.mocap.noise, r.mocap_noise_m.max);
    // What is not randomised is the base's.
    ASSERT_EQ(s.dynamics.drag, base.dynamics.drag);
    ASSERT_EQ(s.wind.gust_rate_hz, base.wind.gust_rate_hz);
    ASSERT_EQ(s.wind.gust_duration_s, base.wind.gust_duration_s);
    ASSERT_EQ(s.wind.vertical_scale, base.wind.vertical_scale);
    ASSERT_EQ(s.mocap.rate_hz, base.mocap.rate_hz);
    ASSERT_EQ(s.mocap.drop_probability, base.mocap.drop_probability);
    ASSERT_EQ(s.integration_step_s, base.integration_step_s);
    ASSERT_EQ(s.max_duration_s, base.max_duration_s);
    ASSERT_EQ(s.seed, base.seed);
    u.push_back((s.dynamics.latency_s - r.latency_s.min) / (r.latency_s.max - r.latency_s.min));
    u.push_back((dyaw - r.yaw_offset_delta_deg.min) / (r.yaw_offset_delta_deg.max - r.yaw_offset_delta_deg.min));
    u.push_back((s.wind.steady_max / base.wind.steady_max - r.wind_steady_scale.min) /
                (r.wind_steady_scale.max - r.wind_steady_scale.min));
    u.push_back((s.wind.gust_max / base.wind.gust_max - r.wind_gust_scale.min) /
                (r.wind_gust_scale.max - r.wind_gust_scale.min));
    u.push_back((s.mocap.noise - r.mocap_noise_m.min) / (r.mocap_noise_m.max - r.mocap_noise_m.min));
    for (std::size_t i = 0; i < u.size(); ++i) {
      lo[i] = std::min(lo[i], u[i]);
      hi[i] = std::max(hi[i], u[i]);
    }
  }
  // Uniform: with 5000 draws the extremes are within 0.01 of the ends (a miss has
  // probability 0.99^5000 ~ 1e-22 per end).
  for (std::size_t i = 0; i < lo.size(); ++i) {
    EXPECT_LT(lo[i], 0.01) << i;
    EXPECT_GT(hi[i], 0.99) << i;
  }
}

TEST(DomainRandomization, DefaultRangesAreTheDocumentedOnes) {
  const DomainRandomization r;
  EXPECT_EQ(r.gain_scale.min, 0.8);
  EXPECT_EQ(r.gain_scale.max, 1.2);
  EXPECT_EQ(r.tau_scale.min, 0.75);
  EXPECT_EQ(r.tau_scale.max, 1.25);
  EXPECT_EQ(r.latency_s.min, 0.20);
  EXPECT_EQ(r.latency_s.max, 0.40);
  EXPECT_EQ(r.yaw_offset_delta_deg.min, -10.0);
  EXPECT_EQ(r.yaw_offset_delta_deg.max, 10.0);
  EXPECT_EQ(r.wind_steady_scale.min, 0.5);
  EXPECT_EQ(r.wind_gust_scale.max, 1.5);
  EXPECT_EQ(r.mocap_noise_m.min, 0.001);
  EXPECT_EQ(r.mocap_noise_m.max, 0.003);
  EXPECT_NO_THROW(validate(r));
}

TEST(DomainRandomization, ADegenerateRangeGivesItsValue) {
  DomainRandomization r;
  r.latency_s = {0.25, 0.25};
  r.mocap_noise_m = {0.0, 0.0};
  r.gain_scale = {1.0, 1.0};
  const SimulatorSettings base;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const SimulatorSettings s = randomize_settings(base, seed, r);
    EXPECT_EQ(s.dynamics.latency_s, 0.25);
    EXPECT_EQ(s.mocap.noise, 0.0);
    for (std::size_t a = 0; a < 3; ++a) EXPECT_EQ(s.dynamics.axes[a].gain, base.dynamics.axes[a].gain);
  }
}

TEST(DomainRandomization, DrawsAroundTheGivenBase) {
  SimulatorSettings base;
  base.dynamics.axes[0].gain = 2.0;
  base.wind.steady_max = 1.0;
  base.dynamics.yaw_offset_rad = 0.0;
  const SimulatorSettings s = randomize_settings(base, 3);
  EXPECT_GE(s.dynamics.axes[0].gain, 1.6);
  EXPECT_LE(s.dynamics.axes[0].gain, 2.4);
  EXPECT_GE(s.wind.steady_max, 0.5);
  EXPECT_LE(s.wind.steady_max, 1.5);
  EXPECT_LE(std::fabs(s.dynamics.yaw_offset_rad), 10.0 * kDeg + 1e-12);
}

// The message names the field.
void expect_refused(const DomainRandomization& r, const std::string& field) {
  try {
    validate(r);
    ADD_FAILURE() << "accepted: " << field;
  } catch (const SettingError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
  EXPECT_THROW(randomize_settings(SimulatorSettings{}, 1, r), SettingError) << field;
}

TEST(DomainRandomization, BadRangesAreRefusedByName) {
  DomainRandomization r;
  r.gain_scale = {1.3, 1.2};
  expect_refused(r, "gain_scale.min");
  r = {};
  r.tau_scale = {0.0, 1.0};  // tau must stay > 0
  expect_refused(r, "tau_scale.min");
  r = {};
  r.tau_scale = {1.2, 0.9};
  expect_refused(r, "tau_scale.min");
  r = {};
  r.latency_s = {-0.1, 0.3};
  expect_refused(r, "latency_s.min");
  r = {};
  r.latency_s = {0.4, 0.2};
  expect_refused(r, "latency_s.min");
  r = {};
  r.yaw_offset_delta_deg = {5.0, -5.0};
  expect_refused(r, "yaw_offset_delta_deg.min");
  r = {};
  r.yaw_offset_delta_deg = {-10.0, 200.0};
  expect_refused(r, "yaw_offset_delta_deg.max");
  r = {};
  r.wind_steady_scale = {-0.5, 1.5};
  expect_refused(r, "wind_steady_scale.min");
  r = {};
  r.wind_gust_scale = {0.5, -1.0};
  expect_refused(r, "wind_gust_scale.max");
  r = {};
  r.mocap_noise_m = {0.001, -0.003};
  expect_refused(r, "mocap_noise_m.max");
  r = {};
  r.mocap_noise_m = {0.001, std::nan("")};
  expect_refused(r, "mocap_noise_m.max");
  r = {};
  r.gain_scale = {0.8, INFINITY};
  expect_refused(r, "gain_scale.max");
  // A signed yaw delta is fine; one that takes the yaw beyond pi is refused by the
  // simulator's own check, naming its field.
  r = {};
  r.yaw_offset_delta_deg = {-10.0, -5.0};
  EXPECT_NO_THROW(validate(r));
  SimulatorSettings base;
  base.dynamics.yaw_offset_rad = 3.1;
  r.yaw_offset_delta_deg = {20.0, 30.0};
  try {
    randomize_settings(base, 1, r);
    ADD_FAILURE() << "a yaw beyond pi was accepted";
  } catch (const SettingError& e) {
    EXPECT_NE(std::string(e.what()).find("yaw_offset_rad"), std::string::npos) << e.what();
  }
}

TEST(DomainRandomization, DrawnParametersReadTheSettings) {
  const SimulatorSettings base;
  const DrawnParameters p = drawn_parameters(base);
  EXPECT_EQ(p.gain[1], 0.34);
  EXPECT_EQ(p.tau[2], 0.30);
  EXPECT_EQ(p.latency_s, 0.29);
  EXPECT_NEAR(p.yaw_offset_deg, 16.87, 0.01);
  EXPECT_EQ(p.wind_steady_max_mps, 0.10);
  EXPECT_EQ(p.wind_gust_max_mps, 0.16);
  EXPECT_EQ(p.mocap_noise_m, 0.002);
  EXPECT_EQ(to_string(p),
            "gain 0.650/0.340/0.190 tau 0.650/0.600/0.300 s latency 0.290 s yaw 16.9 deg "
            "wind 0.100+0.160 m/s noise 2.00 mm");
}

TEST(DomainRandomization, ARandomisedFlightDiffersFromTheDefaultOne) {
  const std::vector<Vec3> path{{-0.8, 0.8, 1.0}, {0.6, 0.7, 1.2}, {0.8, -0.6, 1.3}, {-0.917, -0.92, 1.0}};
  const PiSettings pi;
  SimulatorSettings base;
  base.seed = 4;
  const SimulatedFlight plain = simulate_flight(path, pi, base);
  const SimulatorSettings drawn = randomize_settings(base, 4);
  const SimulatedFlight a = simulate_flight(path, pi, drawn);
  const SimulatedFlight b = simulate_flight(path, pi, randomize_settings(base, 4));
  ASSERT_TRUE(plain.reached_goal);
  ASSERT_TRUE(a.reached_goal);
  // Deterministic: the same draw flies the same flight, bit for bit.
  ASSERT_EQ(a.log.samples.size(), b.log.samples.size());
  for (std::size_t i = 0; i < a.log.samples.size(); ++i) {
    ASSERT_EQ(a.log.samples[i].position, b.log.samples[i].position) << i;
    ASSERT_EQ(a.log.samples[i].truth, b.log.samples[i].truth) << i;
  }
  // Another drone: the true trajectory departs from the default one.
  const std::size_t n = std::min(plain.log.samples.size(), a.log.samples.size());
  double max_gap = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    max_gap = std::max(max_gap, distance(*plain.log.samples[i].truth, *a.log.samples[i].truth));
  }
  EXPECT_GT(max_gap, 0.01);
  EXPECT_NE(plain.log.samples.size(), a.log.samples.size());
}

}  // namespace
}  // namespace tubewatch
