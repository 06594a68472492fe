// The ARCH-COMP problems of bench/bench_arch.cpp that need no subdivision
// (issue 17): float solutions stay in the tubes, and the measures the benchmark
// reports are below DynIbex's best. Van der Pol, which needs subdivision, is in
// test_subdivision.cpp.
#include <gtest/gtest.h>

#include "reference_solutions.hpp"
#include "tubewatch/integration/reference_fields.hpp"
#include "tubewatch/integration/validated_integrator.hpp"

using namespace tubewatch;

namespace {

// LOVO21 (no split needed): sampled solutions inside, and the area the benchmark reports.
TEST(ArchLovo21, SampledSolutionsStayInTheTube) {
  InitialValueProblem p;
  p.initial_state = {Interval(1.288, 1.312), Interval(1.0)};
  const Tube t = integrate<QuadraticForm>(reference_fields::LotkaVolterra{}, p, 3.64, test::integrator_settings(IntegrationMethod::kRk4, 1e-8));
  const auto rep = test::check_samples(reference_fields::LotkaVolterra{}, t, test::sample_problems(p, 200, 21, 3.64));
  EXPECT_EQ(rep.escapes, 0u) << rep.first;
  const auto box = t.final_box();
  EXPECT_LT(box[0].diam() * box[1].diam(), 3.0e-5);  // DynIbex's best: 3.07e-5
}

// ROBE21 case 1 (stiff, a point start): the float solution (RK4, h = 1e-5) stays in
// the tube, and the width of x + y + z at T is what the benchmark reports.
TEST(ArchRobertson, Case1TheSolutionStaysInTheTube) {
  InitialValueProblem p;
  p.initial_state = {Interval(1.0), Interval(0.0), Interval(0.0)};
  p.parameters = {Interval(1e2), Interval(1e3)};
  const Tube t = integrate<AffineForm>(reference_fields::Robertson{}, p, 40.0, test::integrator_settings(IntegrationMethod::kRk4, 1e-8));
  const auto rep = test::check_samples(reference_fields::Robertson{}, t, test::sample_problems(p, 1, 31, 40.0), 1e-5);
  EXPECT_EQ(rep.escapes, 0u) << rep.first;
  EXPECT_GT(rep.checks, 1000u);
  const auto& b = t.final_box();
  EXPECT_LT(b[0].diam() + b[1].diam() + b[2].diam(), 4.6e-3);  // DynIbex's best: 4.6e-3
}

}  // namespace
