#pragma once
// The drone problem (x_i' = a_i (wp_i - x_i) + b_i, Kp = 1, wp = (2, 1, 1),
// a_i in [0.8, 1], b_i in [-0.1, 0.1] constant, x(0) in [0, 0.002]^2 x [1, 1.002])
// and its closed-form solution set, for the oracle tests.
#include <cmath>
#include <span>

#include "tubewatch/integration/vector_field.hpp"

namespace tubewatch::test {

/// The drone model with p = (a_x, a_y, a_z, b_x, b_y, b_z).
struct DroneField {
  template <class T>
  void operator()(const T&, std::span<const T> x, std::span<const T> p, std::span<T> dx) const {
    const double wp[3] = {2.0, 1.0, 1.0};
    for (int i = 0; i < 3; ++i) dx[i] = p[i] * (wp[i] - x[i]) + p[3 + i];
  }
};

inline InitialValueProblem drone_ivp() {
  InitialValueProblem d;
  d.initial_state = {Interval(0, 0.002), Interval(0, 0.002), Interval(1, 1.002)};
  d.parameters = {Interval(0.8, 1), Interval(0.8, 1), Interval(0.8, 1),
                  Interval(-0.1, 0.1), Interval(-0.1, 0.1), Interval(-0.1, 0.1)};
  return d;
}

/// Exact solution x(t) = x0 e^{-at} + (w + b/a)(1 - e^{-at}) (in double).
inline double drone_solution(double a, double b, double w, double x0, double t) {
  const double e = std::exp(-a * t);
  return x0 * e + (w + b / a) * (1.0 - e);
}

/// Inner approximation of the exact hull of axis i at time t: x is monotone in x0
/// and in b, a is sampled densely (the true hull contains this one, so a width
/// bound against it is stricter than against the true hull).
inline Interval drone_exact_hull(int axis, double t, int a_samples = 2000) {
  const double w[3] = {2.0, 1.0, 1.0};
  const InitialValueProblem d = drone_ivp();
  Interval h = Interval::empty();
  for (int k = 0; k <= a_samples; ++k) {
    const double a = 0.8 + 0.2 * k / a_samples;
    for (double b : {-0.1, 0.1})
      for (double x0 : {d.initial_state[axis].lb(), d.initial_state[axis].ub()})
        h |= Interval(drone_solution(a, b, w[axis], x0, t));
  }
  return h;
}

}  // namespace tubewatch::test
