#pragma once
// Test oracle for the validated integrator: point solutions computed in double
// with classical RK4 and tiny steps (the same vector field, instantiated with
// T = double), checked against a tube at every step end (the tight end box) and
// at sub-step times inside every step (the step enclosure).
//
// A float solution is not exact: RK4 with steps of `h_ref` has a global error
// of order h_ref^4 (about 1e-13 here), plus rounding. Containment is therefore
// checked up to `slack` (1e-9 by default), far below every tube width that the
// tests rely on, so an escape by more than float noise is always caught.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "tubewatch/integration/integrator_settings.hpp"
#include "tubewatch/integration/tube.hpp"
#include "tubewatch/integration/vector_field.hpp"

namespace tubewatch::test {

/// One sampled member of the problem: a point initial state and parameters, and
/// a disturbance w(t) piecewise constant on a grid (empty: no disturbance).
struct PointProblem {
  std::vector<double> y0;
  std::vector<double> p;
  double w_period = 0.0;                 ///< w is constant over [k w_period, (k+1) w_period)
  std::vector<std::vector<double>> w;    ///< w[k] = value on the k-th period
};

inline double uniform_in(const Interval& x, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(x.lb(), x.ub());
  return x.is_degenerate() ? x.lb() : u(rng);
}

/// Sample k: the first 2^(n+m) samples (when that is at most `samples`) are the
/// corners of the initial and parameter boxes (the extreme solutions of
/// monotone problems), the others uniform. Disturbances: random +-max with
/// random switching (bang-bang values are the extreme ones).
inline std::vector<PointProblem> sample_problems(const InitialValueProblem& ivp, std::size_t samples,
                                                 std::uint64_t seed, double t_end, double w_period = 0.05) {
  std::mt19937_64 rng(seed);
  std::vector<Interval> all = ivp.initial_state;
  all.insert(all.end(), ivp.parameters.begin(), ivp.parameters.end());
  const std::size_t dims = all.size();
  const std::size_t corners = dims < 20 ? (std::size_t{1} << dims) : samples + 1;
  std::vector<PointProblem> out;
  for (std::size_t k = 0; k < samples; ++k) {
    std::vector<double> v(dims);
    for (std::size_t i = 0; i < dims; ++i)
      v[i] = corners <= samples && k < corners ? (((k >> i) & 1) ? all[i].ub() : all[i].lb()) : uniform_in(all[i], rng);
    PointProblem pp;
    pp.y0.assign(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(ivp.state_dimension()));
    pp.p.assign(v.begin() + static_cast<std::ptrdiff_t>(ivp.state_dimension()), v.end());
    if (!ivp.disturbance.empty()) {
      pp.w_period = w_period;
      const auto periods = static_cast<std::size_t>(std::ceil((t_end - ivp.t0) / w_period)) + 1;
      std::bernoulli_distribution coin(0.5);
      for (std::size_t j = 0; j < periods; ++j) {
        std::vector<double> w(ivp.state_dimension());
        for (std::size_t i = 0; i < w.size(); ++i) {
          const Interval& b = ivp.disturbance[i];
          w[i] = (k % 3 == 0) ? uniform_in(b, rng) : (coin(rng) ? b.ub() : b.lb());
        }
        pp.w.push_back(w);
      }
    }
    out.push_back(std::move(pp));
  }
  return out;
}

template <class Field>
void rk4_step(const Field& f, double t, double h, std::vector<double>& y, const std::vector<double>& p,
              const std::vector<double>& w) {
  const std::size_t n = y.size();
  auto eval = [&](double tt, const std::vector<double>& yy, std::vector<double>& dy) {
    dy.assign(n, 0.0);
    f(tt, std::span<const double>(yy), std::span<const double>(p), std::span<double>(dy));
    for (std::size_t i = 0; i < w.size(); ++i) dy[i] += w[i];
  };
  std::vector<double> k1, k2, k3, k4, tmp(n);
  eval(t, y, k1);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
  eval(t + 0.5 * h, tmp, k2);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
  eval(t + 0.5 * h, tmp, k3);
  for (std::size_t i = 0; i < n; ++i) tmp[i] = y[i] + h * k3[i];
  eval(t + h, tmp, k4);
  for (std::size_t i = 0; i < n; ++i) y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

inline bool inside(const Interval& box, double v, double slack) {
  return v >= box.lb() - slack && v <= box.ub() + slack;
}

/// Result of a check: number of samples that left the tube, and the first escape.
struct EscapeReport {
  std::size_t escapes = 0;
  std::size_t checks = 0;
  std::string first;
};

/// Follows every sample through the tube's steps (see the file comment). For
/// piecewise fields, `breakpoints` are the switching times: on_segment is called
/// on the copy of the field used for the float solution as the integrator does.
template <class Field>
EscapeReport check_samples(Field field, const Tube& tube, const std::vector<PointProblem>& samples,
                           double h_ref = 1e-3, double slack = 1e-9, std::span<const double> breakpoints = {}) {
  EscapeReport rep;
  std::vector<double> cuts(breakpoints.begin(), breakpoints.end());
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const PointProblem& pp = samples[s];
    std::vector<double> y = pp.y0;
    double t = tube.start_time();
    auto next_cut = [&](double after) {
      auto it = std::upper_bound(cuts.begin(), cuts.end(), after);
      return it == cuts.end() ? tube.end_time() : std::min(*it, tube.end_time());
    };
    bool escaped = false;
    auto record = [&](const char* where, std::size_t j, double at, std::size_t i, double v, const Interval& b) {
      ++rep.escapes;
      escaped = true;
      if (rep.first.empty()) {
        std::ostringstream os;
        os.precision(17);
        os << "sample " << s << " leaves the " << where << " of step " << j << " at t = " << at << ", component "
           << i << ": " << v << " not in " << b;
        rep.first = os.str();
      }
    };
    if constexpr (requires(Field& f) { f.on_segment(0.0, 1.0); }) field.on_segment(t, next_cut(t));
    for (std::size_t j = 0; j < tube.size() && !escaped; ++j) {
      const TubeStep& st = tube[j];
      const double a = st.time.lb(), b = st.time.ub();
      if constexpr (requires(Field& f) { f.on_segment(0.0, 1.0); }) {
        if (std::binary_search(cuts.begin(), cuts.end(), a)) field.on_segment(a, next_cut(a));
      }
      const int sub = std::max(1, static_cast<int>(std::ceil((b - a) / h_ref)));
      const double h = (b - a) / sub;
      for (int q = 0; q < sub; ++q) {
        const double tq = a + q * h;
        std::vector<double> w;
        if (!pp.w.empty()) w = pp.w[std::min(pp.w.size() - 1, static_cast<std::size_t>((tq - tube.start_time()) / pp.w_period))];
        rk4_step(field, tq, (q + 1 == sub) ? (b - tq) : h, y, pp.p, w);
        const bool last = q + 1 == sub;
        for (std::size_t i = 0; i < y.size() && !escaped; ++i) {
          ++rep.checks;
          if (!inside(last ? st.end[i] : st.enclosure[i], y[i], slack))
            record(last ? "end box" : "enclosure", j, last ? b : tq + h, i, y[i], last ? st.end[i] : st.enclosure[i]);
        }
      }
      t = b;
    }
  }
  return rep;
}

/// The settings of a case: `method` with the adaptive step at tolerance `tol`.
inline IntegratorSettings integrator_settings(IntegrationMethod method, double tol) {
  IntegratorSettings s;
  s.method = method;
  s.abs_tolerance = tol;
  return s;
}

}  // namespace tubewatch::test
