// Nonlinear problems of the validated-integration literature: sampled float
// solutions (sampled initial states and parameters, RK4 with tiny steps) must lie
// in the tube at every step end and in the step enclosures in between.
// Default run: hundreds of samples; the `Long` suite runs thousands.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "reference_solutions.hpp"
#include "tubewatch/integration/reference_fields.hpp"
#include "tubewatch/integration/validated_integrator.hpp"

using namespace tubewatch;

namespace {

using reference_fields::Brusselator;
using reference_fields::Lorenz;
using reference_fields::VanDerPol;

// Damped pendulum: theta' = omega, omega' = -g sin(theta) - c omega.
struct Pendulum {
  template <class T>
  void operator()(const T&, std::span<const T> y, std::span<const T> p, std::span<T> dy) const {
    using std::sin;
    dy[0] = y[1];
    dy[1] = -(p[0] * sin(y[0])) - 0.1 * y[1];
  }
};

// A saturated proportional law (non-smooth: min/max switch branch along the flight).
struct Saturated {
  template <class T>
  void operator()(const T&, std::span<const T> y, std::span<const T> p, std::span<T> dy) const {
    using std::max;
    using std::min;
    dy[0] = min(T(0.5), max(T(-0.5), 2.0 * (1.0 - y[0]))) + p[0];
  }
};

// abs: y' = 0.5 - |y| crossing y = 0 from below.
struct AbsField {
  template <class T>
  void operator()(const T&, std::span<const T> y, std::span<const T>, std::span<T> dy) const {
    using std::abs;
    dy[0] = 0.5 - abs(y[0]);
  }
};

struct Decay {
  template <class T>
  void operator()(const T&, std::span<const T> y, std::span<const T>, std::span<T> dy) const {
    dy[0] = -y[0];
  }
};

// Integrates, samples, and reports the widths per method (the figures of docs/integration.md).
template <class Num = AffineForm, class F>
void check_problem(const std::string& name, F f, const InitialValueProblem& ivp, double T, std::size_t samples,
                   std::initializer_list<IntegrationMethod> methods, double tol, std::uint64_t seed) {
  const auto pts = test::sample_problems(ivp, samples, seed, T);
  for (auto m : methods) {
    IntegrationStats st;
    const Tube tube = integrate<Num>(f, ivp, T, test::integrator_settings(m, tol), {}, &st);
    ASSERT_GT(tube.size(), 0u);
    const auto rep = test::check_samples(f, tube, pts);
    EXPECT_EQ(rep.escapes, 0u) << name << " " << to_string(m) << ": " << rep.first;
    EXPECT_GT(rep.checks, samples);
    std::cout << "[ widths   ] " << name << " " << to_string(m) << " tol " << tol << ": steps " << st.steps
              << ", final width " << max_width(tube.final_box()) << ", max enclosure width "
              << tube.max_enclosure_width() << "\n";
  }
}

const auto kAll = {IntegrationMethod::kHeun, IntegrationMethod::kRk4, IntegrationMethod::kTaylor};

InitialValueProblem vdp() {
  InitialValueProblem p;
  p.initial_state = {Interval(1.99, 2.01), Interval(-0.01, 0.01)};
  p.parameters = {Interval(0.98, 1.02)};
  return p;
}
InitialValueProblem lorenz() {
  InitialValueProblem p;
  p.initial_state = {Interval(14.999, 15.001), Interval(14.999, 15.001), Interval(35.999, 36.001)};
  p.parameters = {Interval(8.0 / 3.0 - 1e-3, 8.0 / 3.0 + 1e-3)};
  return p;
}
InitialValueProblem brusselator() {
  InitialValueProblem p;
  p.initial_state = {Interval(0.9, 1.0), Interval(0.1, 0.2)};
  p.parameters = {Interval(1.45, 1.55)};
  return p;
}
InitialValueProblem pendulum() {
  InitialValueProblem p;
  p.initial_state = {Interval(0.99, 1.01), Interval(-0.01, 0.01)};
  p.parameters = {Interval(9.7, 9.9)};
  return p;
}
// The pendulum needs sin on the phase-2 number type; with an affine arithmetic
// that has no sin yet, phase 2 runs on intervals (still sound, wider).
constexpr bool kAffineSin = requires(const AffineForm& x) { sin(x); };
using PendulumNum = std::conditional_t<kAffineSin, AffineForm, Interval>;

}  // namespace

