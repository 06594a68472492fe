// The drone model's closed-loop zonotope (monitoring/zonotope_closed_loop.hpp)
// over one tick in which the acting command changes, against the exact solution.
//
// Oracle: with a point airframe and a point latency the first ticks of a tube are
// an open-loop linear system driven by the known commands, so each position
// coordinate is increasing in that axis' start position, start velocity and
// (constant) disturbance, and its extremes over the start set are the flights
// from the corners, solved here in closed form per piece in long double (error
// ~1e-19 m, far below the 3e-13 m the bug this guards against put the face
// inside the true set).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "support/shared_data.hpp"
#include "tubewatch/control/waypoint_tracker.hpp"
#include "tubewatch/identification/identify.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/monitoring/sampled_tube.hpp"
#include "tubewatch/monitoring/zonotope_closed_loop.hpp"
#include "tubewatch/scene/scene_file.hpp"

namespace tubewatch {
namespace {

struct Command {
  long double t, ux, uy;
};

// Axis i (0: x, 1: y) of the flight from w0, v0 with disturbance d over [t0, t1],
// the command sent at c.t acting from c.t + L, turned by R(psi).
long double exact_position(int i, long double w, long double v, long double d, long double k, long double tau,
                           long double psi, long double L, const std::vector<Command>& sent, long double t0,
                           long double t1) {
  std::vector<long double> cuts{t0};
  for (const Command& c : sent) {
    if (c.t + L > t0 && c.t + L < t1) cuts.push_back(c.t + L);
  }
  cuts.push_back(t1);
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
    const long double mid = 0.5L * (cuts[p] + cuts[p + 1]);
    const Command* cur = &sent.front();
    for (const Command& c : sent) {
      if (c.t + L <= mid) cur = &c;
    }
    const long double a = i == 0 ? std::cos(psi) * cur->ux - std::sin(psi) * cur->uy
                                 : std::sin(psi) * cur->ux + std::cos(psi) * cur->uy;
    const long double vs = k * a + tau * d, h = cuts[p + 1] - cuts[p];
    const long double e = std::exp(-h / tau);
    w += vs * h + (v - vs) * tau * (1.0L - e);
    v = vs + (v - vs) * e;
  }
  return w;
}

// The authors' flight (../shared/data/tello-u2is/data1.txt, 2.769 s, values
// inlined): the first tick of a tube in which the command sent 0.29 s earlier
// takes over 5.8 ms after the tick's start, and x and y have different lags.
TEST(ZonotopeKernels, ACommandChangingInsideATickIsEnclosedOnEveryAxisItDrives) {
  LagVelocityModel l;
  l.k = {Interval(0.6473204507638939), Interval(0.3258734904980802), Interval(0.19031109483233455)};
  l.tau = {Interval(0.7050000000000002), Interval(0.6425000000000001), Interval(0.3375)};
  l.beta_v = {Interval(-0.015270485754248662, 0.015270485754248662),
              Interval(-0.07008463144302368, 0.07008463144302368), Interval(-0.0223, 0.0223)};
  l.latency = Interval(0.29);
  l.heading = Interval(0.28571638111405595);
  const UncertainModel model = lag_drone_model("point-airframe", l);

  ClosedLoopRoute route;
  route.path = {Vec3{-0.48, 0.92, 1.38}, Vec3{1.5, 0.92, 1.38}};
  const TrackerState tracker = initial_tracker_state(route.path, route.pi);
  ZonotopeClosedLoop z(model, route, 0.005, 64);
  const PositionBox w0{Interval(-0.486759, -0.47675899999999999), Interval(0.91602899999999998, 0.92602899999999999),
                       Interval(1.3823099999999999, 1.3923100000000002)};
  const IntervalVector3 v0{Interval(0.24520583467070572, 0.43404552311820571),
                           Interval(-0.050445610231389222, 0.10174572500560028),
                           Interval(-0.13730944383559085, 0.033807960156064812)};
  const std::vector<SentCommand> sent{
      {2.4741499999999998, {Interval(0.16905899999999999), Interval(-0.17011100000000001), Interval(-0.308006)}},
      {2.4847000000000001, {Interval(0.16222300000000001), Interval(-0.170515), Interval(-0.306948)}},
      {2.76892, {Interval(0.41691099999999998), Interval(-0.26790599999999998), Interval(-0.34634199999999998)}}};
  const double t0 = 2.76892, t1 = 2.7793899999999998;
  z.reset(w0, v0, tracker, t0, sent);
  z.advance(Interval(t1) - Interval(t0), false);
  const PositionBox box = z.hull();

  // The commands as the zonotope got them (doubles, read exactly).
  std::vector<Command> cmds;
  for (std::size_t c = 0; c < 2; ++c) cmds.push_back({sent[c].t, sent[c].u[0].lb(), sent[c].u[1].lb()});
  // The latency and heading as the model holds them (the doubles nearest 0.29 and psi).
  const long double L = 0.29, psi = 0.28571638111405595;
  for (int i = 0; i < 2; ++i) {
    const long double k = l.k[i].lb(), tau = l.tau[i].lb();
    const long double lo = exact_position(i, w0[i].lb(), v0[i].lb(), l.beta_v[i].lb(), k, tau, psi, L, cmds, t0, t1);
    const long double hi = exact_position(i, w0[i].ub(), v0[i].ub(), l.beta_v[i].ub(), k, tau, psi, L, cmds, t0, t1);
    EXPECT_LE(static_cast<long double>(box[i].lb()), lo) << "axis " << i << ": the face is "
                                                         << static_cast<double>(box[i].lb() - lo) << " m inside";
    EXPECT_GE(static_cast<long double>(box[i].ub()), hi) << "axis " << i << ": the face is "
                                                         << static_cast<double>(hi - box[i].ub()) << " m inside";
    // And tight: a point airframe's tick is the exact linear map, up to roundings.
    EXPECT_LT(static_cast<double>(lo - box[i].lb()), 1e-9);
    EXPECT_LT(static_cast<double>(box[i].ub() - hi), 1e-9);
  }
}

// The same bug on a whole flight: with a point airframe (the shipped model's
// midpoints: every face of the set is reached by some flight), the model's own
// flights from each tube's start set (monitoring/sampled_tube.hpp) stay inside the
// zonotope mode's 1 s tubes on the authors' held-out flight. Before the fix 46 of
// 3187 compared samples had a sampled flight outside (by 1e-12 to 2e-9 m).
TEST(ZonotopeKernels, SampledFlightsOfAPointAirframeStayInTheZonotopeTubesOfARealFlight) {
  TW_REQUIRE_SHARED(held_path, "data/tello-u2is/data1.txt");
  UncertainModel model = load_model(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml");
  LagVelocityModel& l = std::get<LagVelocityModel>(model.dynamics);
  for (std::size_t i = 0; i < 3; ++i) {
    l.k[i] = Interval(0.5 * (l.k[i].lb() + l.k[i].ub()));
    l.tau[i] = Interval(0.5 * (l.tau[i].lb() + l.tau[i].ub()));
  }
  l.heading = Interval(0.5 * (l.heading.lb() + l.heading.ub()));
  const FlightLog held = drop_first_seconds(read_flight_log(held_path), 1.0);
  const Scene scene = load_scene(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/scenes/u2is-paper.yaml");
  MonitorSettings ms;
  ms.mode = MonitorMode::kClosedLoop;
  ms.sensor_box_m = 0.005;
  ms.closed_loop.zonotope = true;
  ms.keep_steps = true;
  const HorizonResult r = monitor_horizon(held, scene, model, ms, 1.0);
  const TubeTightness t = measure_tightness(held, model, ms, r.tubes, {10, 1});
  EXPECT_GT(t.checked, 3000u);
  EXPECT_EQ(t.escapes, 0u);
}

// A way point switch's time as the uncertain quantity (zonotope_closed_loop.cpp,
// switch_and_merge): the engine alone, without the box engine it is met with in
// the monitor, against flights of the same discrete loop. A point airframe (the
// shipped model's midpoints), the latency a whole number of periods, a constant
// disturbance at a bound or inside, noise on every measurement the controller
// sees, and a start box wide enough (6 cm) that a switch is uncertain for several
// ticks, so that pending branches are made, carried and closed. Each flight is
// solved tick by tick in closed form (long double) and must lie, at every tick's
// end, in the hull of the engine's branches.
TEST(ZonotopeKernels, PendingSwitchesHoldEveryFlightOfTheLoop) {
  UncertainModel model = load_model(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml");
  LagVelocityModel& l = std::get<LagVelocityModel>(model.dynamics);
  const double dt = 0.0105;
  const int D = 28;  // latency D periods
  for (std::size_t i = 0; i < 3; ++i) {
    l.k[i] = Interval(0.5 * (l.k[i].lb() + l.k[i].ub()));
    l.tau[i] = Interval(0.5 * (l.tau[i].lb() + l.tau[i].ub()));
  }
  l.heading = Interval(0.5 * (l.heading.lb() + l.heading.ub()));
  l.latency = Interval(D * dt);
  ClosedLoopRoute route;
  route.path = {Vec3{0, 0, 1}, Vec3{1.5, 0.4, 1}, Vec3{1.6, 1.6, 1.2}};
  route.pi.intermediate_spacing = 0.25;
  const double r = 0.005, r0 = 0.03, rv = 0.05, horizon = 5.0;
  ZonotopeClosedLoop z(model, route, r, 256);
  PositionBox b0;
  for (int a = 0; a < 3; ++a) b0[a] = Interval(route.path[0][a] - r0, route.path[0][a] + r0);
  const IntervalVector3 v0{Interval(-rv, rv), Interval(-rv, rv), Interval(-rv, rv)};
  std::vector<SentCommand> sent;
  for (int j = D + 2; j >= 1; --j) sent.push_back({-j * dt, {Interval(0.0), Interval(0.0), Interval(0.0)}});
  z.reset(b0, v0, initial_tracker_state(route.path, route.pi), 0.0, sent);
  const int ticks = static_cast<int>(horizon / dt);
  std::vector<PositionBox> hulls;
  std::size_t most_pending = 0, pending_ticks = 0;
  for (int k = 0; k < ticks; ++k) {
    z.advance(Interval(dt), k > 0);
    hulls.push_back(z.hull());
    std::size_t pending = 0;
    for (std::size_t q = 0; q < z.branches(); ++q) pending += z.pure(q) ? 0 : 1;
    most_pending = std::max(most_pending, pending);
    pending_ticks += pending > 0 ? 1 : 0;
  }
  EXPECT_GE(most_pending, 1u);
  EXPECT_GT(pending_ticks, 20u);
  std::printf("ticks with a pending switch: %zu of %d, at most %zu pending branches, %zu branches at the end\n",
              pending_ticks, ticks, most_pending, z.branches());

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto pick = [&](double radius) {
    const double u = unit(rng);
    return std::fabs(u) > 0.6 ? (u > 0 ? radius : -radius) : u * radius;  // the bounds 40 % of the time
  };
  const long double c = std::cos(static_cast<long double>(l.heading.lb()));
  const long double sn = std::sin(static_cast<long double>(l.heading.lb()));
  std::size_t checked = 0, outside = 0, switched = 0;
  for (int f = 0; f < 40; ++f) {
    long double w[3], v[3], d[3];
    for (int a = 0; a < 3; ++a) {
      w[a] = route.path[0][a] + pick(r0);
      v[a] = pick(rv);
      const double dm = 0.5 * (l.beta_v[a].lb() + l.beta_v[a].ub());
      d[a] = dm + pick(0.5 * (l.beta_v[a].ub() - l.beta_v[a].lb()));
    }
    std::vector<std::array<long double, 3>> u(D + 2, {0.0L, 0.0L, 0.0L});  // sent before t0
    TrackerState tr = initial_tracker_state(route.path, route.pi);
    for (int k = 0; k < ticks; ++k) {
      // The controller: measure, switch (at most once a loop, none at the tube's first), command.
      Vec3 meas{};
      for (int a = 0; a < 3; ++a) meas[a] = static_cast<double>(w[a]) + pick(r);
      if (k > 0 && !tr.finished && distance(meas, tr.target) < target_margin(route.path, route.pi, tr)) {
        tr = tubewatch::advance(route.path, route.pi, tr);
        ++switched;
      }
      std::array<long double, 3> cmd{};
      for (int a = 0; a < 3; ++a) {
        const double x = route.pi.kp * (tr.target[a] - meas[a]);
        cmd[a] = tr.finished ? 0.0L : std::clamp(x, -route.pi.saturation, route.pi.saturation);
      }
      u.push_back(cmd);
      // The command acting over this tick: sent D periods ago, turned by R(psi).
      const std::array<long double, 3>& in = u[u.size() - 1 - D];
      const long double act[3] = {c * in[0] - sn * in[1], sn * in[0] + c * in[1], in[2]};
      for (int a = 0; a < 3; ++a) {
        const long double k0 = l.k[a].lb(), tau = l.tau[a].lb();
        const long double vs = k0 * act[a] + tau * d[a], e = std::exp(-static_cast<long double>(dt) / tau);
        w[a] += vs * dt + (v[a] - vs) * tau * (1.0L - e);
        v[a] = vs + (v[a] - vs) * e;
      }
      for (int a = 0; a < 3; ++a) {
        const bool in_box = static_cast<long double>(hulls[k][a].lb()) <= w[a] + 1e-12L &&
                            w[a] - 1e-12L <= static_cast<long double>(hulls[k][a].ub());
        outside += in_box ? 0 : 1;
        ++checked;
      }
    }
  }
  EXPECT_EQ(outside, 0u) << "of " << checked;
  EXPECT_GT(switched, 40u * 4u);  // the flights cross several intermediate targets
}

}  // namespace
}  // namespace tubewatch
