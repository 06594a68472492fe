#pragma once
// QuadraticForm: a second-order extension of affine arithmetic in the style of
// F. Messine and A. Touhami, "A general reliable quadratic form: an extension of
// affine arithmetic", Reliable Computing 12(3), 2006, 171-192:
//
//     x = x0 + sum_k x_k eps_k + sum_{i<=j; i,j in P} x_ij eps_i eps_j + [-e, e],
//     every eps in [-1, 1],  e >= 0.
//
// Why: affine arithmetic turns the product of two uncertain quantities into a
// fresh independent error, so a solution that depends bilinearly on two
// uncertain parameters (x(t) = ... + kappa eps_a eps_b in the drone model,
// docs/integration.md) is over-approximated by 2|kappa| at each step. Here the
// products of the symbols of a small set P, the "primary" symbols, are kept as
// second-order terms, and the range evaluates the resulting quadratic polynomial
// tightly (see to_interval below).
//
// The primary symbols. A form keeps second-order terms only among the symbols
// whose id is below its `primary_limit()` (ids are handed out in increasing order
// by NoiseSymbols, so "the first symbols of a computation" are the primary ones:
// the integrator allocates the initial state and the constant parameters first).
// A binary operation uses the larger of the two limits. The choice only bounds the
// cost (at most |P|(|P|+1)/2 second-order terms): every term that is kept is an
// exact part of the representation, so soundness never depends on which symbols
// are primary.
//
// Meaning and guarantee (as AffineForm): a form computed from inputs encloses the
// exact value of the expression for every value of the inputs, as a function of
// the symbols: for each admissible eps there is a d in [-e, e] with
// value = x0 + sum x_k eps_k + sum x_ij eps_i eps_j + d.
//
// How each operation keeps that (all coefficients computed in round-to-nearest;
// every rounding error is bounded exactly as in AffineForm, affine_form.hpp:
// TwoSum errors for sums, affine_detail::mul_rounding_bound / rounding_bound for
// products and quotients, all added to e with up_add):
//   * + - and scaling are exact on the representation (the coefficients of equal
//     monomials are added).
//   * x * y, with x = X0 + L_x + Q_x + E_x (center, first-order, second-order and
//     error parts), expands exactly into
//       X0 Y0 + X0 L_y + Y0 L_x + X0 Q_y + Y0 Q_x              (kept exactly)
//       + L_x L_y                                              (second order)
//       + L_x Q_y + Q_x L_y                                    (third order)
//       + Q_x Q_y                                              (fourth order)
//       + X' E_y + E_x Y' + E_x E_y  (X' = X0 + L_x + Q_x)     (error parts)
//     - L_x L_y: the products of two primary symbols become second-order terms
//       (exact). The products that involve a non-primary symbol are bounded as in
//       AffineForm::mul: a shared non-primary symbol k gives x_k y_k eps_k^2 in
//       [min(0, x_k y_k), max(0, x_k y_k)]; all the other products are at most
//       |N_x|(|N_y| + |P_y|) + |P_x||N_y| - sum_k |x_k y_k| in magnitude (N, P the
//       non-primary and primary parts, |.| the sum of absolute coefficients; the
//       subtraction removes the diagonal counted in |N_x||N_y|). The interval is
//       re-centred: midpoint into x0, radius into e.
//     - third order: each monomial c eps_k eps_i eps_j (k a first-order symbol of
//       one factor, (i, j) a second-order term of the other) is replaced soundly by
//       a first-order term plus an error, the best uniform (Chebyshev) linear
//       approximation on [-1, 1]^3 of the monomials that have one:
//         k = i = j:          t^3 = (3/4) t + (1/4) T3(t), |T3(t)| = |4t^3 - 3t| <= 1,
//                             so c eps^3 = (3c/4) eps + d with |d| <= |c|/4;
//         k = i != j (or j):  eps_k^2 eps_o = eps_o/2 + eps_o (eps_k^2 - 1/2),
//                             |eps_o (eps_k^2 - 1/2)| <= 1/2: (c/2) eps_o + |c|/2;
//         i = j != k:         eps_i^2 eps_k = eps_k/2 + ..., the same: (c/2) eps_k + |c|/2;
//         all distinct:       |c eps_k eps_i eps_j| <= |c| into e.
//       (The monomial c eps_i eps_j eps_k is a product of numbers in [-1, 1], so
//       |monomial| <= |c| in every case; the linear parts are exact identities.)
//     - fourth order: |Q_x Q_y| <= |Q_x||Q_y| into e.
//     - errors: |X' E_y + E_x Y' + E_x E_y| <= e_y (|X0| + |L_x| + |Q_x|) +
//       e_x (|Y0| + |L_y| + |Q_y|) + e_x e_y (each factor bounded by the sum of
//       the magnitudes of its coefficients, every monomial being in [-1, 1]).
//   * x * I (an interval), x + I: as AffineForm (mid(I) exactly, the rest in e
//     with the tight range of x).
//   * Non-polynomial functions (1/x, sqrt, exp, log, sin, cos, tan, atan, abs and
//     min/max across a branch, pow with n < 0): the form is first reduced to an
//     AffineForm with the same first-order terms (to_affine: the second-order
//     part is bounded by its per-term range, see below, and enters the center and
//     e), the affine function is applied (affine_elementary.hpp, an affine
//     enclosure), and the result is lifted back (exact). Each step is an
//     enclosure as a function of the symbols, so the composition is.
//
// Overflow gives the unbounded form (center 0, no terms, e = +inf), the empty set
// a NaN center, as AffineForm.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "tubewatch/arithmetic/affine_form.hpp"
#include "tubewatch/arithmetic/affine_terms.hpp"
#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/arithmetic/noise_symbols.hpp"
#include "tubewatch/arithmetic/rounding.hpp"
#include "tubewatch/arithmetic/small_list.hpp"

