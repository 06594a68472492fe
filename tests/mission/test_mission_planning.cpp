// The mission's planning scene: moving obstacles are planned around as the box
// they may sweep over [t, t + lookahead] (an enclosure, outward-rounded), so a
// plan never crosses where an obstacle can be in that window; a drone too close
// to an arena face backs off into the planning arena before planning.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "tubewatch/core/error.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/mission/mission.hpp"
#include "tubewatch/planning/rrt_star.hpp"
#include "tubewatch/scene/scene_checker.hpp"
#include "tubewatch/scene/scene_file.hpp"

namespace tubewatch {
namespace {

std::filesystem::path missions() { return std::filesystem::path(TUBEWATCH_SOURCE_DIR) / "examples/missions"; }

// A dyadic number with at most 12 significant bits: sums and products of a few
// of them are exact in double, so sampled obstacle positions are exact.
double dyadic(std::mt19937_64& rng, int lo, int hi) {
  std::uniform_int_distribution<int> k(lo * 64, hi * 64);
  return k(rng) / 64.0;
}

TEST(MissionPlanningScene, SweptBoxEnclosesEveryPositionInTheWindow) {
  std::mt19937_64 rng(3);
  for (int n = 0; n < 300; ++n) {
    Scene s;
    s.arena = {{-100, -100, -100}, {100, 100, 100}};
    Obstacle o;
    o.name = "o";
    std::array<std::array<double, 2>, 3> v{};
    for (int a = 0; a < 3; ++a) {
      o.box.min[a] = dyadic(rng, -5, 5);
      o.box.max[a] = o.box.min[a] + dyadic(rng, 0, 2);
      double v0 = dyadic(rng, -1, 1), v1 = dyadic(rng, -1, 1);
      if (v0 > v1) std::swap(v0, v1);
      v[static_cast<std::size_t>(a)] = {v0, v1};
    }
    o.velocity = v;
    s.obstacles = {o, {"static", {{1, 1, 1}, {2, 2, 2}}, std::nullopt}};
    const double t = dyadic(rng, 0, 8), look = dyadic(rng, 0, 4);
    const double margin = n % 2 ? 0.25 : 0.0;
    const Scene ps = mission_planning_scene(s, {margin, margin}, t, look);
    ASSERT_EQ(ps.obstacles.size(), 2u);
    EXPECT_FALSE(ps.obstacles[0].velocity.has_value());
    EXPECT_EQ(ps.obstacles[1].box, s.obstacles[1].box.inflated(margin));
    const AlignedBox swept = ps.obstacles[0].box;
    // Every time of the window (ends included) and every velocity in the bounds
    // (corners included): the moved box is inside the swept box.
    for (int i = 0; i <= 8; ++i) {
      const double tau = t + look * i / 8.0;
      for (int c = 0; c < 27; ++c) {
        Vec3 shift;
        for (int a = 0; a < 3; ++a) {
          const int pick = (c / (a == 0 ? 1 : a == 1 ? 3 : 9)) % 3;  // lo, mid, hi
          const auto& va = v[static_cast<std::size_t>(a)];
          shift[a] = tau * (pick == 0 ? va[0] : pick == 2 ? va[1] : (va[0] + va[1]) / 2);
        }
        for (int a = 0; a < 3; ++a) {
          ASSERT_LE(swept.min[a], o.box.min[a] + shift[a] - margin) << n;
          ASSERT_GE(swept.max[a], o.box.max[a] + shift[a] + margin) << n;
        }
      }
    }
    // Tight on exact data: the bounds are attained by a corner time and velocity.
    for (int a = 0; a < 3; ++a) {
      const auto& va = v[static_cast<std::size_t>(a)];
      const double lo = std::min({t * va[0], (t + look) * va[0]}), hi = std::max({t * va[1], (t + look) * va[1]});
      EXPECT_EQ(swept.min[a], o.box.min[a] + lo - margin) << n;
      EXPECT_EQ(swept.max[a], o.box.max[a] + hi + margin) << n;
    }
  }
}

TEST(MissionPlanningScene, SweptBoxIsRoundedOutward) {
  // Inexact data (0.1 s, 0.3 m/s): the bounds are at or beyond the
  // round-to-nearest evaluation of the corners.
  Scene s;
  s.arena = {{-10, -10, -10}, {10, 10, 10}};
  s.obstacles = {{"o", {{0.7, 0.7, 0.7}, {1.3, 1.3, 1.3}}, std::array<std::array<double, 2>, 3>{{{-0.3, 0.3}, {0.1, 0.7}, {0, 0}}}}};
  const double t = 0.1, look = 2.9;
  const AlignedBox b = mission_planning_scene(s, {0.0}, t, look).obstacles[0].box;
  EXPECT_LE(b.min.x, 0.7 + (t + look) * -0.3);
  EXPECT_GE(b.max.x, 1.3 + (t + look) * 0.3);
  EXPECT_LE(b.min.y, 0.7 + t * 0.1);
  EXPECT_GE(b.max.y, 1.3 + (t + look) * 0.7);
  EXPECT_EQ(b.min.z, 0.7);            // zero velocity: exact
  EXPECT_THROW((void)mission_planning_scene(s, {}, t, look), SettingError);
  EXPECT_THROW((void)mission_planning_scene(s, {0.0}, -1, look), SettingError);
  EXPECT_THROW((void)mission_planning_scene(s, {0.0}, t, NAN), SettingError);
}

// Independent of the swept box: the segment against the obstacle's inflated
// box at many times of the window and velocities in its bounds.
bool clear_of_future_positions(const Obstacle& o, double inflation, double t, double look, Vec3 a, Vec3 b) {
  for (int i = 0; i <= 60; ++i) {
    const double tau = t + look * i / 60.0;
    for (int c = 0; c < 8; ++c) {
      Vec3 shift;
      for (int k = 0; k < 3; ++k) shift[k] = tau * (*o.velocity)[static_cast<std::size_t>(k)][(c >> k) & 1];
      const CollisionChecker one({{-1e3, -1e3, -1e3}, {1e3, 1e3, 1e3}},
                                 {AlignedBox{o.box.min + shift, o.box.max + shift}.inflated(inflation)});
      if (!one.is_free(a, b)) return false;
    }
  }
  return true;
}

TEST(MissionPlanning, PlanAvoidsWhereTheCartCanBeOverTheLookahead) {
  // The cart of the moving-obstacle scenario rolls across the straight line:
  // free at t = 0, but the cart can be on it within 3 s.
  const Scene scene = load_scene(missions() / "cart.scene.yaml");
  ASSERT_TRUE(scene.obstacles[0].velocity.has_value());
  const Obstacle& cart = scene.obstacles[0];
  const double look = 3.0;
  ASSERT_TRUE(make_collision_checker(scene).is_free(scene.start, scene.goal));
  ASSERT_FALSE(clear_of_future_positions(cart, scene.inflation, 0.0, look, scene.start, scene.goal));
  const CollisionChecker planning = make_collision_checker(mission_planning_scene(scene, {0.0}, 0.0, look));
  EXPECT_FALSE(planning.is_free(scene.start, scene.goal));  // refused
  PlannerSettings st;
  st.max_iterations = 1500;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    st.seed = seed;
    const PlanResult r = RrtStar().plan(planning, scene.start, scene.goal, st);
    ASSERT_TRUE(r.success) << seed;  // re-routed
    for (std::size_t i = 1; i < r.path.size(); ++i) {
      EXPECT_TRUE(clear_of_future_positions(cart, scene.inflation, 0.0, look, r.path[i - 1], r.path[i]))
          << "seed " << seed << " edge " << i;
    }
  }
  // A replan later in the mission sweeps from its own time: from t = 6.5 s the
  // cart (y_max 6.3 - 0.4 t, plus the inflation) has passed y = 4 whatever its
  // speed within its bounds, and the straight line is free again.
  EXPECT_TRUE(make_collision_checker(mission_planning_scene(scene, {0.0}, 6.5, 0.5)).is_free(scene.start, scene.goal));
}

MissionResult run_file(const std::string& name, double max_duration) {
  MissionFile mf = load_mission_file(missions() / name);
  if (max_duration > 0) mf.settings.max_duration_s = max_duration;
  const Scene scene = load_scene(*mf.scene);
  const UncertainModel model = model_preset(*mf.model) ? *model_preset(*mf.model) : load_model(*mf.model);
  return run_mission(scene, model, mf.settings);
}

TEST(MissionPlanning, TheMissionsFirstPlanAvoidsTheCartsSweep) {
  const MissionFile mf = load_mission_file(missions() / "moving-obstacle.yaml");
  const Scene scene = load_scene(*mf.scene);
  const MissionResult r = run_file("moving-obstacle.yaml", 0.2);  // only the first plan matters here
  ASSERT_FALSE(r.plans.empty());
  const std::vector<Vec3>& p = r.plans.front();
  EXPECT_EQ(p.front(), scene.start);
  for (std::size_t i = 1; i < p.size(); ++i) {
    EXPECT_TRUE(clear_of_future_positions(scene.obstacles[0], scene.inflation, 0.0, mf.settings.plan_lookahead_s,
                                          p[i - 1], p[i]))
        << "edge " << i;
  }
}

TEST(MissionPlanning, MovingObstacleScenarioReachesItsGoalWithoutContact) {
  const MissionResult r = run_file("moving-obstacle.yaml", 0.0);
  EXPECT_TRUE(r.reached_goal);
  EXPECT_EQ(r.collisions, 0u);
  // Every plan, each from its own time, keeps clear of the cart's sweep.
  std::size_t k = 0;
  const Scene scene = load_scene(missions() / "cart.scene.yaml");
  const MissionFile mf = load_mission_file(missions() / "moving-obstacle.yaml");
  for (const MissionEvent& e : r.events) {
    if (e.kind != "plan") continue;
    ASSERT_LT(k, r.plans.size());
    const std::vector<Vec3>& p = r.plans[k++];
    for (std::size_t i = 2; i < p.size(); ++i) {  // from the first way point on (the drone starts where it is)
      EXPECT_TRUE(clear_of_future_positions(scene.obstacles[0], scene.inflation, e.t, mf.settings.plan_lookahead_s,
                                            p[i - 1], p[i]))
          << "plan " << k << " edge " << i;
    }
  }
}

TEST(MissionPlanning, ADroneTooCloseToAFaceBacksOffIntoThePlanningArena) {
  // The start 0.05 m above the floor, closer than the inflation (the default
  // arena margin): the first plan backs off upwards, then stays in the planning arena.
  Scene scene = load_scene(missions() / "pillar.scene.yaml");
  scene.start.z = 0.05;
  const MissionFile mf = load_mission_file(missions() / "repair.yaml");
  MissionSettings st = mf.settings;
  st.max_duration_s = 0.2;
  const UncertainModel model = load_model(*mf.model);
  const MissionResult r = run_mission(scene, model, st);
  ASSERT_FALSE(r.plans.empty());
  const std::vector<Vec3>& p = r.plans.front();
  ASSERT_GE(p.size(), 3u);
  EXPECT_EQ(p[0], scene.start);
  const AlignedBox inside = scene.planning_arena();
  for (std::size_t i = 1; i < p.size(); ++i) EXPECT_TRUE(inside.contains(p[i])) << "way point " << i;
  bool backed_off = false;
  for (const MissionEvent& e : r.events) backed_off |= e.kind == "back-off";
  EXPECT_TRUE(backed_off);
}

}  // namespace
}  // namespace tubewatch
