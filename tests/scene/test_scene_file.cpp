// Scene files: built-in scenes equal the shipped examples and the authors'
// data; every error names file, line and field; YAML round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "support/shared_data.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_file.hpp"

namespace tubewatch {
namespace {

std::filesystem::path example(const std::string& name) {
  return test::source_dir() / "examples" / "scenes" / name;
}

std::vector<std::vector<double>> read_rows(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \r\t") == std::string::npos) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// Min/max corners of consecutive groups of 8 corner points.
std::vector<AlignedBox> boxes_from_corners(const std::vector<std::vector<double>>& rows) {
  std::vector<AlignedBox> boxes;
  for (std::size_t i = 0; i + 8 <= rows.size(); i += 8) {
    AlignedBox b{{1e9, 1e9, 1e9}, {-1e9, -1e9, -1e9}};
    for (std::size_t k = i; k < i + 8; ++k) {
      for (int a = 0; a < 3; ++a) {
        b.min[a] = std::min(b.min[a], rows[k][static_cast<std::size_t>(a)]);
        b.max[a] = std::max(b.max[a], rows[k][static_cast<std::size_t>(a)]);
      }
    }
    boxes.push_back(b);
  }
  return boxes;
}

TEST(SceneFile, BuiltInScenesEqualTheExampleFiles) {
  EXPECT_TRUE(u2is_scene().same_geometry(load_scene(example("u2is.yaml"))));
  EXPECT_TRUE(u2is_paper_scene().same_geometry(load_scene(example("u2is-paper.yaml"))));
  EXPECT_TRUE(wall_gap_scene().same_geometry(load_scene(example("wall-gap.yaml"))));
  EXPECT_EQ(load_scene(example("u2is.yaml")).source, example("u2is.yaml").string());
}

TEST(SceneFile, BuiltInScenesAreValid) {
  EXPECT_NO_THROW(validate_scene(u2is_scene()));
  EXPECT_NO_THROW(validate_scene(u2is_paper_scene()));
  EXPECT_NO_THROW(validate_scene(wall_gap_scene()));
}

TEST(SceneFile, U2isMatchesTheAuthorsFiles) {
  TW_REQUIRE_SHARED(dir, "data/tello-u2is");
  const Scene s = u2is_scene();
  const auto bounds = read_rows(dir / "boundaries.txt");
  ASSERT_EQ(bounds.size(), 6u);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(s.arena.min[a], bounds[static_cast<std::size_t>(2 * a)][0]) << "axis " << a;
    EXPECT_EQ(s.arena.max[a], bounds[static_cast<std::size_t>(2 * a + 1)][0]) << "axis " << a;
  }
  const auto boxes = boxes_from_corners(read_rows(dir / "obstacles.txt"));
  ASSERT_EQ(boxes.size(), s.obstacles.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) EXPECT_EQ(s.obstacles[i].box, boxes[i]) << "box " << i;
  const auto sd = read_rows(dir / "start_destination.txt");
  ASSERT_EQ(sd.size(), 2u);
  EXPECT_EQ(s.start, (Vec3{sd[0][0], sd[0][1], sd[0][2]}));
  EXPECT_EQ(s.goal, (Vec3{sd[1][0], sd[1][1], sd[1][2]}));
  EXPECT_EQ(s.inflation, kTelloDiagonal);
}

TEST(SceneFile, U2isPaperBoxesInflatedByTheirMarginAreTheirInflatedFile) {
  // obstacles_inflated.txt is the authors' monitoring boxes (README) grown by 0.25 m:
  // an independent check of the three boxes typed from the README.
  TW_REQUIRE_SHARED(dir, "data/tello-u2is/obstacles_inflated.txt");
  const Scene s = u2is_paper_scene();
  const auto boxes = boxes_from_corners(read_rows(dir));
  ASSERT_EQ(boxes.size(), s.obstacles.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const AlignedBox g = s.obstacles[i].box.inflated(0.25);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(g.min[a], boxes[i].min[a], 1e-12) << "box " << i << " axis " << a;
      EXPECT_NEAR(g.max[a], boxes[i].max[a], 1e-12) << "box " << i << " axis " << a;
    }
  }
  EXPECT_GE(s.inflation, 0.0);
  EXPECT_LE(s.inflation, 0.06);  // the README's range that reproduces the paper's verdicts
}

TEST(SceneFile, DefaultsAndBothBoxForms) {
  const Scene s = parse_scene(
      "arena: {min: [0, 0, 0], max: [4, 4, 2]}\n"
      "obstacles:\n"
      "  - {name: a, min: [1, 1, 0], max: [2, 2, 1]}\n"
      "  - {name: b, origin: [3, 0, 0], size: [0.5, 0.5, 0.5]}\n"
      "start: [0.5, 0.5, 1]\n"
      "goal: [3.5, 3.5, 1]\n",
      "t.yaml");
  EXPECT_EQ(s.inflation, kTelloDiagonal);
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[1].box, (AlignedBox{{3, 0, 0}, {3.5, 0.5, 0.5}}));
  EXPECT_FALSE(s.obstacles[0].velocity.has_value());
  EXPECT_EQ(s.source, "t.yaml");
}