namespace tubewatch {

/// One second-order term coef * eps_i * eps_j (i <= j; i = j is coef * eps_i^2).
struct QuadraticTerm {
  NoiseSymbolId i;  ///< the smaller symbol id
  NoiseSymbolId j;  ///< the larger (or equal) symbol id
  double coef;      ///< finite, non-zero in a normalized form
};
static_assert(std::is_trivially_copyable_v<QuadraticTerm>);

namespace quadratic_detail {


/// Lexicographic order of second-order terms by (i, j).
inline bool key_less(const QuadraticTerm& a, const QuadraticTerm& b) noexcept {
  return a.i < b.i || (a.i == b.i && a.j < b.j);
}
inline bool key_equal(const QuadraticTerm& a, const QuadraticTerm& b) noexcept { return a.i == b.i && a.j == b.j; }

}  // namespace quadratic_detail

/// A quadratic form (see the file comment). A value type; no heap while it has at
/// most AffineTermList::kInline first-order and kInlineQuadraticTerms
/// second-order terms.
class QuadraticForm {
 public:
  static constexpr std::size_t kInlineQuadraticTerms = 10;
  /// to_interval enumerates the vertices of at most this many symbols of the
  /// second-order part (2^k vertices); beyond, the per-term bound is used.
  static constexpr std::size_t kMaxEnumeratedSymbols = 6;
  using QuadraticTermList = SmallList<QuadraticTerm, kInlineQuadraticTerms>;

