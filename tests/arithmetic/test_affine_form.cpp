// Tests of AffineForm (affine_form.hpp, affine_elementary.hpp, affine_vector.hpp).
//
// Oracles, none of them the affine code itself:
//   * Interval arithmetic at a point: for a random value of the noise symbols eps,
//     the input point x(eps) is enclosed in a tight interval P and the expression
//     is evaluated on P with Interval (an enclosure of the exact value, H1's
//     arithmetic, tested against ITF1788 and MPFI). The affine result evaluated
//     at the same eps must meet it: if it did not, the exact value would be
//     outside the affine enclosure.
//   * MPFR at 8192 bits, where every operation of the tested expressions is exact
//     (checked through MPFR's ternary value): exact values for the rounding and
//     condensing tests.
//   * Geometry: a rotation keeps the bounding box of a rotated square.
#include <gtest/gtest.h>
#include <mpfr.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "tubewatch/arithmetic/affine_form.hpp"
#include "tubewatch/arithmetic/affine_vector.hpp"

using tubewatch::AffineTerm;
using tubewatch::AffineForm;
using tubewatch::AffineVector;
using tubewatch::Interval;
using tubewatch::NoiseSymbolId;
using tubewatch::NoiseSymbols;

namespace {

// ---------------------------------------------------------------------------
// Random expression trees
// ---------------------------------------------------------------------------
enum class Op { Var, Const, Add, Sub, Mul, Div, Sqr, Sqrt, Exp, Log, Sin, Cos, Atan, Neg, Scale, AddConst, Tan, Abs };

struct Node {
  Op op;
  int a = -1, b = -1;  // children (indices of earlier nodes)
  int var = 0;
  double c = 0.0;
};

struct Expr {
  std::vector<Node> nodes;  // topological order, the last one is the root
};

struct ExprGen {
  std::mt19937_64& rng;
  int nvars;
  bool affine_only;  // only + - neg scale add-constant (affine expressions)
  Expr e;

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  int pick(int n) { return static_cast<int>(std::uniform_int_distribution<int>(0, n - 1)(rng)); }