TEST(SceneFile, VelocityOfAMovingObstacle) {
  const Scene s = parse_scene(
      "arena: {min: [0, 0, 0], max: [4, 4, 2]}\n"
      "obstacles:\n"
      "  - {name: a, min: [1, 1, 0], max: [2, 2, 1], velocity: [[-0.1, 0.2], [0, 0], [0, 0.05]]}\n"
      "inflation: 0\n"
      "start: [0.5, 0.5, 1]\n"
      "goal: [3.5, 3.5, 1]\n",
      "t.yaml");
  ASSERT_TRUE(s.obstacles[0].velocity.has_value());
  EXPECT_EQ((*s.obstacles[0].velocity)[0][0], -0.1);
  EXPECT_EQ((*s.obstacles[0].velocity)[2][1], 0.05);
}

struct BadCase {
  const char* what;
  std::string yaml;
  std::size_t line;
  std::string field;
};

const std::string kArena = "arena: {min: [0, 0, 0], max: [4, 4, 2]}\n";
const std::string kEnds = "start: [0.5, 0.5, 1]\ngoal: [3.5, 3.5, 1]\n";

std::vector<BadCase> bad_cases() {
  return {
      {"arena min > max", "arena: {min: [0, 5, 0], max: [4, 4, 2]}\n" + kEnds, 1, "arena.max"},
      {"obstacle min > max", kArena + "obstacles:\n  - {name: a, min: [1, 1, 1], max: [2, 0.5, 2]}\n" + kEnds, 3,
       "obstacles[0].max"},
      {"negative size", kArena + "obstacles:\n  - {name: a, origin: [1, 1, 1], size: [1, -1, 1]}\n" + kEnds, 3,
       "obstacles[0].size"},
      {"start in inflated obstacle",
       kArena + "obstacles:\n  - {name: a, min: [1, 1, 0], max: [2, 2, 2]}\ninflation: 0.6\narena_margin: 0\n" + kEnds, 6,
       "start"},
      {"goal on an inflated face",
       kArena + "obstacles:\n  - {name: a, min: [3.5, 3.5, 1.5], max: [3.9, 3.9, 2]}\ninflation: 0.5\n" + kEnds, 6,
       "goal"},
      {"start outside arena", kArena + "start: [5, 0.5, 1]\ngoal: [3.5, 3.5, 1]\n", 2, "start"},
      {"goal outside arena", kArena + "start: [0.5, 0.5, 1]\n\ngoal: [3.5, 3.5, -1]\n", 4, "goal"},
      {"missing goal", kArena + "start: [0.5, 0.5, 1]\n", 1, "goal"},
      {"missing arena", kEnds, 1, "arena"},
      {"missing obstacle box", kArena + "obstacles:\n  - {name: a}\n" + kEnds, 3, "obstacles[0].min"},
      {"missing obstacle max", kArena + "obstacles:\n  - {name: a, min: [1, 1, 1]}\n" + kEnds, 3, "obstacles[0].max"},
      {"missing name", kArena + "obstacles:\n  - {min: [1, 1, 1], max: [2, 2, 2]}\n" + kEnds, 3, "obstacles[0].name"},
      {"negative inflation", kArena + "inflation: -0.1\n" + kEnds, 2, "inflation"},
      {"unknown top key (typo)", kArena + "inflaton: 0.1\n" + kEnds, 2, "inflaton"},
      {"unknown obstacle key", kArena + "obstacles:\n  - {name: a, min: [1, 1, 1], max: [2, 2, 2], colour: red}\n" + kEnds,
       3, "obstacles[0].colour"},
      {"unknown arena key", "arena: {min: [0, 0, 0], max: [4, 4, 2], mx: 1}\n" + kEnds, 1, "arena.mx"},
      {"wrong type: text", kArena + "inflation: big\n" + kEnds, 2, "inflation"},
      {"wrong type: list length", kArena + "start: [0.5, 0.5]\ngoal: [3.5, 3.5, 1]\n", 2, "start"},
      {"wrong type: map for list", kArena + "start: {x: 1}\ngoal: [3.5, 3.5, 1]\n", 2, "start"},
      {"NaN", kArena + "start: [.nan, 0.5, 1]\ngoal: [3.5, 3.5, 1]\n", 2, "start[0]"},
      {"infinity", kArena + "inflation: .inf\n" + kEnds, 2, "inflation"},
      {"both box forms",
       kArena + "obstacles:\n  - {name: a, min: [1, 1, 1], max: [2, 2, 2], origin: [1, 1, 1], size: [1, 1, 1]}\n" + kEnds,
       3, "obstacles[0].min"},
      {"velocity lo > hi",
       kArena + "obstacles:\n  - {name: a, min: [1, 1, 1], max: [2, 2, 2], velocity: [[1, 0], [0, 0], [0, 0]]}\n" + kEnds,
       3, "obstacles[0].velocity[0]"},
      {"duplicate name",
       kArena + "obstacles:\n  - {name: a, min: [1, 1, 1], max: [2, 2, 2]}\n  - {name: a, min: [1, 1, 1], max: [2, 2, 2]}\n" +
           kEnds,
       4, "obstacles[1].name"},
      {"obstacles not a list", kArena + "obstacles: {name: a}\n" + kEnds, 2, "obstacles"},
      {"negative arena margin", kArena + "arena_margin: -0.1\n" + kEnds, 2, "arena_margin"},
      {"arena margin not a number", kArena + "arena_margin: wide\n" + kEnds, 2, "arena_margin"},
      {"arena vanishes under its margin", kArena + "arena_margin: 1.01\n" + kEnds, 2, "arena_margin"},
      {"arena vanishes under the inflation (default margin)",
       "arena: {min: [0, 0, 0], max: [4, 4, 0.2]}\ninflation: 0.11\nstart: [1, 1, 0.1]\ngoal: [3, 3, 0.1]\n", 1, "arena"},
      {"start closer to a face than the inflation", kArena + "inflation: 0.6\n" + kEnds, 3, "start"},
      {"goal closer to a face than the arena margin",
       kArena + "inflation: 0\narena_margin: 0.6\nstart: [1, 1, 1]\ngoal: [3.5, 3.5, 1]\n", 5, "goal"},
      {"syntax error", kArena + "start: [0.5, 0.5, 1\ngoal: [3.5, 3.5, 1]\n", 0, "(syntax)"},
      {"arena beyond 10 km", "arena: {min: [-1e300, 0, 0], max: [4, 4, 2]}\n" + kEnds, 1, "arena.min[0]"},
      {"obstacle beyond 10 km", kArena + "obstacles:\n  - {name: a, origin: [1e9, 1, 1], size: [1, 1, 1]}\n" + kEnds, 3,
       "obstacles[0].origin[0]"},
      {"obstacle size beyond 10 km", kArena + "obstacles:\n  - {name: a, origin: [1, 1, 1], size: [1, 2e4, 1]}\n" + kEnds,
       3, "obstacles[0].size[1]"},
      {"velocity beyond 100 m/s",
       kArena + "obstacles:\n  - {name: a, min: [1, 1, 1], max: [2, 2, 2], velocity: [[0, 0], [0, 1e6], [0, 0]]}\n" +
           kEnds,
       3, "obstacles[0].velocity[1]"},
      {"inflation beyond 10 km", kArena + "inflation: 1e7\n" + kEnds, 2, "inflation"},
  };
}

