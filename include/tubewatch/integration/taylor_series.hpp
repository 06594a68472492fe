#pragma once
// TaylorSeries<T>: truncated Taylor series u(s) = sum_{k=0}^{K} u_k s^k with
// coefficients in T (Interval or AffineForm), the number type of Taylor-mode
// automatic differentiation (Moore 1966, ch. 11; Griewank and Walther,
// "Evaluating derivatives", 2nd ed., ch. 13, table 13.1/13.2 for the
// recurrences used below).
//
// Why it is an enclosure: every recurrence below is an identity between the
// exact Taylor coefficients of smooth functions (the k-th coefficient of a
// product is the Cauchy product, that of exp follows from w' = u' w, ...). When
// the coefficients are evaluated in a sound arithmetic (Interval, AffineForm) at
// a base point that is itself a set (u_0 an interval), each computed coefficient
// encloses the exact coefficient at every point of that set: the recurrences
// are compositions of the arithmetic operations, and interval/affine arithmetic
// is inclusion monotone. This is the classical basis of validated Taylor
// methods (Moore 1966; Nedialkov, Jackson, Corliss, "Validated solutions of
// IVPs for ODEs", Appl. Math. Comput. 105, 1999, sec. 4).
//
// Non-smooth functions (abs, min, max, sign): over a base set where the function
// is smooth (abs away from 0, min/max of two separated arguments, sign of a
// value of fixed sign) the series is that of the smooth branch. Otherwise only
// the value (coefficient 0) is kept, as the exact range, and the series is
// flagged non-smooth: its higher coefficients are meaningless and a consumer
// that needs them (a Lagrange remainder) must use a first-order bound instead
// (see validated_integrator.hpp). The flag propagates through every operation.
//
// Lipschitz first order: abs, min and max are Lipschitz, and along a path
// s -> u(s) the one-sided derivatives of |u| lie in [-1, 1] * u'(s), those of
// min(u, v) and max(u, v) in the convex hull of {u'(s), v'(s)} (Clarke's
// generalized gradient). So for a series with two coefficients (order 1) the
// coefficient 1 after a branch change is set to that hull: it encloses the
// derivative wherever it exists, which is almost everywhere, and that suffices
// for integral bounds (validated_integrator.hpp). `lipschitz()` stays true;
// sign (discontinuous), a division by a set containing 0, sqrt or log at 0 and
// a possible pole of tan make it false.
#include <algorithm>
#include <cmath>
#include <array>
#include <cstddef>
#include <initializer_list>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/integration/number_traits.hpp"

namespace tubewatch {

namespace taylor_detail {
/// Coefficient storage without heap traffic up to kInline coefficients, for a
/// trivially copyable T (Interval): the integrator builds thousands of short
/// series per second (orders 2..5), and a std::vector would allocate for each.
/// Larger series spill to a std::vector. Only the operations TaylorSeries uses.
template <class T, std::size_t kInline = 6>
class SmallCoefficients {
 public:
  SmallCoefficients() = default;
  SmallCoefficients(std::size_t n, const T& value) : n_(n) {
    if (n > kInline) heap_.assign(n, value);
    else
      for (std::size_t i = 0; i < n; ++i) inline_[i] = value;
  }
  std::size_t size() const noexcept { return n_; }
  bool empty() const noexcept { return n_ == 0; }
  T* data() noexcept { return n_ > kInline ? heap_.data() : inline_.data(); }
  const T* data() const noexcept { return n_ > kInline ? heap_.data() : inline_.data(); }
  T& operator[](std::size_t i) noexcept { return data()[i]; }
  const T& operator[](std::size_t i) const noexcept { return data()[i]; }
  T* begin() noexcept { return data(); }
  T* end() noexcept { return data() + n_; }
  const T* begin() const noexcept { return data(); }
  const T* end() const noexcept { return data() + n_; }