  int leaf() {
    Node n{};
    if (pick(4) == 0) {
      n.op = Op::Const;
      n.c = uniform(-3.0, 3.0);
    } else {
      n.op = Op::Var;
      n.var = pick(nvars);
    }
    e.nodes.push_back(n);
    return static_cast<int>(e.nodes.size()) - 1;
  }
  int build(int depth) {
    if (depth == 0 || pick(5) == 0) return leaf();
    Node n{};
    if (affine_only) {
      static constexpr Op ops[] = {Op::Add, Op::Sub, Op::Neg, Op::Scale, Op::AddConst};
      n.op = ops[pick(5)];
    } else {
      static constexpr Op ops[] = {Op::Add, Op::Sub, Op::Mul, Op::Div, Op::Sqr, Op::Sqrt, Op::Exp, Op::Log,
                                   Op::Sin, Op::Cos, Op::Atan, Op::Neg, Op::Scale, Op::Tan, Op::Abs};
      n.op = ops[pick(15)];
    }
    n.a = build(depth - 1);
    if (n.op == Op::Add || n.op == Op::Sub || n.op == Op::Mul || n.op == Op::Div) n.b = build(depth - 1);
    if (n.op == Op::Scale || n.op == Op::AddConst) n.c = uniform(-2.0, 2.0);
    e.nodes.push_back(n);
    return static_cast<int>(e.nodes.size()) - 1;
  }
};

/// Evaluates e over T (Interval or AffineForm); leaf(j) gives variable j.
/// domain_hit is set when an Interval argument leaves the domain of sqrt, log, /
/// (the exact point might then be outside the domain: nothing to compare).
template <class T, class Leaf>
T eval(const Expr& e, Leaf&& leaf, bool* domain_hit = nullptr) {
  std::vector<T> v;
  v.reserve(e.nodes.size());
  for (const Node& n : e.nodes) {
    switch (n.op) {
      case Op::Var: v.push_back(leaf(n.var)); break;
      case Op::Const: v.push_back(T(n.c)); break;
      case Op::Add: v.push_back(v[n.a] + v[n.b]); break;
      case Op::Sub: v.push_back(v[n.a] - v[n.b]); break;
      case Op::Mul: v.push_back(v[n.a] * v[n.b]); break;
      case Op::Div:
        if constexpr (std::is_same_v<T, Interval>) {
          if (domain_hit && v[n.b].contains(0.0)) *domain_hit = true;
        }
        v.push_back(v[n.a] / v[n.b]);
        break;
      case Op::Sqr: v.push_back(sqr(v[n.a])); break;
      case Op::Sqrt:
        if constexpr (std::is_same_v<T, Interval>) {
          if (domain_hit && v[n.a].lb() < 0.0) *domain_hit = true;
        }
        v.push_back(sqrt(v[n.a]));
        break;
      case Op::Exp: v.push_back(exp(v[n.a])); break;
      case Op::Log:
        if constexpr (std::is_same_v<T, Interval>) {
          if (domain_hit && v[n.a].lb() <= 0.0) *domain_hit = true;
        }
        v.push_back(log(v[n.a]));
        break;
      case Op::Sin: v.push_back(sin(v[n.a])); break;
      case Op::Cos: v.push_back(cos(v[n.a])); break;
      case Op::Atan: v.push_back(atan(v[n.a])); break;
      case Op::Tan: v.push_back(tan(v[n.a])); break;
      case Op::Abs: v.push_back(abs(v[n.a])); break;
      case Op::Neg: v.push_back(-v[n.a]); break;
      case Op::Scale: v.push_back(v[n.a] * n.c); break;
      case Op::AddConst: v.push_back(v[n.a] + n.c); break;
    }
  }
  return v.back();
}

struct Inputs {
  std::vector<Interval> box;
  std::vector<AffineForm> forms;
};

Inputs random_inputs(std::mt19937_64& rng, int nvars, NoiseSymbols& s) {
  Inputs in;
  std::uniform_real_distribution<double> center(-2.0, 2.0), logr(-4.0, 0.0);
  for (int j = 0; j < nvars; ++j) {
    const double c = center(rng), r = std::pow(10.0, logr(rng));
    in.box.emplace_back(c - r, c + r);
    in.forms.emplace_back(in.box.back(), s);
  }
  return in;
}

/// A random value of the symbols, with the end points -1 and 1 now and then.
double random_eps(std::mt19937_64& rng) {
  const int k = static_cast<int>(rng() % 8);
  if (k == 0) return -1.0;
  if (k == 1) return 1.0;
  return std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
}

/// Runs `cases` random expressions with `points` random points each; counts the
/// point checks made in `checks` (failures are reported by gtest).
void check_random_expressions(std::uint64_t seed, int cases, int points, int depth, long& checks,
                              int& bounded) {
  std::mt19937_64 rng(seed);
  checks = 0;
  bounded = 0;  // cases with a bounded, non-empty affine result (the test is not vacuous)
  const int nvars = 3;
  for (int k = 0; k < cases; ++k) {
    NoiseSymbols s;
    const Inputs in = random_inputs(rng, nvars, s);
    ExprGen gen{rng, nvars, false, {}};
    gen.build(depth);
    const AffineForm a = eval<AffineForm>(gen.e, [&](int j) { return in.forms[j]; });
    const Interval ra = a.to_interval();
    ASSERT_FALSE(std::isnan(ra.lb()) || std::isnan(ra.ub())) << "case " << k;
    if (!a.is_empty()) {
      ASSERT_FALSE(std::isnan(a.center()));
    }
    if (!a.is_empty() && a.is_bounded()) ++bounded;
    for (int p = 0; p < points; ++p) {
      std::map<NoiseSymbolId, double> eps;
      std::vector<Interval> point;
      for (int j = 0; j < nvars; ++j) {
        const double e = random_eps(rng);
        const auto& t = in.forms[j].terms();
        ASSERT_EQ(t.size(), 1u);
        eps[t[0].id] = e;
        // the exact point c + r*e, enclosed
        point.push_back(Interval(in.forms[j].center()) + Interval(t[0].coef) * Interval(e));
      }
      bool domain_hit = false;
      const Interval v = eval<Interval>(gen.e, [&](int j) { return point[j]; }, &domain_hit);
      if (domain_hit || v.is_empty()) continue;
      const Interval av = a.evaluate([&](NoiseSymbolId id) { return eps.at(id); });
      ++checks;
      ASSERT_TRUE(av.intersects(v)) << "case " << k << " point " << p << ": exact value in " << v
                                    << " but the affine form gives " << av << " (range " << ra << ")";
      ASSERT_TRUE(ra.intersects(v)) << "case " << k;
    }
  }
}

// ---------------------------------------------------------------------------
// MPFR helpers (exact arithmetic at 8192 bits for the tested expressions)
// ---------------------------------------------------------------------------
constexpr mpfr_prec_t kPrec = 8192;

struct Mp {
  mpfr_t v;
  Mp() { mpfr_init2(v, kPrec); mpfr_set_zero(v, 1); }
  explicit Mp(double d) { mpfr_init2(v, kPrec); mpfr_set_d(v, d, MPFR_RNDN); }
  Mp(const Mp& o) { mpfr_init2(v, kPrec); mpfr_set(v, o.v, MPFR_RNDN); }
  Mp& operator=(const Mp& o) { mpfr_set(v, o.v, MPFR_RNDN); return *this; }
  ~Mp() { mpfr_clear(v); }
};
int g_inexact = 0;  // count of inexact MPFR operations (must stay 0)
Mp operator+(const Mp& a, const Mp& b) { Mp r; g_inexact += mpfr_add(r.v, a.v, b.v, MPFR_RNDN) != 0; return r; }
Mp operator-(const Mp& a, const Mp& b) { Mp r; g_inexact += mpfr_sub(r.v, a.v, b.v, MPFR_RNDN) != 0; return r; }
Mp operator*(const Mp& a, const Mp& b) { Mp r; g_inexact += mpfr_mul(r.v, a.v, b.v, MPFR_RNDN) != 0; return r; }
bool operator<=(const Mp& a, const Mp& b) { return mpfr_lessequal_p(a.v, b.v) != 0; }

/// The exact set {x0 + sum_i x_i*eps_i + d : d in [-e, e], eps_i = eps(id) for the
/// ids in eps, free in [-1, 1] for the others} as [lo, hi] in MPFR.
struct MpRange { Mp lo, hi; };
MpRange exact_range(const AffineForm& x, const std::map<NoiseSymbolId, double>& eps) {
  Mp s(x.center()), free_rad(x.error());
  for (const auto& t : x.terms()) {
    const auto it = eps.find(t.id);
    if (it != eps.end()) {
      s = s + Mp(t.coef) * Mp(it->second);
    } else {
      free_rad = free_rad + Mp(std::fabs(t.coef));
    }
  }
  return {s - free_rad, s + free_rad};
}

double mpfr_to_double(const Mp& m) { return mpfr_get_d(m.v, MPFR_RNDN); }

}  // namespace