TEST(SceneFile, EveryErrorNamesFileLineAndField) {
  for (const BadCase& c : bad_cases()) {
    SCOPED_TRACE(c.what);
    try {
      (void)parse_scene(c.yaml, "bad.yaml");
      ADD_FAILURE() << "accepted: " << c.yaml;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, "bad.yaml");
      if (c.line != 0) {
        EXPECT_EQ(e.where().line, c.line) << e.what();
      } else {
        EXPECT_GT(e.where().line, 0u) << e.what();
      }
      EXPECT_EQ(e.where().field, c.field) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos) << e.what();
    }
  }
}

TEST(SceneFile, ArenaMarginDefaultsToTheInflation) {
  const std::string ends = "start: [1, 1, 1]\ngoal: [3, 3, 1]\n";
  const Scene d = parse_scene(kArena + "inflation: 0.25\n" + ends, "t.yaml");
  EXPECT_FALSE(d.arena_margin.has_value());
  EXPECT_EQ(d.effective_arena_margin(), 0.25);
  // 0.25 is a power of two: every shrunk bound is exact.
  EXPECT_EQ(d.planning_arena(), (AlignedBox{{0.25, 0.25, 0.25}, {3.75, 3.75, 1.75}}));
  const Scene z = parse_scene(kArena + "inflation: 0.25\narena_margin: 0\n" + ends, "t.yaml");
  EXPECT_EQ(z.planning_arena(), z.arena);
  const Scene w = parse_scene(kArena + "inflation: 0.25\narena_margin: 0.5\n" + ends, "t.yaml");
  EXPECT_EQ(w.planning_arena(), (AlignedBox{{0.5, 0.5, 0.5}, {3.5, 3.5, 1.5}}));
  // A point at exactly the margin is accepted (closed boxes, as for obstacles).
  EXPECT_NO_THROW((void)parse_scene(kArena + "inflation: 0.5\nstart: [0.5, 3.5, 1.5]\ngoal: [3, 3, 1]\n", "t.yaml"));
  // The key round-trips, and an explicit margin equal to the inflation is the same geometry.
  EXPECT_TRUE(parse_scene(to_yaml(w), "rt").same_geometry(w));
  const Scene same = parse_scene(kArena + "inflation: 0.25\narena_margin: 0.25\n" + ends, "t.yaml");
  EXPECT_TRUE(same.same_geometry(d));
  EXPECT_FALSE(w.same_geometry(d));
}