 private:
  std::array<T, kInline> inline_{};
  std::vector<T> heap_;
  std::size_t n_ = 0;
};
template <class T>
using CoefficientStorage =
    std::conditional_t<std::is_trivially_copyable_v<T>, SmallCoefficients<T>, std::vector<T>>;
}  // namespace taylor_detail

template <class T>
class TaylorSeries {
 public:
  /// The constant 0 with one coefficient.
  TaylorSeries() : c_(1, T(0.0)) {}
  /// The constant c with `size` coefficients (c, 0, 0, ...). Exact.
  explicit TaylorSeries(const T& c, std::size_t size = 1) : c_(std::max<std::size_t>(size, 1), T(0.0)) {
    c_[0] = c;
  }
  /// The series with the given coefficients (at least one).
  explicit TaylorSeries(std::initializer_list<T> coefficients)
      : c_(std::max<std::size_t>(coefficients.size(), 1), T(0.0)) {
    std::size_t k = 0;
    for (const T& x : coefficients) c_[k++] = x;
  }
  /// The independent variable around x0: x0 + 1*s, with `size` coefficients.
  static TaylorSeries variable(const T& x0, std::size_t size) {
    TaylorSeries v(x0, std::max<std::size_t>(size, 2));
    v.c_[1] = T(1.0);
    return v;
  }

  std::size_t size() const noexcept { return c_.size(); }
  /// k-th coefficient (0 beyond the stored ones).
  T operator[](std::size_t k) const { return k < c_.size() ? c_[k] : T(0.0); }
  T& coefficient(std::size_t k) { return c_[k]; }
  std::span<const T> coefficients() const noexcept { return {c_.begin(), c_.size()}; }
  /// False when a non-smooth operation was met whose branch could not be decided:
  /// then only coefficient 0 is meaningful (an enclosure of the value).
  bool smooth() const noexcept { return smooth_; }
  /// False when coefficient 1 is not an enclosure of the derivative almost
  /// everywhere (see the file comment); implies !smooth().
  bool lipschitz() const noexcept { return lipschitz_; }
  void mark_non_smooth() noexcept { smooth_ = false; }
  void mark_non_lipschitz() noexcept { smooth_ = lipschitz_ = false; }

  // ---- arithmetic (each an enclosure of the exact coefficients, see above) ----
  friend TaylorSeries operator+(const TaylorSeries& u, const TaylorSeries& v) {
    TaylorSeries w = u.size() >= v.size() ? u : v;
    const TaylorSeries& o = u.size() >= v.size() ? v : u;
    for (std::size_t k = 0; k < o.size(); ++k) w.c_[k] = w.c_[k] + o.c_[k];
    w.smooth_ = u.smooth_ && v.smooth_;
    w.lipschitz_ = u.lipschitz_ && v.lipschitz_;
    return w;
  }
  friend TaylorSeries operator-(const TaylorSeries& u) {  // flags kept (copy)
    TaylorSeries w = u;
    for (auto& x : w.c_) x = -x;
    return w;
  }
  friend TaylorSeries operator-(const TaylorSeries& u, const TaylorSeries& v) {
    TaylorSeries w(T(0.0), std::max(u.size(), v.size()));
    for (std::size_t k = 0; k < w.size(); ++k) w.c_[k] = u[k] - v[k];
    w.smooth_ = u.smooth_ && v.smooth_;
    w.lipschitz_ = u.lipschitz_ && v.lipschitz_;
    return w;
  }
  /// Cauchy product (w_k = sum_j u_j v_{k-j}). For Interval coefficients the
  /// products with a coefficient that is exactly [0, 0] are skipped (each would be
  /// [0, 0] exactly and adding it is exact, so the result is identical; constant
  /// parameters are series with one non-zero coefficient).
  friend TaylorSeries operator*(const TaylorSeries& u, const TaylorSeries& v) {
    const std::size_t n = std::max(u.size(), v.size());
    TaylorSeries w(T(0.0), n);
    std::size_t du = u.size(), dv = v.size();  // one past the last coefficient that may be non-zero
    if constexpr (std::is_same_v<T, Interval>) {
      while (du > 1 && u.c_[du - 1].lb() == 0.0 && u.c_[du - 1].ub() == 0.0) --du;
      while (dv > 1 && v.c_[dv - 1].lb() == 0.0 && v.c_[dv - 1].ub() == 0.0) --dv;
    }
    for (std::size_t k = 0; k < n; ++k) {
      // j ranges over the indices with u_j and v_{k-j} both possibly non-zero
      const std::size_t jlo = k + 1 > dv ? k + 1 - dv : 0, jhi = std::min(k + 1, du);
      if (jlo >= jhi) continue;  // every product is an exact zero: w_k stays 0
      T s = u[jlo] * v[k - jlo];
      for (std::size_t j = jlo + 1; j < jhi; ++j) s = s + u[j] * v[k - j];
      w.c_[k] = s;
    }
    w.smooth_ = u.smooth_ && v.smooth_;
    w.lipschitz_ = u.lipschitz_ && v.lipschitz_;
    return w;
  }
  /// w = u / v: w_k = (u_k - sum_{j<k} w_j v_{k-j}) / v_0. Not smooth if v_0 may be 0.
  friend TaylorSeries operator/(const TaylorSeries& u, const TaylorSeries& v) {
    const std::size_t n = std::max(u.size(), v.size());
    TaylorSeries w(T(0.0), n);
    for (std::size_t k = 0; k < n; ++k) {
      T s = u[k];
      for (std::size_t j = 0; j < k; ++j) s = s - w.c_[j] * v[k - j];
      w.c_[k] = s / v[0];
    }
    w.lipschitz_ = u.lipschitz_ && v.lipschitz_ && excludes_zero(range_of(v[0]));
    w.smooth_ = u.smooth_ && v.smooth_ && w.lipschitz_;
    return w;
  }