// ---------------------------------------------------------------------------
// The core
// ---------------------------------------------------------------------------

TEST(AffineFormCore, ConstructionFromAnIntervalIsSoundAndCorrelated) {
  NoiseSymbols s;
  const Interval box(0.1, 0.7);
  const AffineForm x(box, s);
  EXPECT_EQ(x.size(), 1u);
  EXPECT_EQ(x.error(), 0.0);
  EXPECT_TRUE(box.is_subset(x.to_interval()));
  EXPECT_LE(x.to_interval().diam(), box.diam() * (1 + 1e-15));
  const AffineForm y(box, s);
  EXPECT_NE(x.terms()[0].id, y.terms()[0].id);  // fresh symbol
  // a constant and a point interval carry no symbol
  EXPECT_EQ(AffineForm(2.5).to_interval(), Interval(2.5));
  EXPECT_EQ(AffineForm(Interval(2.5), s).size(), 0u);
  const AffineForm e = AffineForm::from_interval_as_error(box);
  EXPECT_EQ(e.size(), 0u);
  EXPECT_TRUE(box.is_subset(e.to_interval()));
}

TEST(AffineFormCore, SelfSubtractionIsExactlyZero) {
  NoiseSymbols s;
  const AffineForm x(Interval(0.1, 0.3), s);  // inexact center and radius
  const AffineForm y = x;
  EXPECT_EQ((x - y).to_interval(), Interval(0.0));
  EXPECT_EQ((x - x).to_interval(), Interval(0.0));
  EXPECT_EQ((x - y).size(), 0u);
  const AffineForm u(Interval(1.0, 3.0), s), v(Interval(-2.0, 6.0), s);
  EXPECT_EQ(((u + v) - (v + u)).to_interval(), Interval(0.0));
  EXPECT_EQ((2.0 * u - u - u).to_interval(), Interval(0.0));
  // the same expression in intervals does not cancel
  EXPECT_EQ((Interval(1.0, 3.0) - Interval(1.0, 3.0)), Interval(-2.0, 2.0));
}

