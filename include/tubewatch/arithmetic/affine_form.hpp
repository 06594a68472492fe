#pragma once
// AffineForm: affine arithmetic (Comba and Stolfi 1993; Stolfi and de Figueiredo,
// "Self-validated numerical methods and applications", 1997; de Figueiredo and
// Stolfi, "Affine arithmetic: concepts and applications", Numerical Algorithms
// 37, 2004), in the variant with one accumulated error term of Messine's AF1 and
// of DynIbex's Affine2 (Ninin, Messine, Alexandre dit Sandretto):
//
//     x = x0 + sum_i x_i*eps_i + [-e, e],      eps_i in [-1, 1],  e >= 0.
//
// The eps_i are noise symbols shared between forms (NoiseSymbols hands them
// out): they carry the correlation, so x - x = 0 and a linear map applied to a
// box is a linear map of the symbols (no wrapping effect). The error term
// [-e, e] is anonymous: it belongs to this form only and never cancels.
//
// What a form means, and the guarantee: a form built from inputs encloses the
// exact real value of the expression for EVERY value of the inputs, as a
// function of the symbols: for each admissible eps there is a d in [-e, e]
// with value = x0 + sum x_i*eps_i + d (the "affine enclosure"). to_interval()
// is then an enclosure of the range.
//
// Rounding (how every floating-point error is accounted for): all coefficients
// are computed in round-to-nearest (no change of the FPU mode, see
// rounding.hpp for the build flags that make this IEEE 754 binary64 with no
// contraction or excess precision). The error of each rounded operation is
// bounded and added, rounded upward, to e:
//   * a + b: the error is computed EXACTLY by Knuth's TwoSum (two_sum_error);
//     when the sum is exact the form stays exact (x - x = 0 has e = 0). If an
//     intermediate overflows the error comes out inf/NaN and the form becomes
//     the unbounded one (sound).
//   * a * b and a / b: for the correctly rounded result r = fl(a op b),
//     |r - (a op b)| <= 2^-53 * |r| when r is normal (half an ulp of r; also at
//     a power of two, where the gap below is half as large), and <= 2^-1075 when
//     r is subnormal or a non-exact 0 (gradual underflow). rounding_bound()
//     returns next_up(2^-53*|r|) (>= denorm_min = 2^-1074 whenever r != 0) or
//     denorm_min for an underflow to 0: an upper bound in all cases.
//   * sums of these non-negative bounds are rounded up with up_add (next_up of
//     the round-to-nearest sum is >= the exact sum).
// Overflow of any coefficient turns the form into the unbounded form (center 0,
// no terms, e = +inf; to_interval() = entire), never NaN. The empty set (from an
// empty interval, or sqrt/log outside their domain) is a form with a NaN center;
// every operation propagates it and to_interval() returns Interval::empty().
//
// Non-affine functions (sqr, sqrt, inv, exp, ...) are in this header (sqr) and
// in affine_elementary.hpp (declared below, defined in src/arithmetic/).
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include "tubewatch/arithmetic/affine_terms.hpp"
#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/arithmetic/noise_symbols.hpp"
#include "tubewatch/arithmetic/rounding.hpp"

