// Automatic subdivision (integration/subdivision.hpp; issue 17): the ARCH-COMP
// Van der Pol problem, which one enclosure of the whole initial set cannot
// verify, is verified by bisection; sampled solutions from every piece stay in
// that piece's tube; the pieces cover the initial set; the result does not depend
// on the number of threads; a depth limit that is too low says incomplete.
// (The other ARCH problems' oracles: test_arch_oracles.cpp.)
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "reference_solutions.hpp"
#include "tubewatch/integration/reference_fields.hpp"
#include "tubewatch/integration/subdivision.hpp"

using namespace tubewatch;

namespace {



InitialValueProblem arch_vdp() {
  InitialValueProblem p;
  p.initial_state = {Interval(1.25, 1.55), Interval(2.35, 2.45)};
  p.parameters = {Interval(1.0)};  // mu = 1 (a point: never split)
  return p;
}

SubdivisionSettings below_2_75(unsigned threads) {
  SubdivisionSettings s;
  s.threads = threads;
  s.max_depth = 8;
  s.accept = [](const Tube& t) { return t.hull()[1].ub() < 2.75; };
  return s;
}

TEST(Subdivision, VerifiesTheArchVanDerPolAndEveryPieceHoldsItsSamples) {
  const InitialValueProblem p = arch_vdp();
  // One enclosure of the whole set does not get through (as DynIbex's does not).
  EXPECT_THROW((void)integrate<QuadraticForm>(reference_fields::VanDerPol{}, p, 7.0, test::integrator_settings(IntegrationMethod::kRk4, 1e-8)), ValidationError);
  const SubdividedTube r = integrate_subdivided<QuadraticForm>(reference_fields::VanDerPol{}, p, 7.0, test::integrator_settings(IntegrationMethod::kRk4, 1e-8), below_2_75(1));
  ASSERT_TRUE(r.complete());
  EXPECT_GT(r.pieces.size(), 1u);
  // The pieces cover the initial set: their areas add up to its area (bisections
  // at a double, no gap and no overlap but the shared faces).
  double area = 0.0;
  for (const SubdivisionPiece& piece : r.pieces) {
    area += piece.problem.initial_state[0].diam() * piece.problem.initial_state[1].diam();
    EXPECT_LT(piece.tube.hull()[1].ub(), 2.75);
    const auto rep = test::check_samples(reference_fields::VanDerPol{}, piece.tube, test::sample_problems(piece.problem, 20, 7 + piece.path, 7.0));
    EXPECT_EQ(rep.escapes, 0u) << rep.first;
  }
  EXPECT_NEAR(area, 0.3 * 0.1, 1e-12);
}

// The benchmark's configuration (Arch/VDP): the QR frame (qr_condensation.hpp),
// 64 symbols; two pieces instead of ten, each holding its sampled solutions.
TEST(Subdivision, TheQrFrameVerifiesVanDerPolWithFewerPieces) {
  IntegratorSettings s = test::integrator_settings(IntegrationMethod::kRk4, 1e-8);
  s.max_noise_symbols = 64;
  s.condensation = SymbolCondensation::kQrFrame;
  const SubdividedTube r = integrate_subdivided<QuadraticForm>(reference_fields::VanDerPol{}, arch_vdp(), 7.0, s, below_2_75(1));
  ASSERT_TRUE(r.complete());
  EXPECT_LE(r.pieces.size(), 4u);
  for (const SubdivisionPiece& piece : r.pieces) {
    EXPECT_LT(piece.tube.hull()[1].ub(), 2.75);
    const auto rep = test::check_samples(reference_fields::VanDerPol{}, piece.tube, test::sample_problems(piece.problem, 40, 3 + piece.path, 7.0));
    EXPECT_EQ(rep.escapes, 0u) << rep.first;
    EXPECT_GT(rep.checks, 100u);
  }
}

TEST(Subdivision, TheSameResultWithTwoThreads) {
  const SubdividedTube one = integrate_subdivided<QuadraticForm>(reference_fields::VanDerPol{}, arch_vdp(), 7.0, test::integrator_settings(IntegrationMethod::kRk4, 1e-8), below_2_75(1));
  const SubdividedTube two = integrate_subdivided<QuadraticForm>(reference_fields::VanDerPol{}, arch_vdp(), 7.0, test::integrator_settings(IntegrationMethod::kRk4, 1e-8), below_2_75(2));
  ASSERT_EQ(one.pieces.size(), two.pieces.size());
  for (std::size_t k = 0; k < one.pieces.size(); ++k) {
    EXPECT_EQ(one.pieces[k].path, two.pieces[k].path);
    EXPECT_EQ(one.pieces[k].tube.final_box()[1].ub(), two.pieces[k].tube.final_box()[1].ub());
  }
}

TEST(Subdivision, ADepthLimitTooLowIsIncomplete) {
  SubdivisionSettings s = below_2_75(1);
  s.max_depth = 1;
  const SubdividedTube r = integrate_subdivided<QuadraticForm>(reference_fields::VanDerPol{}, arch_vdp(), 7.0, test::integrator_settings(IntegrationMethod::kRk4, 1e-8), s);
  EXPECT_FALSE(r.complete());
  EXPECT_FALSE(r.failed.empty());
}

}  // namespace