  // Mixed with a scalar of the coefficient type or a double (exact lifting).
  friend TaylorSeries operator+(const TaylorSeries& u, const T& a) { TaylorSeries w = u; w.c_[0] = w.c_[0] + a; return w; }
  friend TaylorSeries operator+(const T& a, const TaylorSeries& u) { return u + a; }
  friend TaylorSeries operator-(const TaylorSeries& u, const T& a) { TaylorSeries w = u; w.c_[0] = w.c_[0] - a; return w; }
  friend TaylorSeries operator-(const T& a, const TaylorSeries& u) { TaylorSeries w = -u; w.c_[0] = a + w.c_[0]; return w; }
  friend TaylorSeries operator*(const TaylorSeries& u, const T& a) { TaylorSeries w = u; for (auto& x : w.c_) x = x * a; return w; }
  friend TaylorSeries operator*(const T& a, const TaylorSeries& u) { return u * a; }
  friend TaylorSeries operator/(const TaylorSeries& u, const T& a) {
    TaylorSeries w = u;
    for (auto& x : w.c_) x = x / a;
    if (!excludes_zero(range_of(a))) w.smooth_ = w.lipschitz_ = false;
    return w;
  }
  friend TaylorSeries operator/(const T& a, const TaylorSeries& u) { return TaylorSeries(a, u.size()) / u; }

  friend TaylorSeries operator+(const TaylorSeries& u, double a) { return u + T(a); }
  friend TaylorSeries operator+(double a, const TaylorSeries& u) { return u + T(a); }
  friend TaylorSeries operator-(const TaylorSeries& u, double a) { return u - T(a); }
  friend TaylorSeries operator-(double a, const TaylorSeries& u) { return T(a) - u; }
  friend TaylorSeries operator*(const TaylorSeries& u, double a) { return a == 1.0 ? u : u * T(a); }  // 1*u = u exactly
  friend TaylorSeries operator*(double a, const TaylorSeries& u) { return a == 1.0 ? u : u * T(a); }
  friend TaylorSeries operator/(const TaylorSeries& u, double a) { return u / T(a); }
  friend TaylorSeries operator/(double a, const TaylorSeries& u) { return T(a) / u; }

