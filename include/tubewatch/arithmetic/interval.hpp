#pragma once
// Interval: a closed interval of the extended reals with double bounds, the
// set-based flavour of IEEE Std 1788-2015 (empty set, unbounded intervals).
//
// A plain value type (two doubles, trivially copyable), in the style of IBEX /
// Codac: `a & b` is the intersection, `a | b` the hull. Every function states
// what it guarantees:
//   exact         the result is the mathematically exact set (no rounding),
//   tightest      the smallest interval with double bounds containing the set,
//   enclosure     contains the exact set, possibly a few ulps wider (the bound
//                 is stated with the function).
// Rounding is controlled as explained in rounding.hpp (round-to-nearest plus
// outward steps decided by error-free transformations; no change of the FPU
// mode). The elementary functions (pow, exp, log, sin, cos, tan, atan) are in
// interval_elementary.hpp, included at the end of this header.
//
// Representation: [lo, hi] with lo <= hi, lo < +inf, hi > -inf; the empty set
// is stored as [+inf, -inf], so that hull and intersection are min/max.
#include <algorithm>
#include <cmath>
#include <iosfwd>
#include <limits>

#include "tubewatch/arithmetic/branchless_rounding.hpp"
#include "tubewatch/arithmetic/rounding.hpp"

namespace tubewatch {

class Interval {
 public:
  /// [0, 0].
  constexpr Interval() noexcept : lo_(0.0), hi_(0.0) {}
  /// The degenerate interval [x, x] (exact). NaN gives the empty set.
  constexpr Interval(double x) noexcept  // NOLINT(google-explicit-constructor): like IBEX
      : lo_(x), hi_(x) {
    if (x != x || x == rounding::kInf || x == -rounding::kInf) set_empty();
  }
  /// [lo, hi] (exact). lo > hi, a NaN bound, lo = +inf or hi = -inf give the empty set.
  constexpr Interval(double lo, double hi) noexcept : lo_(lo), hi_(hi) {
    if (!(lo <= hi) || lo == rounding::kInf || hi == -rounding::kInf) set_empty();
  }

  static constexpr Interval empty() noexcept { return Interval(rounding::kInf, -rounding::kInf, Raw{}); }
  static constexpr Interval entire() noexcept { return Interval(-rounding::kInf, rounding::kInf, Raw{}); }
  /// Build from bounds known to be valid (lo <= hi or the empty pair); no checks.
  static constexpr Interval from_bounds_unchecked(double lo, double hi) noexcept {
    return Interval(lo, hi, Raw{});
  }

  // ---- bounds and measures ----------------------------------------------
  constexpr double lb() const noexcept { return lo_; }  ///< lower bound (+inf if empty)
  constexpr double ub() const noexcept { return hi_; }  ///< upper bound (-inf if empty)

  constexpr bool is_empty() const noexcept { return lo_ > hi_; }
  constexpr bool is_entire() const noexcept { return lo_ == -rounding::kInf && hi_ == rounding::kInf; }
  constexpr bool is_bounded() const noexcept {
    return is_empty() || (lo_ > -rounding::kInf && hi_ < rounding::kInf);
  }
  constexpr bool is_degenerate() const noexcept { return lo_ == hi_; }

  /// Midpoint: a double inside the interval (not an enclosure of anything).
  /// NaN for the empty set, 0 for the entire line, +-DBL_MAX for half-lines (IEEE 1788 mid).
  double mid() const noexcept;
  /// Radius: an upper bound of (hi - lo) / 2 such that [mid-rad, mid+rad] contains the interval.
  double rad() const noexcept;
  /// Width hi - lo, rounded up (an upper bound). NaN for the empty set.
  double diam() const noexcept {
    if (is_empty()) return std::numeric_limits<double>::quiet_NaN();
    return rounding::sub_up(hi_, lo_);
  }
  /// Magnitude max |x| (exact). NaN for the empty set.
  double mag() const noexcept {
    if (is_empty()) return std::numeric_limits<double>::quiet_NaN();
    return std::max(std::fabs(lo_), std::fabs(hi_));
  }
  /// Mignitude min |x| (exact). NaN for the empty set.
  double mig() const noexcept {
    if (is_empty()) return std::numeric_limits<double>::quiet_NaN();
    if (lo_ <= 0.0 && hi_ >= 0.0) return 0.0;
    return std::min(std::fabs(lo_), std::fabs(hi_));
  }

