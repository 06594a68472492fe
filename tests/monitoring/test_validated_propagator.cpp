// The validated-integrator propagator (validated_propagator.hpp) against oracles:
//  * the exact closed forms of OpenLoopPropagator: for the affine model each
//    parameter occurs once per component, so the exact box is the interval hull
//    of the true reachable set (up to outward rounding) and every sound tube must
//    contain it, at every sample time;
//  * sampled trajectories of the model (parameters and start points drawn at
//    random, a long-double simulation independent of both propagators) inside
//    the boxes at every sample time and over every sample;
//  * the monitor (monitor.hpp) with `integrator` set: same windows, boxes that
//    contain the exact monitor's, on synthetic logs and on the authors' flight.
// The extra width over the exact tube is printed (and bounded loosely).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "support/shared_data.hpp"
#include "synthetic_flight.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/models/model_flow.hpp"
#include "tubewatch/monitoring/validated_propagator.hpp"
#include "tubewatch/scene/default_scene.hpp"

namespace tubewatch {
namespace {

// Slack for the comparison with the exact tube: its bounds are outward-rounded
// (a few ulps of |w| <= 10 m per sample, over at most a few hundred samples).
constexpr double kSlack = 1e-11;

bool contains_with_slack(const Interval& outer, const Interval& inner) {
  return outer.lb() <= inner.lb() + kSlack && outer.ub() >= inner.ub() - kSlack;
}

UncertainModel constant(UncertainModel m) {
  m.variation = ParameterVariation::kConstant;
  return m;
}

UncertainModel coupled_model(ParameterVariation v) {
  UncertainModel m = paper_model();
  AffineVelocityModel a = m.affine();
  a.diagonal = false;
  a.alpha[0][1] = Interval(-0.1, 0.1);
  a.alpha[1][0] = Interval(-0.05, 0.1);
  a.alpha[2][0] = Interval(0.0, 0.05);
  m.dynamics = a;
  m.variation = v;
  m.name = "coupled";
  return m;
}

UncertainModel lag_model(ParameterVariation v) {
  UncertainModel m;
  m.name = "lag-test";
  LagVelocityModel l;
  l.k = {Interval(0.4, 0.55), Interval(0.4, 0.55), Interval(0.15, 0.25)};
  l.tau = {Interval(0.3, 0.8), Interval(0.3, 0.8), Interval(0.3, 0.8)};
  l.beta_v = {Interval(-0.05, 0.05), Interval(-0.05, 0.05), Interval(-0.02, 0.02)};
  m.dynamics = l;
  m.variation = v;
  return m;
}

struct Window {
  std::vector<double> times;
  std::vector<std::array<double, 3>> commands;
};

Window window(const FlightLog& log, std::size_t s, std::size_t e) {
  Window w;
  for (std::size_t k = s; k <= e; ++k) w.times.push_back(log.samples[k].t);
  for (std::size_t k = s; k < e; ++k) {
    const Vec3& u = log.samples[k].command;
    w.commands.push_back({u.x, u.y, u.z});
  }
  return w;
}

// Long-double trajectories of the model over a window, parameters drawn per
// sample or once, from a point drawn in the start boxes; checks every sample's
// end point against at_end and the midpoint against over_step. Returns escapes.
std::size_t escapes(const UncertainModel& m, const PositionBox& start, const IntervalVector3& v_start,
                    const Window& w, const std::vector<PropagatedSample>& tube, std::size_t n_traj,
                    std::mt19937_64& rng) {
  std::size_t bad = 0;
  for (std::size_t j = 0; j < n_traj; ++j) {
    std::array<long double, 3> pos{}, vel{}, mid{};
    for (std::size_t i = 0; i < 3; ++i) {
      pos[i] = test::draw(start[i], rng);
      vel[i] = test::draw(v_start[i], rng);
    }
    test::DrawnParameters p = test::draw_parameters(m, rng);
    for (std::size_t k = 0; k < w.commands.size(); ++k) {
      if (m.variation == ParameterVariation::kPerSample) p = test::draw_parameters(m, rng);
      const Vec3 u{w.commands[k][0], w.commands[k][1], w.commands[k][2]};
      const long double dt = static_cast<long double>(w.times[k + 1]) - w.times[k];
      if (m.is_affine()) {
        const auto v = test::affine_velocity(p, u);
        for (std::size_t i = 0; i < 3; ++i) {
          mid[i] = pos[i] + dt / 2 * v[i];
          pos[i] += dt * v[i];
        }
      } else {
        test::lag_sample(p, u, dt, vel, pos, mid);
      }
      // RK4 sub-steps of the lag simulation are accurate to far below 1e-9 m.
      const double tol = m.is_lag() ? 1e-9 : 1e-12;
      for (std::size_t i = 0; i < 3; ++i) {
        if (!tube[k].at_end[i].inflate(tol).contains(static_cast<double>(pos[i]))) ++bad;
        if (!tube[k].over_step[i].inflate(tol).contains(static_cast<double>(mid[i]))) ++bad;
      }
    }
  }
  return bad;
}

struct WidthReport {
  double max_relative_extra = 0.0;  // max over samples and axes of w_val / w_exact - 1
  double final_relative_extra = 0.0;
  std::size_t not_contained = 0;
};

// Compares with the exact propagator over the window.
WidthReport compare_with_exact(const UncertainModel& m, const PositionBox& start, const IntervalVector3& v0,
                               const Window& w, const std::vector<PropagatedSample>& val) {
  WidthReport r;
  OpenLoopPropagator exact(m, start, v0);
  for (std::size_t k = 0; k < w.commands.size(); ++k) {
    exact.step(Interval(w.times[k + 1]) - Interval(w.times[k]), w.commands[k]);
    for (std::size_t i = 0; i < 3; ++i) {
      const Interval& e = exact.position()[i];
      const Interval& v = val[k].at_end[i];
      if (!contains_with_slack(v, e)) ++r.not_contained;
      const double extra = v.diam() / e.diam() - 1.0;
      r.max_relative_extra = std::max(r.max_relative_extra, extra);
      if (k + 1 == w.commands.size()) r.final_relative_extra = std::max(r.final_relative_extra, extra);
    }
  }
  return r;
}

struct Case {
  std::string name;
  UncertainModel model;
  IntegrationMethod method;
};

std::vector<Case> affine_cases() {
  std::vector<Case> c;
  for (const IntegrationMethod me : {IntegrationMethod::kHeun, IntegrationMethod::kEuler, IntegrationMethod::kRk4,
                                     IntegrationMethod::kTaylor}) {
    c.push_back({"paper-per-sample", paper_model(), me});
    c.push_back({"paper-constant", constant(paper_model()), me});
  }
  c.push_back({"coupled-per-sample", coupled_model(ParameterVariation::kPerSample), IntegrationMethod::kHeun});
  c.push_back({"coupled-constant", coupled_model(ParameterVariation::kConstant), IntegrationMethod::kHeun});
  return c;
}

TEST(ValidatedPropagator, AffineContainsTheExactTubeAndSampledTrajectories) {
  for (const Case& c : affine_cases()) {
    std::mt19937_64 rng(2024);
    const double r = 0.01;
    const test::TrueFlight f = test::random_flight(c.model, 220, r, rng);
    WidthReport worst;
    std::size_t bad = 0, steps = 0;
    for (const std::size_t s : {std::size_t{0}, std::size_t{37}, std::size_t{110}}) {
      const std::size_t e = std::min(s + 100, f.log.samples.size() - 1);  // about 1 s
      const Window w = window(f.log, s, e);
      const PositionBox start = box_around(f.log.samples[s].position, r);
      ValidatedTubeStats stats;
      const auto val = validated_open_loop_tube(c.model, start, {}, w.times, w.commands,
                                                monitor_integrator_settings(c.method), &stats);
      ASSERT_EQ(val.size(), w.commands.size());
      steps += stats.steps;
      const WidthReport rep = compare_with_exact(c.model, start, {}, w, val);
      worst.not_contained += rep.not_contained;
      worst.max_relative_extra = std::max(worst.max_relative_extra, rep.max_relative_extra);
      worst.final_relative_extra = std::max(worst.final_relative_extra, rep.final_relative_extra);
      bad += escapes(c.model, start, {}, w, val, 40, rng);
      // The flight's own truth (a trajectory of the model from inside the start box).
      for (std::size_t k = s; k < e; ++k)
        for (std::size_t i = 0; i < 3; ++i) {
          EXPECT_TRUE(val[k - s].at_end[i].inflate(1e-12).contains(static_cast<double>(f.truth[k + 1][i])));
          EXPECT_TRUE(val[k - s].over_step[i].inflate(1e-12).contains(static_cast<double>(f.truth_mid[k][i])));
        }
    }
    std::printf("[ width ] %-20s %-6s steps %5zu  max extra over exact %.3g %%, at 1 s %.3g %%\n", c.name.c_str(),
                to_string(c.method).c_str(), steps, 100.0 * worst.max_relative_extra,
                100.0 * worst.final_relative_extra);
    EXPECT_EQ(worst.not_contained, 0u) << c.name << " " << to_string(c.method);
    EXPECT_EQ(bad, 0u) << c.name << " " << to_string(c.method);
    // The affine field is linear in t for fixed parameters: every method is exact up
    // to rounding and the affine-form condensation, so the extra width must be small.
    EXPECT_LT(worst.max_relative_extra, 0.02) << c.name << " " << to_string(c.method);
  }
}

TEST(ValidatedPropagator, LagModelEnclosesSampledTrajectories) {
  for (const ParameterVariation v : {ParameterVariation::kPerSample, ParameterVariation::kConstant}) {
    for (const IntegrationMethod me : {IntegrationMethod::kHeun, IntegrationMethod::kRk4}) {
      const UncertainModel m = lag_model(v);
      std::mt19937_64 rng(99);
      const double r = 0.01;
      const test::TrueFlight f = test::random_flight(m, 101, r, rng);
      const Window w = window(f.log, 0, 100);
      const PositionBox start = box_around(f.log.samples[0].position, r);
      const IntervalVector3 v0{Interval(-0.3, 0.3), Interval(-0.3, 0.3), Interval(-0.3, 0.3)};  // random_flight's
      ValidatedTubeStats stats;
      const auto val =
          validated_open_loop_tube(m, start, v0, w.times, w.commands, monitor_integrator_settings(me), &stats);
      EXPECT_EQ(escapes(m, start, v0, w, val, 60, rng), 0u);
      for (std::size_t k = 0; k < w.commands.size(); ++k)
        for (std::size_t i = 0; i < 3; ++i)
          EXPECT_TRUE(val[k].at_end[i].inflate(1e-9).contains(static_cast<double>(f.truth[k + 1][i])));
      // The exact propagator is itself an over-approximation for the lag model (box
      // propagation, dependent g and tau), so containment is not an oracle here:
      // only report the widths.
      const WidthReport rep = compare_with_exact(m, start, v0, w, val);
      std::printf("[ width ] lag-%-10s %-5s steps %4zu  exact boxes not contained %zu/300, at 1 s width / exact - 1 "
                  "= %.3g %%\n",
                  v == ParameterVariation::kConstant ? "constant" : "per-sample", to_string(me).c_str(), stats.steps,
                  rep.not_contained, 100.0 * rep.final_relative_extra);
    }
  }
}

TEST(ValidatedPropagator, BadInputAndSettingsAreRefused) {
  const UncertainModel m = paper_model();
  const PositionBox start = box_around({0, 0, 1}, 0.01);
  const std::vector<double> times{0.0, 0.01};
  const std::vector<std::array<double, 3>> two{{0, 0, 0}, {0, 0, 0}};
  const auto st = monitor_integrator_settings(IntegrationMethod::kHeun);
  EXPECT_THROW(validated_open_loop_tube(m, start, {}, times, two, st), SettingError);
  const std::vector<double> back{0.0, -0.01};
  EXPECT_THROW(validated_open_loop_tube(m, start, {}, back, std::span(two).first(1), st), SettingError);
  EXPECT_FALSE(parse_propagator("exact").has_value());
  EXPECT_EQ(parse_propagator("rk4"), IntegrationMethod::kRk4);
  EXPECT_THROW(parse_propagator("dopri"), SettingError);

  MonitorSettings ms;
  ms.integrator = "bogus";
  EXPECT_THROW(ms.validate(), SettingError);
  ms.integrator = "heun";
  ms.validate();
  ms.mode = MonitorMode::kClosedLoop;
  EXPECT_THROW(ms.validate(), SettingError);
}

// Same windows, same comparisons, and every validated box holds the exact one.
void expect_monitor_agrees(const FlightLog& log, const UncertainModel& m, MonitorSettings st, const char* what) {
  st.keep_steps = true;
  st.integrator = "exact";
  const MonitorResult ex = monitor_flight(log, u2is_scene(), m, st);
  st.integrator = "heun";
  const MonitorResult va = monitor_flight(log, u2is_scene(), m, st);
  ASSERT_EQ(ex.horizons.size(), va.horizons.size());
  for (std::size_t h = 0; h < ex.horizons.size(); ++h) {
    const HorizonResult& a = ex.horizons[h];
    const HorizonResult& b = va.horizons[h];
    ASSERT_EQ(a.tubes.size(), b.tubes.size());
    EXPECT_EQ(a.scores.comparisons, b.scores.comparisons);
    // Larger boxes: every intersection and inclusion of the exact tube remains.
    EXPECT_GE(b.scores.intersections, a.scores.intersections);
    EXPECT_GE(b.scores.inclusions, a.scores.inclusions);
    if (a.collision) {
      EXPECT_TRUE(b.collision);
    }
    std::size_t bad = 0;
    for (std::size_t t = 0; t < a.tubes.size(); ++t) {
      ASSERT_EQ(a.tubes[t].steps.size(), b.tubes[t].steps.size());
      for (std::size_t k = 0; k < a.tubes[t].steps.size(); ++k)
        for (std::size_t i = 0; i < 3; ++i)
          if (!contains_with_slack(b.tubes[t].steps[k].at_end[i], a.tubes[t].steps[k].at_end[i])) ++bad;
    }
    EXPECT_EQ(bad, 0u) << what << " horizon " << a.horizon_s;
    std::printf("[ width ] %-28s h=%4.1f s  mean width exact %.6f m, heun %.6f m (+%.3g %%), c_sub %.3f / %.3f\n",
                what, a.horizon_s, a.scores.mean_width_m, b.scores.mean_width_m,
                100.0 * (b.scores.mean_width_m / a.scores.mean_width_m - 1.0), a.scores.c_sub, b.scores.c_sub);
  }
}

TEST(ValidatedPropagator, MonitorWithHeunContainsTheExactMonitorOnASyntheticLog) {
  std::mt19937_64 rng(5);
  const UncertainModel m = constant(paper_model());
  const test::TrueFlight f = test::random_flight(m, 400, 0.01, rng);
  MonitorSettings st;
  st.horizons_s = {1.0, 3.0};
  st.sensor_box_m = 0.01;
  expect_monitor_agrees(f.log, m, st, "synthetic paper-constant");
  expect_monitor_agrees(f.log, paper_model(), st, "synthetic paper-per-sample");
}

TEST(ValidatedPropagator, MonitorWithHeunContainsTheExactMonitorOnTheAuthorsFlight) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  MonitorSettings st;
  st.horizons_s = {1.0, 3.0};
  st.sensor_box_m = 0.1;
  expect_monitor_agrees(log, constant(paper_model()), st, "tello paper-constant");
  expect_monitor_agrees(log, paper_model(), st, "tello paper-per-sample");
}

}  // namespace
}  // namespace tubewatch
