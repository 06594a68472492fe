// The drone model (issue 12): a velocity lag with a command latency, a heading
// offset, a bounded disturbance and noisy measurements. Oracles: an independent
// long-double simulation of the model with parameters drawn inside (and at the
// corners of) the intervals; the monitor's tubes, open and closed loop, offline
// and online, must contain the true position at every sample; a wrong model must
// be caught.
#include <cstdio>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "support/shared_data.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/monitoring/online_replay.hpp"
#include "tubewatch/scene/scene_file.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/models/delay_line.hpp"
#include "tubewatch/identification/identify_drone.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/monitoring/online_monitor.hpp"
#include "tubewatch/models/acting_commands.hpp"

namespace tubewatch {
namespace {

UncertainModel drone_model() {
  LagVelocityModel l;
  l.k = {Interval(0.60, 0.70), Interval(0.32, 0.37), Interval(0.18, 0.21)};
  l.tau = {Interval(0.58, 0.72), Interval(0.54, 0.66), Interval(0.27, 0.33)};
  l.beta_v = {Interval(-0.15, 0.15), Interval(-0.15, 0.15), Interval(-0.1, 0.1)};
  l.latency = Interval(0.26, 0.32);
  l.heading = Interval(0.25, 0.34);
  l.u_max = 1.0;
  return lag_drone_model("drone-test", l);
}

double draw(const Interval& x, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double p = u01(rng);
  if (p < 0.2) return x.lb();
  if (p < 0.4) return x.ub();
  return x.lb() + (x.ub() - x.lb()) * u01(rng);
}

struct TrueFlight {
  FlightLog log;
  std::vector<std::array<long double, 3>> truth;
};

// The model's own flight, simulated independently of the monitor (long double,
// 40 RK4 sub-steps per control loop): one k, tau, L, psi per flight, a new
// disturbance at every loop, measurement noise within noise_m. Closed loop: the
// P law u = kp (target - measured) (the monitor's default ki = 0), way points
// switched at 0.2 m (0.18 m for the last), as the log monitor's tracker; open
// loop: a smooth command sequence. `model` gives the intervals drawn from.
TrueFlight fly_model(const UncertainModel& model, std::uint64_t seed, bool closed, double noise_m,
                     std::size_t samples = 900) {
  const LagVelocityModel& l = model.lag();
  std::mt19937_64 rng(seed);
  std::array<long double, 3> k{}, tau{}, w{0.2L, -0.3L, 1.0L}, v{0.0L, 0.0L, 0.0L};
  for (std::size_t i = 0; i < 3; ++i) {
    k[i] = draw(l.k[i], rng);
    tau[i] = draw(l.tau[i], rng);
  }
  const long double L = draw(l.latency, rng), psi = draw(l.heading, rng);
  const long double c = std::cos(psi), s = std::sin(psi);
  const std::vector<Vec3> targets{{0.9, 0.2, 1.2}, {0.6, 0.9, 1.0}, {-0.2, 0.7, 1.3}, {-0.6, -0.4, 1.0}};
  std::size_t target = 0;
  std::uniform_real_distribution<double> noise(-noise_m, noise_m), jitter(0.0095, 0.0115);
  std::vector<double> sent_t;
  std::vector<std::array<double, 3>> sent_u;
  TrueFlight out;
  double t = 0.0;
  for (std::size_t n = 0; n < samples; ++n) {
    FlightSample f;
    f.t = t;
    f.position = {static_cast<double>(w[0]) + noise(rng), static_cast<double>(w[1]) + noise(rng),
                  static_cast<double>(w[2]) + noise(rng)};
    Vec3 u{};
    if (closed) {
      const double margin = target + 1 == targets.size() ? 0.18 : 0.2;
      if (target + 1 < targets.size() && distance(f.position, targets[target]) < margin) ++target;
      const Vec3 e = targets[target] - f.position;
      u = 1.8 * e;
      for (int a = 0; a < 3; ++a) u[a] = std::clamp(u[a], -0.8, 0.8);
      f.waypoint = targets[target];
      f.waypoint_index = static_cast<int>(target) + 1;
    } else {
      u = {0.5 * std::sin(0.9 * t), 0.4 * std::cos(0.6 * t), 0.2 * std::sin(1.7 * t)};
      f.waypoint = targets[0];
      f.waypoint_index = 1;
    }
    f.command = u;
    out.log.samples.push_back(f);
    out.truth.push_back(w);
    sent_t.push_back(t);
    sent_u.push_back({u.x, u.y, u.z});
    // Advance to the next loop.
    const double dt = jitter(rng);
    std::array<long double, 3> d{};
    for (std::size_t i = 0; i < 3; ++i) d[i] = draw(l.beta_v[i], rng);
    auto acting = [&](long double time) {
      // The command in force at time - L (before the first: 0, the hover).
      std::array<long double, 3> a{0, 0, 0};
      const long double q = time - L;
      for (std::size_t j = sent_t.size(); j-- > 0;) {
        if (sent_t[j] <= q) {
          a = {sent_u[j][0], sent_u[j][1], sent_u[j][2]};
          break;
        }
      }
      return std::array<long double, 3>{c * a[0] - s * a[1], s * a[0] + c * a[1], a[2]};
    };
    // The forcing is piecewise constant: it switches at sent_t[j] + L. Integrate
    // each constant piece with 10 RK4 steps (a linear ODE with constant forcing:
    // error O(h^5), far below a micrometre).
    std::vector<long double> cuts{static_cast<long double>(t)};
    for (double ts : sent_t) {
      const long double b = ts + L;
      if (b > t && b < t + dt) cuts.push_back(b);
    }
    cuts.push_back(static_cast<long double>(t) + dt);
    for (std::size_t piece = 0; piece + 1 < cuts.size(); ++piece) {
      const auto a = acting(0.5L * (cuts[piece] + cuts[piece + 1]));
      const long double h = (cuts[piece + 1] - cuts[piece]) / 10.0L;
      auto f_v = [&](const std::array<long double, 3>& vv) {
        std::array<long double, 3> dv{};
        for (std::size_t i = 0; i < 3; ++i) dv[i] = (k[i] * a[i] - vv[i]) / tau[i] + d[i];
        return dv;
      };
      for (int q = 0; q < 10; ++q) {
        const auto k1 = f_v(v);
        std::array<long double, 3> v2{}, v3{}, v4{};
        for (std::size_t i = 0; i < 3; ++i) v2[i] = v[i] + 0.5L * h * k1[i];
        const auto k2 = f_v(v2);
        for (std::size_t i = 0; i < 3; ++i) v3[i] = v[i] + 0.5L * h * k2[i];
        const auto k3 = f_v(v3);
        for (std::size_t i = 0; i < 3; ++i) v4[i] = v[i] + h * k3[i];
        const auto k4 = f_v(v4);
        for (std::size_t i = 0; i < 3; ++i) {
          w[i] += h / 6.0L * (v[i] + 2.0L * v2[i] + 2.0L * v3[i] + v4[i]);
          v[i] += h / 6.0L * (k1[i] + 2.0L * k2[i] + 2.0L * k3[i] + k4[i]);
        }
      }
    }
    t += dt;
  }
  return out;
}

Scene open_scene() {
  Scene scene;
  scene.arena = {{-100, -100, -100}, {100, 100, 100}};
  scene.inflation = 0.0;
  return scene;
}

// Every tube box (at the sample times) contains the truth; returns the count checked.
std::size_t check_truth_inside(const HorizonResult& r, const TrueFlight& f, double slack) {
  std::size_t checked = 0;
  for (const MonitoredTube& tube : r.tubes) {
    std::size_t k = tube.start_sample;
    for (const PositionStep& st : tube.steps) {
      while (k < f.log.samples.size() && f.log.samples[k].t < st.t1) ++k;
      if (k >= f.log.samples.size() || f.log.samples[k].t != st.t1) continue;
      for (std::size_t i = 0; i < 3; ++i) {
        const long double x = f.truth[k][i];
        EXPECT_LE(st.at_end[i].lb() - slack, x) << "tube from " << tube.start_sample << " sample " << k << " axis " << i;
        EXPECT_GE(st.at_end[i].ub() + slack, x) << "tube from " << tube.start_sample << " sample " << k << " axis " << i;
      }
      ++checked;
    }
  }
  return checked;
}

TEST(DroneModel, ActingCommandsEncloseEveryDelayAndHeading) {
  const UncertainModel m = drone_model();
  const LagVelocityModel& l = m.lag();
  const TrueFlight f = fly_model(m, 3, false, 0.0, 300);
  const std::vector<IntervalVector3> acting = acting_commands(f.log, l);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto& s = f.log.samples;
  for (std::size_t k = 0; k + 1 < s.size(); ++k) {
    for (int trial = 0; trial < 20; ++trial) {
      const double t = s[k].t + (s[k + 1].t - s[k].t) * u01(rng);
      const double L = l.latency.lb() + (l.latency.ub() - l.latency.lb()) * u01(rng);
      const double psi = l.heading.lb() + (l.heading.ub() - l.heading.lb()) * u01(rng);
      const double q = t - L;
      std::array<double, 3> u{};
      bool known = false;
      for (std::size_t j = s.size(); j-- > 0;) {
        if (s[j].t <= q) {
          u = {s[j].command.x, s[j].command.y, s[j].command.z};
          known = true;
          break;
        }
      }
      if (!known) continue;  // before the log: the u_max box, checked below
      const std::array<double, 3> r{std::cos(psi) * u[0] - std::sin(psi) * u[1],
                                    std::sin(psi) * u[0] + std::cos(psi) * u[1], u[2]};
      for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(acting[k][i].contains(r[i])) << k << " axis " << i;
    }
  }
  // The first step's window lies before the log: any command within u_max, turned.
  EXPECT_GE(acting[0][0].ub(), 1.0);
  // Without latency and heading: exactly the logged command.
  LagVelocityModel plain = l;
  plain.latency = Interval(0.0);
  plain.heading = Interval(0.0);
  const auto exact = acting_commands(f.log, plain);
  EXPECT_EQ(exact[5][0].lb(), s[5].command.x);
  EXPECT_EQ(exact[5][0].ub(), s[5].command.x);
}

TEST(DroneModel, DelayLineHullsWhatIsInForce) {
  DelayLine line;
  const Interval any(-1.0, 1.0);
  IntervalVector3 before = line.acting(0.0, 1.0, 1.0);
  EXPECT_EQ(before[0].lb(), -1.0);  // nothing known
  for (int j = 0; j < 10; ++j) {
    const double u = 0.1 * j;
    line.push(0.01 * j, 0.01 * j, {Interval(u), Interval(-u), Interval(0.0)}, -1.0);
  }
  // In force over [0.035, 0.052]: the commands sent at 0.03, 0.04, 0.05.
  const IntervalVector3 a = line.acting(0.035, 0.052, 1.0);
  EXPECT_DOUBLE_EQ(a[0].lb(), 0.3);
  EXPECT_DOUBLE_EQ(a[0].ub(), 0.5);
  // Before the oldest entry: the a priori box.
  EXPECT_EQ(line.acting(-0.5, 0.0, 0.7)[0].lb(), -0.7);
  // Pruning keeps the entry in force at keep_after.
  line.push(0.10, 0.10, {Interval(1.0), Interval(-1.0), Interval(0.0)}, 0.065);
  const IntervalVector3 b = line.acting(0.065, 0.066, 1.0);
  EXPECT_DOUBLE_EQ(b[0].lb(), 0.6);
  EXPECT_DOUBLE_EQ(b[0].ub(), 0.6);
  // Slot-by-slot hull with a line of other times is refused.
  DelayLine other;
  other.push(0.5, 0.5, {any, any, any}, -1.0);
  EXPECT_FALSE(line.hull_with(other));
  std::array<SentCommand, 4> out{};
  EXPECT_EQ(line.export_to(out), 4u);
  EXPECT_DOUBLE_EQ(out[3].t, 0.10);
}

// The line is a ring (its head moves instead of its entries): checked against a
// plain vector with push's rule, over pushes that wrap it many times, fill it
// (the oldest forgotten anyway), copy it mid-ring and hull two copies. Every
// query must answer bit for bit as the reference does.
TEST(DroneModel, DelayLineRingAnswersAsAPlainList) {
  struct Ref {
    struct E {
      double t_lo, t_hi;
      IntervalVector3 u;
    };
    std::vector<E> e;
    void push(double t_lo, double t_hi, const IntervalVector3& u, double keep_after) {
      std::size_t drop = 0;
      while (drop + 1 < e.size() && e[drop + 1].t_hi <= keep_after) ++drop;
      if (e.size() - drop == DelayLine::kCapacity) ++drop;
      e.erase(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(drop));
      e.push_back({t_lo, t_hi, u});
    }
    IntervalVector3 acting(double a, double b, double u_max) const {
      IntervalVector3 h{Interval::empty(), Interval::empty(), Interval::empty()};
      if (e.empty() || a < e[0].t_hi) {
        h = {Interval(-u_max, u_max), Interval(-u_max, u_max), Interval(-u_max, u_max)};
        if (e.empty()) return h;
      }
      for (std::size_t i = 0; i < e.size(); ++i) {
        if (e[i].t_lo > b) break;
        if (i + 1 < e.size() && e[i + 1].t_lo <= a && e[i + 1].t_hi <= a) continue;
        for (std::size_t k = 0; k < 3; ++k) h[k] |= e[i].u[k];
      }
      return h;
    }
  };
  auto same = [](const IntervalVector3& x, const IntervalVector3& y) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (!(x[k].lb() == y[k].lb() && x[k].ub() == y[k].ub())) return false;
    }
    return true;
  };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  DelayLine line, copy;
  Ref ref, ref_copy;
  double t = 0.0;
  std::size_t wrapped_checks = 0;
  for (int j = 0; j < 3000; ++j) {
    t += 0.01;
    const double c = unit(rng);
    const IntervalVector3 u{Interval(c - 0.01, c + 0.01), Interval(-c), Interval(0.5 * c)};
    // Mostly a keep-after 0.3 s back (a latency), sometimes none (the line fills
    // up and forgets its oldest entry because it is full).
    const double keep_after = (j / 200) % 2 == 0 ? t - 0.3 : -1.0;
    line.push(t, t + 0.001, u, keep_after);
    ref.push(t, t + 0.001, u, keep_after);
    ASSERT_EQ(line.size(), ref.e.size()) << "push " << j;
    ASSERT_EQ(line.newest_t_hi(), ref.e.back().t_hi);
    for (double back : {0.0, 0.05, 0.2, 0.31, 1.0}) {
      const double a = t - back, b = t - back + 0.02;
      ASSERT_TRUE(same(line.acting(a, b, 0.8), ref.acting(a, b, 0.8))) << "push " << j << " window " << back;
    }
    if (j % 97 == 0) {
      copy = line;  // mid-ring: re-based at slot 0
      ref_copy = ref;
      ++wrapped_checks;
    }
    if (j % 97 == 50) {
      // The copy has since fallen behind: other send times, refused.
      EXPECT_FALSE(copy.hull_with(line));
      DelayLine twin = line;
      ASSERT_TRUE(twin.hull_with(line));
      std::array<SentCommand, DelayLine::kCapacity> a{}, b{};
      ASSERT_EQ(twin.export_to(a), line.export_to(b));
      for (std::size_t i = 0; i < line.size(); ++i) {
        ASSERT_EQ(a[i].t, b[i].t);
        ASSERT_TRUE(same(a[i].u, b[i].u));
      }
    }
    if (j % 97 == 10) {
      // The copy keeps answering as the list it was copied from.
      copy.push(t, t + 0.001, u, keep_after);
      ref_copy.push(t, t + 0.001, u, keep_after);
      ASSERT_TRUE(same(copy.acting(t - 0.2, t - 0.18, 0.8), ref_copy.acting(t - 0.2, t - 0.18, 0.8)));
    }
  }
  // Export, oldest first, the newest last.
  std::array<SentCommand, 5> out{};
  ASSERT_EQ(line.export_to(out), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(out[i].t, ref.e[ref.e.size() - 5 + i].t_lo);
  EXPECT_GT(wrapped_checks, 20u);
}

TEST(DroneModel, ModelFileRoundTripsLatencyHeadingAndObservation) {
  const UncertainModel m = drone_model();
  const UncertainModel back = parse_model(model_to_yaml(m), "round.yaml");
  ASSERT_TRUE(back.is_lag());
  EXPECT_EQ(back.lag().latency.lb(), m.lag().latency.lb());
  EXPECT_EQ(back.lag().latency.ub(), m.lag().latency.ub());
  EXPECT_EQ(back.lag().heading.lb(), m.lag().heading.lb());
  EXPECT_EQ(back.lag().heading.ub(), m.lag().heading.ub());
  EXPECT_EQ(back.lag().u_max, 1.0);
  EXPECT_EQ(back.observation, Observation::kNoisy);
  EXPECT_THROW(parse_model("kind: lag\nk: [1, 1, 1]\ntau: [1, 1, 1]\nbeta_v: [0, 0, 0]\nlatency: [-0.1, 0.2]\n", "bad.yaml"),
               InputError);
  EXPECT_THROW(parse_model("kind: lag\nk: [1, 1, 1]\ntau: [1, 1, 1]\nbeta_v: [0, 0, 0]\nheading: [0, 9]\n", "bad.yaml"),
               InputError);
  EXPECT_THROW(parse_model("kind: affine\nalpha: [1, 1, 1]\nbeta: [0, 0, 0]\nobservation: maybe\n", "bad.yaml"),
               InputError);
}

TEST(DroneModel, OpenLoopTubesContainTheTrueFlight) {
  const UncertainModel m = drone_model();
  MonitorSettings st;
  st.stride = 7;
  st.sensor_box_m = 0.005;
  std::size_t checked = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const TrueFlight f = fly_model(m, seed, false, 0.0025);
    for (double h : {1.0, 3.0}) {
      const HorizonResult r = monitor_horizon(f.log, open_scene(), m, st, h);
      checked += check_truth_inside(r, f, 1e-9);
      // Noise within r / 2: the measured points are in the tubes too (uncertain_model.hpp).
      EXPECT_EQ(r.scores.inclusions, r.scores.comparisons) << "seed " << seed << " h " << h;
      EXPECT_EQ(r.scores.intersections, r.scores.comparisons);
    }
  }
  EXPECT_GT(checked, 5000u);
}