namespace tubewatch {

namespace affine_detail {

/// Upper bound of s + t for s, t >= 0 (next_up of the round-to-nearest sum; t = 0 exact).
inline double up_add(double s, double t) noexcept {
  return t == 0.0 ? s : rounding::next_up(s + t);
}

/// The exact rounding error (a + b) - s of s = fl(a + b) (Knuth's TwoSum, valid in
/// round-to-nearest; inf or NaN if s or an intermediate overflowed).
inline double two_sum_error(double a, double b, double s) noexcept {
  const double bb = s - a;
  return (a - (s - bb)) + (b - bb);
}

/// Upper bound of |r - (a op b)| for r = fl(a op b), op in {*, /}, a and b finite
/// (proof in the header comment). inf if r overflowed.
inline double rounding_bound(double r, bool exact_zero) noexcept {
  if (r == 0.0) return exact_zero ? 0.0 : std::numeric_limits<double>::denorm_min();
  return rounding::next_up(std::fabs(r) * 0x1p-53);
}
/// True for +-2^k with a normal k (a bit test: zero significand field, exponent
/// field neither 0 nor 2047).
inline bool is_power_of_two(double a) noexcept {
  const auto bits = std::bit_cast<std::uint64_t>(a);
  const auto exponent = (bits >> 52) & 0x7ffu;
  return (bits & 0xfffffffffffffull) == 0 && exponent != 0 && exponent != 0x7ffu;
}
/// Upper bound of |p - a*b| for p = fl(a*b): 0 when the product is known to be
/// exact (a factor 0, or a factor +-2^k and a normal result: only the exponent
/// changes), else rounding_bound(p).
inline double mul_rounding_bound(double a, double b, double p) noexcept {
  if (a == 0.0 || b == 0.0) return 0.0;
  if ((is_power_of_two(a) || is_power_of_two(b)) && std::fabs(p) >= DBL_MIN && std::fabs(p) <= DBL_MAX)
    return 0.0;
  return rounding_bound(p, false);
}

/// out = a * x term by term (terms that underflow to 0 dropped), the rounding
/// error of every coefficient, and of every dropped one, added to *rerr (an upper
/// bound). `out` must hold x.size() terms. AffineForm::scale and QuadraticForm::scale.
inline void scale_terms(std::span<const AffineTerm> x, double a, AffineTermList& out_terms, double* rerr_out) noexcept {
  double rerr = *rerr_out;
  AffineTerm* out = out_terms.data();
  for (const AffineTerm& t : x) {
    const double c = a * t.coef;
    rerr = up_add(rerr, mul_rounding_bound(a, t.coef, c));
    if (c != 0.0) *out++ = {t.id, c};  // an underflow to 0 is covered by rerr
  }
  out_terms.set_size(static_cast<std::size_t>(out - out_terms.data()));
  *rerr_out = rerr;
}

/// Outward bounds of the sum of the products x_k y_k of the shared symbols that
/// multiply eps_k^2 in [0, 1], split by sign (a product of one sign ranges over
/// [0, x_k y_k] or [x_k y_k, 0]).
struct DiagonalSums {
  double pos_lo = 0.0, pos_hi = 0.0, neg_lo = 0.0, neg_hi = 0.0;
};

/// The first-order part of a product (x_c + L_x)(y_c + L_y): out = x_c L_y + y_c L_x
/// over the merged, sorted symbols (terms that round to 0 dropped), the rounding
/// error of every coefficient added to *rerr (an upper bound, exact TwoSum errors
/// for the sums of a shared symbol); for every shared symbol k with diagonal(k), the
/// product x_k y_k (the coefficient of eps_k^2) accumulated into *d. `out` must hold
/// x.size() + y.size() terms (reserved by the caller). Used by AffineForm::mul
/// (every shared symbol) and QuadraticForm's product (the non-primary ones).
template <class Diagonal>
void product_first_order(std::span<const AffineTerm> x, double xc, std::span<const AffineTerm> y, double yc,
                         AffineTermList& out_terms, double* rerr_out, DiagonalSums* d_out, Diagonal diagonal) noexcept {
  using namespace rounding;
  // Local accumulators: stores through `out` could alias *rerr_out and *d_out,
  // which would force a reload of each at every term.
  double rerr = *rerr_out;
  DiagonalSums d = *d_out;
  AffineTerm* out = out_terms.data();
  const AffineTerm *a = x.data(), *ae = x.data() + x.size();
  const AffineTerm *b = y.data(), *be = y.data() + y.size();
  auto emit_one = [&](NoiseSymbolId id, double factor, double coef) {
    const double c = factor * coef;
    rerr = up_add(rerr, mul_rounding_bound(factor, coef, c));
    if (c != 0.0) *out++ = {id, c};
  };
  while (a != ae || b != be) {
    if (b == be || (a != ae && a->id < b->id)) {
      emit_one(a->id, yc, a->coef);
      ++a;
    } else if (a == ae || b->id < a->id) {
      emit_one(b->id, xc, b->coef);
      ++b;
    } else {
      const double p1 = xc * b->coef, p2 = yc * a->coef, c = p1 + p2;
      rerr = up_add(rerr, mul_rounding_bound(xc, b->coef, p1));
      rerr = up_add(rerr, mul_rounding_bound(yc, a->coef, p2));
      rerr = up_add(rerr, std::fabs(two_sum_error(p1, p2, c)));
      if (c != 0.0) *out++ = {a->id, c};
      if (diagonal(a->id)) {  // x_k y_k eps_k^2: its sign is the sign of the product
        if ((a->coef > 0.0) == (b->coef > 0.0)) {
          d.pos_lo = add_down(d.pos_lo, mul_down(a->coef, b->coef));
          d.pos_hi = add_up(d.pos_hi, mul_up(a->coef, b->coef));
        } else {
          d.neg_lo = add_down(d.neg_lo, mul_down(a->coef, b->coef));
          d.neg_hi = add_up(d.neg_hi, mul_up(a->coef, b->coef));
        }
      }
      ++a;
      ++b;
    }
  }
  out_terms.set_size(static_cast<std::size_t>(out - out_terms.data()));
  *rerr_out = rerr;
  *d_out = d;
}

}  // namespace affine_detail

/// An affine form x0 + sum_i x_i*eps_i + [-e, e] (see the file comment).
/// A value type; copies are cheap while the form has at most
/// AffineTermList::kInline terms (no heap).
class AffineForm {
 public:
  // ---- construction ------------------------------------------------------
  /// The exact constant 0.
  AffineForm() noexcept : center_(0.0), err_(0.0) {}
  /// The exact constant c (implicit, like Interval). NaN or an infinity gives the
  /// empty form, as Interval(c) does.
  AffineForm(double c) noexcept  // NOLINT(google-explicit-constructor): like Interval
      : center_(std::isfinite(c) ? c : std::numeric_limits<double>::quiet_NaN()), err_(0.0) {}
  /// A new independent quantity known to lie in x: center mid(x) plus rad(x)*eps
  /// with a fresh symbol of s (enclosure: [mid - rad, mid + rad] contains x, see
  /// Interval::rad). A degenerate x gives the exact constant (no symbol); an
  /// unbounded x the unbounded form, an empty x the empty form.
  AffineForm(const Interval& x, NoiseSymbols& s) : AffineForm(from_interval_as_error(x)) {
    if (err_ > 0.0 && err_ < rounding::kInf) {
      terms_.push_back({s.fresh(), err_});
      err_ = 0.0;
    }
  }
  /// x as a form without symbol: center mid(x), error term rad(x) (enclosure). The
  /// result is uncorrelated with everything (use it for an interval that has no
  /// identity, e.g. a Lagrange remainder).
  static AffineForm from_interval_as_error(const Interval& x) noexcept {
    if (x.is_empty()) return empty();
    if (!x.is_bounded()) return entire();
    AffineForm f;
    f.center_ = x.mid();
    f.err_ = x.rad();
    return f;
  }
  /// The empty form (to_interval() is empty).
  static AffineForm empty() noexcept { return AffineForm(std::numeric_limits<double>::quiet_NaN()); }
  /// The unbounded form (to_interval() is the entire line).
  static AffineForm entire() noexcept {
    AffineForm f;
    f.err_ = rounding::kInf;
    return f;
  }
  /// center + coef*eps_id (exact; coef is taken as is, id must come from the
  /// computation's NoiseSymbols). A non-finite center gives the empty form, a
  /// non-finite coef the unbounded one. Used by tests and by callers that manage
  /// their own symbols.
  static AffineForm with_symbol(double center, NoiseSymbolId id, double coef) {
    AffineForm f(center);
    if (f.is_empty()) return f;
    if (!std::isfinite(coef)) return entire();
    if (coef != 0.0) f.terms_.push_back({id, coef});
    return f;
  }