TEST(SceneFile, EveryShippedSceneKeepsItsEndsInsideThePlanningArena) {
  // The planning arena is the arena shrunk by the inflation: every shipped scene
  // and mission scene must still load (start and goal keep the margin).
  std::size_t n = 0;
  for (const auto* sub : {"examples/scenes", "examples/missions"}) {
    for (const auto& e : std::filesystem::directory_iterator(test::source_dir() / sub)) {
      const std::string f = e.path().filename().string();
      const bool scene_file = e.path().parent_path().filename() == "scenes" || f.find(".scene.yaml") != std::string::npos;
      if (!scene_file || e.path().extension() != ".yaml") continue;
      SCOPED_TRACE(e.path().string());
      Scene s;
      ASSERT_NO_THROW(s = load_scene(e.path()));
      EXPECT_TRUE(s.planning_arena().contains(s.start));
      EXPECT_TRUE(s.planning_arena().contains(s.goal));
      ++n;
    }
  }
  EXPECT_GE(n, 7u);  // 3 scenes + 4 mission scenes
  for (const Scene& s : {u2is_scene(), u2is_paper_scene(), wall_gap_scene()}) {
    EXPECT_TRUE(s.planning_arena().contains(s.start)) << s.source;
    EXPECT_TRUE(s.planning_arena().contains(s.goal)) << s.source;
  }
}