TEST(DroneModel, ClosedLoopTubesContainTheTrueFlight) {
  const UncertainModel m = drone_model();
  MonitorSettings st;
  st.mode = MonitorMode::kClosedLoop;
  st.stride = 11;
  st.sensor_box_m = 0.005;
  std::size_t checked = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const TrueFlight f = fly_model(m, 100 + seed, true, 0.0025);
    for (double h : {1.0, 3.0}) {
      const HorizonResult r = monitor_horizon(f.log, open_scene(), m, st, h);
      checked += check_truth_inside(r, f, 1e-9);
      EXPECT_EQ(r.scores.inclusions, r.scores.comparisons) << "seed " << seed << " h " << h;
    }
  }
  EXPECT_GT(checked, 3000u);
}

TEST(DroneModel, ZonotopeClosedLoopContainsTheTrueFlight) {
  // The experimental zonotope tube (zonotope_closed_loop.hpp): sound whatever its width.
  const UncertainModel m = drone_model();
  MonitorSettings st;
  st.mode = MonitorMode::kClosedLoop;
  st.closed_loop.zonotope = true;
  st.stride = 23;
  st.sensor_box_m = 0.005;
  std::size_t checked = 0;
  // The parameters are drawn at their bounds 40 % of the time (draw()): the
  // constant parameters' symbols (their first-order effect kept, the rest bounded)
  // are tested where the rest is largest. The 3 s tubes cross way point switches
  // (joins of branches) and the goal (a finished branch: any command within +-s).
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const TrueFlight f = fly_model(m, 200 + seed, true, 0.0025, 500);
    for (double h : {1.0, 3.0}) {
      if (h == 3.0 && seed != 1) continue;
      const HorizonResult r = monitor_horizon(f.log, open_scene(), m, st, h);
      checked += check_truth_inside(r, f, 0.0);
      EXPECT_EQ(r.scores.inclusions, r.scores.comparisons) << "seed " << seed << " h " << h;
    }
  }
  EXPECT_GT(checked, 1500u);
}

