#pragma once
// Explicit Runge-Kutta formulas, evaluated generically over the number type.
//
// One Butcher tableau per method (Hairer, Norsett, Wanner, "Solving ODEs I",
// 2nd ed., sec. II.1): explicit Euler (order 1), Heun (order 2, the paper's and
// DynIbex's RK2 with c = (0, 1)), classical RK4 (order 4). All coefficients are
// dyadic rationals or 1/3, 1/6; the ones that are not doubles (1/3, 1/6) are
// carried as intervals so the formula stays an enclosure (see `rk_formula`).
//
// `rk_formula` computes Phi(t, z, h) = z + h * sum_i b_i k_i with
// k_i = F(t + c_i h, z + h sum_{l<i} a_il k_l), where F is the extended field of
// vector_field.hpp. With z a set and a sound number type (Interval, AffineForm,
// TaylorSeries<Interval>), the result encloses {Phi(t, z, h) : z in the set}:
// it is a composition of sound operations (inclusion monotonicity).
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/integration/vector_field.hpp"

namespace tubewatch {

/// A Butcher tableau of an explicit method (at most 4 stages).
struct ButcherTableau {
  std::string name;
  std::size_t stages = 0;
  int order = 0;  ///< classical order p: the local error is O(h^{p+1})
  std::array<std::array<Interval, 4>, 4> a{};  ///< strictly lower triangular
  std::array<Interval, 4> b{};
  std::array<Interval, 4> c{};
};

/// Explicit Euler: order 1 (exact coefficients).
inline ButcherTableau euler_tableau() {
  ButcherTableau t;
  t.name = "euler";
  t.stages = 1;
  t.order = 1;
  t.b[0] = 1.0;
  return t;
}
/// Heun's method (explicit trapezoidal rule): order 2 (exact coefficients).
inline ButcherTableau heun_tableau() {
  ButcherTableau t;
  t.name = "heun";
  t.stages = 2;
  t.order = 2;
  t.a[1][0] = 1.0;
  t.b = {Interval(0.5), Interval(0.5), Interval(0.0), Interval(0.0)};
  t.c = {Interval(0.0), Interval(1.0), Interval(0.0), Interval(0.0)};
  return t;
}
/// Classical RK4: order 4 (1/6 and 1/3 as enclosing intervals).
inline ButcherTableau rk4_tableau() {
  ButcherTableau t;
  t.name = "rk4";
  t.stages = 4;
  t.order = 4;
  t.a[1][0] = 0.5;
  t.a[2][1] = 0.5;
  t.a[3][2] = 1.0;
  const Interval sixth = Interval(1.0) / Interval(6.0), third = Interval(1.0) / Interval(3.0);
  t.b = {sixth, third, third, sixth};
  t.c = {Interval(0.0), Interval(0.5), Interval(0.5), Interval(1.0)};
  return t;
}

namespace detail {
/// Multiply by a tableau coefficient: as a double when it is one (exact lifting),
/// else as an interval (an enclosure). Keeps affine forms free of needless error terms.
template <class T>
auto times_coefficient(const Interval& coef, const T& x) {
  using R = decltype(x * coef);
  if (coef.is_degenerate()) return R(coef.lb() * x);
  return R(x * coef);
}
/// A time or step value as a T: exact for a double or a T, an enclosure
/// (T(0) + interval) for an Interval.
template <class T, class X>
T lift(const X& x) {
  if constexpr (std::is_same_v<X, T>) {
    return x;
  } else if constexpr (std::is_same_v<X, Interval>) {
    return T(0.0) + x;
  } else {
    return T(x);
  }
}
}  // namespace detail

/// Phi(t, z, h) of the tableau (see the file comment); T is the number type of
/// the states, `t` and `h` may be double, Interval or T. An enclosure for sound T.
template <class T, class Field, class Time, class Step>
std::vector<T> rk_formula(const ButcherTableau& tab, const Field& field, const Time& t,
                          std::span<const T> z, const Step& h, std::size_t n,
                          std::span<const double> w_center) {
  const std::size_t dim = z.size();
  std::array<std::vector<T>, 4> k;
  std::vector<T> stage(dim, T(0.0));
  // Components d >= n are the constant parameters: their derivative is exactly 0
  // (evaluate_extended), so their stages and their result are z[d] exactly; they
  // are copied instead of computed as z[d] + h * 0.
  for (std::size_t d = n; d < dim; ++d) stage[d] = z[d];
  for (std::size_t i = 0; i < tab.stages; ++i) {
    for (std::size_t d = 0; d < n; ++d) {
      bool any = false;
      T acc(0.0);
      for (std::size_t l = 0; l < i; ++l) {
        if (tab.a[i][l] == Interval(0.0)) continue;
        const T term = detail::times_coefficient(tab.a[i][l], k[l][d]);
        acc = any ? acc + term : term;
        any = true;
      }
      stage[d] = any ? z[d] + h * acc : z[d];
    }
    k[i].assign(dim, T(0.0));
    const T ti = tab.c[i] == Interval(0.0) ? detail::lift<T>(t)
                                           : detail::lift<T>(t + detail::times_coefficient(tab.c[i], h));
    evaluate_extended<T>(field, ti, std::span<const T>(stage), n, w_center, std::span<T>(k[i]));
  }
  std::vector<T> out(z.begin(), z.end());  // the parameters (d >= n) stay z[d]
  for (std::size_t d = 0; d < n; ++d) {
    bool any = false;
    T acc(0.0);
    for (std::size_t i = 0; i < tab.stages; ++i) {
      if (tab.b[i] == Interval(0.0)) continue;
      const T term = detail::times_coefficient(tab.b[i], k[i][d]);
      acc = any ? acc + term : term;
      any = true;
    }
    out[d] = z[d] + h * acc;
  }
  return out;
}

}  // namespace tubewatch
