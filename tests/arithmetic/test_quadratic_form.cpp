// Tests of QuadraticForm (quadratic_form.hpp).
//
// Oracles, none of them the quadratic code itself:
//   * Interval arithmetic at a point (as test_affine_form.cpp): for a random value
//     of the symbols eps, the inputs x(eps) are enclosed in tight intervals and
//     the expression is evaluated on them with Interval; the form evaluated at the
//     same eps, and its range, must meet that enclosure of the exact value.
//   * Closed-form ranges of small polynomials (bilinear forms, one-symbol
//     quadratics) computed by hand, and dense sampling of random forms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <vector>

#include "tubewatch/arithmetic/quadratic_form.hpp"

using tubewatch::AffineForm;
using tubewatch::Interval;
using tubewatch::NoiseSymbolId;
using tubewatch::NoiseSymbols;
using tubewatch::QuadraticForm;

namespace {

// ---------------------------------------------------------------------------
// Random expression trees (the generator of test_affine_form.cpp, with more products)
// ---------------------------------------------------------------------------
enum class Op { Var, Const, Add, Sub, Mul, Div, Sqr, Sqrt, Exp, Log, Sin, Cos, Atan, Neg, Scale, AddConst, Tan, Abs,
                Min, Max, Pow3, MulInterval };

struct Node {
  Op op;
  int a = -1, b = -1;
  int var = 0;
  double c = 0.0;
};

struct ExprGen {
  std::mt19937_64& rng;
  int nvars;
  bool polynomial;  // only + - * neg scale add-constant sqr pow3 (polynomial expressions)
  std::vector<Node> nodes;

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  int pick(int n) { return static_cast<int>(std::uniform_int_distribution<int>(0, n - 1)(rng)); }