TEST(SceneFile, PlanningArenaIsRoundedInward) {
  // Oracle: x86-64 long double has a 64-bit significand, so min + m is exact in it
  // when the magnitudes are within 2^10 of each other (53 + 10 + 1 bits): each
  // shrunk bound must be on the inner side of the exact value, and the next
  // double outward must not be (the tightest inward rounding).
  static_assert(std::numeric_limits<long double>::digits >= 64, "needs x87 extended precision");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mag(0.1, 50), marg(0.05, 1);
  int inexact = 0;
  for (int k = 0; k < 20000; ++k) {
    Scene s;
    const double lo = -mag(rng), hi = mag(rng);
    s.arena = {{lo, lo, lo}, {hi, hi, hi}};
    s.arena_margin = marg(rng);
    const long double m = *s.arena_margin;
    const AlignedBox p = s.planning_arena();
    const long double exact_min = static_cast<long double>(s.arena.min.x) + m;
    const long double exact_max = static_cast<long double>(s.arena.max.x) - m;
    ASSERT_GE(static_cast<long double>(p.min.x), exact_min) << k;
    ASSERT_LT(static_cast<long double>(std::nextafter(p.min.x, -HUGE_VAL)), exact_min) << k;
    ASSERT_LE(static_cast<long double>(p.max.x), exact_max) << k;
    ASSERT_GT(static_cast<long double>(std::nextafter(p.max.x, HUGE_VAL)), exact_max) << k;
    inexact += static_cast<long double>(s.arena.min.x + *s.arena_margin) != exact_min;
  }
  EXPECT_GT(inexact, 1000);  // the rounding is exercised
}

TEST(SceneFile, MissingFileIsAnInputError) {
  EXPECT_THROW((void)load_scene("/nonexistent/scene.yaml"), InputError);
}

TEST(SceneFile, YamlRoundTripIsExact) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-10, 10), w(0.01, 3);
  for (int k = 0; k < 200; ++k) {
    Scene s;
    s.arena = {{-20, -20, -20}, {20, 20, 20}};
    s.inflation = w(rng) / 10;
    const int n = static_cast<int>(rng() % 5);
    for (int i = 0; i < n; ++i) {
      const Vec3 lo{u(rng), u(rng), u(rng)};
      Obstacle o{"box " + std::to_string(i) + (i % 2 ? " \"quoted\"" : ""), {lo, lo + Vec3{w(rng), w(rng), w(rng)}},
                 std::nullopt};
      if (i % 3 == 1) o.velocity = {{{-w(rng), w(rng)}, {0, 0}, {-1e-3, 1e-3}}};
      s.obstacles.push_back(o);
    }
    s.start = {19.5, 19.5, 19.5};  // kept out of the random boxes (they stay within [-10, 13])
    s.goal = {-19.5, -19.5, -19.5};
    const Scene back = parse_scene(to_yaml(s), "round-trip");
    EXPECT_TRUE(back.same_geometry(s)) << to_yaml(s);
  }
}

TEST(SceneFile, SaveThenLoad) {
  const auto p = std::filesystem::temp_directory_path() / "tubewatch_test_scene_save.yaml";
  save_scene(wall_gap_scene(), p);
  EXPECT_TRUE(load_scene(p).same_geometry(wall_gap_scene()));
  std::filesystem::remove(p);
}

}  // namespace
}  // namespace tubewatch