  // ---- observers ----------------------------------------------------------
  /// The center x0 (NaN for the empty form).
  double center() const noexcept { return center_; }
  /// The error term e >= 0 (+inf for the unbounded form).
  double error() const noexcept { return err_; }
  /// Number of noise terms.
  std::size_t size() const noexcept { return terms_.size(); }
  /// The terms, sorted by strictly increasing symbol id, coefficients finite and non-zero.
  std::span<const AffineTerm> terms() const noexcept { return terms_.span(); }
  /// The coefficient of symbol id (0 when absent).
  double coefficient(NoiseSymbolId id) const noexcept {
    for (const AffineTerm& t : terms_)
      if (t.id == id) return t.coef;
    return 0.0;
  }
  bool is_empty() const noexcept { return center_ != center_; }
  /// False only for the unbounded form.
  bool is_bounded() const noexcept { return err_ < rounding::kInf; }
  /// Total deviation sum_i |x_i| + e, rounded up (an upper bound; NaN if empty).
  double radius() const noexcept {
    if (is_empty()) return std::numeric_limits<double>::quiet_NaN();
    double r = err_;  // tightest upward sum (TwoSum decides the side, rounding.hpp)
    for (const AffineTerm& t : terms_) r = rounding::add_up(r, std::fabs(t.coef));
    return r;
  }
  /// Enclosure of the range: [x0 - radius, x0 + radius], outward rounded.
  Interval to_interval() const noexcept {
    if (is_empty()) return Interval::empty();
    const double r = radius();
    return Interval::from_bounds_unchecked(rounding::sub_down(center_, r),
                                           rounding::add_up(center_, r));
  }
  /// Enclosure of x0 + sum_i x_i*E(id_i) + [-e, e] in interval arithmetic, where
  /// eps_of(id) returns an Interval E(id) (a subset of [-1, 1] for the result to be
  /// meaningful). With point intervals this evaluates the form at one value of the
  /// symbols: the tests use it to check the affine enclosure, not only the range.
  template <class EpsOf>
  Interval evaluate(EpsOf&& eps_of) const {
    if (is_empty()) return Interval::empty();
    Interval v(center_);
    for (const AffineTerm& t : terms_) v += Interval(t.coef) * Interval(eps_of(t.id));
    return v.inflate(err_);
  }