  int leaf() {
    Node n{};
    if (pick(5) == 0) {
      n.op = Op::Const;
      n.c = uniform(-3.0, 3.0);
    } else {
      n.op = Op::Var;
      n.var = pick(nvars);
    }
    nodes.push_back(n);
    return static_cast<int>(nodes.size()) - 1;
  }
  int build(int depth) {
    if (depth == 0 || pick(6) == 0) return leaf();
    Node n{};
    if (polynomial) {
      static constexpr Op ops[] = {Op::Add, Op::Sub, Op::Mul, Op::Mul, Op::Neg, Op::Scale, Op::AddConst, Op::Sqr,
                                   Op::Pow3, Op::MulInterval};
      n.op = ops[pick(10)];
    } else {
      static constexpr Op ops[] = {Op::Add, Op::Sub, Op::Mul, Op::Mul, Op::Div, Op::Sqr, Op::Sqrt, Op::Exp,
                                   Op::Log, Op::Sin, Op::Cos, Op::Atan, Op::Neg, Op::Scale, Op::Tan, Op::Abs,
                                   Op::Min, Op::Max, Op::Pow3, Op::MulInterval};
      n.op = ops[pick(20)];
    }
    n.a = build(depth - 1);
    if (n.op == Op::Add || n.op == Op::Sub || n.op == Op::Mul || n.op == Op::Div || n.op == Op::Min ||
        n.op == Op::Max)
      n.b = build(depth - 1);
    if (n.op == Op::Scale || n.op == Op::AddConst || n.op == Op::MulInterval) n.c = uniform(-2.0, 2.0);
    nodes.push_back(n);
    return static_cast<int>(nodes.size()) - 1;
  }
};

/// Evaluates the tree over T; domain_hit as in test_affine_form.cpp.
template <class T, class Leaf>
T eval(const std::vector<Node>& nodes, Leaf&& leaf, bool* domain_hit = nullptr) {
  using std::max;
  using std::min;
  std::vector<T> v;
  v.reserve(nodes.size());
  auto hit = [&](bool h) {
    if (domain_hit && h) *domain_hit = true;
  };
  for (const Node& n : nodes) {
    switch (n.op) {
      case Op::Var: v.push_back(leaf(n.var)); break;
      case Op::Const: v.push_back(T(n.c)); break;
      case Op::Add: v.push_back(v[n.a] + v[n.b]); break;
      case Op::Sub: v.push_back(v[n.a] - v[n.b]); break;
      case Op::Mul: v.push_back(v[n.a] * v[n.b]); break;
      case Op::Div:
        if constexpr (std::is_same_v<T, Interval>) hit(v[n.b].contains(0.0));
        v.push_back(v[n.a] / v[n.b]);
        break;
      case Op::Sqr: v.push_back(sqr(v[n.a])); break;
      case Op::Sqrt:
        if constexpr (std::is_same_v<T, Interval>) hit(v[n.a].lb() < 0.0);
        v.push_back(sqrt(v[n.a]));
        break;
      case Op::Exp: v.push_back(exp(v[n.a])); break;
      case Op::Log:
        if constexpr (std::is_same_v<T, Interval>) hit(v[n.a].lb() <= 0.0);
        v.push_back(log(v[n.a]));
        break;
      case Op::Sin: v.push_back(sin(v[n.a])); break;
      case Op::Cos: v.push_back(cos(v[n.a])); break;
      case Op::Atan: v.push_back(atan(v[n.a])); break;
      case Op::Tan: v.push_back(tan(v[n.a])); break;
      case Op::Abs: v.push_back(abs(v[n.a])); break;
      case Op::Min: v.push_back(min(v[n.a], v[n.b])); break;
      case Op::Max: v.push_back(max(v[n.a], v[n.b])); break;
      case Op::Pow3: v.push_back(pow(v[n.a], 3)); break;
      case Op::Neg: v.push_back(-v[n.a]); break;
      case Op::Scale: v.push_back(v[n.a] * n.c); break;
      case Op::AddConst: v.push_back(v[n.a] + n.c); break;
      case Op::MulInterval: v.push_back(v[n.a] * Interval(n.c, n.c + 0.25)); break;
    }
  }
  return v.back();
}

double random_eps(std::mt19937_64& rng) {
  const int k = static_cast<int>(rng() % 8);
  if (k == 0) return -1.0;
  if (k == 1) return 1.0;
  return std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
}

/// Random expressions on `nvars` inputs, each c + r*eps with a fresh symbol (the
/// first `nprimary` primary, the others not); `points` random eps each.
void check_random_expressions(std::uint64_t seed, int cases, int points, int depth, bool polynomial, long& checks,
                              int& bounded) {
  std::mt19937_64 rng(seed);
  checks = 0;
  bounded = 0;
  const int nvars = 4, nprimary = 3;
  std::uniform_real_distribution<double> center(-2.0, 2.0), logr(-3.0, 0.0);
  for (int k = 0; k < cases; ++k) {
    NoiseSymbols s;
    std::vector<QuadraticForm> in;
    std::vector<double> c(nvars), r(nvars);
    for (int j = 0; j < nvars; ++j) {
      c[j] = center(rng);
      r[j] = std::pow(10.0, logr(rng));
      in.push_back(QuadraticForm::with_symbol(c[j], s.fresh(), r[j], j < nprimary));
    }
    ExprGen gen{rng, nvars, polynomial, {}};
    gen.build(depth);
    const QuadraticForm q = eval<QuadraticForm>(gen.nodes, [&](int j) { return in[j]; });
    const Interval rq = q.to_interval();
    ASSERT_FALSE(std::isnan(rq.lb()) || std::isnan(rq.ub())) << "case " << k;
    if (!q.is_empty() && q.is_bounded()) ++bounded;
    for (int p = 0; p < points; ++p) {
      std::map<NoiseSymbolId, double> eps;
      std::vector<Interval> point;
      for (int j = 0; j < nvars; ++j) {
        const double e = random_eps(rng);
        eps[static_cast<NoiseSymbolId>(j)] = e;
        point.push_back(Interval(c[j]) + Interval(r[j]) * Interval(e));
      }
      bool domain_hit = false;
      const Interval v = eval<Interval>(gen.nodes, [&](int j) { return point[j]; }, &domain_hit);
      if (domain_hit || v.is_empty()) continue;
      const Interval qv = q.evaluate([&](NoiseSymbolId id) { return eps.at(id); });
      ++checks;
      ASSERT_TRUE(qv.intersects(v)) << "case " << k << " point " << p << ": exact value in " << v
                                    << " but the quadratic form gives " << qv;
      ASSERT_TRUE(rq.intersects(v)) << "case " << k << " point " << p << ": exact value in " << v << ", range " << rq;
    }
  }
}

/// A random form with a quadratic part: products of random affine inputs in
/// `nsym` primary symbols plus a non-primary symbol and an error term.
QuadraticForm random_quadratic(std::mt19937_64& rng, int nsym, bool with_error = true) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto lin = [&] {
    QuadraticForm f(u(rng));
    for (int j = 0; j < nsym; ++j) f = f + QuadraticForm::with_symbol(0.0, static_cast<NoiseSymbolId>(j), u(rng));
    return f;
  };
  QuadraticForm f = lin() * lin() + lin() * u(rng);
  f = f + QuadraticForm::with_symbol(0.0, 100, 0.1 * u(rng), false);
  if (with_error) f = f + Interval(-0.01, 0.01);
  return f;
}

}  // namespace

