#pragma once
// Test helper for the online monitor: a closed-loop flight of the affine model
// itself (the model the monitor encloses), flown by the real PathFollower, so the
// truth is known. Independent of the monitor's code: plain double integration
// w_{k+1} = w_k + dt (alpha_k u_k + beta_k), alpha_k, beta_k drawn per sample
// inside the model's intervals (corners with probability 1/4), measurements the
// truth plus uniform noise in [-r, r].
#include <array>
#include <random>
#include <vector>

#include "tubewatch/control/path_follower.hpp"
#include "tubewatch/monitoring/online_monitor.hpp"
#include "tubewatch/models/uncertain_model.hpp"
#include "tubewatch/scene/scene.hpp"

namespace tubewatch::test {

struct OnlineTrueFlight {
  std::vector<OnlineMeasurement> inputs;
  std::vector<Vec3> truth;  // at each input's time
};

inline double draw_in(const Interval& x, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double p = u01(rng);
  if (p < 0.125) return x.lb();
  if (p < 0.25) return x.ub();
  return x.lb() + (x.ub() - x.lb()) * u01(rng);
}

/// A per-axis affine model for the tests: alpha in [0.4, 0.6], beta in +-0.05 m/s.
inline UncertainModel online_test_model() {
  UncertainModel m;
  m.name = "online-test";
  m.dynamics = AffineVelocityModel::per_axis({Interval(0.4, 0.6), Interval(0.4, 0.6), Interval(0.4, 0.6)},
                                             {Interval(-0.05, 0.05), Interval(-0.05, 0.05), Interval(-0.05, 0.05)});
  m.variation = ParameterVariation::kPerSample;
  return m;
}

inline ClosedLoopRoute online_test_route(std::vector<Vec3> path) {
  ClosedLoopRoute r;
  r.path = std::move(path);
  r.pi.kp = 1.8;
  r.pi.saturation = 0.8;
  r.pi.rate_hz = 1.0 / 0.01;
  return r;
}

/// An empty 6 x 4 x 3 m arena (obstacles added by the tests).
inline Scene online_test_scene() {
  Scene s;
  s.arena = AlignedBox{{0, 0, 0}, {6, 4, 3}};
  s.inflation = 0.1;
  s.start = {0.5, 2, 1};
  s.goal = {5, 2, 1};
  return s;
}

/// The monitor's input at time t: the measured position, the command the follower
/// computed from it (o) and the follower's state after that step.
inline OnlineMeasurement follower_measurement(double t, const Vec3& measured, const FollowerOutput& o,
                                              const PathFollower& follower) {
  OnlineMeasurement m;
  m.t = t;
  m.position = measured;
  m.command = o.command;
  m.tracker = follower.tracker().state();
  m.pi = follower.pi_state();
  return m;
}

/// n control loops of period dt along the route, in the model, seeded.
inline OnlineTrueFlight fly_model(const UncertainModel& model, const ClosedLoopRoute& route, std::size_t n,
                                  double dt, double noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> un(-noise, noise);
  PathFollower follower(route.path, route.pi);
  const AffineVelocityModel& a = model.affine();
  OnlineTrueFlight f;
  Vec3 w = route.path.front();
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Vec3 measured{w.x + un(rng), w.y + un(rng), w.z + un(rng)};
    const FollowerOutput o = follower.step(measured);
    f.inputs.push_back(follower_measurement(t, measured, o, follower));
    f.truth.push_back(w);
    for (int i = 0; i < 3; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      w[i] += dt * (draw_in(a.alpha[ii][ii], rng) * o.command[i] + draw_in(a.beta[ii], rng));
    }
  }
  return f;
}

inline bool box_has(const PositionBox& b, const Vec3& p) { return box_contains(b, p); }

}  // namespace tubewatch::test