TEST(NonlinearOracles, VanDerPol) { check_problem("vanderpol", VanDerPol{}, vdp(), 3.0, 100, kAll, 1e-7, 11); }
TEST(NonlinearOracles, LorenzShortHorizon) { check_problem("lorenz", Lorenz{}, lorenz(), 0.5, 100, kAll, 1e-6, 12); }
TEST(NonlinearOracles, Brusselator) { check_problem("brusselator", Brusselator{}, brusselator(), 4.0, 100, kAll, 1e-7, 13); }
TEST(NonlinearOracles, Pendulum) {
  check_problem<PendulumNum>("pendulum", Pendulum{}, pendulum(), 2.0, 150, kAll, 1e-7, 14);
}
TEST(NonlinearOracles, EulerIsSoundToo) {
  check_problem("vanderpol", VanDerPol{}, vdp(), 1.0, 60, {IntegrationMethod::kEuler}, 1e-6, 15);
}

// The same problems with the state in second-order forms (quadratic_state.hpp).
// The Taylor method with QuadraticForm is the slow combination (sanitizer build):
// it runs on Van der Pol here and on every problem in the Long case.
const auto kHeunRk4 = {IntegrationMethod::kHeun, IntegrationMethod::kRk4};
TEST(NonlinearOraclesQuadratic, VanDerPol) {
  check_problem<QuadraticForm>("vanderpol-quadratic", VanDerPol{}, vdp(), 3.0, 40, kAll, 1e-7, 41);
}
TEST(NonlinearOraclesQuadratic, LorenzShortHorizon) {
  check_problem<QuadraticForm>("lorenz-quadratic", Lorenz{}, lorenz(), 0.5, 40, kHeunRk4, 1e-6, 42);
}
TEST(NonlinearOraclesQuadratic, Brusselator) {
  check_problem<QuadraticForm>("brusselator-quadratic", Brusselator{}, brusselator(), 4.0, 40, kHeunRk4, 1e-7, 43);
}
TEST(NonlinearOraclesQuadratic, PendulumAndEuler) {
  check_problem<QuadraticForm>("pendulum-quadratic", Pendulum{}, pendulum(), 2.0, 40, kHeunRk4, 1e-7, 44);
  check_problem<QuadraticForm>("vanderpol-quadratic", VanDerPol{}, vdp(), 1.0, 40, {IntegrationMethod::kEuler}, 1e-6, 45);
}
TEST(NonlinearOraclesQuadratic, SaturationAndAbs) {
  InitialValueProblem p;
  p.initial_state = {Interval(-0.2, 0.2)};
  p.parameters = {Interval(-0.05, 0.05)};
  const Tube tube = integrate<QuadraticForm>(Saturated{}, p, 3.0, test::integrator_settings(IntegrationMethod::kHeun, 1e-7));
  const auto rep = test::check_samples(Saturated{}, tube, test::sample_problems(p, 100, 46, 3.0));
  EXPECT_EQ(rep.escapes, 0u) << rep.first;
  InitialValueProblem q;
  q.initial_state = {Interval(-0.3, -0.25)};
  const Tube t2 = integrate<QuadraticForm>(AbsField{}, q, 2.0, test::integrator_settings(IntegrationMethod::kRk4, 1e-8));
  const auto rep2 = test::check_samples(AbsField{}, t2, test::sample_problems(q, 60, 47, 2.0));
  EXPECT_EQ(rep2.escapes, 0u) << rep2.first;
}