TEST(DroneModel, ZonotopeModeIsInsideTheBoxModeAndNarrower) {
  // With the zonotope, each box branch is met with the zonotope branch of the same
  // way point state at every tick (ClosedLoopStepper::couple_with_zonotope). The
  // box engine is inclusion-isotone (interval arithmetic, hulls, intersections,
  // switch tests that only pass more often on wider boxes), so every box of the
  // coupled tube lies in the box engine's own box at the same step.
  const UncertainModel m = drone_model();
  MonitorSettings st;
  st.mode = MonitorMode::kClosedLoop;
  st.stride = 37;
  st.sensor_box_m = 0.005;
  st.keep_steps = true;
  const TrueFlight f = fly_model(m, 301, true, 0.0025, 500);
  const HorizonResult boxes = monitor_horizon(f.log, open_scene(), m, st, 3.0);
  st.closed_loop.zonotope = true;
  const HorizonResult both = monitor_horizon(f.log, open_scene(), m, st, 3.0);
  ASSERT_EQ(boxes.tubes.size(), both.tubes.size());
  double sum_boxes = 0.0, sum_both = 0.0;
  std::size_t steps = 0;
  for (std::size_t k = 0; k < boxes.tubes.size(); ++k) {
    const auto& a = boxes.tubes[k].steps;
    const auto& b = both.tubes[k].steps;
    ASSERT_EQ(a.size(), b.size()) << k;
    for (std::size_t j = 0; j < a.size(); ++j) {
      for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_TRUE(b[j].at_end[i].is_subset(a[j].at_end[i])) << "tube " << k << " step " << j << " axis " << i;
        EXPECT_TRUE(b[j].over_step[i].is_subset(a[j].over_step[i])) << "tube " << k << " step " << j << " axis " << i;
        sum_boxes += a[j].at_end[i].diam();
        sum_both += b[j].at_end[i].diam();
      }
      ++steps;
    }
  }
  EXPECT_GT(steps, 1000u);
  // Narrower on the whole (measured 2026-12-22: the ratio printed below).
  std::printf("zonotope mode / box mode, mean side at 3 s: %.4f\n", sum_both / sum_boxes);
  EXPECT_LT(sum_both, 0.98 * sum_boxes);
  EXPECT_EQ(both.scores.inclusions, both.scores.comparisons);
}