  // ---- arithmetic (enclosures; see the file comment for the rounding) -------
  friend AffineForm operator+(const AffineForm& x, const AffineForm& y) { return add(x, y, false); }
  friend AffineForm operator-(const AffineForm& x, const AffineForm& y) {
    if (&x == &y && !x.is_empty() && x.is_bounded()) return AffineForm();  // x - x = 0 exactly
    return add(x, y, true);
  }
  /// Negation (exact).
  friend AffineForm operator-(const AffineForm& x) {
    AffineForm z(x);
    z.center_ = -z.center_;
    for (AffineTerm& t : z.terms_) t.coef = -t.coef;
    return z;
  }
  friend AffineForm operator+(const AffineForm& x, double c) { return add_constant(x, c); }
  friend AffineForm operator+(double c, const AffineForm& x) { return add_constant(x, c); }
  friend AffineForm operator-(const AffineForm& x, double c) { return add_constant(x, -c); }
  friend AffineForm operator-(double c, const AffineForm& x) { return add_constant(-x, c); }
  /// x + I: the interval enters the error term (center mid(I), error rad(I)).
  friend AffineForm operator+(const AffineForm& x, const Interval& i) { return add_interval(x, i); }
  friend AffineForm operator+(const Interval& i, const AffineForm& x) { return add_interval(x, i); }
  friend AffineForm operator-(const AffineForm& x, const Interval& i) { return add_interval(x, -i); }
  friend AffineForm operator-(const Interval& i, const AffineForm& x) { return add_interval(-x, i); }