  TaylorSeries& operator+=(const TaylorSeries& v) { return *this = *this + v; }
  TaylorSeries& operator-=(const TaylorSeries& v) { return *this = *this - v; }
  TaylorSeries& operator*=(const TaylorSeries& v) { return *this = *this * v; }
  TaylorSeries& operator/=(const TaylorSeries& v) { return *this = *this / v; }

  // ---- elementary functions --------------------------------------------------
  /// Square: w_k = sum_j u_j u_{k-j} (an enclosure; coefficient 0 is sqr(u_0)).
  friend TaylorSeries sqr(const TaylorSeries& u) {
    TaylorSeries w = u * u;
    w.c_[0] = sqr(u.c_[0]);
    return w;
  }
  /// sqrt: w_k = (u_k - sum_{j=1}^{k-1} w_j w_{k-j}) / (2 w_0). Not smooth if u_0 may be <= 0.
  friend TaylorSeries sqrt(const TaylorSeries& u) {
    TaylorSeries w(T(0.0), u.size());
    w.c_[0] = sqrt(u.c_[0]);
    for (std::size_t k = 1; k < u.size(); ++k) {
      T s = u.c_[k];
      for (std::size_t j = 1; j < k; ++j) s = s - w.c_[j] * w.c_[k - j];
      w.c_[k] = s / (2.0 * w.c_[0]);
    }
    w.lipschitz_ = u.lipschitz_ && range_of(u.c_[0]).lb() > 0.0;
    w.smooth_ = u.smooth_ && w.lipschitz_;
    return w;
  }
  /// exp: k w_k = sum_{j=1}^{k} j u_j w_{k-j} (from w' = u' w).
  friend TaylorSeries exp(const TaylorSeries& u) {
    TaylorSeries w(T(0.0), u.size());
    w.c_[0] = exp(u.c_[0]);
    for (std::size_t k = 1; k < u.size(); ++k) {
      T s = u.c_[1] * w.c_[k - 1];
      for (std::size_t j = 2; j <= k; ++j) s = s + static_cast<double>(j) * (u.c_[j] * w.c_[k - j]);
      w.c_[k] = s / static_cast<double>(k);
    }
    w.smooth_ = u.smooth_;
    w.lipschitz_ = u.lipschitz_;
    return w;
  }
  /// log: u_0 k w_k = k u_k - sum_{j=1}^{k-1} j w_j u_{k-j} (from u w' = u'). Not smooth if u_0 may be <= 0.
  friend TaylorSeries log(const TaylorSeries& u) {
    TaylorSeries w(T(0.0), u.size());
    w.c_[0] = log(u.c_[0]);
    for (std::size_t k = 1; k < u.size(); ++k) {
      T s = static_cast<double>(k) * u.c_[k];
      for (std::size_t j = 1; j < k; ++j) s = s - static_cast<double>(j) * (w.c_[j] * u.c_[k - j]);
      w.c_[k] = s / (static_cast<double>(k) * u.c_[0]);
    }
    w.lipschitz_ = u.lipschitz_ && range_of(u.c_[0]).lb() > 0.0;
    w.smooth_ = u.smooth_ && w.lipschitz_;
    return w;
  }
  /// sin and cos together: k s_k = sum j u_j c_{k-j}, k c_k = -sum j u_j s_{k-j}.
  friend std::pair<TaylorSeries, TaylorSeries> sin_cos(const TaylorSeries& u) {
    TaylorSeries s(T(0.0), u.size()), c(T(0.0), u.size());
    s.c_[0] = sin(u.c_[0]);
    c.c_[0] = cos(u.c_[0]);
    for (std::size_t k = 1; k < u.size(); ++k) {
      T a = u.c_[1] * c.c_[k - 1];
      T b = u.c_[1] * s.c_[k - 1];
      for (std::size_t j = 2; j <= k; ++j) {
        a = a + static_cast<double>(j) * (u.c_[j] * c.c_[k - j]);
        b = b + static_cast<double>(j) * (u.c_[j] * s.c_[k - j]);
      }
      s.c_[k] = a / static_cast<double>(k);
      c.c_[k] = -(b / static_cast<double>(k));
    }
    s.smooth_ = c.smooth_ = u.smooth_;
    s.lipschitz_ = c.lipschitz_ = u.lipschitz_;
    return {s, c};
  }
  friend TaylorSeries sin(const TaylorSeries& u) { return sin_cos(u).first; }
  friend TaylorSeries cos(const TaylorSeries& u) { return sin_cos(u).second; }
  /// tan: k w_k = sum_{j=1}^{k} j u_j v_{k-j} with v = 1 + w^2 (from w' = (1 + w^2) u').
  friend TaylorSeries tan(const TaylorSeries& u) {
    TaylorSeries w(T(0.0), u.size());
    std::vector<T> v(u.size(), T(0.0));
    w.c_[0] = tan(u.c_[0]);
    v[0] = 1.0 + sqr(w.c_[0]);
    for (std::size_t k = 1; k < u.size(); ++k) {
      T s = u.c_[1] * v[k - 1];
      for (std::size_t j = 2; j <= k; ++j) s = s + static_cast<double>(j) * (u.c_[j] * v[k - j]);
      w.c_[k] = s / static_cast<double>(k);
      T q = w.c_[0] * w.c_[k];
      for (std::size_t j = 1; j <= k; ++j) q = q + w.c_[j] * w.c_[k - j];
      v[k] = q;  // (w^2)_k for k >= 1 (Cauchy product)
    }
    // tan is smooth where it is finite; an unbounded range means a pole may be inside.
    w.lipschitz_ = u.lipschitz_ && range_of(w.c_[0]).is_bounded() && !range_of(w.c_[0]).is_empty();
    w.smooth_ = u.smooth_ && w.lipschitz_;
    return w;
  }
  /// atan: v_0 k w_k = k u_k - sum_{j=1}^{k-1} j w_j v_{k-j}, v = 1 + u^2 (from v w' = u').
  friend TaylorSeries atan(const TaylorSeries& u) {
    const TaylorSeries v = 1.0 + sqr(u);
    TaylorSeries w(T(0.0), u.size());
    w.c_[0] = atan(u.c_[0]);
    for (std::size_t k = 1; k < u.size(); ++k) {
      T s = static_cast<double>(k) * u.c_[k];
      for (std::size_t j = 1; j < k; ++j) s = s - static_cast<double>(j) * (w.c_[j] * v.c_[k - j]);
      w.c_[k] = s / (static_cast<double>(k) * v.c_[0]);
    }
    w.smooth_ = u.smooth_;
    w.lipschitz_ = u.lipschitz_;
    return w;
  }
  /// Integer power u^n: binary powering with Cauchy products (smooth everywhere for
  /// n >= 0), n < 0 as 1 / u^{-n}. Coefficient 0 is replaced by pow(u_0, n), the
  /// tighter enclosure of the same exact value u_0^n.
  friend TaylorSeries pow(const TaylorSeries& u, int n) {
    if (n < 0) return 1.0 / pow(u, -n);
    TaylorSeries result(T(1.0), u.size()), base = u;
    result.smooth_ = u.smooth_;
    result.lipschitz_ = u.lipschitz_;
    for (int e = n; e > 0; e >>= 1) {
      if (e & 1) result = result * base;
      if (e > 1) base = base * base;
    }
    result.c_[0] = pow(u.c_[0], n);
    return result;
  }

