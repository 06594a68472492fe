// condense_in_qr_frame (integration/qr_condensation.hpp): the condensed state
// must contain the state it replaces. Both are zonotopes (centre, symbols,
// per-component error boxes), convex, so the new one contains the old one iff
// its support function is at least the old one's in every direction; the
// support functions are compared exactly (8192-bit MPFR), on random states and
// random directions, without tolerance. Then what the frame buys: a rotated box
// comes back as itself (the per-component condensation gives the axis-aligned
// box around it), and Laub-Loomis gets narrower than with the per-component
// condensation while the sampled solutions stay inside.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "reference_solutions.hpp"
#include "support/mpfr_exact.hpp"
#include "tubewatch/integration/qr_condensation.hpp"
#include "tubewatch/integration/reference_fields.hpp"
#include "tubewatch/integration/validated_integrator.hpp"

using namespace tubewatch;
using test::ExactReal;

namespace {

// h(a) = a.c + sum_s |sum_i a_i x_is| + sum_i |a_i| e_i, exactly (the first-order
// part and the error terms: a QuadraticForm's second-order part is compared apart).
template <class Form>
ExactReal support(const std::vector<Form>& z, const std::vector<double>& a) {
  ExactReal h;
  std::map<NoiseSymbolId, ExactReal> by_symbol;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const ExactReal ai(a[i]);
    h = h + ai * ExactReal(z[i].center()) + abs(ai) * ExactReal(z[i].error());
    for (const AffineTerm& t : z[i].terms()) by_symbol[t.id] = by_symbol[t.id] + ai * ExactReal(t.coef);
  }
  for (const auto& [id, s] : by_symbol) h = h + abs(s);
  return h;
}

std::vector<std::vector<double>> directions(std::size_t n, std::mt19937_64& rng, std::size_t count) {
  std::vector<std::vector<double>> d;
  for (std::size_t i = 0; i < n; ++i) {  // the axes, both ways: the componentwise ranges
    std::vector<double> e(n, 0.0);
    e[i] = 1.0;
    d.push_back(e);
    e[i] = -1.0;
    d.push_back(e);
  }
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t k = 0; k < count; ++k) {
    std::vector<double> a(n);
    for (double& x : a) x = g(rng);
    d.push_back(a);
  }
  return d;
}

TEST(QrCondensation, TheCondensedStateContainsTheOldOneInEveryDirection) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> scale(-12, 0);
  for (int trial = 0; trial < 200; ++trial) {
    NoiseSymbols symbols;
    const std::size_t n = 2 + static_cast<std::size_t>(trial % 6);
    std::vector<NoiseSymbolId> initial;
    for (std::size_t k = 0; k < n; ++k) initial.push_back(symbols.fresh());
    std::vector<NoiseSymbolId> later;
    for (int k = 0; k < 3 * static_cast<int>(n); ++k) later.push_back(symbols.fresh());
    std::vector<AffineForm> z;
    for (std::size_t i = 0; i < n; ++i) {
      AffineForm x = AffineForm::with_symbol(u(rng) * 10.0, initial[i], 0.01 * (1.0 + u(rng)));
      x = x + AffineForm::with_symbol(0.0, initial[(i + 1) % n], 0.003 * u(rng));
      if (i + 1 == n && trial % 3 == 0) {  // a parameter: only its own symbol
        z.push_back(AffineForm::with_symbol(2.0, initial[i], 0.5));
        continue;
      }
      for (NoiseSymbolId id : later) {
        if (u(rng) < 0.0) continue;
        x = x + AffineForm::with_symbol(0.0, id, u(rng) * std::ldexp(1.0, scale(rng)));
      }
      if (trial % 2 == 0) x = x + Interval(-1e-5, 1e-5) * std::fabs(u(rng));
      z.push_back(x);
    }
    const std::vector<AffineForm> before = z;
    ASSERT_TRUE(condense_in_qr_frame(z, initial, symbols));
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(z[i].center(), before[i].center());
      for (NoiseSymbolId id : initial) EXPECT_EQ(z[i].coefficient(id), before[i].coefficient(id));
      for (NoiseSymbolId id : later) EXPECT_EQ(z[i].coefficient(id), 0.0) << "a condensed symbol stayed";
    }
    if (trial % 3 == 0) {
      EXPECT_EQ(z[n - 1].size(), 1u) << "the parameter got terms";
    }
    for (const auto& a : directions(n, rng, 50)) {
      ASSERT_TRUE(support(before, a) <= support(z, a)) << "trial " << trial << ": the condensed state lost a point";
    }
  }
}