TEST(DroneModel, AWrongModelIsCaught) {
  // A flight with little disturbance ([d] = +-0.02 m/s^2), so that the model's
  // other parameters show.
  UncertainModel truth = drone_model();
  for (auto& d : std::get<LagVelocityModel>(truth.dynamics).beta_v) d = Interval(-0.02, 0.02);
  MonitorSettings st;
  st.stride = 7;
  st.sensor_box_m = 0.005;
  const TrueFlight f = fly_model(truth, 4, false, 0.0025);
  EXPECT_EQ(monitor_horizon(f.log, open_scene(), truth, st, 3.0).scores.c_sub, 1.0);
  // No latency and no heading.
  UncertainModel wrong = truth;
  LagVelocityModel& l = std::get<LagVelocityModel>(wrong.dynamics);
  l.latency = Interval(0.0);
  l.heading = Interval(0.0);
  EXPECT_LT(monitor_horizon(f.log, open_scene(), wrong, st, 1.0).scores.c_sub, 1.0);
  EXPECT_LT(monitor_horizon(f.log, open_scene(), wrong, st, 3.0).scores.c_sub, 0.9);
  // Half the gain on x.
  UncertainModel weak = truth;
  LagVelocityModel& w = std::get<LagVelocityModel>(weak.dynamics);
  w.k[0] = Interval(w.k[0].lb() / 2, w.k[0].ub() / 2);
  const HorizonResult r = monitor_horizon(f.log, open_scene(), weak, st, 3.0);
  EXPECT_LT(r.scores.c_sub, 0.9);
  EXPECT_LT(r.scores.c_cap, 0.9);
}

