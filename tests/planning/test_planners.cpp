// RRT and RRT* on hundreds of random scenes, with independent checks of every
// returned edge; RRT* monotonicity and convergence; determinism; the k-d tree
// index against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "tubewatch/core/error.hpp"
#include "tubewatch/planning/grid_point_index.hpp"
#include "tubewatch/planning/path_postprocess.hpp"
#include "tubewatch/planning/planner.hpp"
#include "tubewatch/planning/point_index.hpp"
#include "tubewatch/planning/rrt.hpp"
#include "tubewatch/planning/rrt_star.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_checker.hpp"

namespace tubewatch {
namespace {

Scene random_scene(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ux(0, 4), uz(0, 2), side(0.2, 1.2), unit(0, 1);
  Scene s;
  s.arena = {{0, 0, 0}, {4, 4, 2}};
  s.inflation = 0.1;
  const int n = static_cast<int>(rng() % 7);
  for (int i = 0; i < n; ++i) {
    const Vec3 lo{ux(rng), ux(rng), unit(rng) < 0.5 ? 0.0 : uz(rng)};
    s.obstacles.push_back({std::string("b").append(std::to_string(i)), {lo, lo + Vec3{side(rng), side(rng), 2 * side(rng)}}, std::nullopt});
  }
  const CollisionChecker c = make_collision_checker(s);
  const auto free_point = [&] {
    for (;;) {
      const Vec3 p{ux(rng), ux(rng), uz(rng)};
      if (c.is_free(p)) return p;
    }
  };
  s.start = free_point();
  s.goal = free_point();
  return s;
}

// Independent of the slab test: points along the segment (dense, in double)
// must be in the arena and outside every inflated obstacle.
bool dense_segment_free(const Scene& s, Vec3 a, Vec3 b) {
  const int n = 200;
  for (int k = 0; k <= n; ++k) {
    const Vec3 p = a + (b - a) * (static_cast<double>(k) / n);
    // The drone's centre keeps the arena margin from every face (planning arena).
    if (!s.planning_arena().inflated(1e-12).contains(p)) return false;
    for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
      if (s.inflated(i).contains_strictly(p)) return false;
    }
  }
  return true;
}

void check_result(const Scene& s, const PlanResult& r, const PlannerSettings& st) {
  const CollisionChecker c = make_collision_checker(s);
  ASSERT_TRUE(r.success);
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_EQ(r.path.front(), s.start);
  EXPECT_LE(distance(r.path.back(), s.goal), st.goal_tolerance);
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    EXPECT_TRUE(c.is_free(r.path[i - 1], r.path[i])) << "edge " << i;
    EXPECT_TRUE(dense_segment_free(s, r.path[i - 1], r.path[i])) << "edge " << i;
    EXPECT_LE(distance(r.path[i - 1], r.path[i]), st.step * (1 + 1e-12) + st.goal_tolerance) << "edge " << i;
  }
  EXPECT_NEAR(r.cost, path_length(r.path), 1e-9);
  // Triangle inequality (the path may end within the tolerance, not at the goal).
  EXPECT_GE(r.cost, distance(s.start, r.path.back()) * (1 - 1e-12));
  EXPECT_EQ(r.tree_nodes.size(), r.vertices);
  EXPECT_EQ(r.tree_parents.size(), r.vertices);
  EXPECT_LE(r.iterations, st.max_iterations);
}

void run_random_scenes(const Planner& planner, std::uint64_t seed, int scenes, std::size_t iterations,
                       bool check_tree) {
  std::mt19937_64 rng(seed);
  int solved = 0;
  for (int k = 0; k < scenes; ++k) {
    SCOPED_TRACE("scene " + std::to_string(k));
    const Scene s = random_scene(rng);
    PlannerSettings st;
    st.max_iterations = iterations;
    st.seed = seed + static_cast<std::uint64_t>(k);
    const PlanResult r = planner.plan(s, st);
    if (r.success) {
      ++solved;
      check_result(s, r, st);
    }
    if (check_tree) {
      const CollisionChecker c = make_collision_checker(s);
      for (std::size_t v = 0; v < r.tree_nodes.size(); ++v) {
        if (r.tree_parents[v] < 0) continue;
        const Vec3 a = r.tree_nodes[static_cast<std::size_t>(r.tree_parents[v])], b = r.tree_nodes[v];
        ASSERT_TRUE(c.is_free(a, b));
        ASSERT_TRUE(dense_segment_free(s, a, b));
      }
    }
  }
  // Random boxes may wall the goal off; most scenes must be solved.
  EXPECT_GT(solved, scenes * 8 / 10);
}

