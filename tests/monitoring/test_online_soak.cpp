// Soak test of the online monitor (issue 13, item 5): a long simulated flight at
// 95 Hz, replayed sample by sample, with a dropout every 3 minutes, an isolated
// outlier every 2 minutes and a model failure every 10 minutes (the true drone
// kicked 0.3 m up, a jump the model cannot make). Checked:
//   - no memory growth after the first 10 minutes (resident set, /proc/self/statm);
//   - no state drift: after every model failure, a fresh monitor started at that
//     sample gives the same verdicts, update by update, until the next failure;
//   - the events are what was injected (dropouts, outliers, failures), none lost
//     (drained after each update: without draining, the log of a monitor left
//     running stops at twice its reserve, which this soak found at 40 minutes);
//   - the p99 update latency per hour is printed (first hour against the last):
//     a figure for the note, not a timed assertion (speed targets live in bench/).
// The flight is the affine test model's own (test_online_flight.hpp), generated
// on the fly so the test's memory does not grow with the flight. 10 minutes run
// with the suite; 4 hours under the `long` label (OnlineSoakLong).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <vector>

#include "test_online_flight.hpp"

namespace tubewatch {
namespace {

using test::draw_in;
using test::online_test_model;
using test::online_test_route;
using test::online_test_scene;

constexpr double kRate = 95.0;
constexpr double kNoise = 0.002;

// Resident set size, bytes (Linux; 0 elsewhere: the check is then vacuous).
std::size_t resident_bytes() {
  std::ifstream f("/proc/self/statm");
  std::size_t pages = 0, resident = 0;
  if (!(f >> pages >> resident)) return 0;
  return resident * 4096;
}

// Laps of a rectangle in the 6 x 4 x 3 m test arena, enough for `seconds`.
std::vector<Vec3> laps(double seconds) {
  const std::vector<Vec3> corners{{1, 1, 1}, {5, 1, 1.2}, {5, 3, 1.5}, {1, 3, 1.2}};
  std::vector<Vec3> path{{1, 1, 1}};
  // A lap is 12 m at about 0.4 m/s: 30 s; twice as many laps as needed.
  const std::size_t n = static_cast<std::size_t>(seconds / 15.0) + 4;
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t c = 1; c <= corners.size(); ++c) path.push_back(corners[c % corners.size()]);
  }
  return path;
}

bool same_verdict(const OnlineVerdict& a, const OnlineVerdict& b) {
  auto same_box = [](const PositionBox& x, const PositionBox& y) {
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(x[i] == y[i])) return false;
    }
    return true;
  };
  return a.kind == b.kind && a.t == b.t && a.horizon_end == b.horizon_end && a.obstacle == b.obstacle &&
         a.collision_t == b.collision_t && a.depth_m == b.depth_m && a.may_leave_arena == b.may_leave_arena &&
         a.reach_possible == b.reach_possible && a.branches == b.branches && same_box(a.now, b.now) &&
         same_box(a.end, b.end);
}

struct SoakFigures {
  std::size_t updates = 0, failures = 0, outliers = 0, dropouts = 0, compared = 0, mismatches = 0;
  std::size_t rss_after_warm_up = 0, rss_end = 0;
  std::vector<double> p99_us_per_hour;
};

