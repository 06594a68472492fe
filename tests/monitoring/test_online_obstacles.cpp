// The online monitor against moving obstacles (swept boxes per tick), its verdicts,
// and its hot path: no allocation per update after warm-up.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "support/shared_data.hpp"
#include "test_online_flight.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/scene/default_scene.hpp"

// Counting allocator for the no-allocation test (counts only while armed).
namespace {
std::atomic<bool> g_armed{false};
std::atomic<std::size_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
// The replacement pair is malloc/free on both sides; GCC cannot see that the
// pointer a sized delete gets came from this operator new.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace tubewatch {
namespace {

using test::online_test_model;
using test::online_test_route;
using test::online_test_scene;

constexpr double kDt = 0.01;

// A drone at (1, 2, 1) about to fly along +y (x and z held by the P law).
OnlineMeasurement hover_sample(double t, const ClosedLoopRoute& route) {
  PathFollower f(route.path, route.pi);
  OnlineMeasurement m;
  m.t = t;
  m.position = route.path.front();
  const FollowerOutput o = f.step(m.position);
  m.command = o.command;
  m.tracker = f.tracker().state();
  m.pi = f.pi_state();
  return m;
}

Scene scene_with(std::optional<std::array<std::array<double, 2>, 3>> velocity) {
  Scene s = online_test_scene();
  Obstacle o;
  o.name = "cart";
  o.box = AlignedBox{{3.0, 0.5, 0.0}, {3.2, 3.9, 3.0}};
  o.velocity = velocity;
  s.obstacles.push_back(o);
  return s;
}

OnlineVerdict first_verdict(const Scene& scene, double horizon) {
  const ClosedLoopRoute route = online_test_route({{1, 2, 1}, {1, 3.5, 1}});
  OnlineMonitorSettings st;
  st.horizon_s = horizon;
  st.control_period_s = kDt;
  OnlineMonitor mon(scene, online_test_model(), route, st);
  return mon.update(hover_sample(0.0, route)).verdict;
}

TEST(OnlineMovingObstacle, ApproachingObstacleIsSeenWhenItCanArrive) {
  // Moves towards the drone at 0.9 to 1 m/s: its inflated face (x = 2.9 at t = 0)
  // can reach x = 1 + (tube half-width) only after about 1.8 s.
  const Scene approaching = scene_with(std::array<std::array<double, 2>, 3>{{{-1.0, -0.9}, {0, 0}, {0, 0}}});
  const OnlineVerdict short_h = first_verdict(approaching, 1.0);
  EXPECT_NE(short_h.kind, OnlineVerdictKind::kCollisionPossible);
  const OnlineVerdict long_h = first_verdict(approaching, 2.5);
  ASSERT_EQ(long_h.kind, OnlineVerdictKind::kCollisionPossible);
  EXPECT_EQ(long_h.obstacle, 0u);
  // A lower bound of the first contact: the face cannot be at x <= 1 + 0.2 before
  // (2.9 - 1.2) / 1 s (the tube's x side is far narrower than 0.2 m), and it can
  // reach x = 1 (inside the tube) at (2.9 - 1) / 1 = 1.9 s.
  EXPECT_GE(long_h.collision_t, 1.7 - kDt);
  EXPECT_LE(long_h.collision_t, 1.9);
}

TEST(OnlineMovingObstacle, StaticAndReceedingObstaclesAreSafe) {
  EXPECT_NE(first_verdict(scene_with(std::nullopt), 2.5).kind, OnlineVerdictKind::kCollisionPossible);
  const Scene away = scene_with(std::array<std::array<double, 2>, 3>{{{0.9, 1.0}, {0, 0}, {0, 0}}});
  EXPECT_NE(first_verdict(away, 2.5).kind, OnlineVerdictKind::kCollisionPossible);
  // An obstacle that may or may not move towards the drone (velocity straddling 0)
  // is checked by its whole swept set: over 3 s it covers x >= 3 - 3 = 0.
  const Scene either = scene_with(std::array<std::array<double, 2>, 3>{{{-1.0, 1.0}, {0, 0}, {0, 0}}});
  EXPECT_EQ(first_verdict(either, 3.0).kind, OnlineVerdictKind::kCollisionPossible);
}

// Sampling oracle for "way point reached": whenever the monitor says so, the true
// position at the end of the horizon is within the margin of that update's target.
TEST(OnlineVerdicts, WaypointReachedIsTrueOfTheFlight) {
  const UncertainModel model = online_test_model();
  const ClosedLoopRoute route = online_test_route({{0.5, 2, 1}, {3.0, 2.4, 1.2}, {5.0, 2.0, 1.0}});
  const std::size_t ahead = 20;
  OnlineMonitorSettings st;
  st.horizon_s = static_cast<double>(ahead) * kDt;
  st.control_period_s = kDt;
  st.reach_margin_m = 0.2;
  std::size_t reached = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const auto f = test::fly_model(model, route, 700, kDt, 0.002, seed);
    OnlineMonitor mon(online_test_scene(), model, route, st);
    for (std::size_t k = 0; k + ahead < f.inputs.size(); ++k) {
      const OnlineUpdate u = mon.update(f.inputs[k]);
      if (u.verdict.kind != OnlineVerdictKind::kWaypointReached) continue;
      ++reached;
      const Vec3 w = f.inputs[k].tracker.target, p = f.truth[k + ahead];
      for (int a = 0; a < 3; ++a) EXPECT_LE(std::abs(p[a] - w[a]), 0.2) << "seed " << seed << " k " << k;
    }
  }
  EXPECT_GT(reached, 0u);
}

TEST(OnlineHotPath, UpdatesAllocateNothingAfterWarmUp) {
  const UncertainModel model = online_test_model();
  const ClosedLoopRoute route = online_test_route({{0.5, 2, 1}, {3.0, 2.4, 1.2}, {5.0, 2.0, 1.0}});
  const auto f = test::fly_model(model, route, 400, kDt, 0.002, 5);
  OnlineMonitorSettings st;
  st.horizon_s = 1.0;
  st.control_period_s = kDt;
  st.event_capacity = 256;
  OnlineMonitor mon(scene_with(std::array<std::array<double, 2>, 3>{{{-0.1, 0.1}, {0, 0}, {0, 0}}}), model, route, st);
  for (std::size_t k = 0; k < 50; ++k) mon.update(f.inputs[k]);
  g_allocations = 0;
  g_armed = true;
  for (std::size_t k = 50; k < f.inputs.size(); ++k) {
    if (k % 37 == 0) {
      mon.missing(f.inputs[k].t, std::nullopt);  // dropouts too
    } else {
      mon.update(f.inputs[k]);
    }
  }
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0u);
}

// The lag model's hot path too: the velocity ring (VelocityHistory) and its
// contractor allocate nothing, on the real flight with the shipped lag model.
TEST(OnlineHotPath, LagModelUpdatesAllocateNothingAfterWarmUp) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  const UncertainModel model = load_model(test::source_dir() / "examples/models/tello-u2is-lag.yaml");
  const ClosedLoopRoute route = closed_loop_route(log, MonitorSettings{});
  const std::vector<OnlineMeasurement> inputs = online_inputs(log, route);
  OnlineMonitorSettings st;
  st.sensor_box_m = 0.004;
  st.build_budget = 96;
  st.event_capacity = 256;
  OnlineMonitor mon(u2is_scene(), model, route, st);
  for (std::size_t k = 0; k < 100; ++k) mon.update(inputs[k]);
  g_allocations = 0;
  g_armed = true;
  for (std::size_t k = 100; k < 900; ++k) {
    if (k % 37 == 0) {
      mon.missing(inputs[k].t, inputs[k].command);  // dropouts too
    } else {
      mon.update(inputs[k]);
    }
  }
  g_armed = false;
  EXPECT_EQ(g_allocations.load(), 0u);
}

}  // namespace
}  // namespace tubewatch