TEST(Rrt, RandomScenesGiveFreePathsFromStartToGoal) { run_random_scenes(Rrt(), 100, 200, 3000, false); }
TEST(RrtStar, RandomScenesGiveFreePathsFromStartToGoal) { run_random_scenes(RrtStar(), 200, 200, 600, false); }
TEST(RrtStar, RandomScenesEveryTreeEdgeIsFree) { run_random_scenes(RrtStar(), 300, 30, 400, true); }
TEST(RrtStar, LongRandomScenes) { run_random_scenes(RrtStar(), 400, 2000, 2000, true); }
TEST(Rrt, LongRandomScenes) { run_random_scenes(Rrt(), 500, 2000, 5000, true); }

TEST(RrtStar, CostNeverIncreasesWithIterations) {
  for (const Scene& s : {u2is_scene(), wall_gap_scene()}) {
    PlannerSettings st;
    st.max_iterations = 3000;
    std::vector<double> costs;
    const PlanResult r = RrtStar().plan(s, st, [&](std::size_t, double c) { costs.push_back(c); });
    ASSERT_TRUE(r.success);
    ASSERT_EQ(costs.size(), r.iterations);
    for (std::size_t i = 1; i < costs.size(); ++i) ASSERT_LE(costs[i], costs[i - 1]) << "iteration " << i + 1;
    EXPECT_EQ(costs.back(), r.cost);
    EXPECT_LT(r.cost, costs[static_cast<std::size_t>(std::find_if(costs.begin(), costs.end(),
                                                                  [](double c) { return std::isfinite(c); }) -
                                                     costs.begin())]);
    // The same seed with a larger budget runs the same first iterations: never worse.
    st.max_iterations = 1000;
    const PlanResult r1 = RrtStar().plan(s, st);
    EXPECT_EQ(r1.cost, costs[999]);
    EXPECT_LE(r.cost, r1.cost);
  }
}

TEST(RrtStar, EmptyArenaCostApproachesTheStraightLine) {
  Scene s;
  s.arena = {{0, 0, 0}, {5, 5, 3}};
  s.start = {0.5, 0.5, 0.5};
  s.goal = {4.5, 4.2, 2.5};
  const double straight = distance(s.start, s.goal);
  PlannerSettings st;
  double previous = std::numeric_limits<double>::infinity();
  std::vector<Vec3> path;
  for (std::size_t n : {500u, 2000u, 8000u}) {
    st.max_iterations = n;
    const PlanResult r = RrtStar().plan(s, st);
    ASSERT_TRUE(r.success);
    EXPECT_GE(r.cost, straight * (1 - 1e-12));
    EXPECT_LT(r.cost, previous);  // strictly better with 4x the samples here
    previous = r.cost;
    path = r.path;
  }
  // RRT* converges slowly in 3-D (about 4 % above the line at 8000 samples,
  // 2.5 % at 50000 with this seed).
  EXPECT_LT(previous, straight * 1.06);
  // Shortcutting an empty-arena path gives the straight line itself.
  const std::vector<Vec3> direct = shortcut_path(path, make_collision_checker(s));
  ASSERT_EQ(direct.size(), 2u);
  EXPECT_EQ(path_length(direct), straight);
}

TEST(Planners, SameSeedSamePathOtherSeedOtherPath) {
  for (const char* name : {"rrt", "rrtstar"}) {
    const auto p = make_planner(name);
    PlannerSettings st;
    st.max_iterations = 2000;
    const PlanResult a = p->plan(u2is_scene(), st), b = p->plan(u2is_scene(), st);
    ASSERT_TRUE(a.success);
    EXPECT_EQ(a.path, b.path) << name;
    EXPECT_EQ(a.tree_nodes, b.tree_nodes) << name;
    st.seed = 99;
    EXPECT_NE(p->plan(u2is_scene(), st).path, a.path) << name;
  }
}

TEST(Rrt, StopsAtFirstSolutionAndRrtStarImproves) {
  PlannerSettings st;
  st.max_iterations = 5000;
  const PlanResult rrt = Rrt().plan(wall_gap_scene(), st);
  ASSERT_TRUE(rrt.success);
  EXPECT_LT(rrt.iterations, st.max_iterations);
  const PlanResult star = RrtStar().plan(wall_gap_scene(), st);
  ASSERT_TRUE(star.success);
  EXPECT_EQ(star.iterations, st.max_iterations);
  EXPECT_LT(star.cost, rrt.cost);
  check_result(wall_gap_scene(), star, st);
  // The shortest path of the wall-gap world goes round both walls: about 19.5 m
  // (start -> (2.94, 7.06) -> (4.06, 7.06) -> (5.94, 2.94) -> (7.06, 2.94) -> goal).
  EXPECT_GT(star.cost, 19.4);
}