TEST(AffineFormCore, SpecialFormsNeverGiveNaN) {
  NoiseSymbols s;
  const AffineForm x(Interval(-1.0, 2.0), s);
  const AffineForm ent = AffineForm(Interval::entire(), s);
  EXPECT_TRUE(ent.to_interval().is_entire());
  EXPECT_TRUE((x + ent).to_interval().is_entire());
  EXPECT_TRUE((x * ent).to_interval().is_entire());
  EXPECT_EQ((AffineForm(0.0) * ent).to_interval(), Interval(0.0));
  EXPECT_TRUE(AffineForm(Interval::empty(), s).to_interval().is_empty());
  EXPECT_TRUE((x + AffineForm::empty()).to_interval().is_empty());
  EXPECT_TRUE((x / 0.0).to_interval().is_empty());
  EXPECT_TRUE(AffineForm(std::numeric_limits<double>::quiet_NaN()).to_interval().is_empty());
  // overflow of a coefficient turns the form into the unbounded one
  const AffineForm big(Interval(1e308, 1.7e308), s);
  const AffineForm o = big * 1e10;
  EXPECT_TRUE(o.to_interval().is_entire());
  EXPECT_FALSE(std::isnan(o.center()));
  EXPECT_TRUE((big + big + big).to_interval().is_entire());
  EXPECT_TRUE((big * big).to_interval().is_entire());
  // half-lines and division by forms containing 0
  const AffineForm half(Interval(1.0, tubewatch::rounding::kInf), s);
  EXPECT_TRUE(half.to_interval().is_entire());
  EXPECT_TRUE((1.0 / x).to_interval().is_entire());
}

TEST(AffineFormCore, ProductEnclosesAndUsesTheTightRemainder) {
  NoiseSymbols s;
  const AffineForm x(Interval(1.0, 3.0), s), y(Interval(-1.0, 2.0), s);
  const AffineForm p = x * y;
  EXPECT_TRUE(Interval(-3.0, 6.0).is_subset(p.to_interval()));  // the exact range
  // x*x for x = 2 + eps: [1, 9] exactly is the range; affine sqr gives center 4.5,
  // 4*eps, error 0.5 (Chebyshev), range [0, 9]: no wider than the interval sqr.
  const AffineForm q = x * x;
  EXPECT_TRUE(Interval(1.0, 9.0).is_subset(q.to_interval()));
  EXPECT_LE(q.to_interval().diam(), 9.0 + 1e-12);
  // (x - 2)^2 has range [0, 1]; the naive product of radii would give [-1, 1]
  const AffineForm d = sqr(x - 2.0);
  EXPECT_TRUE(Interval(0.0, 1.0).is_subset(d.to_interval()));
  EXPECT_LE(d.to_interval().diam(), 1.0 + 1e-12);
}

TEST(AffineFormCore, IntervalOperandsEnterTheErrorTerm) {
  NoiseSymbols s;
  const AffineForm x(Interval(1.0, 3.0), s);
  const AffineForm y = x + Interval(-0.5, 0.5);
  EXPECT_EQ(y.size(), 1u);
  EXPECT_GE(y.error(), 0.5);
  EXPECT_TRUE(Interval(0.5, 3.5).is_subset(y.to_interval()));
  // the symbol survives: y - x is the interval alone
  EXPECT_TRUE(Interval(-0.5, 0.5).is_subset((y - x).to_interval()));
  EXPECT_LE((y - x).to_interval().diam(), 1.0 + 1e-12);
  const AffineForm z = x * Interval(2.0, 4.0);
  EXPECT_TRUE(Interval(2.0, 12.0).is_subset(z.to_interval()));
  const AffineForm w = x / Interval(2.0, 4.0);
  EXPECT_TRUE(Interval(0.25, 1.5).is_subset(w.to_interval()));
}