  /// Product with the sound quadratic remainder (see mul()).
  friend AffineForm operator*(const AffineForm& x, const AffineForm& y) { return mul(x, y); }
  /// Scaling by a double.
  friend AffineForm operator*(const AffineForm& x, double a) { return scale(x, a); }
  friend AffineForm operator*(double a, const AffineForm& x) { return scale(x, a); }
  /// x * I = mid(I)*x + x*[-rad(I), rad(I)]; the second part enters the error term
  /// as rad(I) * mag(range of x).
  friend AffineForm operator*(const AffineForm& x, const Interval& i) { return mul_interval(x, i); }
  friend AffineForm operator*(const Interval& i, const AffineForm& x) { return mul_interval(x, i); }
  /// Division by a double: each coefficient divided, errors bounded. x / 0 is empty.
  friend AffineForm operator/(const AffineForm& x, double a) { return divide(x, a); }
  /// x / I = x * (1 / I) (the interval quotient, outward rounded, then as x * I).
  friend AffineForm operator/(const AffineForm& x, const Interval& i) { return mul_interval(x, Interval(1.0) / i); }
  // AffineForm / AffineForm, double / AffineForm and Interval / AffineForm go through
  // inv() and are in affine_elementary.hpp.

  AffineForm& operator+=(const AffineForm& y) { return *this = *this + y; }
  AffineForm& operator-=(const AffineForm& y) { return *this = *this - y; }
  AffineForm& operator*=(const AffineForm& y) { return *this = *this * y; }
  AffineForm& operator/=(const AffineForm& y);  // affine_elementary.hpp
  AffineForm& operator+=(double c) { return *this = *this + c; }
  AffineForm& operator-=(double c) { return *this = *this - c; }
  AffineForm& operator*=(double c) { return *this = *this * c; }
  AffineForm& operator/=(double c) { return *this = *this / c; }
  AffineForm& operator+=(const Interval& i) { return *this = *this + i; }
  AffineForm& operator-=(const Interval& i) { return *this = *this - i; }
  AffineForm& operator*=(const Interval& i) { return *this = *this * i; }
  AffineForm& operator/=(const Interval& i) { return *this = *this / i; }

  /// alpha*x + zeta + [-delta, delta] (alpha, zeta any finite doubles, delta >= 0 an
  /// upper bound): the building block of the non-affine functions, which bound
  /// f(x) - alpha*x - zeta over the range of x by delta in interval arithmetic.
  /// Rounding of alpha*x + zeta is accounted for as everywhere else.
  /// Non-finite alpha or zeta, or a delta that is not >= 0, give the unbounded form.
  static AffineForm affine_combination(const AffineForm& x, double alpha, double zeta, double delta) {
    if (x.is_empty()) return empty();
    if (!std::isfinite(alpha) || !std::isfinite(zeta) || !(delta >= 0.0)) return entire();
    AffineForm z = scale(x, alpha) + zeta;
    if (z.is_empty()) return z;
    z.err_ = affine_detail::up_add(z.err_, delta);
    z.normalize();
    return z;
  }

