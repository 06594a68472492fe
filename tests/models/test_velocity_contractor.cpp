// The lag model's initial-velocity contractor (lag_velocity_enclosure,
// models/velocity_contractor.hpp) against sampled trajectories of the model itself: the true
// velocity must lie in the enclosure at every sample (zero escapes), the passes of
// the contractor only shrink it, and on the authors' real flight it is far tighter
// than the a priori bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "support/shared_data.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/monitoring/online_monitor.hpp"
#include "tubewatch/models/model_flow.hpp"
#include "tubewatch/models/velocity_contractor.hpp"

namespace tubewatch {
namespace {

LagVelocityModel test_model() {
  LagVelocityModel m;
  m.k = {Interval(0.5, 0.7), Interval(0.3, 0.4), Interval(0.15, 0.25)};
  m.tau = {Interval(0.5, 0.7), Interval(0.4, 0.6), Interval(0.25, 0.35)};
  m.beta_v = {Interval(-0.3, 0.3), Interval(-0.2, 0.25), Interval(-0.1, 0.1)};
  m.v_max = {2.0, 2.0, 2.0};
  return m;
}

// One flight of the model: parameters drawn once per flight (k, tau) and the
// disturbance per sample (a corner a quarter of the time), commands piecewise
// constant, the exact solution of the linear ODE over each sample (long double);
// measurements = truth + uniform noise within +-r. Checks the enclosure at every
// sample against the true velocity. Returns the number of escapes.
std::size_t escapes_on_one_flight(std::mt19937_64& rng, const LagVelocityModel& m, double r, double* width_sum,
                                  std::size_t* checks) {
  std::uniform_real_distribution<double> unit(0.0, 1.0), noise(-r, r), dt_d(0.009, 0.012), du(-0.3, 0.3);
  auto draw = [&](const Interval& x) {
    const double q = unit(rng);
    if (q < 0.125) return x.lb();
    if (q < 0.25) return x.ub();
    return x.lb() + unit(rng) * (x.ub() - x.lb());
  };
  std::array<long double, 3> w{0, 0, 1}, v{}, k{}, tau{};
  std::array<double, 3> u{};
  for (std::size_t i = 0; i < 3; ++i) {
    k[i] = draw(m.k[i]);
    tau[i] = draw(m.tau[i]);
    v[i] = std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
  }
  VelocityHistory h;
  double t = 0.0;
  std::size_t escapes = 0;
  for (int n = 0; n < 600; ++n) {
    const std::array<double, 3> p{static_cast<double>(w[0]) + noise(rng), static_cast<double>(w[1]) + noise(rng),
                                  static_cast<double>(w[2]) + noise(rng)};
    if (n % 15 == 0) {
      for (double& c : u) c = std::clamp(c + du(rng), -0.8, 0.8);
    }
    h.push(t, p, {Interval(u[0]), Interval(u[1]), Interval(u[2])});
    const IntervalVector3 enc = lag_velocity_enclosure(h, r, m);
    for (std::size_t i = 0; i < 3; ++i) {
      // The truth, rounded to the nearest double, inside; allow for that one rounding.
      const double vt = static_cast<double>(v[i]);
      if (!enc[i].inflate(1e-15).contains(vt)) ++escapes;
      *width_sum += enc[i].diam();
      ++*checks;
    }
    const double dt = dt_d(rng);
    for (std::size_t i = 0; i < 3; ++i) {
      const long double beta = draw(m.beta_v[i]);
      const long double e = std::exp(-static_cast<long double>(dt) / tau[i]);
      const long double g = tau[i] * (1 - e);
      const long double vinf = k[i] * u[i] + tau[i] * beta;
      w[i] += g * v[i] + (dt - g) * vinf;
      v[i] = e * v[i] + (1 - e) * vinf;
    }
    t += dt;
  }
  return escapes;
}

// lag_step_coefficients memoises per thread (models/model_flow.cpp): whatever the
// order, the evictions and the collisions in its 512 slots, a query returns the
// very Intervals of the first computation, and they enclose exp(-dt/tau) at
// sampled points (a memo returning a wrong entry would fail one or the other).
TEST(LagVelocity, MemoisedStepCoefficientsAreTheComputedOnes) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> udt(0.008, 0.012), utau(0.1, 1.2), u01(0.0, 1.0);
  struct Query {
    Interval dt, tau;
    LagStepCoefficients c;
  };
  std::vector<Query> q;
  for (int n = 0; n < 3000; ++n) {
    const double d = udt(rng), t = utau(rng);
    const Interval dt(d, d + (n % 3 == 0 ? 0.0 : 1e-6)), tau(t, t * (1.0 + 0.1 * (n % 2)));
    q.push_back({dt, tau, lag_step_coefficients(dt, tau)});
  }
  std::shuffle(q.begin(), q.end(), rng);
  for (const Query& x : q) {
    const LagStepCoefficients c = lag_step_coefficients(x.dt, x.tau);
    EXPECT_TRUE(c.e == x.c.e && c.g == x.c.g && c.rest == x.c.rest);
    const double d = x.dt.lb() + u01(rng) * (x.dt.ub() - x.dt.lb());
    const double t = x.tau.lb() + u01(rng) * (x.tau.ub() - x.tau.lb());
    const long double e = std::exp(-static_cast<long double>(d) / t);
    EXPECT_LE(c.e.lb(), e);
    EXPECT_GE(c.e.ub(), e);
    EXPECT_LE(c.g.lb(), t * (1 - e));
    EXPECT_GE(c.g.ub(), t * (1 - e));
  }
}

TEST(LagVelocity, SampledTrajectoriesNeverEscapeTheEnclosure) {
  std::mt19937_64 rng(20261213);
  const LagVelocityModel m = test_model();
  std::size_t escapes = 0, checks = 0;
  double width = 0.0;
  for (const double r : {0.0005, 0.002, 0.004}) {
    for (int flight = 0; flight < 6; ++flight) escapes += escapes_on_one_flight(rng, m, r, &width, &checks);
  }
  EXPECT_EQ(escapes, 0u);
  EXPECT_GT(checks, 30000u);
  // The enclosure is useful: on average far inside the a priori [-2, 2] (width 4).
  const double mean = width / static_cast<double>(checks);
  RecordProperty("mean_width_m_s", std::to_string(mean));
  EXPECT_LT(mean, 0.4);
}

TEST(LagVelocityLong, SampledTrajectoriesNeverEscapeTheEnclosure) {
  std::mt19937_64 rng(99);
  const LagVelocityModel m = test_model();
  std::size_t escapes = 0, checks = 0;
  double width = 0.0;
  for (int flight = 0; flight < 200; ++flight) escapes += escapes_on_one_flight(rng, m, 0.002, &width, &checks);
  EXPECT_EQ(escapes, 0u);
  EXPECT_GT(checks, 300000u);
}

// A wrong model is caught: if the drone's real time constant is outside [tau], the
// acceleration bound is wrong and the enclosure must miss the truth at some point
// (the oracle above can fail).
TEST(LagVelocity, AWrongModelIsCaughtByTheOracle) {
  std::mt19937_64 rng(5);
  LagVelocityModel wrong = test_model();
  // The fast drone (tau 0.05 s instead of 0.5-0.7 s): accelerations about ten
  // times the wrong model's bound.
  std::uniform_real_distribution<double> dt_d(0.009, 0.012);
  VelocityHistory h;
  long double w = 0, v = 0;
  double t = 0, u = 0.8;
  std::size_t missed = 0;
  for (int n = 0; n < 400; ++n) {
    if (n % 40 == 0) u = -u;  // bang-bang: the fast drone accelerates hard
    h.push(t, {static_cast<double>(w), 0.0, 1.0}, {Interval(u), Interval(0.0), Interval(0.0)});
    if (!lag_velocity_enclosure(h, 0.0005, wrong)[0].contains(static_cast<double>(v))) ++missed;
    const double dt = dt_d(rng);
    const long double e = std::exp(-dt / 0.05L), g = 0.05L * (1 - e), vinf = 0.6L * u;
    w += g * v + (dt - g) * vinf;
    v = e * v + (1 - e) * vinf;
    t += dt;
  }
  EXPECT_GT(missed, 0u);
}

// More passes never widen (each pass intersects), and the log entry point is the
// ring entry point on the same samples.
TEST(LagVelocity, PassesOnlyShrinkAndTheLogVersionAgrees) {
  std::mt19937_64 rng(3);
  const LagVelocityModel m = test_model();
  FlightLog log;
  std::uniform_real_distribution<double> noise(-0.002, 0.002);
  double x = 0.0, vx = 0.0;
  for (int n = 0; n < 200; ++n) {
    FlightSample s;
    s.t = 0.0105 * n;
    s.position = {x + noise(rng), 0.5 + noise(rng), 1.0 + noise(rng)};
    s.command = {n < 100 ? 0.6 : -0.6, 0.0, 0.1};
    log.samples.push_back(s);
    vx += 0.0105 * (0.6 * s.command.x - vx) / 0.6;
    x += 0.0105 * vx;
  }
  for (std::size_t s = 1; s < log.samples.size(); s += 7) {
    VelocityHistory h;
    for (std::size_t j = s >= 64 ? s - 64 : 0; j <= s; ++j) {
      const FlightSample& f = log.samples[j];
      h.push(f.t, {f.position.x, f.position.y, f.position.z},
             {Interval(f.command.x), Interval(f.command.y), Interval(f.command.z)});
    }
    const IntervalVector3 one = lag_velocity_enclosure(h, 0.002, m, 1);
    const IntervalVector3 four = lag_velocity_enclosure(h, 0.002, m, 4);
    const IntervalVector3 from_log = lag_initial_velocity(log, s, 0.002, m);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_TRUE(four[i].is_subset(one[i])) << s;
      EXPECT_TRUE(one[i].is_subset(Interval(-2.0, 2.0)));
      EXPECT_EQ(from_log[i].lb(), four[i].lb());
      EXPECT_EQ(from_log[i].ub(), four[i].ub());
    }
  }
}