TEST(DroneModel, OnlineMonitorEnclosesTheTrueFlight) {
  const UncertainModel m = drone_model();
  const TrueFlight f = fly_model(m, 21, true, 0.0025);
  MonitorSettings ms;
  const ClosedLoopRoute route = closed_loop_route(f.log, ms);
  OnlineMonitorSettings os;
  os.horizon_s = 1.0;
  os.sensor_box_m = 0.005;
  os.control_period_s = 0.0105;
  OnlineMonitor mon(open_scene(), m, route, os);
  const std::vector<OnlineMeasurement> in = online_inputs(f.log, route);
  std::size_t checked = 0;
  for (std::size_t s = 0; s < in.size(); ++s) {
    const OnlineUpdate u = mon.update(in[s], in[s].t);
    EXPECT_EQ(u.status, OnlineStatus::kAccepted) << s;
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_LE(u.verdict.now[i].lb(), f.truth[s][i]) << s;
      EXPECT_GE(u.verdict.now[i].ub(), f.truth[s][i]) << s;
    }
    ++checked;
  }
  EXPECT_EQ(mon.outliers(), 0u);
  EXPECT_GT(checked, 800u);
}

TEST(DroneModel, IdentificationIsPhysicalProvedAndCrossValidated) {
  const UncertainModel m = drone_model();
  const TrueFlight train = fly_model(m, 7, true, 0.002, 2400);
  DroneIdentifySettings st;
  st.horizon_s = 1.0;
  const DroneIdentification id = identify_drone({train.log}, st);
  const LagVelocityModel& l = id.model.lag();
  // The least-squares centre lands near the flight's own latency and heading.
  EXPECT_GT(l.latency.ub(), 0.24);
  EXPECT_LT(l.latency.lb(), 0.34);
  EXPECT_GT(l.heading.ub(), 0.2);
  EXPECT_LT(l.heading.lb(), 0.4);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GT(l.tau[i].lb(), 0.1) << i;  // a lag, not an affine model in disguise
    EXPECT_LT(l.beta_v[i].ub(), 2.0) << i;
  }
  EXPECT_EQ(id.model.observation, Observation::kNoisy);
  EXPECT_EQ(id.training.inclusions, id.training.comparisons);
  EXPECT_GT(id.training.comparisons, 1000u);
  EXPECT_EQ(id.folds.size(), st.blocks);
  EXPECT_GT(id.cross_validated.comparisons, 1000u);
  // Independently: the monitor itself on the training flight.
  MonitorSettings ms;
  ms.stride = st.stride;
  ms.sensor_box_m = st.sensor_box_m;
  const HorizonResult r = monitor_horizon(train.log, open_scene(), id.model, ms, 1.0);
  EXPECT_EQ(r.scores.inclusions, r.scores.comparisons);
  // Deterministic.
  const DroneIdentification again = identify_drone({train.log}, st);
  EXPECT_EQ(again.model.lag().beta_v[1].ub(), l.beta_v[1].ub());
  // Bad settings and logs.
  DroneIdentifySettings bad = st;
  bad.blocks = 1;
  EXPECT_THROW(identify_drone({train.log}, bad), SettingError);
  FlightLog tiny;
  tiny.samples.assign(train.log.samples.begin(), train.log.samples.begin() + 300);
  EXPECT_THROW(identify_drone({tiny}, st), InputError);
}

