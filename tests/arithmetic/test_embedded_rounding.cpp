// embedded_rounding.hpp (AVX-512 per-instruction directed rounding) against two
// oracles:
//   * MPFR: x + y, x - y and x * y computed exactly (2,200 bits hold any sum
//     or product of two doubles) and rounded to a double towards -inf / +inf
//     by mpfr_get_d: the functions must return exactly that value (the
//     tightest bound: IEEE 754 roundTowardNegative / roundTowardPositive).
//   * rounding.hpp: the same value as its functions wherever those are the
//     tightest bound, and a tighter (never looser) one in the ranges where
//     rounding.hpp widens without asking (products below kExactTiny, TwoSum
//     overflow near DBL_MAX): what closed_loop_stepper.cpp relies on when it
//     uses these functions in place of the branchless ones.
// Operands: finite ones only (the documented domain), special values (zeros,
// subnormals, the kExactTiny boundary, DBL_MAX) and random ones over the whole
// exponent range, with cancellations and exact cases. On a CPU without
// AVX-512F the test skips with a message (the instructions would fault).
#include <gtest/gtest.h>
#include <mpfr.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "tubewatch/arithmetic/embedded_rounding.hpp"
#include "tubewatch/arithmetic/rounding.hpp"

namespace tw = tubewatch;

namespace {

struct Exact {
  mpfr_t v;
  Exact() { mpfr_init2(v, 2200); }
  ~Exact() { mpfr_clear(v); }
  Exact(const Exact&) = delete;
  Exact& operator=(const Exact&) = delete;
};

enum class Op { kAdd, kSub, kMul };

// The exact result of x op y rounded to a double in direction `rnd`.
double oracle(Op op, double x, double y, mpfr_rnd_t rnd) {
  Exact a, b, r;
  mpfr_set_d(a.v, x, MPFR_RNDN);  // exact: 2,200 bits hold any double
  mpfr_set_d(b.v, y, MPFR_RNDN);
  // Exact at 2,200 bits: a sum spans at most 2,098 bits, a product 106.
  if (op == Op::kAdd) mpfr_add(r.v, a.v, b.v, MPFR_RNDN);
  if (op == Op::kSub) mpfr_sub(r.v, a.v, b.v, MPFR_RNDN);
  if (op == Op::kMul) mpfr_mul(r.v, a.v, b.v, MPFR_RNDN);
  // mpfr_get_d rounds in direction rnd, into the subnormals and to +-DBL_MAX
  // or +-inf on overflow as IEEE 754 does.
  return mpfr_get_d(r.v, rnd);
}

bool skip_without_avx512() {
  if (tw::embedded_rounding::kCompiled && tw::embedded_rounding::available()) return false;
  std::printf("[  SKIPPED ] this CPU (or TUBEWATCH_DISABLE_AVX512) has no AVX-512F: "
              "embedded_rounding.hpp is not used here\n");
  return true;
}

std::vector<double> operands(std::size_t n, std::uint64_t seed) {
  const std::vector<double> special{0.0, -0.0, std::numeric_limits<double>::denorm_min(),
                                    -std::numeric_limits<double>::denorm_min(), DBL_MIN, -DBL_MIN,
                                    DBL_MAX, -DBL_MAX, tw::rounding::kExactTiny, -tw::rounding::kExactTiny,
                                    0x1p-480, 0x1p-481, 0x1p-1022 * 3.0, 1.0, -1.0, 0.1, -0.1, 3.0,
                                    1.92, 0.002, 0x1p1000, -0x1p1000, 0x1p-1000};
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> wide(-1074, 1023);
  std::uniform_int_distribution<int> moderate(-30, 10);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  std::vector<double> out(special);
  while (out.size() < n) {
    const bool far = rng() % 3 == 0;
    const double v = std::ldexp(mantissa(rng), far ? wide(rng) : moderate(rng));
    if (std::isfinite(v)) out.push_back((rng() & 1) ? v : -v);
  }
  return out;
}

}  // namespace

TEST(EmbeddedRounding, IsTheTightestDirectedBoundByMpfr) {
  if (skip_without_avx512()) GTEST_SKIP() << "no AVX-512F";
  namespace er = tw::embedded_rounding;
  const std::vector<double> xs = operands(3000, 1788);
  std::mt19937_64 rng(2026);
  std::size_t failures = 0, cases = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    for (int k = 0; k < 8; ++k) {
      const double x = xs[i];
      double y = xs[rng() % xs.size()];
      if (k == 1) y = -x * (1.0 + std::ldexp(1.0, -52 + static_cast<int>(rng() % 3)));  // cancellation
      if (k == 2) y = x;
      if (k == 3) y = -x;  // exact zero: -0 rounded down, +0 up (IEEE 754 6.3)
      const struct {
        Op op;
        double down, up;
      } got[] = {{Op::kAdd, er::add_down(x, y), er::add_up(x, y)},
                 {Op::kSub, er::sub_down(x, y), er::sub_up(x, y)},
                 {Op::kMul, er::mul_down(x, y), er::mul_up(x, y)}};
      for (const auto& g : got) {
        ++cases;
        const double d = oracle(g.op, x, y, MPFR_RNDD), u = oracle(g.op, x, y, MPFR_RNDU);
        if (!(g.down == d && g.up == u)) {
          if (++failures <= 5) {
            ADD_FAILURE() << "op " << static_cast<int>(g.op) << " x = " << x << " y = " << y << ": got ["
                          << g.down << ", " << g.up << "], exact rounding [" << d << ", " << u << "]";
          }
        }
      }
    }
  }
  EXPECT_EQ(failures, 0u) << "of " << cases;
  EXPECT_GE(cases, 70000u);
}

TEST(EmbeddedRounding, EqualsRoundingHppOrIsTighter) {
  if (skip_without_avx512()) GTEST_SKIP() << "no AVX-512F";
  namespace er = tw::embedded_rounding;
  namespace rd = tw::rounding;
  const std::vector<double> xs = operands(4000, 99);
  std::mt19937_64 rng(7);
  std::size_t equal = 0, tighter = 0, looser = 0;
  auto count = [&](double e_down, double r_down, double e_up, double r_up) {
    if (e_down < r_down || e_up > r_up) {
      ++looser;
    } else if (e_down == r_down && e_up == r_up) {
      ++equal;
    } else {
      ++tighter;
    }
  };
  for (int k = 0; k < 200000; ++k) {
    const double x = xs[rng() % xs.size()];
    const double y = (k % 5 == 0) ? -x : xs[rng() % xs.size()];
    count(er::add_down(x, y), rd::add_down(x, y), er::add_up(x, y), rd::add_up(x, y));
    count(er::sub_down(x, y), rd::sub_down(x, y), er::sub_up(x, y), rd::sub_up(x, y));
    count(er::mul_down(x, y), rd::mul_down(x, y), er::mul_up(x, y), rd::mul_up(x, y));
    // Where rounding.hpp is exact (a product at or above kExactTiny, or zero),
    // the two agree exactly.
    const double p = std::fabs(x * y);
    if ((p >= rd::kExactTiny && p <= DBL_MAX) || x == 0.0 || y == 0.0) {
      ASSERT_EQ(er::mul_down(x, y), rd::mul_down(x, y)) << x << " * " << y;
      ASSERT_EQ(er::mul_up(x, y), rd::mul_up(x, y)) << x << " * " << y;
    }
  }
  EXPECT_EQ(looser, 0u);
  EXPECT_GT(equal, 500000u);
  EXPECT_GT(tighter, 0u);  // the operands reach rounding.hpp's widening ranges
}
