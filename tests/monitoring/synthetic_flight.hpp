#pragma once
// Test helper: random "true" flights of an UncertainModel, with a recorded
// truth, to check by sampling that the monitor's tubes contain every
// trajectory the model allows. The simulation is a plain long-double
// integrator of the same model, independent of the monitor's code:
//  * affine model: w_{k+1} = w_k + dt (alpha_k u_k + beta_k), parameters drawn
//    per sample (kPerSample) or once per flight (kConstant);
//  * lag model: per sample, 32 RK4 sub-steps of v' = (k u - v)/tau + beta_v, w' = v.
// Measurements are the truth plus uniform noise in [-r, r]; parameters are
// drawn uniformly inside their intervals, and at an end point with
// probability 1/4 (the corners of the set are where escapes would show).
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch::test {

struct TrueFlight {
  FlightLog log;
  std::vector<std::array<long double, 3>> truth;       // at each sample time
  // Truth at the middle of [t_k, t_{k+1}] (for the over-step sets).
  std::vector<std::array<long double, 3>> truth_mid;
};

inline double draw(const Interval& x, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double p = u01(rng);
  if (p < 0.125) return x.lb();
  if (p < 0.25) return x.ub();
  return x.lb() + (x.ub() - x.lb()) * u01(rng);
}

struct DrawnParameters {
  std::array<std::array<double, 3>, 3> alpha{};
  std::array<double, 3> beta{}, k{}, tau{}, beta_v{};
};

inline DrawnParameters draw_parameters(const UncertainModel& m, std::mt19937_64& rng) {
  DrawnParameters p;
  if (m.is_affine()) {
    const auto& a = m.affine();
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) p.alpha[i][j] = draw(a.alpha[i][j], rng);
      p.beta[i] = draw(a.beta[i], rng);
    }
  } else {
    const auto& l = m.lag();
    for (std::size_t i = 0; i < 3; ++i) {
      p.k[i] = draw(l.k[i], rng);
      p.tau[i] = draw(l.tau[i], rng);
      p.beta_v[i] = draw(l.beta_v[i], rng);
    }
  }
  return p;
}

// Velocity of the affine model for drawn parameters.
inline std::array<long double, 3> affine_velocity(const DrawnParameters& p, const Vec3& u) {
  std::array<long double, 3> v{};
  for (std::size_t i = 0; i < 3; ++i) {
    long double s = p.beta[i];
    for (std::size_t j = 0; j < 3; ++j) s += static_cast<long double>(p.alpha[i][j]) * u[static_cast<int>(j)];
    v[i] = s;
  }
  return v;
}

// One sample of the lag model from (v, w) over dt (RK4, sub-steps); returns the
// state at dt/2 in mid (position only).
inline void lag_sample(const DrawnParameters& p, const Vec3& u, long double dt,
                       std::array<long double, 3>& v, std::array<long double, 3>& w,
                       std::array<long double, 3>& mid) {
  const int sub = 32;
  const long double h = dt / sub;
  for (std::size_t i = 0; i < 3; ++i) {
    const long double k = p.k[i], tau = p.tau[i], b = p.beta_v[i], ui = u[static_cast<int>(i)];
    auto f = [&](long double vv) { return (k * ui - vv) / tau + b; };
    long double vv = v[i], ww = w[i];
    for (int s = 0; s < sub; ++s) {
      if (s == sub / 2) mid[i] = ww;
      const long double k1 = f(vv), l1 = vv;
      const long double k2 = f(vv + h / 2 * k1), l2 = vv + h / 2 * k1;
      const long double k3 = f(vv + h / 2 * k2), l3 = vv + h / 2 * k2;
      const long double k4 = f(vv + h * k3), l4 = vv + h * k3;
      vv += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      ww += h / 6 * (l1 + 2 * l2 + 2 * l3 + l4);
    }
    v[i] = vv;
    w[i] = ww;
  }
}