  // ---- non-smooth functions (see the header comment) -----------------------
  /// |u|: the series of u or -u when u_0 has a fixed sign; otherwise the exact
  /// range of the value, the Clarke hull [-1, 1] * u_1 as coefficient 1, and the
  /// non-smooth flag.
  friend TaylorSeries abs(const TaylorSeries& u) {
    const Interval r = range_of(u.c_[0]);
    if (r.lb() >= 0.0 && (r.lb() > 0.0 || u.size() == 1)) return u;
    if (r.ub() <= 0.0 && (r.ub() < 0.0 || u.size() == 1)) return -u;
    TaylorSeries w = value_only(abs(u.c_[0]), u.size());
    if (u.size() > 1) w.c_[1] = u.c_[1] * Interval(-1.0, 1.0);
    w.lipschitz_ = u.lipschitz_;
    return w;
  }
  /// min(u, v): the smaller branch when the ranges are separated, else the value,
  /// the Clarke hull of u_1 and v_1 as coefficient 1, and the non-smooth flag.
  friend TaylorSeries min(const TaylorSeries& u, const TaylorSeries& v) {
    const Interval a = range_of(u.c_[0]), b = range_of(v.c_[0]);
    if (a.ub() < b.lb()) return with_flags(u, v, u);
    if (b.ub() < a.lb()) return with_flags(v, u, v);
    return clarke_hull(min(u.c_[0], v.c_[0]), u, v);
  }
  /// max(u, v): the larger branch when the ranges are separated, else as min.
  friend TaylorSeries max(const TaylorSeries& u, const TaylorSeries& v) {
    const Interval a = range_of(u.c_[0]), b = range_of(v.c_[0]);
    if (a.lb() > b.ub()) return with_flags(u, v, u);
    if (b.lb() > a.ub()) return with_flags(v, u, v);
    return clarke_hull(max(u.c_[0], v.c_[0]), u, v);
  }
  friend TaylorSeries min(const TaylorSeries& u, double a) { return min(u, TaylorSeries(T(a), u.size())); }
  friend TaylorSeries max(const TaylorSeries& u, double a) { return max(u, TaylorSeries(T(a), u.size())); }
  friend TaylorSeries min(double a, const TaylorSeries& u) { return min(u, a); }
  friend TaylorSeries max(double a, const TaylorSeries& u) { return max(u, a); }
  /// sign(u): the constant +-1 when u_0 has a fixed sign; otherwise [-1, 1]
  /// (Filippov hull) with the non-smooth flag.
  friend TaylorSeries sign(const TaylorSeries& u) {
    const Interval r = range_of(u.c_[0]);
    const Interval s = sign_enclosure(r);
    TaylorSeries w(T(0.0), u.size());
    if (s.is_degenerate() && s.lb() != 0.0) {
      w.c_[0] = T(s.lb());
      w.smooth_ = u.smooth_;
      w.lipschitz_ = u.lipschitz_;
      return w;
    }
    w.c_[0] = T(0.0) + s;  // T + Interval: the coefficient type takes the interval (enclosure)
    w.smooth_ = w.lipschitz_ = false;
    return w;
  }

