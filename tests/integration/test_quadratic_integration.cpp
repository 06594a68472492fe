// The validated integrator with the state in second-order forms
// (ValidatedIntegrator<Field, QuadraticForm>, quadratic_state.hpp).
// Oracles: the closed-form solution set of the drone model (issue 3's DynIbex
// comparison) and sampled float solutions.
#include <gtest/gtest.h>

#include <iostream>

#include "drone_oracle.hpp"
#include "reference_solutions.hpp"
#include "tubewatch/integration/validated_integrator.hpp"

using namespace tubewatch;

namespace {

IntegratorSettings heun(double tol) {
  IntegratorSettings s;
  s.method = IntegrationMethod::kHeun;
  s.abs_tolerance = tol;
  return s;
}

// One axis of the drone with a way point that switches at 1 s (held command).
struct Held {
  double wp = 2.0;
  void on_segment(double a, double) { wp = a < 1.0 ? 2.0 : 1.5; }
  template <class T>
  void operator()(const T&, std::span<const T> x, std::span<const T> p, std::span<T> dx) const {
    dx[0] = p[0] * (wp - x[0]) + p[1];
  }
};

}  // namespace

TEST(QuadraticIntegration, DroneContainsTheExactSetAndIsWithinTheDynIbexWidth) {
  // Issue 3: Heun, tolerance 1e-6, horizons 1, 3, 15 s; DynIbex is 4.7 % over exact.
  const InitialValueProblem d = test::drone_ivp();
  for (double T : {1.0, 3.0, 15.0}) {
    IntegrationStats st;
    const Tube q = integrate<QuadraticForm>(test::DroneField{}, d, T, heun(1e-6), {}, &st);
    const Tube a = integrate<AffineForm>(test::DroneField{}, d, T, heun(1e-6));
    for (int i = 0; i < 3; ++i) {
      const Interval exact = test::drone_exact_hull(i, T);
      const Interval fin = q.final_box()[i];
      EXPECT_TRUE(exact.is_subset(fin)) << "T " << T << " axis " << i << " " << exact << " vs " << fin;
      // issue target: <= 4.7 % (DynIbex); measured ~0.05 %, asserted within 0.5 %
      EXPECT_LE(fin.diam(), 1.005 * exact.diam()) << "T " << T << " axis " << i;
      EXPECT_LE(fin.diam(), a.final_box()[i].diam() * (1.0 + 1e-9)) << "T " << T << " axis " << i;
      std::cout << "[ widths   ] drone quadratic T " << T << " axis " << i << ": steps " << st.steps << ", width "
                << fin.diam() << " (+" << 100.0 * (fin.diam() / exact.diam() - 1.0) << " % over exact), affine "
                << a.final_box()[i].diam() << "\n";
    }
    if (T <= 3.0) {
      const auto rep = test::check_samples(test::DroneField{}, q, test::sample_problems(d, 80, 5, T), 2e-3);
      EXPECT_EQ(rep.escapes, 0u) << rep.first;
    }
  }
}

TEST(QuadraticIntegration, DroneEveryMethodContainsTheExactSet) {
  const InitialValueProblem d = test::drone_ivp();
  for (auto m : {IntegrationMethod::kEuler, IntegrationMethod::kHeun, IntegrationMethod::kRk4, IntegrationMethod::kTaylor}) {
    IntegratorSettings s;
    s.method = m;
    s.abs_tolerance = m == IntegrationMethod::kEuler ? 1e-4 : 1e-7;
    const double T = 3.0;
    IntegrationStats st;
    const Tube q = integrate<QuadraticForm>(test::DroneField{}, d, T, s, {}, &st);
    for (int i = 0; i < 3; ++i) {
      const Interval exact = test::drone_exact_hull(i, T, 400);
      EXPECT_TRUE(exact.is_subset(q.final_box()[i])) << to_string(m) << " axis " << i;
    }
    std::cout << "[ widths   ] drone quadratic " << to_string(m) << " T 3: steps " << st.steps << ", width x "
              << q.final_box()[0].diam() << " (exact " << test::drone_exact_hull(0, T).diam() << ")\n";
    const auto rep = test::check_samples(test::DroneField{}, q, test::sample_problems(d, 40, 6, T), 2e-3);
    EXPECT_EQ(rep.escapes, 0u) << to_string(m) << ": " << rep.first;
  }
}

TEST(QuadraticIntegration, ThePiecewiseDroneKeepsTheCorrelationAcrossBreakpoints) {
  // A command held over 95 Hz samples (the waypoint changes at 1 s): the steps end
  // at every breakpoint and the second-order terms are carried across.
  InitialValueProblem d;
  d.initial_state = {Interval(0, 0.002)};
  d.parameters = {Interval(0.8, 1), Interval(-0.1, 0.1)};
  std::vector<double> cuts;
  for (int k = 1; k < 190; ++k) cuts.push_back(k / 95.0);
  IntegratorSettings s;
  ValidatedIntegrator<Held, QuadraticForm> q(Held{}, d, s);
  q.advance_to(2.0, cuts);
  ValidatedIntegrator<Held, AffineForm> a(Held{}, d, s);
  a.advance_to(2.0, cuts);
  EXPECT_LT(q.state_box()[0].diam(), a.state_box()[0].diam());
  const auto rep = test::check_samples(Held{}, q.tube(), test::sample_problems(d, 60, 7, 2.0), 1e-3, 1e-9,
                                       std::span<const double>(cuts));
  EXPECT_EQ(rep.escapes, 0u) << rep.first;
}