TEST(QuadraticFormCore, ProductsOfPrimarySymbolsAreKeptExactly) {
  NoiseSymbols s;
  const QuadraticForm x(Interval(1.0, 3.0), s), y(Interval(-1.0, 1.0), s);  // 2 + e0, e1
  const QuadraticForm z = x * y;                                           // 2 e1 + e0 e1
  EXPECT_EQ(z.error(), 0.0);
  ASSERT_EQ(z.quadratic_terms().size(), 1u);
  EXPECT_EQ(z.quadratic_terms()[0].coef, 1.0);
  // range of 2 e1 + e0 e1 over the square: [-3, 3], exactly
  EXPECT_EQ(z.to_interval().lb(), -3.0);
  EXPECT_EQ(z.to_interval().ub(), 3.0);
  // x*y - y*x cancels exactly (affine arithmetic leaves 2 * |e0 e1| = [-2, 2])
  const QuadraticForm d = x * y - y * x;
  EXPECT_EQ(d.to_interval().lb(), 0.0);
  EXPECT_EQ(d.to_interval().ub(), 0.0);
}

TEST(QuadraticFormCore, RangeOfKnownBilinearFormsIsExactWithinRounding) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 500; ++k) {
    const double c = u(rng), a = u(rng), b = u(rng), kk = u(rng);
    NoiseSymbols s;
    const QuadraticForm e1(Interval(-1.0, 1.0), s), e2(Interval(-1.0, 1.0), s);
    const QuadraticForm x = c + a * e1 + b * e2 + kk * (e1 * e2);
    // bilinear: the extremes are at the four corners
    double lo = 1e300, hi = -1e300;
    for (double v1 : {-1.0, 1.0})
      for (double v2 : {-1.0, 1.0}) {
        const double val = c + a * v1 + b * v2 + kk * v1 * v2;
        lo = std::min(lo, val);
        hi = std::max(hi, val);
      }
    const Interval r = x.to_interval();
    EXPECT_LE(r.lb(), lo + 1e-14) << k;
    EXPECT_GE(r.ub(), hi - 1e-14) << k;
    EXPECT_GE(r.lb(), lo - 1e-13) << k;  // tight: within rounding of the exact range
    EXPECT_LE(r.ub(), hi + 1e-13) << k;
  }
}

TEST(QuadraticFormCore, SquaresUseMonotonicityAndConvexity) {
  NoiseSymbols s;
  const QuadraticForm e(Interval(-1.0, 1.0), s);
  // e + 0.3 e^2 is increasing on [-1, 1]: exact range [-0.7, 1.3] (the plain
  // relaxation eps^2 in [0, 1] would give [-1, 1.3])
  const Interval r1 = (e + 0.3 * sqr(e)).to_interval();
  EXPECT_NEAR(r1.lb(), -0.7, 1e-15);
  EXPECT_NEAR(r1.ub(), 1.3, 1e-15);
  // e^2: convex, its max is at a vertex; its min 0 comes from the relaxation
  const Interval r2 = sqr(e).to_interval();
  EXPECT_EQ(r2.lb(), 0.0);
  EXPECT_EQ(r2.ub(), 1.0);
  // 0.1 e - e^2 (concave, not monotone): exact range [-1.1, 0.0025]; the bound
  // must contain it (relaxed: max <= 0.1)
  const Interval r3 = (0.1 * e - sqr(e)).to_interval();
  EXPECT_LE(r3.lb(), -1.1);
  EXPECT_GE(r3.lb(), -1.1 - 1e-15);
  EXPECT_GE(r3.ub(), 0.0025);
  EXPECT_LE(r3.ub(), 0.1 + 1e-15);
}