  // ---- construction ------------------------------------------------------
  /// The exact constant 0.
  QuadraticForm() noexcept : center_(0.0), err_(0.0) {}
  /// The exact constant c (implicit, like AffineForm); NaN or an infinity gives the empty form.
  QuadraticForm(double c) noexcept  // NOLINT(google-explicit-constructor): like Interval
      : center_(std::isfinite(c) ? c : std::numeric_limits<double>::quiet_NaN()), err_(0.0) {}
  /// A new quantity known to lie in x: mid(x) + rad(x) eps with a fresh symbol of
  /// s (an enclosure, as AffineForm(x, s)). When `primary`, the symbol is primary
  /// for this form (primary_limit() = its id + 1; allocate primary symbols first).
  QuadraticForm(const Interval& x, NoiseSymbols& s, bool primary = true)
      : QuadraticForm(from_affine(AffineForm(x, s))) {
    if (primary && !lin_.empty()) limit_ = lin_[0].id + 1;
  }
  /// The affine form a as a quadratic form (exact: same center, terms and error),
  /// with the given primary limit.
  static QuadraticForm from_affine(const AffineForm& a, NoiseSymbolId primary_limit = 0) {
    QuadraticForm f;
    f.limit_ = primary_limit;
    if (a.is_empty()) return empty();
    if (!a.is_bounded()) return entire();
    f.center_ = a.center();
    f.err_ = a.error();
    f.lin_.reserve(a.size());
    for (const AffineTerm& t : a.terms()) f.lin_.push_back(t);
    return f;
  }
  /// x as a form without symbol (center mid(x), error rad(x)): an enclosure with no identity.
  static QuadraticForm from_interval_as_error(const Interval& x) noexcept {
    if (x.is_empty()) return empty();
    if (!x.is_bounded()) return entire();
    QuadraticForm f;
    f.center_ = x.mid();
    f.err_ = x.rad();
    return f;
  }
  /// center + coef*eps_id (exact), primary or not (see the file comment).
  static QuadraticForm with_symbol(double center, NoiseSymbolId id, double coef, bool primary = true) {
    QuadraticForm f(center);
    if (f.is_empty()) return f;
    if (!std::isfinite(coef)) return entire();
    if (coef != 0.0) f.lin_.push_back({id, coef});
    if (primary) f.limit_ = id + 1;
    return f;
  }
  static QuadraticForm empty() noexcept { return QuadraticForm(std::numeric_limits<double>::quiet_NaN()); }
  static QuadraticForm entire() noexcept {
    QuadraticForm f;
    f.err_ = rounding::kInf;
    return f;
  }

  // ---- observers ----------------------------------------------------------
  double center() const noexcept { return center_; }
  double error() const noexcept { return err_; }
  /// Number of first-order terms.
  std::size_t size() const noexcept { return lin_.size(); }
  /// First-order terms, sorted by strictly increasing id.
  std::span<const AffineTerm> terms() const noexcept { return lin_.span(); }
  /// Second-order terms, sorted by (i, j), i <= j, both ids below primary_limit().
  std::span<const QuadraticTerm> quadratic_terms() const noexcept { return quad_.span(); }
  /// Symbols with an id below this are primary for this form.
  NoiseSymbolId primary_limit() const noexcept { return limit_; }
  /// Raises the primary limit to at least `limit` (exact: only the treatment of
  /// later products changes).
  void raise_primary_limit(NoiseSymbolId limit) noexcept { limit_ = std::max(limit_, limit); }
  double coefficient(NoiseSymbolId id) const noexcept {
    for (const AffineTerm& t : lin_)
      if (t.id == id) return t.coef;
    return 0.0;
  }
  bool is_empty() const noexcept { return center_ != center_; }
  bool is_bounded() const noexcept { return err_ < rounding::kInf; }

