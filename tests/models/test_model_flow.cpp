// Open-loop propagation against independent oracles: the exact Minkowski sums of
// the per-sample semantics (long double), the closed form of the lag model,
// and the inclusion kConstant tube inside kPerSample tube.
#include <gtest/gtest.h>

#include <random>

#include "tubewatch/models/model_flow.hpp"

namespace tubewatch {
namespace {

TEST(OpenLoopTube, PerSampleIsTheMinkowskiSumOfTheSamples) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-0.9, 0.9), D(0.008, 0.012);
  const UncertainModel m = paper_model();
  const auto& a = m.affine();
  const PositionBox start = box_around({0.1, -0.2, 1.0}, 0.05);
  OpenLoopPropagator p(m, start);
  long double lo[3], hi[3];
  for (std::size_t i = 0; i < 3; ++i) {
    lo[i] = start[i].lb();
    hi[i] = start[i].ub();
  }
  for (int k = 0; k < 500; ++k) {
    const std::array<double, 3> u{U(rng), U(rng), U(rng)};
    const double dt = D(rng);
    const PositionBox before = p.position();
    const PositionBox over = p.step(Interval(dt), u);
    for (std::size_t i = 0; i < 3; ++i) {
      // The exact set: [lo + dt*min(alpha*u + beta), hi + dt*max(alpha*u + beta)].
      const long double al = a.alpha[i][i].lb(), ah = a.alpha[i][i].ub();
      const long double vmin = std::min(al * u[i], ah * u[i]) + a.beta[i].lb();
      const long double vmax = std::max(al * u[i], ah * u[i]) + a.beta[i].ub();
      lo[i] += dt * vmin;
      hi[i] += dt * vmax;
      EXPECT_LE(p.position()[i].lb(), lo[i]);
      EXPECT_GE(p.position()[i].ub(), hi[i]);
      EXPECT_NEAR(p.position()[i].lb(), static_cast<double>(lo[i]), 1e-12);  // tight
      EXPECT_NEAR(p.position()[i].ub(), static_cast<double>(hi[i]), 1e-12);
      // The over-step set holds both ends.
      EXPECT_TRUE(before[i].is_subset(over[i]));
      EXPECT_TRUE(p.position()[i].is_subset(over[i]));
    }
  }
}

TEST(OpenLoopTube, ConstantParametersGiveASubsetOfPerSample) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-0.9, 0.9);
  UncertainModel per = paper_model();
  UncertainModel con = per;
  con.variation = ParameterVariation::kConstant;
  const PositionBox start = box_around({0.0, 0.0, 1.0}, 0.01);
  OpenLoopPropagator pp(per, start), pc(con, start);
  double narrower = 0.0;
  for (int k = 0; k < 300; ++k) {
    // Commands that change sign: constant alpha then cancels, per-sample cannot.
    const std::array<double, 3> u{U(rng), U(rng), U(rng)};
    const PositionBox op = pp.step(Interval(0.01), u);
    const PositionBox oc = pc.step(Interval(0.01), u);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_TRUE(pc.position()[i].is_subset(pp.position()[i].inflate(1e-12)));
      EXPECT_TRUE(oc[i].is_subset(op[i].inflate(0.05)));  // sweep of one step: loose but near
    }
    narrower = pp.position()[0].diam() - pc.position()[0].diam();
  }
  EXPECT_GT(narrower, 0.0);
}

TEST(OpenLoopTube, ConstantParametersEncloseSampledTrajectories) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> U(-0.9, 0.9), t01(0.0, 1.0);
  UncertainModel con = paper_model();
  con.variation = ParameterVariation::kConstant;
  const auto& a = con.affine();
  std::vector<std::array<double, 3>> us(200);
  for (auto& u : us) u = {U(rng), U(rng), U(rng)};
  const PositionBox start = box_around({0.0, 0.0, 1.0}, 0.01);
  for (int traj = 0; traj < 200; ++traj) {
    double al[3], be[3];
    long double w[3];
    for (std::size_t i = 0; i < 3; ++i) {
      al[i] = a.alpha[i][i].lb() + t01(rng) * (a.alpha[i][i].ub() - a.alpha[i][i].lb());
      be[i] = a.beta[i].lb() + t01(rng) * (a.beta[i].ub() - a.beta[i].lb());
      w[i] = start[i].lb() + t01(rng) * (start[i].ub() - start[i].lb());
    }
    OpenLoopPropagator p(con, start);
    for (const auto& u : us) {
      const PositionBox over = p.step(Interval(0.01), u);
      for (std::size_t i = 0; i < 3; ++i) {
        const long double mid = w[i] + 0.005L * (al[i] * u[i] + be[i]);
        w[i] += 0.01L * (al[i] * u[i] + be[i]);
        EXPECT_TRUE(p.position()[i].inflate(1e-12).contains(static_cast<double>(w[i])));
        EXPECT_TRUE(over[i].inflate(1e-12).contains(static_cast<double>(mid)));
      }
    }
  }
}

TEST(OpenLoopTube, LagModelContainsTheClosedFormSolution) {
  // Point parameters but a box of initial states: the exact solution of the
  // linear ODE from the box's corners (the closed form, long double) is inside.
  UncertainModel m;
  LagVelocityModel l;
  l.k = {Interval(0.5), Interval(0.45, 0.55), Interval(0.2)};
  l.tau = {Interval(0.6), Interval(0.5, 0.7), Interval(0.4)};
  l.beta_v = {Interval(0.0), Interval(-0.05, 0.05), Interval(0.0)};
  m.dynamics = l;
  m.variation = ParameterVariation::kConstant;
  const PositionBox start = box_around({0.0, 0.0, 1.0}, 0.002);
  const IntervalVector3 v0{Interval(0.1, 0.12), Interval(-0.2, -0.18), Interval(0.0, 0.01)};
  OpenLoopPropagator p(m, start, v0);
  const std::array<double, 3> u{0.7, -0.3, 0.5};
  for (int k = 1; k <= 150; ++k) {
    p.step(Interval(0.01), u);
    const long double t = 0.01L * k;
    for (std::size_t i : {std::size_t{0}, std::size_t{2}}) {  // the point-parameter axes
      const long double K = l.k[i].lb(), tau = l.tau[i].lb();
      for (double vv : {v0[i].lb(), v0[i].ub()}) {
        for (double ww : {start[i].lb(), start[i].ub()}) {
          const long double vinf = K * u[i], e = std::exp(-t / tau);
          const long double w = ww + vinf * t + (vv - vinf) * tau * (1 - e);
          const long double v = vinf + (vv - vinf) * e;
          EXPECT_TRUE(p.position()[i].inflate(1e-12).contains(static_cast<double>(w))) << k;
          EXPECT_TRUE(p.velocity()[i].inflate(1e-12).contains(static_cast<double>(v))) << k;
        }
      }
      // Not absurdly wide: within 1 mm of the exact range here.
      EXPECT_LT(p.position()[i].diam(), start[i].diam() + 0.02 * t + 1e-3);
    }
  }
}

TEST(OpenLoopTube, ExpEnclosureContainsExtendedPrecisionExp) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> X(-30.0, 5.0);
  for (int i = 0; i < 10000; ++i) {
    const double x = X(rng);
    const Interval e = exp_enclosure(Interval(x));
    const long double ref = std::exp(static_cast<long double>(x));
    EXPECT_LE(static_cast<long double>(e.lb()), ref);
    EXPECT_GE(static_cast<long double>(e.ub()), ref);
  }
}

}  // namespace
}  // namespace tubewatch