// The airframe intervals (step 1 of identify_drone.hpp) span the fit on the whole
// flight and the fits that leave out one block each, widened by the margins; the
// fit alone (fold_span false) gives intervals inside them.
TEST(DroneModel, AirframeIntervalsSpanTheFitsWithoutEachBlock) {
  const UncertainModel m = drone_model();
  const TrueFlight train = fly_model(m, 7, true, 0.002, 2400);
  DroneIdentifySettings st;
  const DroneIdentification id = identify_drone({train.log}, st);
  st.fold_span = false;
  const DroneIdentification fit = identify_drone({train.log}, st);
  const LagVelocityModel& l = id.model.lag();
  const LagVelocityModel& f = fit.model.lag();
  ASSERT_EQ(id.block_fits.size(), st.blocks + 1);  // without each block, then all
  for (const DroneIdentification::BlockFit& b : id.block_fits) {
    EXPECT_TRUE(l.latency.contains(b.latency_s));
    EXPECT_TRUE(l.heading.contains(b.heading_rad));
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_TRUE(l.k[i].contains(b.k[i])) << i;
      EXPECT_TRUE(l.tau[i].contains(b.tau[i])) << i;
    }
  }
  EXPECT_TRUE(f.latency.is_subset(l.latency));
  EXPECT_TRUE(f.heading.is_subset(l.heading));
  bool wider = false;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(f.k[i].is_subset(l.k[i])) << i;
    EXPECT_TRUE(f.tau[i].is_subset(l.tau[i])) << i;
    wider = wider || l.tau[i].diam() > f.tau[i].diam() || l.k[i].diam() > f.k[i].diam();
  }
  EXPECT_TRUE(wider);  // the fits without a block do move
  EXPECT_EQ(id.training.inclusions, id.training.comparisons);
  EXPECT_EQ(fit.training.inclusions, fit.training.comparisons);
}