TEST(QuadraticFormCore, RangeContainsDenseSamplesOfRandomForms) {
  std::mt19937_64 rng(11);
  for (int k = 0; k < 200; ++k) {
    const int nsym = 1 + k % 7;  // 7 symbols: beyond the enumeration limit, per-term bound
    // no error term: the evaluation at a point is then tight (rounding only), so
    // meeting the range is a real test of the vertex bound
    const QuadraticForm f = random_quadratic(rng, nsym, false);
    ASSERT_LT(f.error(), 1e-13);
    const Interval r = f.to_interval();
    for (int p = 0; p < 300; ++p) {
      std::map<NoiseSymbolId, double> eps;
      for (int j = 0; j < nsym; ++j) eps[static_cast<NoiseSymbolId>(j)] = random_eps(rng);
      eps[100] = random_eps(rng);
      const Interval v = f.evaluate([&](NoiseSymbolId id) { return eps.at(id); });
      ASSERT_LT(v.diam(), 1e-12);
      ASSERT_TRUE(r.intersects(v)) << k << " " << r << " " << v;
    }
  }
}

TEST(QuadraticFormCore, AffineReductionEnclosesTheForm) {
  std::mt19937_64 rng(13);
  for (int k = 0; k < 200; ++k) {
    const QuadraticForm f = random_quadratic(rng, 3);
    const AffineForm a = f.to_affine();
    const Interval rf = f.to_interval(), ra = a.to_interval();
    EXPECT_TRUE(rf.is_subset(ra.inflate(1e-13))) << rf << " " << ra;
    for (int p = 0; p < 100; ++p) {
      std::map<NoiseSymbolId, double> eps;
      for (int j = 0; j < 3; ++j) eps[static_cast<NoiseSymbolId>(j)] = random_eps(rng);
      eps[100] = random_eps(rng);
      const Interval vf = f.evaluate([&](NoiseSymbolId id) { return eps.at(id); });
      const Interval va = a.evaluate([&](NoiseSymbolId id) { return eps.at(id); });
      ASSERT_TRUE(vf.is_subset(va.inflate(1e-15))) << vf << " " << va;
    }
  }
}

TEST(QuadraticFormCore, SpecialFormsNeverGiveNaN) {
  NoiseSymbols s;
  const QuadraticForm x(Interval(1.0, 2.0), s);
  const QuadraticForm e = QuadraticForm::empty(), u = QuadraticForm::entire();
  EXPECT_TRUE((x * e).to_interval().is_empty());
  EXPECT_TRUE((x + u).to_interval().is_entire());
  EXPECT_TRUE((x * u).to_interval().is_entire());
  EXPECT_TRUE((QuadraticForm(0.0) * u).to_interval() == Interval(0.0));
  EXPECT_TRUE((x / 0.0).to_interval().is_empty());
  const QuadraticForm big = QuadraticForm::with_symbol(1e300, 0, 1e300);
  const Interval r = (big * big * big).to_interval();
  EXPECT_FALSE(std::isnan(r.lb()) || std::isnan(r.ub()));
  EXPECT_TRUE(r.is_entire());
  EXPECT_TRUE(sqrt(x - 10.0).to_interval().is_empty());
}

TEST(QuadraticFormCore, RandomPolynomialExpressionsEncloseEveryPoint) {
  long checks = 0;
  int bounded = 0;
  check_random_expressions(21, 400, 40, 5, true, checks, bounded);
  EXPECT_GT(checks, 10000);
  EXPECT_GT(bounded, 300);
}

TEST(QuadraticFormCore, RandomExpressionsEncloseEveryPoint) {
  long checks = 0;
  int bounded = 0;
  check_random_expressions(22, 400, 30, 4, false, checks, bounded);
  EXPECT_GT(checks, 5000);
  EXPECT_GT(bounded, 200);
}

TEST(QuadraticFormLong, RandomExpressionsEncloseEveryPointLong) {
  long checks = 0;
  int bounded = 0;
  check_random_expressions(23, 20000, 50, 6, true, checks, bounded);
  EXPECT_GT(checks, 500000);
  check_random_expressions(24, 20000, 50, 5, false, checks, bounded);
  EXPECT_GT(checks, 300000);
}

TEST(QuadraticFormCore, NonPrimarySymbolsAreBoundedNotKept) {
  NoiseSymbols s;
  const QuadraticForm p(Interval(-1.0, 1.0), s, true);
  const QuadraticForm n(Interval(-1.0, 1.0), s, false);
  const QuadraticForm z = p * n;
  EXPECT_TRUE(z.quadratic_terms().empty());
  EXPECT_GT(z.error(), 0.0);
  EXPECT_TRUE(Interval(-1.0, 1.0).is_subset(z.to_interval()));
  EXPECT_EQ((p * p).quadratic_terms().size(), 1u);
}