  /// Enclosure of the range of the form (outward rounded). The non-primary and
  /// first-order-only symbols and e contribute +-(sum |x_k| + e). The symbols S of
  /// the second-order part (with their first-order coefficients) form a quadratic
  /// polynomial P(eps_S) = sum l_i eps_i + sum_{i<=j} x_ij eps_i eps_j, independent
  /// of the rest, whose range over [-1, 1]^S is enclosed as follows when |S| <=
  /// kMaxEnumeratedSymbols (else by the per-term bound of to_affine):
  ///   max P <= max over the vertices v in {-1, 1}^S of
  ///            sum l_i v_i + sum_{i<j} x_ij v_i v_j + sum_i D_i,
  ///   D_i = x_ii when x_ii >= 0 or P is proved monotone in eps_i, else 0;
  /// and symmetrically for the min (D_i = x_ii when x_ii <= 0 or monotone, else 0).
  /// Proof (max): g = P - sum_{i relaxed} x_ii eps_i^2 >= P, since the removed
  /// x_ii < 0. In each eps_i, on the whole box, g is convex (x_ii >= 0), monotone
  /// (dg/deps_i = dP/deps_i = l_i + 2 x_ii eps_i + sum_{j != i} x_ij eps_j does not
  /// vanish: |l_i| > 2|x_ii| + sum_j |x_ij|, checked with upward rounding) or affine
  /// (relaxed). Each of these properties holds on the whole box, so moving the
  /// coordinates one after the other to the better end point never decreases g:
  /// max over the box of g = max over the vertices, where eps_i^2 = 1. (This is the
  /// multilinear vertex argument with s_i = eps_i^2 relaxed to [0, 1], where the
  /// relaxed s_i sits at the end point favourable to the bound, made exact for
  /// convex or monotone coordinates.) When every coordinate is monotone or of the
  /// right convexity the bound is the exact range up to rounding. Every vertex
  /// value is bounded with a rigorous summation error bound (see the source).
  /// The result is cached in the form (a form is a value: every operation that
  /// changes the represented set drops the cache).
  Interval to_interval() const noexcept {
    if (!range_cached_) {
      range_ = compute_interval();
      range_cached_ = true;
    }
    return range_;
  }
  /// Enclosure of the value at symbol values given as intervals E(id) (subsets of
  /// [-1, 1]): interval evaluation of the polynomial, inflated by e. With point
  /// intervals the tests check the enclosure as a function of the symbols.
  template <class EpsOf>
  Interval evaluate(EpsOf&& eps_of) const {
    if (is_empty()) return Interval::empty();
    Interval v(center_);
    for (const AffineTerm& t : lin_) v += Interval(t.coef) * Interval(eps_of(t.id));
    for (const QuadraticTerm& q : quad_) {
      const Interval ei(eps_of(q.i));
      v += Interval(q.coef) * (q.i == q.j ? sqr(ei) : ei * Interval(eps_of(q.j)));
    }
    return v.inflate(err_);
  }
  /// The same first-order terms with the second-order part bounded into the center
  /// and the error (an affine enclosure of this form, as a function of the
  /// symbols): x_ii eps_i^2 in [min(0, x_ii), max(0, x_ii)], |x_ij eps_i eps_j| <= |x_ij|.
  AffineForm to_affine() const;

  // ---- arithmetic (enclosures; see the file comment) ---------------------
  friend QuadraticForm operator+(const QuadraticForm& x, const QuadraticForm& y) { return add(x, y, false); }
  friend QuadraticForm operator-(const QuadraticForm& x, const QuadraticForm& y) {
    if (&x == &y && !x.is_empty() && x.is_bounded()) return QuadraticForm();  // x - x = 0 exactly
    return add(x, y, true);
  }
  /// Negation (exact).
  friend QuadraticForm operator-(const QuadraticForm& x) {
    QuadraticForm z(x);
    z.drop_cached_range();
    z.center_ = -z.center_;
    for (AffineTerm& t : z.lin_) t.coef = -t.coef;
    for (QuadraticTerm& q : z.quad_) q.coef = -q.coef;
    return z;
  }
  friend QuadraticForm operator+(const QuadraticForm& x, double c) { return add_constant(x, c); }
  friend QuadraticForm operator+(double c, const QuadraticForm& x) { return add_constant(x, c); }
  friend QuadraticForm operator-(const QuadraticForm& x, double c) { return add_constant(x, -c); }
  friend QuadraticForm operator-(double c, const QuadraticForm& x) { return constant_minus(c, x); }
  friend QuadraticForm operator+(const QuadraticForm& x, const Interval& i) { return add_interval(x, i); }
  friend QuadraticForm operator+(const Interval& i, const QuadraticForm& x) { return add_interval(x, i); }
  friend QuadraticForm operator-(const QuadraticForm& x, const Interval& i) { return add_interval(x, -i); }
  friend QuadraticForm operator-(const Interval& i, const QuadraticForm& x) { return add_interval(-x, i); }
  friend QuadraticForm operator*(const QuadraticForm& x, const QuadraticForm& y) { return mul(x, y); }
  friend QuadraticForm operator*(const QuadraticForm& x, double a) { return scale(x, a); }
  friend QuadraticForm operator*(double a, const QuadraticForm& x) { return scale(x, a); }
  /// x * I = mid(I) x + x (I - mid(I)); the second part enters e as rad(I) mag(range x).
  friend QuadraticForm operator*(const QuadraticForm& x, const Interval& i) { return mul_interval(x, i); }
  friend QuadraticForm operator*(const Interval& i, const QuadraticForm& x) { return mul_interval(x, i); }
  /// Division by a double (each coefficient divided, errors bounded; x / 0 is empty).
  friend QuadraticForm operator/(const QuadraticForm& x, double a) { return divide(x, a); }
  friend QuadraticForm operator/(const QuadraticForm& x, const Interval& i) {
    return mul_interval(x, Interval(1.0) / i);
  }
  // QuadraticForm / QuadraticForm and the elementary functions: below the class.