// Second-order forms: the second-order part (among the initial symbols) comes
// through unchanged and the rest contains the old rest; a second-order term in a
// symbol to condense is refused (z unchanged).
TEST(QrCondensation, SecondOrderFormsKeepTheirSecondOrderPart) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    NoiseSymbols symbols;
    const NoiseSymbolId a = symbols.fresh(), b = symbols.fresh();
    std::vector<NoiseSymbolId> later;
    for (int k = 0; k < 8; ++k) later.push_back(symbols.fresh());
    std::vector<QuadraticForm> z;
    for (int i = 0; i < 3; ++i) {
      QuadraticForm x = QuadraticForm::with_symbol(1.0 + i, a, 0.1 * u(rng)) * QuadraticForm::with_symbol(2.0, b, 0.05 * u(rng));
      for (NoiseSymbolId id : later) x = x + QuadraticForm::from_affine(AffineForm::with_symbol(0.0, id, 1e-3 * u(rng)));
      x = x + Interval(-1e-4, 1e-4);
      z.push_back(x);
    }
    const std::vector<QuadraticForm> before = z;
    const std::vector<NoiseSymbolId> initial = {a, b};
    ASSERT_TRUE(condense_in_qr_frame(std::span<QuadraticForm>(z), initial, symbols));
    for (std::size_t i = 0; i < z.size(); ++i) {
      EXPECT_EQ(z[i].center(), before[i].center());
      EXPECT_EQ(z[i].coefficient(a), before[i].coefficient(a));
      EXPECT_EQ(z[i].coefficient(b), before[i].coefficient(b));
      const auto q = z[i].quadratic_terms(), q0 = before[i].quadratic_terms();
      ASSERT_EQ(q.size(), q0.size());
      ASSERT_GT(q.size(), 0u);
      for (std::size_t k = 0; k < q.size(); ++k) {
        EXPECT_EQ(q[k].i, q0[k].i);
        EXPECT_EQ(q[k].j, q0[k].j);
        EXPECT_EQ(q[k].coef, q0[k].coef);
      }
      for (NoiseSymbolId id : later) EXPECT_EQ(z[i].coefficient(id), 0.0);
    }
    for (const auto& dir : directions(z.size(), rng, 30)) ASSERT_TRUE(support(before, dir) <= support(z, dir));
  }
  NoiseSymbols symbols;
  const NoiseSymbolId a = symbols.fresh(), c = symbols.fresh();
  const QuadraticForm sq = QuadraticForm::with_symbol(0.0, c, 0.1) * QuadraticForm::with_symbol(1.0, c, 0.1);
  std::vector<QuadraticForm> z = {sq + QuadraticForm::with_symbol(0.0, a, 0.2)};
  ASSERT_GT(z[0].quadratic_terms().size(), 0u);
  const std::vector<NoiseSymbolId> keep = {a};
  EXPECT_FALSE(condense_in_qr_frame(std::span<QuadraticForm>(z), keep, symbols));
  EXPECT_EQ(z[0].coefficient(c), sq.coefficient(c));
}

// Deviations that are a box in a rotated frame come back as that box: the
// support function grows by rounding only (1e-12 relative). The per-component
// condensation boxes them in the axes: the diagonal direction grows by ~40 %.
TEST(QrCondensation, ARotatedBoxComesBackAsItself) {
  const double c = std::cos(0.5), s = std::sin(0.5);
  const double r1 = 1e-3, r2 = 2e-4;  // the box's half-widths along (c, s) and (-s, c)
  for (int variant = 0; variant < 2; ++variant) {
    NoiseSymbols symbols;
    const NoiseSymbolId a = symbols.fresh(), b = symbols.fresh();
    std::vector<AffineForm> z = {AffineForm::with_symbol(1.0, a, c * r1) + AffineForm::with_symbol(0.0, b, -s * r2),
                                 AffineForm::with_symbol(2.0, a, s * r1) + AffineForm::with_symbol(0.0, b, c * r2)};
    const std::vector<AffineForm> before = z;
    if (variant == 0) {
      ASSERT_TRUE(condense_in_qr_frame(z, {}, symbols));
    } else {  // the axis-aligned box: every symbol into the error term
      for (auto& x : z) x.absorb_terms_into_error([](NoiseSymbolId) { return false; });
    }
    double worst = 0.0;
    for (int k = 0; k < 64; ++k) {
      const double t = k * 0.0981747704;  // pi/32
      const std::vector<double> dir = {std::cos(t), std::sin(t)};
      const double old_h = (support(before, dir) - ExactReal(dir[0] * 1.0 + dir[1] * 2.0)).to_double();
      const double new_h = (support(z, dir) - ExactReal(dir[0] * 1.0 + dir[1] * 2.0)).to_double();
      ASSERT_TRUE(support(before, dir) <= support(z, dir));
      worst = std::max(worst, new_h / old_h);
    }
    if (variant == 0) {
      EXPECT_LT(worst, 1.0 + 1e-12);
    } else {
      EXPECT_GT(worst, 1.3);
    }
  }
}