// Identified on command.txt only (3 s horizon), the held-out flight data1.txt
// (first second dropped) in open loop: every comparison inside. With the airframe
// intervals around the whole-flight fit alone it missed 2.5 % of them (c_sub 0.975,
// docs/identification.md), a model fitted to one flight's own centre.
TEST(DroneModel, HeldOutRealFlightHoldsAt3sOpenLoop) {
  TW_REQUIRE_SHARED(train_path, "data/tello-u2is/command.txt");
  TW_REQUIRE_SHARED(held_path, "data/tello-u2is/data1.txt");
  DroneIdentifySettings st;
  st.horizon_s = 3.0;
  const DroneIdentification id = identify_drone({read_flight_log(train_path)}, st);
  const FlightLog held = drop_first_seconds(read_flight_log(held_path), 1.0);
  const Scene scene = load_scene(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/scenes/u2is-paper.yaml");
  MonitorSettings ms;
  ms.sensor_box_m = st.sensor_box_m;
  const HorizonResult r = monitor_horizon(held, scene, id.model, ms, 3.0);
  EXPECT_GT(r.scores.comparisons, 3000u);
  EXPECT_EQ(r.scores.inclusions, r.scores.comparisons);
  EXPECT_EQ(r.scores.intersections, r.scores.comparisons);
}

// The shipped model (identified on command.txt) replayed online on the authors'
// flight: its only alarm is the cold start, which the warm-up (latency + 0.25 s)
// leaves out of the counts; no model failure.
TEST(DroneModel, OnlineReplayOfTheRealFlightAlarmsOnlyInTheWarmUp) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  const UncertainModel m = load_model(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml");
  const Scene scene = load_scene(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/scenes/u2is-paper.yaml");
  OnlineReplaySettings st;
  st.horizons_s = {1.0};
  st.monitor.sensor_box_m = 0.005;
  const OnlineReplayResult r = replay_online(log, scene, m, st);
  ASSERT_EQ(r.horizons.size(), 1u);
  EXPECT_EQ(r.horizons[0].model_failures, 0u);
  EXPECT_EQ(r.horizons[0].alarms, 0u);
  EXPECT_NEAR(r.horizons[0].warm_up_s, m.lag().latency.ub() + 0.25, 1e-12);
  st.warm_up_s = 0.0;
  const OnlineReplayResult cold = replay_online(log, scene, m, st);
  EXPECT_GE(cold.horizons[0].alarms, 1u);  // the cold start, counted without a warm-up
}

}  // namespace
}  // namespace tubewatch