  /// Replaces all terms whose symbol is not kept by keep(id) by their magnitude in
  /// the error term (sound: |x_i*eps_i| <= |x_i|). Returns the number removed.
  template <class Keep>
  std::size_t absorb_terms_into_error(Keep&& keep) {
    std::size_t n = 0;
    AffineTerm* out = terms_.begin();
    for (const AffineTerm& t : terms_) {
      if (keep(t.id)) {
        *out++ = t;
      } else {
        err_ = affine_detail::up_add(err_, std::fabs(t.coef));
        ++n;
      }
    }
    terms_.set_size(static_cast<std::size_t>(out - terms_.begin()));
    normalize();
    return n;
  }
  /// Replaces every term whose symbol is not kept by keep(id), and the error
  /// term, by `added` (ids increasing and larger than every kept id; zero
  /// coefficients are skipped) and the error term `error` (>= 0). Not an
  /// enclosure by itself: the caller proves that the new terms and error enclose
  /// what they replace (integration/qr_condensation.cpp does, for the state of
  /// an integration). A non-finite coefficient or error gives the unbounded form;
  /// ids out of order are a logic error (std::invalid_argument).
  template <class Keep>
  void replace_terms_and_error(Keep&& keep, std::span<const AffineTerm> added, double error) {
    if (is_empty()) return;
    if (!replace_terms(terms_, keep, added)) {
      *this = entire();
      return;
    }
    err_ = error >= 0.0 ? error : rounding::kInf;  // NaN -> unbounded
    normalize();
  }
  /// Replaces the error term e by e*eps_id for a symbol id larger than every id
  /// of this form (exact: [-e, e] = {e*eps}); used by condensing to turn an
  /// anonymous error into a named one. No-op when e = 0 or the form is unbounded.
  void name_error_term(NoiseSymbolId id) {
    if (is_empty() || !is_bounded() || err_ == 0.0) return;
    terms_.push_back({id, err_});
    err_ = 0.0;
  }

 private:
  /// Turns an overflowed form (a non-finite center or an error term that is +inf
  /// or NaN after an overflow) into the unbounded form. The empty form is excluded
  /// by the callers (they return early).
  void normalize() noexcept {
    if (!(err_ < rounding::kInf) || !std::isfinite(center_)) {
      center_ = 0.0;
      err_ = rounding::kInf;
      terms_.clear();
    }
  }

  // x + y, or x - y when negate_y. Linear-time merge of the sorted term lists.
  static AffineForm add(const AffineForm& x, const AffineForm& y, bool negate_y) {
    using affine_detail::two_sum_error;
    using affine_detail::up_add;
    if (x.is_empty() || y.is_empty()) return empty();
    if (!x.is_bounded() || !y.is_bounded()) return entire();
    const double sy = negate_y ? -1.0 : 1.0;  // negation is exact
    AffineForm z;
    const double yc = sy * y.center_;
    z.center_ = x.center_ + yc;
    double rerr = std::fabs(two_sum_error(x.center_, yc, z.center_));
    z.terms_.reserve(x.terms_.size() + y.terms_.size());
    AffineTerm* out = z.terms_.data();
    const AffineTerm *a = x.terms_.begin(), *ae = x.terms_.end();
    const AffineTerm *b = y.terms_.begin(), *be = y.terms_.end();
    while (a != ae && b != be) {
      if (a->id < b->id) {
        *out++ = *a++;
      } else if (b->id < a->id) {
        *out++ = {b->id, sy * b->coef};
        ++b;
      } else {
        const double yb = sy * b->coef;
        const double c = a->coef + yb;
        rerr = up_add(rerr, std::fabs(two_sum_error(a->coef, yb, c)));
        if (c != 0.0) *out++ = {a->id, c};  // an exact 0 is dropped (x - x)
        ++a;
        ++b;
      }
    }
    while (a != ae) *out++ = *a++;
    for (; b != be; ++b) *out++ = {b->id, sy * b->coef};
    z.terms_.set_size(static_cast<std::size_t>(out - z.terms_.data()));
    // NaN rerr (an overflow in TwoSum) propagates through up_add and normalize().
    z.err_ = up_add(up_add(x.err_, y.err_), rerr);
    if (rerr != rerr) z.err_ = rerr;
    z.normalize();
    return z;
  }