// Laub-Loomis W = 0.01 (ARCH-COMP LALO20, bench/bench_arch.cpp): float solutions
// inside the tube with the QR frame, and the width of x4 at T = 20 below the
// per-component condensation's and below DynIbex's best (0.0154).
TEST(QrCondensation, LaubLoomisStaysInsideAndNarrowerThanPerComponent) {
  InitialValueProblem p;
  for (double c : {1.2, 1.05, 1.5, 2.4, 1.0, 0.1, 0.45}) p.initial_state.push_back(Interval(c - 0.01, c + 0.01));
  IntegratorSettings s = test::integrator_settings(IntegrationMethod::kRk4, 1e-6);
  s.max_noise_symbols = 256;  // the benchmark's settings (Arch/LALO20/W0.01)
  const Tube boxed = integrate<AffineForm>(reference_fields::LaubLoomis{}, p, 20.0, s);
  s.condensation = SymbolCondensation::kQrFrame;
  const Tube framed = integrate<AffineForm>(reference_fields::LaubLoomis{}, p, 20.0, s);
  const auto rep = test::check_samples(reference_fields::LaubLoomis{}, framed, test::sample_problems(p, 64, 5, 20.0));
  EXPECT_EQ(rep.escapes, 0u) << rep.first;
  EXPECT_GT(rep.checks, 1000u);
  EXPECT_LT(framed.final_box()[3].diam(), boxed.final_box()[3].diam());
  EXPECT_LT(framed.final_box()[3].diam(), 0.0154);
}

// Laub-Loomis W = 0.1 (LALO20, x4 < 5), which DynIbex cannot verify: second-order
// forms in the QR frame (the benchmark's settings) verify it, and the float
// solutions from the corners and inside stay in the tube.
TEST(QrCondensation, LaubLoomisWideSetIsVerifiedWithSecondOrderForms) {
  InitialValueProblem p;
  for (double c : {1.2, 1.05, 1.5, 2.4, 1.0, 0.1, 0.45}) p.initial_state.push_back(Interval(c - 0.1, c + 0.1));
  IntegratorSettings s = test::integrator_settings(IntegrationMethod::kRk4, 1e-4);
  s.max_noise_symbols = 512;
  s.condensation = SymbolCondensation::kQrFrame;
  const Tube t = integrate<QuadraticForm>(reference_fields::LaubLoomis{}, p, 20.0, s);
  EXPECT_LT(t.hull()[3].ub(), 5.0);
  const auto rep = test::check_samples(reference_fields::LaubLoomis{}, t, test::sample_problems(p, 160, 9, 20.0));
  EXPECT_EQ(rep.escapes, 0u) << rep.first;
  EXPECT_GT(rep.checks, 1000u);
}

// CVDP23 (bench Arch/CVDP23) is verified by subdividing into a few thousand pieces
// integrated like this one (second-order forms, QR frame, 64 symbols): a piece at
// the strong-coupling end, its sampled solutions (the parameter b sampled too)
// inside its tube at every step.
TEST(QrCondensation, ACoupledVanDerPolPieceHoldsItsSamples) {
  InitialValueProblem p;
  p.initial_state = {Interval(1.475, 1.55), Interval(2.425, 2.45), Interval(1.475, 1.55), Interval(2.425, 2.45)};
  p.parameters = {Interval(2.875, 3.0)};
  IntegratorSettings s = test::integrator_settings(IntegrationMethod::kRk4, 1e-6);
  s.max_noise_symbols = 64;
  s.condensation = SymbolCondensation::kQrFrame;
  const Tube t = integrate<QuadraticForm>(reference_fields::CoupledVanDerPol{}, p, 7.0, s);
  const auto rep = test::check_samples(reference_fields::CoupledVanDerPol{}, t, test::sample_problems(p, 64, 11, 7.0));
  EXPECT_EQ(rep.escapes, 0u) << rep.first;
  EXPECT_GT(rep.checks, 1000u);
}

}  // namespace