TEST(Planners, UnreachableGoalIsNoSuccessNotAnError) {
  Scene s;
  s.arena = {{0, 0, 0}, {4, 4, 2}};
  s.obstacles = {{"wall", {{1.9, -1, -1}, {2.1, 5, 3}}, std::nullopt}};
  s.inflation = 0.05;
  s.start = {1, 1, 1};
  s.goal = {3, 3, 1};
  PlannerSettings st;
  st.max_iterations = 500;
  for (const char* name : {"rrt", "rrtstar"}) {
    const PlanResult r = make_planner(name)->plan(s, st);
    EXPECT_FALSE(r.success);
    EXPECT_TRUE(r.path.empty());
    EXPECT_EQ(r.iterations, 500u);
    EXPECT_TRUE(std::isinf(r.cost));
  }
}

TEST(Planners, BadSettingsAndEndsAreErrors) {
  const Scene s = u2is_scene();
  PlannerSettings st;
  st.step = 0;
  EXPECT_THROW(RrtStar().plan(s, st), SettingError);
  st = {};
  st.goal_bias = 1.5;
  EXPECT_THROW(Rrt().plan(s, st), SettingError);
  st = {};
  st.goal_tolerance = -1;
  EXPECT_THROW(Rrt().plan(s, st), SettingError);
  st = {};
  const CollisionChecker c = make_collision_checker(s);
  EXPECT_THROW(Rrt().plan(c, {-0.9, -0.9, 0.2}, s.goal, st), InputError);  // inside box-near-wall
  EXPECT_THROW(Rrt().plan(c, s.start, {5, 0, 1}, st), InputError);          // outside the arena
  EXPECT_THROW(make_planner("prm"), SettingError);
  EXPECT_EQ(make_planner("rrt*")->name(), "rrtstar");
}

TEST(Planners, TimeBudgetStopsEarly) {
  PlannerSettings st;
  st.max_iterations = 100000000;
  st.time_budget_s = 0.05;
  const PlanResult r = RrtStar().plan(wall_gap_scene(), st);
  EXPECT_LT(r.iterations, st.max_iterations);
}

TEST(Planners, DefaultGammaIsKaramanFrazzoliTimesOmplFactor) {
  // (2 (1 + 1/3))^(1/3) (V / (4 pi / 3))^(1/3) * 1.1 for a cube of side 2: V = 8.
  const double expected = 1.1 * std::cbrt(8.0 / 3.0 * 8.0 / (4.0 / 3.0 * M_PI));
  EXPECT_NEAR(default_rrt_star_gamma({{0, 0, 0}, {2, 2, 2}}), expected, 1e-12);
}

TEST(PointIndex, NearestAndRadiusMatchBruteForce) {
  // Every linear batch: 1 (all in the k-d tree), odd sizes, the default, and one
  // larger than the test (a pure linear scan): the same answers as brute force.
  for (const std::size_t batch : {std::size_t{1}, std::size_t{7}, std::size_t{100}, PointIndex::kDefaultLinearBatch,
                                  std::size_t{1} << 20}) {
  SCOPED_TRACE("linear batch " + std::to_string(batch));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  PointIndex index(64, batch);  // a small hint: must still work beyond it
  std::vector<Vec3> pts;
  std::vector<std::pair<std::size_t, double>> found;
  for (int k = 0; k < 3000; ++k) {
    const Vec3 p{u(rng), u(rng), u(rng)};
    EXPECT_EQ(index.add(p), pts.size());
    pts.push_back(p);
    if (k % 37 != 0) continue;
    const Vec3 q{u(rng), u(rng), u(rng)};
    double best = 1e9;
    for (const Vec3& x : pts) best = std::min(best, distance(x, q));
    EXPECT_DOUBLE_EQ(distance(index.point(index.nearest(q)), q), best);
    const double r = 0.3;
    index.within(q, r, found);
    std::vector<std::size_t> got, want;
    for (const auto& f : found) got.push_back(f.first);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (dot(pts[i] - q, pts[i] - q) < r * r) want.push_back(i);
    }
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want);
  }
  EXPECT_EQ(index.size(), 3000u);
  }
  EXPECT_THROW(PointIndex(16, 0), SettingError);
}