  QuadraticForm& operator+=(const QuadraticForm& y) { return *this = *this + y; }
  QuadraticForm& operator-=(const QuadraticForm& y) { return *this = *this - y; }
  QuadraticForm& operator*=(const QuadraticForm& y) { return *this = *this * y; }
  QuadraticForm& operator/=(const QuadraticForm& y);
  QuadraticForm& operator+=(double c) { return *this = *this + c; }
  QuadraticForm& operator-=(double c) { return *this = *this - c; }
  QuadraticForm& operator*=(double c) { return *this = *this * c; }
  QuadraticForm& operator/=(double c) { return *this = *this / c; }
  QuadraticForm& operator+=(const Interval& i) { return *this = *this + i; }
  QuadraticForm& operator-=(const Interval& i) { return *this = *this - i; }
  QuadraticForm& operator*=(const Interval& i) { return *this = *this * i; }
  QuadraticForm& operator/=(const Interval& i) { return *this = *this / i; }

  /// Replaces the first-order terms whose symbol is not kept by keep(id) by their
  /// magnitude in e (sound: |x_k eps_k| <= |x_k|; second-order terms stay). Returns
  /// the number removed.
  template <class Keep>
  std::size_t absorb_terms_into_error(Keep&& keep) {
    std::size_t n = 0;
    AffineTerm* out = lin_.begin();
    for (const AffineTerm& t : lin_) {
      if (keep(t.id)) {
        *out++ = t;
      } else {
        err_ = affine_detail::up_add(err_, std::fabs(t.coef));
        ++n;
      }
    }
    lin_.set_size(static_cast<std::size_t>(out - lin_.begin()));
    drop_cached_range();
    normalize();
    return n;
  }
  /// AffineForm::replace_terms_and_error for the first-order terms (the
  /// second-order terms, among primary symbols, are kept): the caller proves the
  /// enclosure (integration/qr_condensation.cpp).
  template <class Keep>
  void replace_terms_and_error(Keep&& keep, std::span<const AffineTerm> added, double error) {
    if (is_empty()) return;
    if (!replace_terms(lin_, keep, added)) {
      *this = entire();
      return;
    }
    err_ = error >= 0.0 ? error : rounding::kInf;  // NaN -> unbounded
    drop_cached_range();
    normalize();
  }
  /// Replaces e by e*eps_id, id larger than every id of the form and not primary
  /// (exact: [-e, e] = {e eps}; the set, hence a cached range, is unchanged).
  /// No-op when e = 0 or the form is unbounded.
  void name_error_term(NoiseSymbolId id) {
    if (is_empty() || !is_bounded() || err_ == 0.0) return;
    lin_.push_back({id, err_});
    err_ = 0.0;
  }