  // ---- predicates (all exact) --------------------------------------------
  constexpr bool contains(double x) const noexcept { return lo_ <= x && x <= hi_; }
  /// this is a subset of y (the empty set is a subset of everything).
  constexpr bool is_subset(const Interval& y) const noexcept {
    return is_empty() || (y.lo_ <= lo_ && hi_ <= y.hi_);
  }
  /// this is inside the interior of y (IEEE 1788 interior).
  constexpr bool is_interior_subset(const Interval& y) const noexcept {
    if (is_empty()) return true;
    const bool lo_ok = y.lo_ < lo_ || (y.lo_ == -rounding::kInf && lo_ == -rounding::kInf);
    const bool hi_ok = hi_ < y.hi_ || (y.hi_ == rounding::kInf && hi_ == rounding::kInf);
    return lo_ok && hi_ok;
  }
  constexpr bool intersects(const Interval& y) const noexcept {
    return std::max(lo_, y.lo_) <= std::min(hi_, y.hi_);
  }
  constexpr bool is_disjoint(const Interval& y) const noexcept { return !intersects(y); }
  constexpr bool operator==(const Interval& y) const noexcept {
    return (is_empty() && y.is_empty()) || (lo_ == y.lo_ && hi_ == y.hi_);
  }

  // ---- set operations (exact) --------------------------------------------
  /// Intersection (exact).
  friend constexpr Interval operator&(const Interval& x, const Interval& y) noexcept {
    const double l = std::max(x.lo_, y.lo_), h = std::min(x.hi_, y.hi_);
    return l <= h ? Interval(l, h, Raw{}) : empty();
  }
  /// Interval hull of the union (tightest).
  friend constexpr Interval operator|(const Interval& x, const Interval& y) noexcept {
    return Interval(std::min(x.lo_, y.lo_), std::max(x.hi_, y.hi_), Raw{});
  }
  Interval& operator&=(const Interval& y) noexcept { return *this = *this & y; }
  Interval& operator|=(const Interval& y) noexcept { return *this = *this | y; }

  /// [lo - r, hi + r], outward rounded (r >= 0).
  Interval inflate(double r) const noexcept {
    if (is_empty()) return *this;
    return Interval(branchless::sub_down(lo_, r), branchless::add_up(hi_, r), Raw{});
  }

  // ---- arithmetic ----------------------------------------------------------
  // + and - are tightest; *, / (and sqr, sqrt below) are tightest when the
  // bound's magnitude is >= 2^-960 and at most one ulp wider below that
  // (rounding.hpp: the side of the rounding error is known exactly).
  // +, - and * round through branchless_rounding.hpp: the same bounds as
  // rounding.hpp's, bit for bit (the proof is there, and the closed-loop
  // regression suite compares the two on random and special operands), with
  // the outward step chosen by a mask, because the side of a rounding error is
  // a coin toss and its branch was mispredicted about half the time
  // (docs/online.md, the drone model's online update, has the figures).
  friend Interval operator+(const Interval& x, const Interval& y) noexcept {
    if (x.is_empty() || y.is_empty()) return empty();
    return Interval(branchless::add_down(x.lo_, y.lo_), branchless::add_up(x.hi_, y.hi_), Raw{});
  }
  friend Interval operator-(const Interval& x, const Interval& y) noexcept {
    if (x.is_empty() || y.is_empty()) return empty();
    return Interval(branchless::sub_down(x.lo_, y.hi_), branchless::sub_up(x.hi_, y.lo_), Raw{});
  }
  /// Negation (exact).
  friend constexpr Interval operator-(const Interval& x) noexcept {
    return x.is_empty() ? x : Interval(-x.hi_, -x.lo_, Raw{});
  }
  /// Product (tightest above 2^-960, see above; case analysis on the signs).
  friend Interval operator*(const Interval& x, const Interval& y) noexcept;
  /// Quotient, set-based: {a / b : a in x, b in y, b != 0}, hull when y contains 0.
  friend Interval operator/(const Interval& x, const Interval& y) noexcept;