// Data no model can explain (a 1 m jump between two samples) is reported, and the
// a priori box is kept rather than an empty or a wrong set.
TEST(LagVelocity, ContradictoryDataFallBackToTheAPrioriBound) {
  const LagVelocityModel m = test_model();
  VelocityHistory h;
  for (int n = 0; n < 20; ++n) {
    const double x = n < 19 ? 0.0 : 1.0;
    h.push(0.01 * n, {x, 0.0, 0.0}, {Interval(0.0), Interval(0.0), Interval(0.0)});
  }
  bool contradicted = false;
  const IntervalVector3 v = lag_velocity_enclosure(h, 0.002, m, 4, &contradicted);
  EXPECT_TRUE(contradicted);
  EXPECT_EQ(v[0].lb(), -2.0);
  EXPECT_EQ(v[0].ub(), 2.0);
  // A widened command (missing sample: any command acted) keeps the bound sound and
  // never narrows the result.
  VelocityHistory a, b;
  for (int n = 0; n < 30; ++n) {
    a.push(0.01 * n, {0.001 * n, 0.0, 0.0}, {Interval(0.2), Interval(0.0), Interval(0.0)});
    b.push(0.01 * n, {0.001 * n, 0.0, 0.0}, {Interval(0.2), Interval(0.0), Interval(0.0)});
  }
  b.widen_last_command({Interval(-0.8, 0.8), Interval(-0.8, 0.8), Interval(-0.8, 0.8)});
  b.push(0.3, {0.03, 0.0, 0.0}, {Interval(0.2), Interval(0.0), Interval(0.0)});
  a.push(0.3, {0.03, 0.0, 0.0}, {Interval(0.2), Interval(0.0), Interval(0.0)});
  const IntervalVector3 va = lag_velocity_enclosure(a, 0.002, m), vb = lag_velocity_enclosure(b, 0.002, m);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(va[i].is_subset(vb[i]));
}

