// Path post-processing (subdivision, shortcutting) and the path/tree CSV files.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "tubewatch/core/error.hpp"
#include "tubewatch/io/path_csv.hpp"
#include "tubewatch/planning/path_postprocess.hpp"
#include "tubewatch/planning/rrt_star.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_checker.hpp"

namespace tubewatch {
namespace {

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("tubewatch_h3_" + name);
}

void write_text(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(SubdividePath, NoSegmentAboveTheMaximumSameGeometry) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int k = 0; k < 100; ++k) {
    std::vector<Vec3> path;
    for (int i = 0; i < 6; ++i) path.push_back({u(rng), u(rng), u(rng)});
    const std::vector<Vec3> out = subdivide_path(path, 0.25);
    EXPECT_EQ(out.front(), path.front());
    EXPECT_EQ(out.back(), path.back());
    for (std::size_t i = 1; i < out.size(); ++i) EXPECT_LE(distance(out[i - 1], out[i]), 0.25 * (1 + 1e-12));
    EXPECT_NEAR(path_length(out), path_length(path), 1e-9);  // same polyline
    // Every original way point is kept, in order.
    std::size_t j = 0;
    for (const Vec3& p : out) {
      if (j < path.size() && p == path[j]) ++j;
    }
    EXPECT_EQ(j, path.size());
  }
  EXPECT_THROW(subdivide_path({{0, 0, 0}, {1, 0, 0}}, 0.0), SettingError);
  EXPECT_EQ(subdivide_path({{0, 0, 0}, {1, 0, 0}}, 0.25).size(), 5u);  // 4 parts of 0.25
}

// A post-processed path: the same ends as the original and every segment free.
void expect_free_with_the_same_ends(const std::vector<Vec3>& out, const std::vector<Vec3>& original,
                                    const CollisionChecker& c) {
  EXPECT_EQ(out.front(), original.front());
  EXPECT_EQ(out.back(), original.back());
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_TRUE(c.is_free(out[i - 1], out[i]));
}

// RRT* on the wall-gap world with the default settings (step 0.5 m, goal bias 0.05).
PlanResult wall_gap_plan(std::size_t iterations, std::uint64_t seed) {
  PlannerSettings st;
  st.max_iterations = iterations;
  st.seed = seed;
  return RrtStar().plan(wall_gap_scene(), st);
}

TEST(ShortcutPath, FreeAndNeverIncreasesLength) {
  const Scene s = wall_gap_scene();
  const CollisionChecker c = make_collision_checker(s);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const PlanResult r = wall_gap_plan(1500, seed);
    ASSERT_TRUE(r.success);
    const std::vector<Vec3> out = shortcut_path(r.path, c);
    expect_free_with_the_same_ends(out, r.path, c);
    EXPECT_LE(path_length(out), path_length(r.path) * (1 + 1e-12));
  }
  // A path through an obstacle is left alone.
  const std::vector<Vec3> bad{{1, 1, 1}, {5, 1, 1}, {9, 9, 1}};
  EXPECT_EQ(shortcut_path(bad, c), bad);
}

// String pulling: free, never longer than the shortcut path, the ends kept; on
// the wall-gap world an RRT* path of 10k iterations comes within 2 % of the
// optimum, 19.53 m (a visibility-graph search over the inflated boxes,
// ../shared/anchors/ompl/README.md), for seeds 1..5 (19.59-19.89 m when written).
TEST(TightenPath, FreeShorterAndNearTheOptimumOnTheWallGapWorld) {
  const Scene s = wall_gap_scene();
  const CollisionChecker c = make_collision_checker(s);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const PlanResult r = wall_gap_plan(10000, seed);
    ASSERT_TRUE(r.success);
    const std::vector<Vec3> out = tighten_path(r.path, c);
    expect_free_with_the_same_ends(out, r.path, c);
    EXPECT_LE(path_length(out), path_length(shortcut_path(r.path, c)));
    EXPECT_LT(path_length(out), 19.53 * 1.02) << "seed " << seed;
    EXPECT_GT(path_length(out), 19.53 * 0.999) << "seed " << seed;  // never below the optimum
  }
  // A path through an obstacle is left alone; a free straight line is two points.
  const std::vector<Vec3> bad{{1, 1, 1}, {5, 1, 1}, {9, 9, 1}};
  EXPECT_EQ(tighten_path(bad, c), bad);
  const std::vector<Vec3> line{{1, 1, 1}, {1.5, 1.2, 1}, {2, 1, 1}};
  EXPECT_EQ(tighten_path(line, c), (std::vector<Vec3>{{1, 1, 1}, {2, 1, 1}}));
}

TEST(PathCsv, RoundTripIsExact) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-5, 5);
  std::vector<Vec3> path;
  for (int i = 0; i < 50; ++i) path.push_back({u(rng), u(rng), u(rng)});
  const auto p = temp("path.csv");
  write_path_csv(p, path);
  EXPECT_EQ(read_path_csv(p), path);
  std::filesystem::remove(p);
}

TEST(PathCsv, TreeCsvHasOneRowPerEdge) {
  const auto p = temp("tree.csv");
  write_tree_csv(p, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {-1, 0, 1});
  std::ifstream in(p);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "x0,y0,z0,x1,y1,z1");
  EXPECT_EQ(lines[2], "1,0,0,1,1,0");
  std::filesystem::remove(p);
}

TEST(PathCsv, ErrorsNameFileLineAndField) {
  struct Case {
    std::string text;
    std::size_t line;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"a,b,c\n1,2,3\n", 1, "header"},
      {"", 1, "header"},
      {"x,y,z\n", 1, "x"},
      {"x,y,z\n1,2,3\n1,2\n", 3, "z"},
      {"x,y,z\n1,2,3\n1,2,3,4\n", 3, "column 4"},
      {"x,y,z\n1,,3\n", 2, "y"},
      {"x,y,z\n1,abc,3\n", 2, "y"},
      {"x,y,z\n1,2,nan\n", 2, "z"},
      {"x,y,z\n1,2,3\n\n4,5,inf\n", 4, "z"},
  };
  const auto p = temp("bad_path.csv");
  for (const Case& c : cases) {
    write_text(p, c.text);
    try {
      (void)read_path_csv(p);
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, p.string()) << c.text;
      EXPECT_EQ(e.where().line, c.line) << c.text << e.what();
      EXPECT_EQ(e.where().field, c.field) << c.text << e.what();
    }
  }
  std::filesystem::remove(p);
  EXPECT_THROW((void)read_path_csv("/nonexistent/path.csv"), InputError);
}

}  // namespace
}  // namespace tubewatch
