#pragma once
// Fixtures of the certification tests (test_flight_certificate.cpp,
// test_certifying_tree.cpp): the hall scenes, the drone model at its midpoints,
// the controller, and the sampled-flight oracle (a flight of the model, exactly
// integrated, and the count of its positions outside a certificate's tube).
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "tubewatch/certification/flight_certificate.hpp"
#include "tubewatch/control/pi_controller.hpp"
#include "tubewatch/control/waypoint_tracker.hpp"
#include "tubewatch/models/model_file.hpp"

namespace tubewatch::certification_fixtures {

// A hall 10 x 10 x 3 m with one pillar beside a 1.2 m straight flight.
inline Scene hall(bool pillar_on_the_way = false) {
  Scene s;
  s.arena = {{-5, -5, 0}, {5, 5, 3}};
  s.obstacles.push_back({"pillar", {{1.5, 1.0, 0.0}, {2.0, 1.5, 3.0}}, std::nullopt});
  if (pillar_on_the_way) s.obstacles.push_back({"post", {{0.5, -0.1, 0.0}, {0.7, 0.1, 3.0}}, std::nullopt});
  s.start = {0, 0, 1};
  s.goal = {1.2, 0, 1};
  return s;
}

// The drone model identified on command.txt (examples/models/tello-u2is-drone.yaml)
// with its airframe at the intervals' midpoints and a latency of 0.28125 s
// (exact in binary, 36 control periods of 1/128 s, so the sampled flights below
// have exactly the model's delay); its disturbance and sensor box as identified.
inline UncertainModel airframe_at_midpoints() {
  UncertainModel m = load_model(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml");
  LagVelocityModel& l = std::get<LagVelocityModel>(m.dynamics);
  for (std::size_t i = 0; i < 3; ++i) {
    l.k[i] = Interval(l.k[i].mid());
    l.tau[i] = Interval(l.tau[i].mid());
  }
  l.latency = Interval(0.28125);
  l.heading = Interval(l.heading.mid());
  return m;
}

inline PiSettings controller() {
  PiSettings pi;
  pi.rate_hz = 128.0;  // a binary period: the sampled flights tick exactly when the tube does
  pi.intermediate_spacing = 0.0;
  return pi;
}

inline CertificateSettings zonotope_settings() {
  CertificateSettings s;
  s.zonotope = true;
  return s;
}

inline const std::vector<Vec3> kPath{{0, 0, 1}, {1.2, 0, 1}};

// A flight of the model: the airframe's point parameters, the exact latency and
// heading, a disturbance drawn in beta_v every sub-step, measurements within the
// sensor box, the start in the start set, the controller and tracker of the
// certificate. k_scale != 1 flies a drone the model does not describe.
struct SampledFlight {
  std::vector<std::array<long double, 3>> at_tick;  // truth at t_k, k >= 1
  std::vector<std::array<long double, 3>> mid_tick; // truth in the middle of [t_k, t_k+1]
};

inline SampledFlight sample_flight(const UncertainModel& m, const PiSettings& pi, const FlightCertificate& c,
                            std::mt19937_64& rng, double k_scale = 1.0) {
  const LagVelocityModel& l = m.lag();
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto in = [&](const Interval& x) { return x.lb() + (x.ub() - x.lb()) * u01(rng); };
  const long double dt = 1.0L / 128.0L;
  constexpr int kSub = 16;
  const long double h = dt / kSub;
  // A latency inside the model's interval, a whole number of sub-steps (the
  // bounds are binary fractions in these tests, so the ends are reachable).
  const int lat_lo = static_cast<int>(std::ceil(l.latency.lb() / static_cast<double>(h)));
  const int lat_hi = static_cast<int>(std::floor(l.latency.ub() / static_cast<double>(h)));
  const int latency_sub = std::uniform_int_distribution<int>(lat_lo, lat_hi)(rng);
  const long double cs = std::cos(static_cast<long double>(l.heading.lb()));
  const long double sn = std::sin(static_cast<long double>(l.heading.lb()));
  std::array<long double, 3> w{}, v{};
  for (std::size_t i = 0; i < 3; ++i) {
    w[i] = in(c.start_box[i]);
    v[i] = in(c.start_velocity[i]);
  }
  WaypointTracker tracker(c.path, pi);
  PiState<double> state;
  std::vector<Vec3> sent;  // the command sent at tick k
  SampledFlight f;
  const std::size_t ticks = c.steps.size();
  for (std::size_t k = 0; k < ticks; ++k) {
    Vec3 measured;
    for (int i = 0; i < 3; ++i) measured[i] = static_cast<double>(w[static_cast<std::size_t>(i)]) + in(Interval(-c.sensor_box_m, c.sensor_box_m));
    if (k > 0 && tracker.update(measured)) state = PiState<double>{};
    if (tracker.finished()) break;  // the certified flight is over for this one
    const PiStep<double> step = pi_step(pi, state, measured, tracker.state().target);
    state = step.state;
    sent.push_back({step.command[0], step.command[1], step.command[2]});
    for (int s = 0; s < kSub; ++s) {
      if (s == kSub / 2) f.mid_tick.push_back(w);
      const long long j = static_cast<long long>(k) * kSub + s - latency_sub;  // the sub-step the command was sent in
      Vec3 u{0, 0, 0};
      if (j >= 0) u = sent[static_cast<std::size_t>(j / kSub)];
      const std::array<long double, 3> a{cs * u.x - sn * u.y, sn * u.x + cs * u.y, static_cast<long double>(u.z)};
      for (std::size_t i = 0; i < 3; ++i) {
        const long double kk = k_scale * l.k[i].lb(), tau = l.tau[i].lb(), d = in(l.beta_v[i]);
        // Exact solution over the sub-step for constant a and d.
        const long double target = kk * a[i] + tau * d;
        const long double e = std::exp(-h / tau);
        const long double v1 = target + (v[i] - target) * e;
        w[i] += target * h + (v[i] - target) * tau * (1 - e);
        v[i] = v1;
      }
    }
    f.at_tick.push_back(w);
  }
  return f;
}

inline std::size_t escapes(const FlightCertificate& c, const SampledFlight& f) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < f.at_tick.size(); ++k) {
    for (std::size_t i = 0; i < 3; ++i) {
      const Interval& b = c.steps[k].over[i];
      const double tol = 1e-9;
      if (!b.inflate(tol).contains(static_cast<double>(f.at_tick[k][i]))) ++n;
      if (!b.inflate(tol).contains(static_cast<double>(f.mid_tick[k][i]))) ++n;
    }
  }
  return n;
}

// The hall with a post beside the straight flight: the path clears the inflated
// post by 8 mm, the tube does not (the heading offset alone turns the flight
// sideways before the feedback corrects it).
inline Scene hall_with_a_post_beside() {
  Scene s = hall();
  s.obstacles.push_back({"post", {{0.5, 0.13, 0.0}, {0.7, 0.33, 3.0}}, std::nullopt});
  return s;
}

// The midpoint airframe with a small disturbance (+-1 mm/s^2) and a 1 mm sensor
// box: tubes narrow enough for a detour of a few decimetres to matter.
inline UncertainModel narrow_model() {
  UncertainModel m = airframe_at_midpoints();
  for (auto& d : std::get<LagVelocityModel>(m.dynamics).beta_v) d = Interval(-0.001, 0.001);
  m.sensor_box_m = 0.001;
  return m;
}

}  // namespace tubewatch::certification_fixtures
