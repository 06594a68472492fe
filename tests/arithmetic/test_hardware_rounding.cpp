// The hardware's directed rounding, both ways tubewatch uses it:
// embedded_rounding.hpp (AVX-512 per-instruction rounding) and
// upward_window.hpp (MXCSR set toward +inf for a scope), against two oracles:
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
// AVX-512F the embedded tests skip with a message (the instructions would
// fault); the window tests need x86-64 only. The window must also give the
// caller's MXCSR back exactly.
#include <gtest/gtest.h>
#include <mpfr.h>

#include <cfenv>
#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "tubewatch/arithmetic/embedded_rounding.hpp"
#include "tubewatch/arithmetic/rounding.hpp"
#include "tubewatch/arithmetic/upward_window.hpp"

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
  if (tw::EmbeddedRounding::kCompiled && tw::EmbeddedRounding::available()) return false;
  std::printf("[  SKIPPED ] this CPU has no AVX-512F: embedded_rounding.hpp is not used here\n");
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

// Runs the two checks on one implementation: `with_ops(f)` calls f(ops) with
// an object whose add_down, ..., mul_up are the functions under test.
template <class WithOps>
void expect_tightest_by_mpfr(WithOps with_ops) {
  const std::vector<double> xs = operands(3000, 1788);
  std::mt19937_64 rng(2026);
  std::size_t failures = 0, cases = 0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    for (int k = 0; k < 8; ++k) {
      const double x = xs[i];
      double y = xs[rng() % xs.size()];
      if (k == 1) y = -x * (1.0 + std::ldexp(1.0, -52 + static_cast<int>(rng() % 3)));  // cancellation
      if (k == 2) y = x;
      if (k == 3) y = -x;  // exact zero
      struct Got {
        Op op;
        double down, up;
      };
      Got got[3];
      with_ops([&](auto& ops) {
        got[0] = {Op::kAdd, ops.add_down(x, y), ops.add_up(x, y)};
        got[1] = {Op::kSub, ops.sub_down(x, y), ops.sub_up(x, y)};
        got[2] = {Op::kMul, ops.mul_down(x, y), ops.mul_up(x, y)};
      });
      for (const Got& g : got) {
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

template <class WithOps>
void expect_rounding_hpp_or_tighter(WithOps with_ops) {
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
    double r[6];
    with_ops([&](auto& ops) {
      r[0] = ops.add_down(x, y), r[1] = ops.add_up(x, y);
      r[2] = ops.sub_down(x, y), r[3] = ops.sub_up(x, y);
      r[4] = ops.mul_down(x, y), r[5] = ops.mul_up(x, y);
    });
    count(r[0], rd::add_down(x, y), r[1], rd::add_up(x, y));
    count(r[2], rd::sub_down(x, y), r[3], rd::sub_up(x, y));
    count(r[4], rd::mul_down(x, y), r[5], rd::mul_up(x, y));
    // Where rounding.hpp is exact (a product at or above kExactTiny, or zero),
    // the two agree exactly.
    const double p = std::fabs(x * y);
    if ((p >= rd::kExactTiny && p <= DBL_MAX) || x == 0.0 || y == 0.0) {
      ASSERT_EQ(r[4], rd::mul_down(x, y)) << x << " * " << y;
      ASSERT_EQ(r[5], rd::mul_up(x, y)) << x << " * " << y;
    }
  }
  EXPECT_EQ(looser, 0u);
  EXPECT_GT(equal, 500000u);
  EXPECT_GT(tighter, 0u);  // the operands reach rounding.hpp's widening ranges
}


auto embedded = [](auto&& f) {
  tw::EmbeddedRounding ops;
  f(ops);
};
// One window per call, as the stepper opens one per tick, in a function of
// its own (upward_window.hpp: no code of the caller may move into it).
template <class F>
[[gnu::noinline, gnu::noclone]] void in_window(F& f) {
  tw::UpwardWindow ops;
  f(ops);
}
auto window = [](auto&& f) { in_window(f); };

bool skip_without_window() {
  if (tw::UpwardWindow::kCompiled) return false;
  std::printf("[  SKIPPED ] not x86-64: upward_window.hpp is not used here\n");
  return true;
}

}  // namespace

TEST(EmbeddedRounding, IsTheTightestDirectedBoundByMpfr) {
  if (skip_without_avx512()) GTEST_SKIP() << "no AVX-512F";
  expect_tightest_by_mpfr(embedded);
}

TEST(EmbeddedRounding, EqualsRoundingHppOrIsTighter) {
  if (skip_without_avx512()) GTEST_SKIP() << "no AVX-512F";
  expect_rounding_hpp_or_tighter(embedded);
}

TEST(UpwardWindow, IsTheTightestDirectedBoundByMpfr) {
  if (skip_without_window()) GTEST_SKIP() << "not x86-64";
  expect_tightest_by_mpfr(window);
}

TEST(UpwardWindow, EqualsRoundingHppOrIsTighter) {
  if (skip_without_window()) GTEST_SKIP() << "not x86-64";
  expect_rounding_hpp_or_tighter(window);
}

// The window gives back the caller's mode: round to nearest after it (and
// plain arithmetic rounds to nearest again: 1 + 2^-60 is 1), and any other
// caller mode comes back unchanged too.
TEST(UpwardWindow, RestoresTheCallersRoundingMode) {
  if (skip_without_window()) GTEST_SKIP() << "not x86-64";
  volatile double one = 1.0, tiny = 0x1p-60;
  {
    tw::UpwardWindow w;
    EXPECT_GT(w.add_up(one, tiny), 1.0);
    EXPECT_EQ(w.add_down(one, tiny), 1.0);
  }
  EXPECT_EQ(std::fegetround(), FE_TONEAREST);
  EXPECT_EQ(one + tiny, 1.0);
  for (int mode : {FE_DOWNWARD, FE_UPWARD, FE_TOWARDZERO}) {
    ASSERT_EQ(std::fesetround(mode), 0);
    {
      tw::UpwardWindow w;
      EXPECT_GT(w.add_up(one, tiny), 1.0);
    }
    EXPECT_EQ(std::fegetround(), mode);
    std::fesetround(FE_TONEAREST);
  }
}