// The 99th percentile of v[0 .. n) (reorders them).
double p99(std::vector<double>& v, std::size_t n) {
  if (n == 0) return 0.0;
  const std::size_t k = static_cast<std::size_t>(0.99 * static_cast<double>(n - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.begin() + static_cast<std::ptrdiff_t>(n));
  return v[k];
}

SoakFigures soak(double seconds, std::uint64_t seed) {
  const UncertainModel model = online_test_model();
  const AffineVelocityModel& a = model.affine();
  const ClosedLoopRoute route = online_test_route(laps(seconds));
  Scene scene = online_test_scene();
  scene.obstacles.push_back({"pillar", AlignedBox{{2.8, 1.8, 0.0}, {3.2, 2.2, 3.0}}, std::nullopt});
  OnlineMonitorSettings ms;
  ms.horizon_s = 1.0;
  ms.control_period_s = 1.0 / kRate;
  ms.sensor_box_m = kNoise;
  ms.event_capacity = 256;  // drained after each update: a small reserve is enough
  ms.outlier_margin_m = 0.0;
  auto main = std::make_unique<OnlineMonitor>(scene, model, route, ms);
  std::unique_ptr<OnlineMonitor> fresh;  // started at the last model failure

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> un(-kNoise, kNoise);
  PathFollower follower(route.path, route.pi);
  Vec3 w = route.path.front();
  Vec3 held{};
  const double dt = 1.0 / kRate;
  const std::size_t n = static_cast<std::size_t>(seconds * kRate);
  const std::size_t per_minute = static_cast<std::size_t>(60.0 * kRate);
  const std::size_t dropout_len = static_cast<std::size_t>(0.3 * kRate);
  SoakFigures fig;
  // One hour of latencies, allocated and touched up front (a buffer filled as the
  // flight goes would show in the resident set as growth).
  std::vector<double> latencies(static_cast<std::size_t>(3600.0 * kRate), 0.0);
  std::size_t filled = 0;
  // The events, drained after every update and counted (the log never fills).
  std::vector<OnlineEvent> drained;
  drained.reserve(64);
  auto count_events = [&] {
    main->drain_events(&drained);
    for (const OnlineEvent& e : drained) {
      fig.outliers += e.kind == OnlineEventKind::kOutlier;
      fig.dropouts += e.kind == OnlineEventKind::kDropout;
    }
    drained.clear();
  };
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;
    const std::size_t in_minute = k % per_minute, minute = k / per_minute;
    // A dropout of 0.3 s at the start of every third minute (not the first).
    const bool dropped = minute > 0 && minute % 3 == 0 && in_minute < dropout_len;
    // The kick: every 10 minutes, at 30 s into the minute.
    if (minute % 10 == 9 && in_minute == per_minute / 2) w.z += 0.3;
    Vec3 measured{w.x + un(rng), w.y + un(rng), w.z + un(rng)};
    // An isolated outlier, 0.5 m off, every second minute at 40 s.
    if (minute % 2 == 1 && in_minute == (per_minute * 2) / 3) measured.y += 0.5;
    if (!dropped) {
      const FollowerOutput o = follower.step(measured);
      held = o.command;
      const OnlineMeasurement m = test::follower_measurement(t, measured, o, follower);
      const auto t0 = std::chrono::steady_clock::now();
      const OnlineUpdate u = main->update(m);
      latencies[filled++] = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      ++fig.updates;
      if (u.status == OnlineStatus::kModelFailure) {
        ++fig.failures;
        fresh = std::make_unique<OnlineMonitor>(scene, model, route, ms);
        fresh->update(m);
      } else if (fresh) {
        const OnlineUpdate f = fresh->update(m);
        ++fig.compared;
        if (f.status != u.status || !same_verdict(f.verdict, u.verdict)) ++fig.mismatches;
      }
    } else {
      const auto t0 = std::chrono::steady_clock::now();
      const OnlineUpdate u = main->missing(t, held);
      latencies[filled++] = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      ++fig.updates;
      if (fresh) {
        const OnlineUpdate f = fresh->missing(t, held);
        ++fig.compared;
        if (f.status != u.status || !same_verdict(f.verdict, u.verdict)) ++fig.mismatches;
      }
    }
    count_events();
    // The true drone flies the held command for one period.
    for (int i = 0; i < 3; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      w[i] += dt * (draw_in(a.alpha[ii][ii], rng) * held[i] + draw_in(a.beta[ii], rng));
    }
    if (k + 1 == 10 * per_minute) fig.rss_after_warm_up = resident_bytes();
    if (filled == latencies.size() || k + 1 == n) {
      fig.p99_us_per_hour.push_back(p99(latencies, filled));
      filled = 0;
    }
  }
  fig.rss_end = resident_bytes();
  EXPECT_EQ(main->events_dropped(), 0u);
  return fig;
}

void check(const SoakFigures& f, double seconds) {
  const double minutes = seconds / 60.0;
  // One failure per 10 minutes, each from three consecutive outliers (the kick);
  // the isolated outliers every 2 minutes; a dropout every 3 minutes.
  EXPECT_EQ(f.failures, static_cast<std::size_t>(minutes / 10.0));
  EXPECT_GE(f.outliers, static_cast<std::size_t>(minutes / 2.0) + 3 * f.failures);
  EXPECT_EQ(f.dropouts, static_cast<std::size_t>((minutes - 1.0) / 3.0));
  EXPECT_GT(f.compared, 0u);
  EXPECT_EQ(f.mismatches, 0u) << "verdicts drifted from a fresh monitor's in " << f.mismatches << " of "
                              << f.compared << " updates";
  if (f.rss_after_warm_up > 0) {
    EXPECT_LE(f.rss_end, f.rss_after_warm_up + (1u << 20)) << "resident set grew after the warm-up";
  }
  std::printf("soak %.0f min: %zu updates, %zu model failures, %zu outliers, %zu dropouts, %zu verdicts compared "
              "with a fresh monitor, resident %.1f MiB after 10 min, %.1f MiB at the end, p99 per hour (us):",
              minutes, f.updates, f.failures, f.outliers, f.dropouts, f.compared,
              static_cast<double>(f.rss_after_warm_up) / (1 << 20), static_cast<double>(f.rss_end) / (1 << 20));
  for (double p : f.p99_us_per_hour) std::printf(" %.1f", p);
  std::printf("\n");
}

TEST(OnlineSoak, TwentyMinutesWithFaults) {
  const double seconds = 20.0 * 60.0;
  check(soak(seconds, 7), seconds);
}

TEST(OnlineSoakLong, FourHoursWithFaults) {
  const double seconds = 4.0 * 3600.0;
  check(soak(seconds, 8), seconds);
}

}  // namespace
}  // namespace tubewatch