TEST(AffineFormCore, RandomExpressionsEncloseEveryPoint) {
  long checks = 0;
  int bounded = 0;
  check_random_expressions(20261213, 400, 12, 4, checks, bounded);
  EXPECT_GT(checks, 2000);
  EXPECT_GT(bounded, 300);
}

TEST(AffineFormLong, RandomExpressionsEncloseEveryPointLong) {
  long checks = 0;
  int bounded = 0;
  check_random_expressions(42, 40000, 25, 5, checks, bounded);
  EXPECT_GT(checks, 200000);
  std::cout << "point checks: " << checks << ", bounded results: " << bounded << " of 40000\n";
}

TEST(AffineFormCore, AffineExpressionsAreNeverWiderThanIntervals) {
  std::mt19937_64 rng(7);
  int strictly_tighter = 0;
  for (int k = 0; k < 500; ++k) {
    NoiseSymbols s;
    const Inputs in = random_inputs(rng, 3, s);
    ExprGen gen{rng, 3, true, {}};
    gen.build(5);
    const Interval ia = eval<AffineForm>(gen.e, [&](int j) { return in.forms[j]; }).to_interval();
    const Interval ii = eval<Interval>(gen.e, [&](int j) { return in.box[j]; });
    // up to the rounding of the coefficients (a few ulps of the magnitudes)
    const double slack = 1e-13 * (ii.mag() + 1.0);
    ASSERT_LE(ia.diam(), ii.diam() + slack) << "case " << k << ": affine " << ia << " interval " << ii;
    if (ia.diam() < 0.99 * ii.diam()) ++strictly_tighter;
  }
  EXPECT_GT(strictly_tighter, 50);  // the dependency effect shows on many of them
}

TEST(AffineFormCore, RotationDoesNotBlowUp) {
  NoiseSymbols s;
  const double pi = 3.14159265358979323846;
  const double th = 2 * pi / 100, c = std::cos(th), sn = std::sin(th);
  AffineForm x(Interval(-1.0, 1.0), s), y(Interval(-1.0, 1.0), s);
  Interval ix(-1.0, 1.0), iy(-1.0, 1.0);
  double max_width = 0.0;
  for (int k = 0; k < 100; ++k) {
    const AffineForm nx = c * x - sn * y, ny = sn * x + c * y;
    x = nx;
    y = ny;
    const Interval jx = c * ix - sn * iy, jy = sn * ix + c * iy;
    ix = jx;
    iy = jy;
    max_width = std::max(max_width, x.to_interval().diam());
    // the bounding box of the rotated square is at most sqrt(2) times as wide
    ASSERT_LE(x.to_interval().diam(), 2 * std::sqrt(2.0) * (1 + 1e-12)) << "step " << k;
  }
  // a full turn: back to the square, up to rounding
  // (the rounding errors of each step are anonymous error terms, which do wrap; they
  // stay at the 1e-12 level)
  EXPECT_NEAR(x.to_interval().diam(), 2.0, 1e-10);
  EXPECT_NEAR(y.to_interval().diam(), 2.0, 1e-10);
  EXPECT_TRUE(Interval(-1.0, 1.0).is_subset(x.to_interval().inflate(1e-10)));
  EXPECT_GT(ix.diam(), 100.0);  // the interval version wraps and blows up
}

