// The online monitor's defined behaviour under faults (issue 6, part 4): dropouts,
// outliers, NaN rows, time going backwards or repeated, samples from the future, a
// truncated log and a log ending mid-flight; and the soundness of its tubes on
// flights of the model itself.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "test_online_flight.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"

namespace tubewatch {
namespace {

using test::fly_model;
using test::online_test_model;
using test::online_test_route;
using test::online_test_scene;

constexpr double kDt = 0.01;
constexpr double kNoise = 0.002;

OnlineMonitorSettings settings(double horizon = 0.5) {
  OnlineMonitorSettings s;
  s.horizon_s = horizon;
  s.control_period_s = kDt;
  s.sensor_box_m = kNoise;
  s.event_capacity = 1024;
  return s;
}

const std::vector<Vec3> kPath{{0.5, 2, 1}, {3.0, 2.4, 1.2}, {5.0, 2.0, 1.0}};

std::size_t count(const OnlineMonitor& m, OnlineEventKind k) {
  std::size_t n = 0;
  for (const OnlineEvent& e : m.events()) n += e.kind == k;
  return n;
}

// Sampling oracle: over many seeded closed-loop flights of the model, the anchor
// contains the truth at every update and the tube's end box contains the truth
// `horizon` later (the horizon is a whole number of periods).
TEST(OnlineSoundness, TubesContainTheTrueFlight) {
  const UncertainModel model = online_test_model();
  const ClosedLoopRoute route = online_test_route(kPath);
  const std::size_t steps_ahead = 30;
  std::size_t checks = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const auto f = fly_model(model, route, 400, kDt, kNoise, seed);
    OnlineMonitor mon(online_test_scene(), model, route, settings(static_cast<double>(steps_ahead) * kDt));
    for (std::size_t k = 0; k < f.inputs.size(); ++k) {
      const OnlineUpdate u = mon.update(f.inputs[k]);
      ASSERT_EQ(u.status, OnlineStatus::kAccepted) << "seed " << seed << " k " << k;
      ASSERT_TRUE(test::box_has(u.verdict.now, f.truth[k])) << "seed " << seed << " k " << k;
      if (k + steps_ahead < f.truth.size()) {
        ASSERT_TRUE(test::box_has(u.verdict.end, f.truth[k + steps_ahead])) << "seed " << seed << " k " << k;
        ++checks;
      }
    }
    EXPECT_EQ(mon.outliers(), 0u);
  }
  EXPECT_GT(checks, 2000u);
}

// Dropouts of 10 ms to 500 ms: the monitor integrates on (tube grows), reports how
// long it has been blind, keeps the truth, and logs a dropout and a reacquisition.
class OnlineDropout : public ::testing::TestWithParam<double> {};

TEST_P(OnlineDropout, IntegratesOnAndReportsBlindTime) {
  const double gap = GetParam();
  const UncertainModel model = online_test_model();
  const ClosedLoopRoute route = online_test_route(kPath);
  const auto f = fly_model(model, route, 200 + static_cast<std::size_t>(gap / kDt) + 20, kDt, kNoise, 11);
  for (const bool command_known : {true, false}) {
    OnlineMonitor mon(online_test_scene(), model, route, settings());
    for (std::size_t k = 0; k <= 100; ++k) mon.update(f.inputs[k]);
    const double width_before = largest_side(mon.verdict().now);
    const auto lost = static_cast<std::size_t>(std::lround(gap / kDt));
    double last_width = width_before;
    for (std::size_t k = 101; k < 101 + lost; ++k) {
      const std::optional<Vec3> cmd = command_known ? std::optional<Vec3>(f.inputs[k].command) : std::nullopt;
      const OnlineUpdate u = mon.missing(f.inputs[k].t, cmd);
      ASSERT_EQ(u.status, OnlineStatus::kAccepted);
      EXPECT_NEAR(u.verdict.blind_s, f.inputs[k].t - f.inputs[100].t, 1e-12);
      ASSERT_TRUE(test::box_has(u.verdict.now, f.truth[k])) << "k " << k;
      EXPECT_GE(largest_side(u.verdict.now), last_width);  // blind: the enclosure only grows
      last_width = largest_side(u.verdict.now);
    }
    EXPECT_GT(last_width, width_before);
    EXPECT_EQ(count(mon, OnlineEventKind::kDropout), 1u);
    const OnlineUpdate back = mon.update(f.inputs[101 + lost]);
    EXPECT_EQ(back.status, OnlineStatus::kAccepted);
    EXPECT_EQ(back.verdict.blind_s, 0.0);
    ASSERT_EQ(count(mon, OnlineEventKind::kReacquired), 1u);
    for (const OnlineEvent& e : mon.events()) {
      if (e.kind == OnlineEventKind::kReacquired) {
        EXPECT_NEAR(e.value, f.inputs[101 + lost].t - f.inputs[100].t, 1e-12);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Gaps, OnlineDropout, ::testing::Values(0.01, 0.05, 0.1, 0.25, 0.5));

// A gap that the caller does not announce (the next sample simply comes late) is
// also a dropout: logged when the measurement arrives.
TEST(OnlineDropout, LateSampleIsLoggedAsReacquired) {
  const UncertainModel model = online_test_model();
  const ClosedLoopRoute route = online_test_route(kPath);
  const auto f = fly_model(model, route, 200, kDt, kNoise, 12);
  OnlineMonitor mon(online_test_scene(), model, route, settings());
  for (std::size_t k = 0; k <= 50; ++k) mon.update(f.inputs[k]);
  // Sample 51 never arrives. The truth moved with command 51 over [t51, t52], which
  // the monitor did not see (it held command 50): the prediction may or may not
  // contain the new measurement; either way the gap is in the log.
  const OnlineUpdate u = mon.update(f.inputs[52]);
  if (u.status == OnlineStatus::kAccepted) {
    EXPECT_EQ(count(mon, OnlineEventKind::kReacquired), 1u);
  } else {
    EXPECT_EQ(u.status, OnlineStatus::kOutlier);
    EXPECT_EQ(count(mon, OnlineEventKind::kOutlier), 1u);
  }
}

// A 1 m outlier: flagged, not used (the anchor stays the model's prediction, which
// still contains the truth), and the next good measurement is accepted again.
TEST(OnlineOutlier, OneMetreOutlierIsFlaggedNotRecentred) {
  const UncertainModel model = online_test_model();
  const ClosedLoopRoute route = online_test_route(kPath);
  const auto f = fly_model(model, route, 200, kDt, kNoise, 21);
  OnlineMonitor mon(online_test_scene(), model, route, settings());
  for (std::size_t k = 0; k < 80; ++k) mon.update(f.inputs[k]);
  OnlineMeasurement bad = f.inputs[80];
  bad.position.x += 1.0;
  const OnlineUpdate u = mon.update(bad);
  EXPECT_EQ(u.status, OnlineStatus::kOutlier);
  EXPECT_FALSE(test::box_has(u.verdict.now, bad.position));
  EXPECT_TRUE(test::box_has(u.verdict.now, f.truth[80]));
  EXPECT_GT(u.verdict.blind_s, 0.0);
  ASSERT_EQ(count(mon, OnlineEventKind::kOutlier), 1u);
  for (const OnlineEvent& e : mon.events()) {
    if (e.kind == OnlineEventKind::kOutlier) {
      EXPECT_GT(e.value, 0.9);
      EXPECT_LT(e.value, 1.0);
    }
  }
  const OnlineUpdate next = mon.update(f.inputs[81]);
  EXPECT_EQ(next.status, OnlineStatus::kAccepted);
  EXPECT_TRUE(test::box_has(next.verdict.now, f.truth[81]));
  EXPECT_EQ(mon.outliers(), 1u);
}

// A persistent 1 m offset (the model or the sensor is wrong): after
// outliers_before_failure samples the model is declared failed, with an explicit
// re-centring event, never silently.
TEST(OnlineOutlier, PersistentOffsetIsAModelFailure) {
  const UncertainModel model = online_test_model();
  const ClosedLoopRoute route = online_test_route(kPath);
  const auto f = fly_model(model, route, 200, kDt, kNoise, 22);
  OnlineMonitorSettings s = settings();
  s.outliers_before_failure = 3;
  OnlineMonitor mon(online_test_scene(), model, route, s);
  for (std::size_t k = 0; k < 80; ++k) mon.update(f.inputs[k]);
  std::vector<OnlineStatus> st;
  for (std::size_t k = 80; k < 84; ++k) {
    OnlineMeasurement m = f.inputs[k];
    m.position.y -= 1.0;
    st.push_back(mon.update(m).status);
  }
  EXPECT_EQ(st[0], OnlineStatus::kOutlier);
  EXPECT_EQ(st[1], OnlineStatus::kOutlier);
  EXPECT_EQ(st[2], OnlineStatus::kModelFailure);
  EXPECT_EQ(st[3], OnlineStatus::kAccepted);  // re-centred on the offset measurements
  EXPECT_EQ(count(mon, OnlineEventKind::kModelFailure), 1u);
  EXPECT_EQ(count(mon, OnlineEventKind::kRecentred), 1u);
  bool failure_verdict = false;
  for (const OnlineEvent& e : mon.events()) {
    failure_verdict = failure_verdict || (e.kind == OnlineEventKind::kVerdictChanged &&
                                          e.index == static_cast<std::size_t>(OnlineVerdictKind::kModelFailure));
  }
  EXPECT_TRUE(failure_verdict);
}

// The state the rejections must leave unchanged.
struct Snapshot {
  double t, tm;
  OnlineVerdict v;
  std::size_t outliers;
};
Snapshot snap(const OnlineMonitor& m) { return {m.time(), m.last_measurement_time(), m.verdict(), m.outliers()}; }
void expect_same(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.tm, b.tm);
  EXPECT_EQ(a.outliers, b.outliers);
  EXPECT_EQ(a.v.kind, b.v.kind);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(a.v.now[i] == b.v.now[i]);
    EXPECT_TRUE(a.v.end[i] == b.v.end[i]);
  }
}

TEST(OnlineRejection, NanTimeTravelAndFutureLeaveTheStateUnchanged) {
  const UncertainModel model = online_test_model();
  const ClosedLoopRoute route = online_test_route(kPath);
  const auto f = fly_model(model, route, 120, kDt, kNoise, 31);
  OnlineMonitor mon(online_test_scene(), model, route, settings());
  EXPECT_EQ(mon.missing(0.0, std::nullopt).status, OnlineStatus::kNotStarted);
  for (std::size_t k = 0; k < 60; ++k) mon.update(f.inputs[k]);
  const Snapshot before = snap(mon);
  const std::size_t events_before = mon.events().size();
  const double nan = std::numeric_limits<double>::quiet_NaN();

  std::vector<std::pair<OnlineMeasurement, OnlineStatus>> bad;
  OnlineMeasurement m = f.inputs[60];
  m.position.z = nan;
  bad.push_back({m, OnlineStatus::kNotFinite});
  m = f.inputs[60];
  m.t = nan;
  bad.push_back({m, OnlineStatus::kNotFinite});
  m = f.inputs[60];
  m.command.x = std::numeric_limits<double>::infinity();
  bad.push_back({m, OnlineStatus::kNotFinite});
  bad.push_back({f.inputs[30], OnlineStatus::kTimeBackwards});
  bad.push_back({f.inputs[59], OnlineStatus::kTimeRepeated});
  for (const auto& [sample, expected] : bad) {
    const OnlineUpdate u = mon.update(sample);
    EXPECT_EQ(u.status, expected);
    EXPECT_TRUE(is_rejection(u.status));
    expect_same(before, snap(mon));
  }
  // From the future: the sample claims a time 1 s after the receiver's clock.
  const OnlineUpdate fut = mon.update(f.inputs[60], f.inputs[60].t - 1.0);
  EXPECT_EQ(fut.status, OnlineStatus::kFromFuture);
  expect_same(before, snap(mon));
  EXPECT_EQ(mon.missing(f.inputs[59].t, std::nullopt).status, OnlineStatus::kTimeRepeated);
  EXPECT_EQ(mon.missing(nan, std::nullopt).status, OnlineStatus::kNotFinite);
  expect_same(before, snap(mon));
  // Every rejection is in the log.
  EXPECT_EQ(mon.events().size(), events_before + bad.size() + 3);
  // And the monitor carries on exactly as if the bad samples had never come.
  OnlineMonitor clean(online_test_scene(), model, route, settings());
  for (std::size_t k = 0; k < 61; ++k) clean.update(f.inputs[k]);
  const OnlineUpdate u = mon.update(f.inputs[60]);
  EXPECT_EQ(u.status, OnlineStatus::kAccepted);
  expect_same(snap(clean), snap(mon));
}

// A truncated log: the reader refuses the partial row (InputError naming the line);
// the complete rows replay to exactly the verdicts of the same prefix of the full
// flight (the monitor is causal). A log ending mid-flight: the last verdict still
// covers a whole horizon after the last sample, and missing() goes on from there.
TEST(OnlineLog, TruncatedLogAndLogEndingMidFlight) {
  const UncertainModel model = online_test_model();
  const ClosedLoopRoute route = online_test_route(kPath);
  const auto f = fly_model(model, route, 150, kDt, kNoise, 41);
  FlightLog log;
  for (const OnlineMeasurement& m : f.inputs) {
    FlightSample s;
    s.t = m.t;
    s.position = m.position;
    s.command = m.command;
    s.waypoint = m.tracker.target;
    log.samples.push_back(s);
  }
  std::ostringstream csv;
  write_flight_log(csv, log);
  std::string text = csv.str();
  text.resize(text.size() - 25);  // cut inside the last row
  std::istringstream in(text);
  try {
    read_flight_log(in, "cut.csv");
    FAIL() << "a truncated row must not be read as complete";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "cut.csv");
    EXPECT_GT(e.where().line, 100u);
  }

  OnlineMonitor full(online_test_scene(), model, route, settings());
  OnlineMonitor cut(online_test_scene(), model, route, settings());
  const std::size_t n_cut = 90;
  for (std::size_t k = 0; k < f.inputs.size(); ++k) {
    const OnlineUpdate a = full.update(f.inputs[k]);
    if (k < n_cut) {
      const OnlineUpdate b = cut.update(f.inputs[k]);
      EXPECT_EQ(a.verdict.kind, b.verdict.kind);
      for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(a.verdict.end[i] == b.verdict.end[i]);
    }
  }
  EXPECT_DOUBLE_EQ(cut.verdict().horizon_end, f.inputs[n_cut - 1].t + settings().horizon_s);
  // The log ended mid-flight: the operator's monitor keeps integrating, blind.
  for (std::size_t k = n_cut; k < n_cut + 20; ++k) {
    const OnlineUpdate u = cut.missing(f.inputs[k].t, std::nullopt);
    EXPECT_TRUE(test::box_has(u.verdict.now, f.truth[k]));
    EXPECT_GT(u.verdict.blind_s, 0.0);
  }
}

TEST(OnlineSettings, BadSettingsAreRejected) {
  const UncertainModel model = online_test_model();
  const ClosedLoopRoute route = online_test_route(kPath);
  OnlineMonitorSettings s = settings();
  s.horizon_s = 0.0;
  EXPECT_THROW(OnlineMonitor(online_test_scene(), model, route, s), SettingError);
  s = settings();
  s.control_period_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(OnlineMonitor(online_test_scene(), model, route, s), SettingError);
  s = settings();
  s.outliers_before_failure = 0;
  EXPECT_THROW(OnlineMonitor(online_test_scene(), model, route, s), SettingError);
  s = settings();
  s.catch_up_budget = s.build_budget - 1;  // the catch-up budget may only add work
  EXPECT_THROW(OnlineMonitor(online_test_scene(), model, route, s), SettingError);
  EXPECT_THROW(OnlineMonitor(online_test_scene(), model, online_test_route({}), settings()), SettingError);
}

}  // namespace
}  // namespace tubewatch