// The planners' grid (grid_point_index.hpp) against brute force: points inside
// and outside its box, uniform and clustered (the informed sampling's
// ellipsoid), queries anywhere, radii below, at and above the cell, every
// linear batch; the nearest distance exactly the brute-force one and the
// radius sets identical.
TEST(GridPointIndex, NearestAndRadiusMatchBruteForce) {
  const AlignedBox box{{0, 0, 0}, {4, 3, 1}};
  for (const std::size_t batch : {std::size_t{1}, std::size_t{7}, GridPointIndex::kDefaultLinearBatch}) {
    for (const double cell : {0.07, 0.5, 10.0}) {
      SCOPED_TRACE("batch " + std::to_string(batch) + " cell " + std::to_string(cell));
      std::mt19937_64 rng(9);
      std::uniform_real_distribution<double> u(-0.5, 1.5);
      std::normal_distribution<double> g(0.0, 0.05);
      GridPointIndex index(box, cell, 16, batch);
      std::vector<Vec3> pts;
      std::vector<std::pair<std::size_t, double>> found;
      for (int k = 0; k < 2500; ++k) {
        // A third of the points in a tight cluster, the rest over a box 2x the grid's.
        const Vec3 p = k % 3 == 0 ? Vec3{1.3 + g(rng), 2.1 + g(rng), 0.4 + g(rng)}
                                  : Vec3{4 * u(rng), 3 * u(rng), u(rng)};
        EXPECT_EQ(index.add(p), pts.size());
        pts.push_back(p);
        if (k % 23 != 0) continue;
        const Vec3 q{4 * u(rng), 3 * u(rng), u(rng)};
        double best = 1e300;
        for (const Vec3& x : pts) best = std::min(best, dot(x - q, x - q));
        const Vec3 n = index.point(index.nearest(q));
        EXPECT_EQ(dot(n - q, n - q), best);
        for (const double r : {0.03, cell, 0.8}) {
          index.within(q, r, found);
          std::vector<std::size_t> got, want;
          for (const auto& f : found) {
            got.push_back(f.first);
            EXPECT_EQ(f.second, dot(pts[f.first] - q, pts[f.first] - q));
          }
          for (std::size_t i = 0; i < pts.size(); ++i) {
            if (dot(pts[i] - q, pts[i] - q) < r * r) want.push_back(i);
          }
          std::sort(got.begin(), got.end());
          EXPECT_EQ(got, want) << "r " << r;
        }
      }
      EXPECT_EQ(index.size(), 2500u);
    }
  }
  EXPECT_THROW(GridPointIndex(box, 0.0), SettingError);
  EXPECT_THROW(GridPointIndex(box, 0.5, 0, 0), SettingError);
  EXPECT_THROW(GridPointIndex(AlignedBox{{0, 0, 0}, {-1, 1, 1}}, 0.5), SettingError);
  // A huge box with tiny cells: the cells are made larger, the answers stay exact.
  GridPointIndex big({{-1e4, -1e4, -1e4}, {1e4, 1e4, 1e4}}, 1e-3, 0, 1);
  big.add({1, 2, 3});
  big.add({-5000, 0, 0});
  EXPECT_EQ(big.nearest({0, 0, 0}), 0u);
  EXPECT_EQ(big.nearest({-4000, 0, 0}), 1u);
}

TEST(RrtStar, PathsKeepTheArenaMarginFromEveryFace) {
  // A narrow hall whose straight line runs 0.05 m from the floor: the planner
  // must keep the drone's centre `inflation` (the default arena margin) above it.
  Scene s;
  s.arena = {{0, 0, 0}, {6, 2, 2}};
  s.inflation = 0.12168;
  s.obstacles = {{"pillar", {{2.8, 0, 0}, {3.2, 1.4, 2}}, std::nullopt}};
  s.start = {0.5, 1.0, 0.2};
  s.goal = {5.5, 1.0, 0.2};
  PlannerSettings st;
  st.max_iterations = 1500;
  const PlanResult r = RrtStar().plan(s, st);
  ASSERT_TRUE(r.success);
  const double m = s.inflation;
  for (const Vec3& p : r.tree_nodes) {
    for (int a = 0; a < 3; ++a) {
      ASSERT_GE(p[a] - s.arena.min[a], m);
      ASSERT_GE(s.arena.max[a] - p[a], m);
    }
  }
  // A start closer than the margin to a face is refused, unless the margin is lowered.
  s.start = {0.5, 1.0, 0.05};
  EXPECT_THROW((void)RrtStar().plan(s, st), InputError);
  s.arena_margin = 0.0;
  EXPECT_TRUE(RrtStar().plan(s, st).success);
}

}  // namespace
}  // namespace tubewatch