// The authors' real flight with the shipped lag model: the enclosure width (printed
// for docs/online.md), never contradicted.
TEST(LagVelocity, RealFlightEnclosureWidth) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  const UncertainModel model = load_model(test::source_dir() / "examples/models/tello-u2is-lag.yaml");
  const double r = 0.004;
  // The passes the log monitor (4) and the online monitor (its default) make; more
  // passes may only shrink the enclosure (each iterate is intersected with the last).
  const int online_passes = OnlineMonitorSettings{}.velocity_iterations;
  std::array<double, 3> mean_online{};
  for (const int passes : {1, online_passes, 4, 8}) {
    std::array<double, 3> sum{}, worst{};
    std::size_t n = 0, contradicted = 0;
    for (std::size_t s = 64; s < log.samples.size(); ++s) {
      VelocityHistory h;
      for (std::size_t j = s - 64; j <= s; ++j) {
        const FlightSample& f = log.samples[j];
        h.push(f.t, {f.position.x, f.position.y, f.position.z},
               {Interval(f.command.x), Interval(f.command.y), Interval(f.command.z)});
      }
      bool c = false;
      const IntervalVector3 v = lag_velocity_enclosure(h, r, model.lag(), passes, &c);
      contradicted += c;
      for (std::size_t i = 0; i < 3; ++i) {
        sum[i] += v[i].diam();
        worst[i] = std::max(worst[i], v[i].diam());
      }
      ++n;
    }
    const double N = static_cast<double>(n);
    std::printf("real flight velocity enclosure width (m/s), %d passes: mean x %.3f y %.3f z %.3f, max %.3f %.3f %.3f\n",
                passes, sum[0] / N, sum[1] / N, sum[2] / N, worst[0], worst[1], worst[2]);
    EXPECT_EQ(contradicted, 0u);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_LT(worst[i], model.lag().v_max[i]);  // tighter than a priori
    if (passes == online_passes) {
      for (std::size_t i = 0; i < 3; ++i) mean_online[i] = sum[i] / N;
    } else if (passes > online_passes) {
      for (std::size_t i = 0; i < 3; ++i) EXPECT_LE(sum[i] / N, mean_online[i]);  // more passes: never wider
    }
  }
}

}  // namespace
}  // namespace tubewatch