  Interval& operator+=(const Interval& y) noexcept { return *this = *this + y; }
  Interval& operator-=(const Interval& y) noexcept { return *this = *this - y; }
  Interval& operator*=(const Interval& y) noexcept { return *this = *this * y; }
  Interval& operator/=(const Interval& y) noexcept { return *this = *this / y; }

 private:
  struct Raw {};
  constexpr Interval(double lo, double hi, Raw) noexcept : lo_(lo), hi_(hi) {}
  constexpr void set_empty() noexcept {
    lo_ = rounding::kInf;
    hi_ = -rounding::kInf;
  }
  double lo_, hi_;
};

std::ostream& operator<<(std::ostream& os, const Interval& x);

// ---------------------------------------------------------------------------
// Inline definitions of the hot operations.
// ---------------------------------------------------------------------------

inline double Interval::mid() const noexcept {
  if (is_empty()) return std::numeric_limits<double>::quiet_NaN();
  if (is_entire()) return 0.0;
  if (lo_ == -rounding::kInf) return -std::numeric_limits<double>::max();
  if (hi_ == rounding::kInf) return std::numeric_limits<double>::max();
  const double m = 0.5 * (lo_ + hi_);
  if (std::isfinite(m)) return std::clamp(m, lo_, hi_);
  return 0.5 * lo_ + 0.5 * hi_;  // lo + hi overflowed; halves cannot
}

inline double Interval::rad() const noexcept {
  if (is_empty()) return std::numeric_limits<double>::quiet_NaN();
  const double m = mid();
  return std::max(rounding::sub_up(m, lo_), rounding::sub_up(hi_, m));
}

inline Interval operator*(const Interval& x, const Interval& y) noexcept {
  using branchless::mul_down;
  using branchless::mul_up;
  if (x.is_empty() || y.is_empty()) return Interval::empty();
  const double a = x.lo_, b = x.hi_, c = y.lo_, d = y.hi_;
  if ((a == 0.0 && b == 0.0) || (c == 0.0 && d == 0.0)) return Interval(0.0);
  if (a >= 0.0) {
    if (c >= 0.0) return Interval(mul_down(a, c), mul_up(b, d), Interval::Raw{});
    if (d <= 0.0) return Interval(mul_down(b, c), mul_up(a, d), Interval::Raw{});
    return Interval(mul_down(b, c), mul_up(b, d), Interval::Raw{});
  }
  if (b <= 0.0) {
    if (c >= 0.0) return Interval(mul_down(a, d), mul_up(b, c), Interval::Raw{});
    if (d <= 0.0) return Interval(mul_down(b, d), mul_up(a, c), Interval::Raw{});
    return Interval(mul_down(a, d), mul_up(a, c), Interval::Raw{});
  }
  // a < 0 < b
  if (c >= 0.0) return Interval(mul_down(a, d), mul_up(b, d), Interval::Raw{});
  if (d <= 0.0) return Interval(mul_down(b, c), mul_up(a, c), Interval::Raw{});
  return Interval(std::min(mul_down(a, d), mul_down(b, c)),
                  std::max(mul_up(a, c), mul_up(b, d)), Interval::Raw{});
}

inline Interval operator/(const Interval& x, const Interval& y) noexcept {
  using namespace rounding;
  if (x.is_empty() || y.is_empty()) return Interval::empty();
  const double a = x.lo_, b = x.hi_, c = y.lo_, d = y.hi_;
  if (c == 0.0 && d == 0.0) return Interval::empty();  // division by {0} only
  if (a == 0.0 && b == 0.0) return Interval(0.0);
  if (c > 0.0 || d < 0.0) {  // 0 not in y
    if (c > 0.0) {
      if (a >= 0.0) return Interval(div_down(a, d), div_up(b, c), Interval::Raw{});
      if (b <= 0.0) return Interval(div_down(a, c), div_up(b, d), Interval::Raw{});
      return Interval(div_down(a, c), div_up(b, c), Interval::Raw{});
    }
    if (a >= 0.0) return Interval(div_down(b, d), div_up(a, c), Interval::Raw{});
    if (b <= 0.0) return Interval(div_down(b, c), div_up(a, d), Interval::Raw{});
    return Interval(div_down(b, d), div_up(a, d), Interval::Raw{});
  }
  // 0 in y, y != {0}: the set {a/b, b != 0} and its hull.
  if (a < 0.0 && b > 0.0) return Interval::entire();
  if (c == 0.0) {  // y = [0, d], d > 0
    if (a >= 0.0) return Interval(div_down(a, d), kInf, Interval::Raw{});
    return Interval(-kInf, div_up(b, d), Interval::Raw{});  // b <= 0
  }
  if (d == 0.0) {  // y = [c, 0], c < 0
    if (a >= 0.0) return Interval(-kInf, div_up(a, c), Interval::Raw{});
    return Interval(div_down(b, c), kInf, Interval::Raw{});
  }
  // c < 0 < d: two half-lines, their hull is the whole line unless x contains only 0
  return Interval::entire();
}

inline Interval operator+(const Interval& x, double y) noexcept { return x + Interval(y); }
inline Interval operator+(double x, const Interval& y) noexcept { return Interval(x) + y; }
inline Interval operator-(const Interval& x, double y) noexcept { return x - Interval(y); }
inline Interval operator-(double x, const Interval& y) noexcept { return Interval(x) - y; }
inline Interval operator*(const Interval& x, double y) noexcept { return x * Interval(y); }
inline Interval operator*(double x, const Interval& y) noexcept { return Interval(x) * y; }
inline Interval operator/(const Interval& x, double y) noexcept { return x / Interval(y); }
inline Interval operator/(double x, const Interval& y) noexcept { return Interval(x) / y; }

/// Square {x^2} (tightest above 2^-960; tighter than x*x, which ignores the dependency).
inline Interval sqr(const Interval& x) noexcept {
  using namespace rounding;
  if (x.is_empty()) return x;
  const double m = x.mig(), M = x.mag();
  return Interval::from_bounds_unchecked(m == 0.0 ? 0.0 : mul_down(m, m), mul_up(M, M));
}

/// Square root of x intersected with [0, +inf) (tightest above 2^-960).
inline Interval sqrt(const Interval& x) noexcept {
  using namespace rounding;
  const Interval y = x & Interval(0.0, kInf);
  if (y.is_empty()) return y;
  return Interval::from_bounds_unchecked(sqrt_down(y.lb()), sqrt_up(y.ub()));
}

/// Absolute value (exact).
inline Interval abs(const Interval& x) noexcept {
  if (x.is_empty()) return x;
  return Interval::from_bounds_unchecked(x.mig(), x.mag());
}
/// {min(a, b)} (exact).
inline Interval min(const Interval& x, const Interval& y) noexcept {
  if (x.is_empty() || y.is_empty()) return Interval::empty();
  return Interval::from_bounds_unchecked(std::min(x.lb(), y.lb()), std::min(x.ub(), y.ub()));
}
/// {max(a, b)} (exact).
inline Interval max(const Interval& x, const Interval& y) noexcept {
  if (x.is_empty() || y.is_empty()) return Interval::empty();
  return Interval::from_bounds_unchecked(std::max(x.lb(), y.lb()), std::max(x.ub(), y.ub()));
}

/// Reciprocal {1 / a : a in x, a != 0} (as 1 / x: tightest above 2^-960; hull
/// when x contains 0; empty for x = [0, 0]).
inline Interval recip(const Interval& x) noexcept { return Interval(1.0) / x; }

// ---------------------------------------------------------------------------
// Integer-valued functions (IEEE 1788 sign, ceil, floor, trunc,
// roundTiesToEven, roundTiesToAway): all exact, since each is monotone
// non-decreasing and its value at a double is a double (or +-0, +-1).
// ---------------------------------------------------------------------------
namespace interval_detail {
template <class F>
inline Interval monotone_exact(const Interval& x, F f) noexcept {
  if (x.is_empty()) return x;
  const double lo = f(x.lb()), hi = f(x.ub());
  // Signed zeros to +0 (the set {0}).
  return Interval::from_bounds_unchecked(lo == 0.0 ? 0.0 : lo, hi == 0.0 ? 0.0 : hi);
}
}  // namespace interval_detail

/// {sign(a)} hull: [-1, -1], [0, 0], [1, 1], or a hull of them (exact).
inline Interval sign(const Interval& x) noexcept {
  return interval_detail::monotone_exact(
      x, [](double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); });
}
/// {ceil(a)} hull (exact).
inline Interval ceil(const Interval& x) noexcept {
  return interval_detail::monotone_exact(x, [](double v) { return std::ceil(v); });
}
/// {floor(a)} hull (exact).
inline Interval floor(const Interval& x) noexcept {
  return interval_detail::monotone_exact(x, [](double v) { return std::floor(v); });
}
/// {trunc(a)} hull (exact).
inline Interval trunc(const Interval& x) noexcept {
  return interval_detail::monotone_exact(x, [](double v) { return std::trunc(v); });
}
/// {round-half-to-even(a)} hull (exact; std::nearbyint in the default
/// round-to-nearest-even mode, which tubewatch never changes).
inline Interval round_ties_to_even(const Interval& x) noexcept {
  return interval_detail::monotone_exact(x, [](double v) { return std::nearbyint(v); });
}
/// {round-half-away-from-zero(a)} hull (exact; std::round).
inline Interval round_ties_to_away(const Interval& x) noexcept {
  return interval_detail::monotone_exact(x, [](double v) { return std::round(v); });
}