/// A random flight of n samples (~100 Hz with jitter) with random bounded
/// commands that change smoothly, from `start`.
inline TrueFlight random_flight(const UncertainModel& m, std::size_t n, double sensor_r,
                                std::mt19937_64& rng, Vec3 start = {0.0, 0.0, 1.0},
                                double u_max = 0.8) {
  TrueFlight f;
  std::uniform_real_distribution<double> jitter(0.009, 0.012), noise(-sensor_r, sensor_r),
      du(-0.05, 0.05);
  DrawnParameters p = draw_parameters(m, rng);
  std::array<long double, 3> w{start.x, start.y, start.z}, v{0, 0, 0};
  if (m.is_lag()) {
    std::uniform_real_distribution<double> v0(-0.3, 0.3);
    for (auto& x : v) x = v0(rng);
  }
  Vec3 u{0.3, -0.2, 0.1};
  double t = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    FlightSample s;
    s.t = t;
    s.position = {static_cast<double>(w[0]) + noise(rng), static_cast<double>(w[1]) + noise(rng),
                  static_cast<double>(w[2]) + noise(rng)};
    for (int a = 0; a < 3; ++a) u[a] = std::clamp(u[a] + du(rng), -u_max, u_max);
    s.command = u;
    s.waypoint = start;
    f.log.samples.push_back(s);
    f.truth.push_back(w);
    if (k + 1 == n) break;
    const double dt = jitter(rng);
    const long double dtl = static_cast<long double>(t + dt) - static_cast<long double>(t);
    if (m.variation == ParameterVariation::kPerSample) p = draw_parameters(m, rng);
    std::array<long double, 3> mid{};
    if (m.is_affine()) {
      const auto vel = affine_velocity(p, u);
      for (std::size_t i = 0; i < 3; ++i) {
        mid[i] = w[i] + dtl / 2 * vel[i];
        w[i] += dtl * vel[i];
      }
    } else {
      lag_sample(p, u, dtl, v, w, mid);
    }
    f.truth_mid.push_back(mid);
    t += dt;
  }
  f.log.source = "synthetic";
  return f;
}

}  // namespace tubewatch::test

#include "tubewatch/control/pi_controller.hpp"
#include "tubewatch/control/waypoint_tracker.hpp"

namespace tubewatch::test {

/// A random closed-loop flight: the PI controller (control/pi_controller.hpp) and
/// way point tracker fly the drone along `path` from the measured positions; the
/// model's parameters are drawn as in random_flight. The log records what the
/// controller saw and sent.
inline TrueFlight random_closed_loop_flight(const UncertainModel& m, const std::vector<Vec3>& path,
                                            const PiSettings& pi, std::size_t n, double sensor_r,
                                            std::mt19937_64& rng) {
  TrueFlight f;
  std::uniform_real_distribution<double> jitter(0.009, 0.012), noise(-sensor_r, sensor_r);
  DrawnParameters p = draw_parameters(m, rng);
  std::array<long double, 3> w{path[0].x, path[0].y, path[0].z}, v{0, 0, 0};
  WaypointTracker tracker(path, pi);
  PiState<double> state;
  double t = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    FlightSample s;
    s.t = t;
    s.position = {static_cast<double>(w[0]) + noise(rng), static_cast<double>(w[1]) + noise(rng),
                  static_cast<double>(w[2]) + noise(rng)};
    if (tracker.update(s.position)) state = PiState<double>{};
    const PiStep<double> step = pi_step(pi, state, s.position, tracker.state().target);
    state = step.state;
    s.command = {step.command[0], step.command[1], step.command[2]};
    s.waypoint = tracker.state().target;
    s.waypoint_index = static_cast<int>(path.size() - tracker.state().planned_index);
    f.log.samples.push_back(s);
    f.truth.push_back(w);
    if (k + 1 == n || tracker.finished()) break;
    const double dt = jitter(rng);
    const long double dtl = static_cast<long double>(t + dt) - static_cast<long double>(t);
    if (m.variation == ParameterVariation::kPerSample) p = draw_parameters(m, rng);
    std::array<long double, 3> mid{};
    if (m.is_affine()) {
      const auto vel = affine_velocity(p, s.command);
      for (std::size_t i = 0; i < 3; ++i) {
        mid[i] = w[i] + dtl / 2 * vel[i];
        w[i] += dtl * vel[i];
      }
    } else {
      lag_sample(p, s.command, dtl, v, w, mid);
    }
    f.truth_mid.push_back(mid);
    t += dt;
  }
  f.log.source = "synthetic-closed-loop";
  return f;
}

}  // namespace tubewatch::test