  static AffineForm add_constant(const AffineForm& x, double c) {
    if (x.is_empty() || !std::isfinite(c)) return empty();
    AffineForm z(x);
    if (!z.is_bounded()) return z;
    z.center_ = x.center_ + c;
    const double e = affine_detail::two_sum_error(x.center_, c, z.center_);
    if (e != e) return entire();
    z.err_ = affine_detail::up_add(z.err_, std::fabs(e));
    z.normalize();
    return z;
  }

  static AffineForm add_interval(const AffineForm& x, const Interval& i) {
    if (x.is_empty() || i.is_empty()) return empty();
    if (!i.is_bounded()) return entire();
    AffineForm z = add_constant(x, i.mid());
    if (z.is_empty()) return z;
    z.err_ = affine_detail::up_add(z.err_, i.rad());  // [mid - rad, mid + rad] contains i
    z.normalize();
    return z;
  }

  static AffineForm scale(const AffineForm& x, double a) {
    using affine_detail::mul_rounding_bound;
    using affine_detail::up_add;
    if (x.is_empty() || !std::isfinite(a)) return empty();
    if (a == 0.0) return AffineForm();  // 0 * x = 0 exactly, also for an unbounded x
    if (!x.is_bounded()) return entire();
    AffineForm z;
    z.center_ = a * x.center_;
    double rerr = mul_rounding_bound(a, x.center_, z.center_);
    z.terms_.reserve(x.terms_.size());
    affine_detail::scale_terms(x.terms_.span(), a, z.terms_, &rerr);
    z.err_ = up_add(rounding::mul_up(std::fabs(a), x.err_), rerr);
    z.normalize();
    return z;
  }

  static AffineForm divide(const AffineForm& x, double a) {
    using affine_detail::rounding_bound;
    using affine_detail::up_add;
    // like Interval(a): a NaN or infinite double is the empty set; x / 0 is empty.
    if (x.is_empty() || !std::isfinite(a) || a == 0.0) return empty();
    if (!x.is_bounded()) return entire();
    AffineForm z;
    z.center_ = x.center_ / a;
    double rerr = rounding_bound(z.center_, x.center_ == 0.0);
    z.terms_.reserve(x.terms_.size());
    AffineTerm* out = z.terms_.data();
    for (const AffineTerm& t : x.terms_) {
      const double c = t.coef / a;
      rerr = up_add(rerr, rounding_bound(c, false));
      if (c != 0.0) *out++ = {t.id, c};
    }
    z.terms_.set_size(static_cast<std::size_t>(out - z.terms_.data()));
    z.err_ = up_add(rounding::div_up(x.err_, std::fabs(a)), rerr);
    z.normalize();
    return z;
  }