// ---------------------------------------------------------------------------
// IEEE 1788 boolean functions beyond the members (all exact). With the
// empty set stored as [+inf, -inf] the bound formulas give the standard's
// values for empty arguments too, as noted.
// ---------------------------------------------------------------------------

/// IEEE 1788 equal: same set.
constexpr bool equal(const Interval& x, const Interval& y) noexcept { return x == y; }
/// IEEE 1788 subset.
constexpr bool subset(const Interval& x, const Interval& y) noexcept { return x.is_subset(y); }
/// IEEE 1788 interior: x is inside the interior of y.
constexpr bool interior(const Interval& x, const Interval& y) noexcept {
  return x.is_interior_subset(y);
}
/// IEEE 1788 disjoint.
constexpr bool disjoint(const Interval& x, const Interval& y) noexcept { return x.is_disjoint(y); }
/// IEEE 1788 less (weakly less: inf x <= inf y and sup x <= sup y; true for
/// two empty sets, false for exactly one).
constexpr bool less(const Interval& x, const Interval& y) noexcept {
  return x.lb() <= y.lb() && x.ub() <= y.ub();
}
/// IEEE 1788 strictLess: inf x < inf y (or both -inf) and sup x < sup y (or
/// both +inf); true for two empty sets.
constexpr bool strictly_less(const Interval& x, const Interval& y) noexcept {
  if (x.is_empty() && y.is_empty()) return true;
  const bool lo_ok = x.lb() < y.lb() || (x.lb() == -rounding::kInf && y.lb() == -rounding::kInf);
  const bool hi_ok = x.ub() < y.ub() || (x.ub() == rounding::kInf && y.ub() == rounding::kInf);
  return lo_ok && hi_ok;
}
/// IEEE 1788 precedes: sup x <= inf y; true when either is empty.
constexpr bool precedes(const Interval& x, const Interval& y) noexcept {
  return x.is_empty() || y.is_empty() || x.ub() <= y.lb();
}
/// IEEE 1788 strictPrecedes: sup x < inf y; true when either is empty.
constexpr bool strictly_precedes(const Interval& x, const Interval& y) noexcept {
  return x.is_empty() || y.is_empty() || x.ub() < y.lb();
}
/// IEEE 1788 isSingleton: x = [a, a] for a real a.
constexpr bool is_singleton(const Interval& x) noexcept { return x.lb() == x.ub(); }
/// IEEE 1788 isCommonInterval: non-empty and bounded.
constexpr bool is_common(const Interval& x) noexcept { return !x.is_empty() && x.is_bounded(); }

}  // namespace tubewatch

#include "tubewatch/arithmetic/interval_elementary.hpp"