 private:
  static TaylorSeries value_only(const T& value, std::size_t size) {
    TaylorSeries w(value, size);
    if (size > 1) w.smooth_ = false;
    return w;
  }
  // The chosen branch w, with the flags of the other operand too (both were evaluated).
  static TaylorSeries with_flags(const TaylorSeries& w0, const TaylorSeries& other, TaylorSeries w) {
    (void)w0;
    w.smooth_ = w.smooth_ && other.smooth_;
    w.lipschitz_ = w.lipschitz_ && other.lipschitz_;
    return w;
  }
  // min/max across a branch change: value, and coefficient 1 in the hull of u_1, v_1
  // written as (u_1 + v_1)/2 + [-1, 1] (u_1 - v_1)/2 (an enclosure of the hull for any T).
  static TaylorSeries clarke_hull(const T& value, const TaylorSeries& u, const TaylorSeries& v) {
    const std::size_t n = std::max(u.size(), v.size());
    TaylorSeries w = value_only(value, n);
    if (n > 1) w.c_[1] = 0.5 * (u[1] + v[1]) + (0.5 * (u[1] - v[1])) * Interval(-1.0, 1.0);
    if (n == 1) w.smooth_ = u.smooth_ && v.smooth_;
    w.lipschitz_ = u.lipschitz_ && v.lipschitz_;
    return w;
  }
  taylor_detail::CoefficientStorage<T> c_;
  bool smooth_ = true;
  bool lipschitz_ = true;
};

}  // namespace tubewatch