  // x * y = x0*y0 + sum (x0*y_i + y0*x_i) eps_i + x0*(ey*d_y) + y0*(ex*d_x) + Q,
  // Q = u_x * u_y the product of the deviations u = sum x_i eps_i + e d. With
  // R_x = sum|x_i| + ex (same for y): Q = sum_i x_i y_i eps_i^2 + (cross terms).
  // The diagonal lies in [Pneg, Ppos] (Ppos = sum of the positive x_i*y_i, Pneg of
  // the negative ones, as eps_i^2 is in [0, 1]), the cross terms in magnitude are
  // at most R_x*R_y - T with T = sum |x_i*y_i| = Ppos - Pneg (expand R_x*R_y).
  // So Q is in [Pneg - O, Ppos + O], O = R_x R_y - T >= 0: its midpoint goes into
  // the center and its radius, R_x R_y - T/2, into the error term (the tighter
  // remainder of Stolfi and de Figueiredo 1997, sec. 3.10, also DynIbex's Affine2;
  // with no common symbol it is the classical R_x*R_y). The error terms d_x, d_y
  // are treated as distinct symbols, which is sound also for x*x (they are only
  // bounded in magnitude). All the bounds are computed with directed rounding.
  static AffineForm mul(const AffineForm& x, const AffineForm& y) {
    using affine_detail::mul_rounding_bound;
    using affine_detail::two_sum_error;
    using affine_detail::up_add;
    using namespace rounding;
    if (x.is_empty() || y.is_empty()) return empty();
    if (!x.is_bounded() || !y.is_bounded()) {
      const bool x0 = x.is_bounded() && x.is_exact_zero(), y0 = y.is_bounded() && y.is_exact_zero();
      return (x0 || y0) ? AffineForm() : entire();
    }
    const double rx = x.radius(), ry = y.radius();
    AffineForm z;
    const double xc = x.center_, yc = y.center_;
    double rerr = 0.0;
    z.terms_.reserve(x.terms_.size() + y.terms_.size());
    affine_detail::DiagonalSums d;
    affine_detail::product_first_order(x.terms_.span(), xc, y.terms_.span(), yc, z.terms_, &rerr, &d,
                                       [](NoiseSymbolId) { return true; });
    const double pos_lo = d.pos_lo, pos_hi = d.pos_hi, neg_lo = d.neg_lo, neg_hi = d.neg_hi;
    // Q in [q_lo, q_hi] (outward), then Q = shift + [-q_rad, q_rad].
    const double t_lo = std::max(0.0, sub_down(pos_lo, neg_hi));
    const double o_up = std::max(0.0, sub_up(mul_up(rx, ry), t_lo));
    const double q_lo = sub_down(neg_lo, o_up), q_hi = add_up(pos_hi, o_up);
    double shift = 0.0, q_rad = o_up;
    if (pos_hi != 0.0 || neg_lo != 0.0) {
      shift = 0.5 * q_lo + 0.5 * q_hi;  // any double will do; this one is central
      if (!std::isfinite(shift)) return entire();
      q_rad = std::max(sub_up(q_hi, shift), sub_up(shift, q_lo));
    }
    const double p0 = xc * yc;
    rerr = up_add(rerr, mul_rounding_bound(xc, yc, p0));
    z.center_ = p0 + shift;
    rerr = up_add(rerr, std::fabs(two_sum_error(p0, shift, z.center_)));
    double e = up_add(mul_up(std::fabs(xc), y.err_), mul_up(std::fabs(yc), x.err_));
    e = up_add(e, q_rad);
    z.err_ = up_add(e, rerr);
    if (rerr != rerr) z.err_ = rerr;
    z.normalize();
    return z;
  }

  static AffineForm mul_interval(const AffineForm& x, const Interval& i) {
    if (x.is_empty() || i.is_empty()) return empty();
    if (i == Interval(0.0)) return AffineForm();
    if (!i.is_bounded()) return x.is_exact_zero() ? AffineForm() : entire();
    AffineForm z = scale(x, i.mid());
    if (z.is_empty() || !z.is_bounded()) return z;
    // x*i - mid(i)*x = x*(i - mid(i)), |.| <= mag(range of x) * rad(i)
    z.err_ = affine_detail::up_add(z.err_, rounding::mul_up(x.to_interval().mag(), i.rad()));
    z.normalize();
    return z;
  }

  bool is_exact_zero() const noexcept { return center_ == 0.0 && err_ == 0.0 && terms_.empty(); }

  double center_;  // x0: finite, or NaN for the empty form
  double err_;     // e in [0, +inf]; +inf only for the unbounded form (no terms, center 0)
  AffineTermList terms_;
};

/// Enclosure of the range of x (same as x.to_interval()).
inline Interval to_interval(const AffineForm& x) noexcept { return x.to_interval(); }

/// x^2 (enclosure): the product x*x, whose quadratic remainder for a single form is
/// [0, sum x_i^2] + cross terms, i.e. the Chebyshev error R^2/2 for one symbol.
inline AffineForm sqr(const AffineForm& x) { return x * x; }

using AffineVector = std::vector<AffineForm>;

}  // namespace tubewatch

#include "tubewatch/arithmetic/affine_elementary.hpp"
