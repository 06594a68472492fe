// The flight and tree figures: well-formed SVG, the expected number of each
// element, and coordinates that map back to the world data.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "tubewatch/core/error.hpp"
#include "tubewatch/report/figures.hpp"
#include "xml_check.hpp"

namespace tubewatch {
namespace {

using test::XmlElement;
using test::XmlParser;

Scene small_scene() {
  Scene s;
  s.arena = {{-2, -1, 0}, {2, 3, 2.5}};
  s.obstacles.push_back({"block <A> & \"B\"", {{-1, 0, 0}, {-0.5, 1, 1}}, std::nullopt});
  s.obstacles.push_back({"pillar", {{0.5, 1.5, 0}, {1, 2, 2.5}}, std::nullopt});
  s.inflation = 0.1;
  s.start = {-1.5, -0.5, 1};
  s.goal = {1.5, 2.5, 1};
  return s;
}

// Window and scale of a figure, read back from its frame rectangle (class "frame").
struct Frame {
  double x, y, w, h;
};
Frame frame_of(const XmlElement& root) {
  const auto f = root.find_class("rect", "frame");
  EXPECT_EQ(f.size(), 1u);
  return {std::stod(f[0]->attrs.at("x")), std::stod(f[0]->attrs.at("y")),
          std::stod(f[0]->attrs.at("width")), std::stod(f[0]->attrs.at("height"))};
}

TEST(FlightFigure, DrawsOneRectanglePerTubeBoxWithTheVerdictColour) {
  FlightFigureData d;
  d.scene = small_scene();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-1.8, 1.5), uy(-0.8, 2.5), uz(0.1, 2.0), us(0.01, 0.3);
  std::size_t expected[3] = {0, 0, 0};
  for (int i = 0; i < 300; ++i) {
    const Vec3 lo{ux(rng), uy(rng), uz(rng)};
    const Vec3 hi = lo + Vec3{us(rng), us(rng), us(rng)};
    const auto v = static_cast<BoxVerdict>(i % 3);
    d.tubes.push_back({{lo, hi}, v});
    ++expected[i % 3];
  }
  for (const PlaneView view : {PlaneView::kTopXY, PlaneView::kSideXZ}) {
    auto root = XmlParser::parse(flight_figure_svg(d, view));
    EXPECT_EQ(root->find_class("rect", "tube-box").size(), d.tubes.size());
    EXPECT_EQ(root->find_class("rect", "verdict-free").size(), expected[0]);
    EXPECT_EQ(root->find_class("rect", "verdict-collision").size(), expected[1]);
    EXPECT_EQ(root->find_class("rect", "verdict-leaves-arena").size(), expected[2]);
    EXPECT_EQ(root->find_class("rect", "obstacle").size(), 2u);
    EXPECT_EQ(root->find_class("rect", "obstacle-inflated").size(), 2u);
    // Three legend swatches for the three verdicts, plus obstacle and inflation.
    EXPECT_EQ(root->find_class("rect", "legend-swatch").size(), 5u);
  }
}

TEST(FlightFigure, BoxesAndTrajectoryMapBackToWorldCoordinates) {
  FlightFigureData d;
  d.scene = small_scene();
  const AlignedBox b{{-0.3, 0.2, 0.5}, {0.4, 0.9, 1.7}};
  d.tubes.push_back({b, BoxVerdict::kFree});
  for (int i = 0; i <= 40; ++i) {
    const double s = i / 40.0;
    d.trajectory.push_back({-1.5 + 3 * s, -0.5 + 3 * s * s, 1 + 0.5 * std::sin(6 * s)});
  }
  for (const PlaneView view : {PlaneView::kTopXY, PlaneView::kSideXZ}) {
    const PlaneWindow w = figure_window(d, view);
    auto root = XmlParser::parse(flight_figure_svg(d, view));
    const Frame f = frame_of(*root);
    const double scale = f.w / (w.h_max - w.h_min);
    EXPECT_NEAR(f.h / (w.v_max - w.v_min), scale, 1e-3);  // same scale on both axes
    auto to_h = [&](double px) { return w.h_min + (px - f.x) / scale; };
    auto to_v = [&](double py) { return w.v_max - (py - f.y) / scale; };
    const double tol = 0.006 / scale + 1e-9;
    const auto rects = root->find_class("rect", "tube-box");
    ASSERT_EQ(rects.size(), 1u);
    const double x = std::stod(rects[0]->attrs.at("x")), y = std::stod(rects[0]->attrs.at("y"));
    const double rw = std::stod(rects[0]->attrs.at("width")), rh = std::stod(rects[0]->attrs.at("height"));
    const double vlo = view == PlaneView::kTopXY ? b.min.y : b.min.z;
    const double vhi = view == PlaneView::kTopXY ? b.max.y : b.max.z;
    EXPECT_NEAR(to_h(x), b.min.x, 2 * tol);
    EXPECT_NEAR(to_h(x + rw), b.max.x, 3 * tol);
    EXPECT_NEAR(to_v(y), vhi, 2 * tol);
    EXPECT_NEAR(to_v(y + rh), vlo, 3 * tol);

    const auto lines = root->find_class("polyline", "trajectory");
    ASSERT_EQ(lines.size(), 1u);
    std::string pts = lines[0]->attrs.at("points");
    std::size_t n = 0, pos = 0;
    while (pos < pts.size()) {
      const auto sp = pts.find(' ', pos);
      const std::string pair = pts.substr(pos, sp == std::string::npos ? std::string::npos : sp - pos);
      const auto comma = pair.find(',');
      ASSERT_NE(comma, std::string::npos);
      // The drawn points are trajectory points in order (sub-pixel neighbours left out).
      const double h = to_h(std::stod(pair.substr(0, comma))), v = to_v(std::stod(pair.substr(comma + 1)));
      auto near = [&](const Vec3& p) {
        return std::fabs(h - p.x) <= 2 * tol && std::fabs(v - (view == PlaneView::kTopXY ? p.y : p.z)) <= 2 * tol;
      };
      while (n < d.trajectory.size() && !near(d.trajectory[n])) ++n;
      ASSERT_LT(n, d.trajectory.size()) << "a drawn point that is no trajectory point: " << pair;
      ++n;
      pos = sp == std::string::npos ? pts.size() : sp + 1;
    }
    EXPECT_EQ(n, d.trajectory.size());
  }
}

TEST(FlightFigure, ClipsBoxesToTheWindowAndDropsThoseOutside) {
  FlightFigureData d;
  d.scene = small_scene();
  d.tubes.push_back({{{-50, -50, -50}, {50, 50, 50}}, BoxVerdict::kCollision});  // covers all
  d.tubes.push_back({{{30, 30, 30}, {31, 31, 31}}, BoxVerdict::kFree});           // far away
  auto root = XmlParser::parse(flight_figure_svg(d, PlaneView::kTopXY));
  const auto rects = root->find_class("rect", "tube-box");
  ASSERT_EQ(rects.size(), 1u);
  const Frame f = frame_of(*root);
  EXPECT_NEAR(std::stod(rects[0]->attrs.at("x")), f.x, 0.01);
  EXPECT_NEAR(std::stod(rects[0]->attrs.at("width")), f.w, 0.02);
  EXPECT_NEAR(std::stod(rects[0]->attrs.at("height")), f.h, 0.02);
}

TEST(FlightFigure, EscapesObstacleNamesAndTitles) {
  FlightFigureData d;
  d.scene = small_scene();
  d.title = "</svg><script>alert(1)</script>";
  const std::string svg = flight_figure_svg(d, PlaneView::kTopXY);
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  auto root = XmlParser::parse(svg);
  const auto titles = root->find_class("text", "title");
  ASSERT_EQ(titles.size(), 1u);
  EXPECT_EQ(titles[0]->text, d.title);
  bool found = false;
  for (const auto* r : root->find_class("rect", "obstacle")) {
    for (const auto& c : r->children) found = found || c->text == "block <A> & \"B\"";
  }
  EXPECT_TRUE(found);
}

TEST(TreeFigure, OneSegmentPerEdgeAndOneMarkerPerWayPoint) {
  const Scene s = small_scene();
  std::vector<TreeEdge> edges;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 123; ++i) {
    edges.push_back({{-1.5 + u(rng), u(rng), 1}, {u(rng), 2 * u(rng), 1 + u(rng)}});
  }
  const std::vector<Vec3> path{s.start, {0, 1.2, 1.2}, s.goal};
  auto root = XmlParser::parse(tree_figure_svg(s, edges, path, "RRT*", PlaneView::kTopXY));
  const auto tree = root->find_class("path", "tree");
  ASSERT_EQ(tree.size(), 1u);
  const std::string dd = tree[0]->attrs.at("d");
  EXPECT_EQ(static_cast<std::size_t>(std::count(dd.begin(), dd.end(), 'M')), edges.size());
  EXPECT_EQ(static_cast<std::size_t>(std::count(dd.begin(), dd.end(), 'L')), edges.size());
  EXPECT_EQ(root->find_class("circle", "waypoint").size(), path.size());
  EXPECT_EQ(root->find_class("polyline", "path").size(), 1u);
  EXPECT_TRUE(root->find_class("rect", "tube-box").empty());
}

TEST(FlightFigure, RejectsADegenerateArena) {
  FlightFigureData d;
  d.scene = small_scene();
  d.scene.arena.max.y = d.scene.arena.min.y;  // flat in y: no top view
  EXPECT_THROW(flight_figure_svg(d, PlaneView::kTopXY), SettingError);
  EXPECT_NO_THROW(flight_figure_svg(d, PlaneView::kSideXZ));
  d.scene.arena.max.x = NAN;
  EXPECT_THROW(flight_figure_svg(d, PlaneView::kSideXZ), SettingError);
}

}  // namespace
}  // namespace tubewatch