TEST(NonSmoothFields, SaturationSwitchesBranchSoundly) {
  InitialValueProblem p;
  p.initial_state = {Interval(-0.2, 0.2)};
  p.parameters = {Interval(-0.05, 0.05)};
  IntegrationStats st;
  const Tube tube = integrate(Saturated{}, p, 3.0, test::integrator_settings(IntegrationMethod::kHeun, 1e-7), {}, &st);
  const auto rep = test::check_samples(Saturated{}, tube, test::sample_problems(p, 200, 21, 3.0));
  EXPECT_EQ(rep.escapes, 0u) << rep.first;
  EXPECT_GT(st.non_smooth_steps, 0u);  // the switch from saturation to the linear law is crossed
  // Away from the switch the Lagrange remainder is used again: the final set settles
  // near 1 + p/2 within a width comparable to the exact one (0.05).
  EXPECT_LT(tube.final_box()[0].diam(), 0.2);
}

TEST(NonSmoothFields, AbsCrossingZero) {
  InitialValueProblem p;
  p.initial_state = {Interval(-0.3, -0.25)};
  const Tube tube = integrate(AbsField{}, p, 2.0, test::integrator_settings(IntegrationMethod::kRk4, 1e-8));
  const auto rep = test::check_samples(AbsField{}, tube, test::sample_problems(p, 100, 22, 2.0));
  EXPECT_EQ(rep.escapes, 0u) << rep.first;
}

TEST(DifferentialInclusion, DecayWithBoundedTimeVaryingInput) {
  // y' in -y + [w], w in [-0.1, 0.1]: the exact reachable hull at t is
  // y0 e^{-t} + [-0.1, 0.1] (1 - e^{-t}) (extremes by the constant extreme inputs).
  InitialValueProblem p;
  p.initial_state = {Interval(1.0, 1.01)};
  p.disturbance = {Interval(-0.1, 0.1)};
  const double T = 2.0;
  const Tube tube = integrate(Decay{}, p, T, test::integrator_settings(IntegrationMethod::kHeun, 1e-6));
  const double e = std::exp(-T);
  const double lo = 1.0 * e - 0.1 * (1 - e), hi = 1.01 * e + 0.1 * (1 - e);
  const Interval fin = tube.final_box()[0];
  EXPECT_TRUE(fin.contains(lo) && fin.contains(hi)) << fin;
  EXPECT_LE(fin.diam(), 1.01 * (hi - lo)) << fin;
  const auto rep = test::check_samples(Decay{}, tube, test::sample_problems(p, 150, 23, T));
  EXPECT_EQ(rep.escapes, 0u) << rep.first;
}

TEST(NonlinearOraclesLong, ThousandsOfSamples) {
  check_problem("vanderpol", VanDerPol{}, vdp(), 3.0, 3000, kAll, 1e-7, 31);
  check_problem("lorenz", Lorenz{}, lorenz(), 0.5, 3000, kAll, 1e-6, 32);
  check_problem("brusselator", Brusselator{}, brusselator(), 4.0, 3000, kAll, 1e-7, 33);
  check_problem<PendulumNum>("pendulum", Pendulum{}, pendulum(), 2.0, 3000, kAll, 1e-7, 34);
  check_problem<QuadraticForm>("vanderpol-quadratic", VanDerPol{}, vdp(), 3.0, 3000, kAll, 1e-7, 36);
  check_problem<QuadraticForm>("lorenz-quadratic", Lorenz{}, lorenz(), 0.5, 3000, kAll, 1e-6, 37);
  check_problem<QuadraticForm>("brusselator-quadratic", Brusselator{}, brusselator(), 4.0, 3000, kAll, 1e-7, 38);
  check_problem<QuadraticForm>("pendulum-quadratic", Pendulum{}, pendulum(), 2.0, 3000, kAll, 1e-7, 39);
  InitialValueProblem p;
  p.initial_state = {Interval(-0.2, 0.2)};
  p.parameters = {Interval(-0.05, 0.05)};
  const Tube tube = integrate(Saturated{}, p, 3.0, test::integrator_settings(IntegrationMethod::kHeun, 1e-7));
  const auto rep = test::check_samples(Saturated{}, tube, test::sample_problems(p, 3000, 35, 3.0));
  EXPECT_EQ(rep.escapes, 0u) << rep.first;
}