 private:
  Interval compute_interval() const noexcept;
  void drop_cached_range() noexcept { range_cached_ = false; }
  void normalize() noexcept {
    range_cached_ = false;
    if (!(err_ < rounding::kInf) || !std::isfinite(center_)) {
      center_ = 0.0;
      err_ = rounding::kInf;
      lin_.clear();
      quad_.clear();
    }
  }
  bool is_exact_zero() const noexcept { return center_ == 0.0 && err_ == 0.0 && lin_.empty() && quad_.empty(); }
  /// sum |x_ij| rounded up.
  double quadratic_norm() const noexcept {
    double r = 0.0;
    for (const QuadraticTerm& q : quad_) r = affine_detail::up_add(r, std::fabs(q.coef));
    return r;
  }

  static QuadraticForm add(const QuadraticForm& x, const QuadraticForm& y, bool negate_y);
  static QuadraticForm add_constant(const QuadraticForm& x, double c);
  static QuadraticForm constant_minus(double c, const QuadraticForm& x);  // c - x in one copy
  static QuadraticForm add_interval(const QuadraticForm& x, const Interval& i);
  static QuadraticForm scale(const QuadraticForm& x, double a);
  static QuadraticForm divide(const QuadraticForm& x, double a);
  static QuadraticForm mul(const QuadraticForm& x, const QuadraticForm& y);
  static QuadraticForm mul_interval(const QuadraticForm& x, const Interval& i);

  double center_;
  double err_;
  NoiseSymbolId limit_ = 0;  // ids below are primary
  AffineTermList lin_;
  QuadraticTermList quad_;
  mutable Interval range_;             // to_interval() once computed
  mutable bool range_cached_ = false;  // false whenever the represented set may have changed

  friend QuadraticForm lift_affine(const AffineForm& a, const QuadraticForm& like);
};

/// Enclosure of the range (x.to_interval()).
inline Interval to_interval(const QuadraticForm& x) noexcept { return x.to_interval(); }

/// a (an affine enclosure computed from `like`) as a quadratic form with the
/// primary limit of `like` (exact).
inline QuadraticForm lift_affine(const AffineForm& a, const QuadraticForm& like) {
  return QuadraticForm::from_affine(a, like.limit_);
}

/// x^2 = x * x (enclosure; the square of the first-order part is kept in the
/// second-order terms for primary symbols).
inline QuadraticForm sqr(const QuadraticForm& x) { return x * x; }

// Non-polynomial functions: through to_affine (see the file comment). Enclosures.
/// sqrt(x) for the part of x in [0, +inf).
QuadraticForm sqrt(const QuadraticForm& x);
/// 1/x (the interval 1/[x] as an error term when the range of x contains 0).
QuadraticForm inv(const QuadraticForm& x);
QuadraticForm exp(const QuadraticForm& x);
/// log(x) for the part of x in (0, +inf).
QuadraticForm log(const QuadraticForm& x);
QuadraticForm sin(const QuadraticForm& x);
QuadraticForm cos(const QuadraticForm& x);
QuadraticForm tan(const QuadraticForm& x);
QuadraticForm atan(const QuadraticForm& x);
/// |x|: x or -x when the sign is proved on the (tight) range, else through to_affine.
QuadraticForm abs(const QuadraticForm& x);
/// min(x, y): x or y when the order is proved, else (x + y - |x - y|) / 2 (exact identity).
QuadraticForm min(const QuadraticForm& x, const QuadraticForm& y);
/// max(x, y): x or y when the order is proved, else (x + y + |x - y|) / 2.
QuadraticForm max(const QuadraticForm& x, const QuadraticForm& y);
/// x^n: binary powering with products (n >= 0), inv(x^-n) for n < 0.
QuadraticForm pow(const QuadraticForm& x, int n);

inline QuadraticForm operator/(const QuadraticForm& x, const QuadraticForm& y) { return x * inv(y); }
inline QuadraticForm operator/(double a, const QuadraticForm& y) { return a * inv(y); }
inline QuadraticForm operator/(const Interval& i, const QuadraticForm& y) { return i * inv(y); }
inline QuadraticForm& QuadraticForm::operator/=(const QuadraticForm& y) { return *this = *this / y; }

using QuadraticVector = std::vector<QuadraticForm>;

}  // namespace tubewatch