// ---------------------------------------------------------------------------
// Rounding with huge, tiny and subnormal coefficients against exact MPFR values
// ---------------------------------------------------------------------------
TEST(AffineFormRounding, HugeTinyAndSubnormalCoefficientsKeepContainment) {
  std::mt19937_64 rng(99);
  const double mags[] = {1e300, 1e150, 1e16, 1.0, 0.1, 1e-16, 1e-150, 1e-300, 4.9e-324, 2.2e-308};
  auto mag = [&] { return mags[rng() % 10] * std::uniform_real_distribution<double>(-1.0, 1.0)(rng); };
  int checked = 0;
  for (int k = 0; k < 300; ++k) {
    NoiseSymbols s;
    // x = cx + rx*e1, y = cy + ry*e2 with coefficients of wild magnitudes
    const double cx = mag(), rx = std::fabs(mag()), cy = mag(), ry = std::fabs(mag());
    const double a = mag(), b = mag(), d = mag();
    const NoiseSymbolId i1 = s.fresh(), i2 = s.fresh();
    const AffineForm x = AffineForm::with_symbol(cx, i1, rx), y = AffineForm::with_symbol(cy, i2, ry);
    // products of two 1e300 overflow: those cases become unbounded (skipped below)
    const AffineForm z = a * x + b * y + x * y - x + d + (x - y) * 0.1;
    if (!z.is_bounded()) continue;
    for (int p = 0; p < 5; ++p) {
      const double e1 = random_eps(rng), e2 = random_eps(rng);
      g_inexact = 0;
      const Mp X = Mp(cx) + Mp(rx) * Mp(e1), Y = Mp(cy) + Mp(ry) * Mp(e2);
      // 0.1 is the double 0.1: exact in MPFR
      const Mp exact = Mp(a) * X + Mp(b) * Y + X * Y - X + Mp(d) + (X - Y) * Mp(0.1);
      ASSERT_EQ(g_inexact, 0) << "the oracle must be exact";
      const MpRange r = exact_range(z, {{i1, e1}, {i2, e2}});
      ASSERT_TRUE(r.lo <= exact && exact <= r.hi)
          << "case " << k << ": exact " << mpfr_to_double(exact) << " outside [" << mpfr_to_double(r.lo) << ", "
          << mpfr_to_double(r.hi) << "]";
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(AffineFormRounding, InexactSumsAreAccountedFor) {
  NoiseSymbols s;
  const AffineForm x(Interval(1e16, 1e16 + 4), s);
  const AffineForm y = (x + 0.1) - x;  // 1e16 + 0.1 is not a double
  EXPECT_TRUE(y.to_interval().contains(0.1));
  EXPECT_GT(y.error(), 0.0);
  EXPECT_LE(y.to_interval().diam(), 8.0);  // a few ulps of 1e16
}

// ---------------------------------------------------------------------------
// Non-affine functions
// ---------------------------------------------------------------------------
TEST(AffineFormElementary, ChebyshevApproximationsAreTightAndSound) {
  NoiseSymbols s;
  const Interval X(0.2, 0.6);
  const AffineForm x(X, s);
  // each result contains the interval image (a range enclosure) and, for convex or
  // concave f, its width is at most the image's width plus the Chebyshev error
  struct Case { const char* name; AffineForm fa; Interval fi; };
  const Case cases[] = {{"exp", exp(x), exp(X)},   {"log", log(x), log(X)},     {"sqrt", sqrt(x), sqrt(X)},
                        {"inv", inv(x), 1.0 / X},  {"sin", sin(x), sin(X)},     {"cos", cos(x), cos(X)},
                        {"atan", atan(x), atan(X)}, {"tan", tan(x * 0.5), tan(X * 0.5)}, {"sqr", sqr(x), sqr(X)}};
  for (const Case& c : cases) {
    EXPECT_TRUE(c.fi.is_subset(c.fa.to_interval().inflate(1e-15))) << c.name << " " << c.fa.to_interval() << " vs " << c.fi;
    EXPECT_LE(c.fa.to_interval().diam(), c.fi.diam() * 1.5 + 1e-3) << c.name;
    EXPECT_EQ(c.fa.size(), 1u) << c.name;  // the correlation with x is kept
  }
  // The best uniform linear approximation of exp on [a, b] (Chebyshev): slope
  // alpha = (e^b - e^a)/(b - a), error (g(a) - g(u))/2 with g = exp - alpha*t and
  // u = log(alpha). The affine error term must be that, up to rounding.
  const double a = 0.2, b = 0.6, alpha = (std::exp(b) - std::exp(a)) / (b - a), u = std::log(alpha);
  const double best = ((std::exp(a) - alpha * a) - (std::exp(u) - alpha * u)) / 2;
  const AffineForm ex = exp(x);
  EXPECT_GE(ex.error(), best * (1 - 1e-9));
  EXPECT_LE(ex.error(), best * 1.001 + 1e-12);
  EXPECT_EQ((ex - ex).to_interval(), Interval(0.0));
}

TEST(AffineFormElementary, OutOfDomainAndUnboundedFallBackSoundly) {
  NoiseSymbols s;
  const AffineForm neg(Interval(-3.0, -1.0), s), straddle(Interval(-1.0, 4.0), s);
  EXPECT_TRUE(sqrt(neg).to_interval().is_empty());
  EXPECT_TRUE(log(neg).to_interval().is_empty());
  EXPECT_TRUE(Interval(0.0, 2.0).is_subset(sqrt(straddle).to_interval()));
  EXPECT_TRUE(log(straddle).to_interval().ub() >= std::log(4.0));
  EXPECT_TRUE(inv(straddle).to_interval().is_entire());
  EXPECT_TRUE(tan(AffineForm(Interval(1.0, 2.0), s)).to_interval().is_entire());  // pi/2 inside
  EXPECT_TRUE(Interval(-1.0, 1.0).is_subset(sin(AffineForm(Interval(0.0, 100.0), s)).to_interval()));
  const AffineForm huge(Interval(0.0, 1000.0), s);
  const Interval e = exp(huge).to_interval();
  EXPECT_FALSE(std::isnan(e.lb()));
  EXPECT_EQ(e.ub(), std::numeric_limits<double>::infinity());
}

TEST(AffineFormElementary, AbsMinMaxPow) {
  NoiseSymbols s;
  const AffineForm x(Interval(-1.0, 3.0), s), y(Interval(0.0, 1.0), s);
  EXPECT_TRUE(Interval(0.0, 3.0).is_subset(abs(x).to_interval()));
  EXPECT_LE(abs(x).to_interval().diam(), 4.0);
  EXPECT_TRUE(Interval(-1.0, 1.0).is_subset(min(x, y).to_interval()));
  EXPECT_TRUE(Interval(0.0, 3.0).is_subset(max(x, y).to_interval()));
  const AffineForm p = AffineForm(Interval(2.0, 5.0), s);
  EXPECT_EQ(min(p, y).to_interval(), y.to_interval());  // the order is proved
  EXPECT_TRUE(Interval(8.0, 125.0).is_subset(pow(p, 3).to_interval()));
  EXPECT_TRUE(Interval(1.0 / 25, 0.25).is_subset(pow(p, -2).to_interval()));
  EXPECT_EQ(pow(p, 0).to_interval(), Interval(1.0));
}

// ---------------------------------------------------------------------------
// Condensing
// ---------------------------------------------------------------------------
TEST(AffineFormCondense, KeepsTheEnclosureOfTheVector) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t max_symbols : {2u, 5u, 8u}) {
    for (int k = 0; k < 20; ++k) {
      NoiseSymbols s;
      AffineVector in;
      for (int j = 0; j < 12; ++j) {
        const double c = u(rng), r = 0.5 * (u(rng) + 1.0);
        in.emplace_back(Interval(c - r, c + r), s);
      }
      AffineVector v(3);
      for (auto& c : v) {
        c = AffineForm(u(rng));
        for (int j = 0; j < 12; ++j) c += u(rng) * in[static_cast<std::size_t>(j)];
        c += 0.1 * in[0] * in[1];  // an error term too
      }
      const AffineVector before = v;
      const std::uint64_t symbols_before = s.count();
      condense(v, max_symbols, s);
      ASSERT_LE(tubewatch::count_symbols(v), max_symbols);
      // for values of the OLD symbols the condensed forms, with the old symbols at
      // the same values and the fresh ones free, contain the exact old value sets
      for (int p = 0; p < 15; ++p) {
        std::map<NoiseSymbolId, double> eps;
        for (NoiseSymbolId id = 0; id < symbols_before; ++id) eps[id] = random_eps(rng);
        for (std::size_t c = 0; c < v.size(); ++c) {
          g_inexact = 0;
          const MpRange old_r = exact_range(before[c], eps), new_r = exact_range(v[c], eps);
          ASSERT_EQ(g_inexact, 0);
          ASSERT_TRUE(new_r.lo <= old_r.lo && old_r.hi <= new_r.hi) << "component " << c << " case " << k;
        }
      }
      // the ranges are kept too: the exact range of the old form is inside the new box
      for (std::size_t c = 0; c < v.size(); ++c) {
        const MpRange old_r = exact_range(before[c], {});
        const Interval box = v[c].to_interval();
        EXPECT_TRUE(Mp(box.lb()) <= old_r.lo && old_r.hi <= Mp(box.ub()));
      }
    }
  }
}

TEST(AffineFormCondense, KeepsTheHeaviestSymbolsAndTheirCorrelation) {
  NoiseSymbols s;
  const AffineForm big(Interval(-10.0, 10.0), s), small1(Interval(0.0, 0.01), s), small2(Interval(0.0, 0.02), s),
      small3(Interval(0.0, 0.04), s);
  AffineVector v{big + small1 + small3, big - small2};
  EXPECT_EQ(tubewatch::count_symbols(v), 4u);
  condense(v, 3, s);  // 3 symbols for 2 components: keep 1, plus one fresh each
  EXPECT_EQ(tubewatch::count_symbols(v), 3u);
  EXPECT_EQ(v[0].coefficient(big.terms()[0].id), 10.0);
  EXPECT_EQ(v[0].error(), 0.0);  // the merged terms became a fresh symbol
  // the difference still cancels the big symbol: its range is the small ones' only
  EXPECT_LE((v[0] - v[1]).to_interval().diam(), 0.2);
  AffineForm one = big + small1 + small2;
  condense(one, 1);
  EXPECT_EQ(one.size(), 1u);
  // exact range of the original inside the condensed box
  const MpRange r = exact_range(big + small1 + small2, {});
  EXPECT_TRUE(Mp(one.to_interval().lb()) <= r.lo && r.hi <= Mp(one.to_interval().ub()));
}

TEST(AffineFormCondense, VectorEnclosuresAsBoxes) {
  NoiseSymbols s;
  const std::vector<Interval> box{Interval(0.0, 1.0), Interval(-2.0, -1.0), Interval(5.0)};
  const AffineVector v = tubewatch::make_affine_vector(box, s);
  EXPECT_EQ(tubewatch::count_symbols(v), 2u);  // the point interval needs no symbol
  const tubewatch::IntervalVector iv = tubewatch::to_interval(v);
  ASSERT_EQ(iv.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(box[i].is_subset(iv[i]));
  const std::array<AffineForm, 2> a{v[0], v[0] - v[0]};
  const tubewatch::Box<2> b = tubewatch::to_box(a);
  EXPECT_TRUE(box[0].is_subset(b[0]));
  EXPECT_EQ(b[1], Interval(0.0));
}

// replace_terms_and_error (the QR condensation's building block): the kept terms
// stay, the added ones follow in order, the error is replaced; ids out of order are
// a logic error; a non-finite coefficient or a NaN error gives the unbounded form.
TEST(AffineFormReplaceTerms, KeepsAddsAndRefusesWhatItMust) {
  NoiseSymbols s;
  const NoiseSymbolId a = s.fresh(), b = s.fresh(), c = s.fresh(), d = s.fresh();
  const AffineForm x = AffineForm::with_symbol(1.0, a, 0.5) + AffineForm::with_symbol(0.0, b, 0.25) + Interval(-0.1, 0.1);
  AffineForm y = x;
  const std::vector<AffineTerm> added = {{c, 0.125}, {d, 0.0}};
  y.replace_terms_and_error([&](NoiseSymbolId id) { return id == a; }, added, 0.01);
  EXPECT_EQ(y.center(), x.center());
  ASSERT_EQ(y.size(), 2u);
  EXPECT_EQ(y.coefficient(a), 0.5);
  EXPECT_EQ(y.coefficient(b), 0.0);
  EXPECT_EQ(y.coefficient(c), 0.125);
  EXPECT_EQ(y.error(), 0.01);
  AffineForm z = x;
  const std::vector<AffineTerm> backwards = {{a, 1.0}};
  EXPECT_THROW(z.replace_terms_and_error([](NoiseSymbolId) { return true; }, backwards, 0.0), std::invalid_argument);
  AffineForm u = x;
  const std::vector<AffineTerm> infinite = {{c, std::numeric_limits<double>::infinity()}};
  u.replace_terms_and_error([](NoiseSymbolId) { return true; }, infinite, 0.0);
  EXPECT_FALSE(u.is_bounded());
  AffineForm v = x;
  v.replace_terms_and_error([](NoiseSymbolId) { return true; }, {}, std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(v.is_bounded());
}
