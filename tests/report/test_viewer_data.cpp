// The 3-D viewer's data (viewer_data.hpp): outward floats, merged hulls that
// enclose what they replace, the page's JSON decoded back (boxes containing the
// monitor's), and a report whose viewer starts from a real monitor run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tubewatch/report/html_report.hpp"
#include "tubewatch/report/mission_report.hpp"
#include "tubewatch/report/viewer_assets.hpp"
#include "tubewatch/report/viewer_data.hpp"

namespace tubewatch {
namespace {

// RFC 4648 base64 decoding, written independently of the encoder under test.
std::vector<unsigned char> unbase64(const std::string& s) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<unsigned char> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : s) {
    const int v = value(c);
    if (v < 0) break;  // '=' padding
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((acc >> bits) & 0xff));
    }
  }
  return out;
}

template <class T>
std::vector<T> array_of(const nlohmann::json& j) {
  const std::vector<unsigned char> b = unbase64(j.get<std::string>());
  EXPECT_EQ(b.size() % sizeof(T), 0u);
  std::vector<T> out(b.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), b.data(), out.size() * sizeof(T));
  return out;
}

TEST(ViewerData, FloatsAreRoundedOutward) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int k = 0; k < 100000; ++k) {
    const double x = u(rng);
    const float lo = float_down(x), hi = float_up(x);
    ASSERT_LE(static_cast<double>(lo), x);
    ASSERT_GE(static_cast<double>(hi), x);
    // Adjacent floats (one ulp apart at most), not any float below and above.
    ASSERT_LE(static_cast<double>(hi) - static_cast<double>(lo), 2.0 * std::fabs(x) * 0x1p-23 + 1e-44);
  }
  EXPECT_EQ(float_down(0.5), 0.5f);
  EXPECT_EQ(float_up(0.5), 0.5f);
  EXPECT_TRUE(std::isinf(float_up(std::numeric_limits<double>::infinity())));
}

TEST(ViewerData, BoxGapIsTheEuclideanGap) {
  const AlignedBox a{{0, 0, 0}, {1, 1, 1}};
  EXPECT_EQ(box_gap(a, {{0.5, 0.5, 0.5}, {2, 2, 2}}), 0.0);  // they meet
  EXPECT_EQ(box_gap(a, {{1, 0, 0}, {2, 1, 1}}), 0.0);        // touching faces
  EXPECT_DOUBLE_EQ(box_gap(a, {{4, 5, 0}, {5, 6, 1}}), 5.0); // 3-4-5 in x-y
  EXPECT_DOUBLE_EQ(box_gap(a, {{0, 0, -3}, {1, 1, -2}}), 2.0);
}

ViewerTube random_tube(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> c(-2.0, 2.0), w(0.0, 0.3);
  ViewerTube t;
  t.t_start = 1.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 p{c(rng), c(rng), c(rng)};
    t.boxes.push_back({p, {p.x + w(rng), p.y + w(rng), p.z + w(rng)}});
    t.box_t_end.push_back(1.0 + 0.01 * static_cast<double>(k + 1));
    t.verdicts.push_back(static_cast<BoxVerdict>(rng() % 3));
  }
  return t;
}

TEST(ViewerData, MergedHullsEncloseEveryBoxTheyReplace) {
  std::mt19937_64 rng(11);
  for (const std::size_t n : {1u, 5u, 12u, 13u, 95u, 1425u}) {
    const ViewerTube t = random_tube(rng, n);
    const ViewerTube m = merged_tube(t, 12);
    ASSERT_LE(m.boxes.size(), 12u);
    ASSERT_EQ(m.boxes.size(), m.verdicts.size());
    ASSERT_EQ(m.boxes.size(), m.box_t_end.size());
    EXPECT_EQ(m.box_t_end.back(), t.box_t_end.back());
    // Each original box lies in the hull of its run, and the run's verdict is at
    // least as bad as its own.
    std::size_t j = 0;
    for (std::size_t k = 0; k < n; ++k) {
      while (t.box_t_end[k] > m.box_t_end[j]) ++j;
      ASSERT_LT(j, m.boxes.size());
      for (int i = 0; i < 3; ++i) {
        EXPECT_LE(m.boxes[j].min[i], t.boxes[k].min[i]);
        EXPECT_GE(m.boxes[j].max[i], t.boxes[k].max[i]);
      }
      if (t.verdicts[k] == BoxVerdict::kCollision) {
        EXPECT_EQ(m.verdicts[j], BoxVerdict::kCollision);
      }
      if (t.verdicts[k] == BoxVerdict::kLeavesArena) {
        EXPECT_NE(m.verdicts[j], BoxVerdict::kFree);
      }
    }
  }
  // No merge asked: the tube as it was.
  const ViewerTube t = random_tube(rng, 30);
  EXPECT_EQ(merged_tube(t, 0).boxes.size(), 30u);
}

ReportInput sample_report(std::mt19937_64& rng) {
  ReportInput in;
  in.title = "viewer </script> <!-- test";
  in.scene.arena = {{-3, -3, 0}, {3, 3, 3}};
  in.scene.inflation = 0.12;
  Obstacle o;
  o.name = "box </script>";
  o.box = {{0, 0, 0}, {1, 1, 1}};
  in.scene.obstacles.push_back(o);
  in.path = {{-2, -2, 1}, {2, 2, 1}};
  for (int k = 0; k < 50; ++k) {
    in.trajectory.push_back({-2.0 + 0.08 * k, -2.0 + 0.08 * k, 1.0});
    in.viewer.t.push_back(0.01 * k);
  }
  in.trees.push_back({"RRT", {{{0, 0, 0}, {1, 1, 1}}}, {}});
  ViewerTubeSet s;
  s.horizon_s = 1.0;
  s.mode = "open-loop";
  for (int k = 0; k < 7; ++k) {
    ViewerTube t = random_tube(rng, 40 + 10 * static_cast<std::size_t>(k));
    t.t_start = 0.05 * k;
    t.clearance_m = 0.1 * k;
    t.alarm = k == 3;
    t.model_failure = k == 5;
    // One box far outside the Uint16 window: cut to it.
    if (k == 6) t.boxes[0] = {{-500, -2, 0}, {500, 2, 1}};
    s.tubes.push_back(t);
  }
  in.viewer.sets.push_back(s);
  return in;
}

TEST(ViewerData, JsonDecodesBackToBoxesThatHoldTheMonitors) {
  std::mt19937_64 rng(3);
  const ReportInput in = sample_report(rng);
  const std::string text = viewer_json(in, in.viewer);
  EXPECT_EQ(text.find('<'), std::string::npos);  // safe inside <script>
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("title"), in.title);            // \u003c decodes back
  EXPECT_EQ(j.at("obstacles")[0].at("name"), "box </script>");
  const std::vector<float> ft = array_of<float>(j.at("flight").at("t"));
  const std::vector<float> fp = array_of<float>(j.at("flight").at("p"));
  ASSERT_EQ(ft.size(), in.trajectory.size());
  ASSERT_EQ(fp.size(), 3 * in.trajectory.size());
  EXPECT_FLOAT_EQ(fp[3 * 10], static_cast<float>(in.trajectory[10].x));
  EXPECT_EQ(array_of<float>(j.at("trees")[0].at("edges")).size(), 6u);
  const double unit = j.at("box_unit").get<double>();
  const std::vector<double> origin = j.at("box_origin").get<std::vector<double>>();
  const nlohmann::json& s = j.at("sets")[0];
  const auto start = array_of<float>(s.at("start"));
  const auto offset = array_of<std::uint32_t>(s.at("offset"));
  const auto boxes = array_of<std::uint16_t>(s.at("boxes"));
  const auto bt = array_of<float>(s.at("bt"));
  const auto verdict = array_of<std::uint8_t>(s.at("verdict"));
  const auto status = array_of<std::uint8_t>(s.at("status"));
  const auto clearance = array_of<float>(s.at("clearance"));
  const std::vector<ViewerTube>& tubes = in.viewer.sets[0].tubes;
  ASSERT_EQ(start.size(), tubes.size());
  ASSERT_EQ(offset.size(), tubes.size() + 1);
  ASSERT_EQ(boxes.size(), 6 * bt.size());
  ASSERT_EQ(verdict.size(), bt.size());
  EXPECT_EQ(status[3], 1u);
  EXPECT_EQ(status[5], 2u);
  EXPECT_LE(static_cast<double>(clearance[4]), 0.4);
  for (std::size_t k = 0; k < tubes.size(); ++k) {
    const ViewerTube m = merged_tube(tubes[k], in.viewer.max_boxes_per_tube);
    ASSERT_EQ(offset[k + 1] - offset[k], m.boxes.size());
    for (std::size_t b = 0; b < m.boxes.size(); ++b) {
      const std::size_t at = 6 * (offset[k] + b);
      for (int i = 0; i < 3; ++i) {
        const double lo = origin[static_cast<std::size_t>(i)] + boxes[at + static_cast<std::size_t>(i)] * unit;
        const double hi = origin[static_cast<std::size_t>(i)] + boxes[at + 3 + static_cast<std::size_t>(i)] * unit;
        const double window_hi = origin[static_cast<std::size_t>(i)] + 65535 * unit;
        // The drawn box holds the hull, cut to the window.
        EXPECT_LE(lo, std::max(m.boxes[b].min[i], origin[static_cast<std::size_t>(i)]) + 1e-9) << k << ' ' << b;
        EXPECT_GE(hi, std::min(m.boxes[b].max[i], window_hi) - 1e-9) << k << ' ' << b;
        EXPECT_LE(hi - lo, m.boxes[b].max[i] - m.boxes[b].min[i] + 4.001 * unit);  // and not much more
      }
    }
  }
}

TEST(ViewerData, TheReportCarriesTheViewerWhenTheBuildBundledIt) {
  std::mt19937_64 rng(5);
  const ReportInput in = sample_report(rng);
  const std::string html = render_report_html(in);
  if (!viewer_bundled()) {
    // A CI build must bundle it (scripts/setup-debian.sh installs npm).
    const char* ci = std::getenv("CI");
    if (ci != nullptr && std::string(ci) == "true") FAIL() << "CI=true but this build has no 3-D viewer";
    GTEST_SKIP() << "this build bundled no 3-D viewer (no npm at configure time)";
  }
  EXPECT_EQ(viewer_three_version(), "0.170.0");  // web/package-lock.json's pin
  EXPECT_GT(viewer_three_js().size(), 500000u);
  EXPECT_NE(html.find("<section id=\"viewer\">"), std::string::npos);
  EXPECT_NE(html.find(std::string(viewer_three_js().substr(viewer_three_js().size() - 300))), std::string::npos);
  EXPECT_NE(html.find(std::string(viewer_app_js().substr(0, 300))), std::string::npos);
  // The JSON sits whole inside its element: no early "</script>" from a name.
  const std::string tag = "<script type=\"application/json\" id=\"tw-data\">";
  const auto a = html.find(tag);
  ASSERT_NE(a, std::string::npos);
  const auto b = html.find("</script>", a);
  const std::string json = html.substr(a + tag.size(), b - a - tag.size());
  EXPECT_TRUE(nlohmann::json::accept(json));
}

TEST(ViewerData, AMissionReportCarriesItsPlansEventsAndFlight) {
  MissionResult r;
  r.reached_goal = true;
  r.plans = {{{-1, -1, 1}, {0, 0, 1}, {1, 1, 1}}, {{-0.5, -0.5, 1}, {1, 1, 1}}};
  r.truth = {{-1, -1, 1}, {-0.9, -0.9, 1}, {-0.8, -0.8, 1}};
  r.events = {{0.0, "plan", "RRT*"}, {0.01, "alarm", "wall </script>"}, {0.02, "replan", "inflated"}};
  Scene scene;
  scene.arena = {{-2, -2, 0}, {2, 2, 2}};
  const ReportInput in = report_from_mission(r, scene, 0.01, "sim-drone");
  EXPECT_EQ(in.path.size(), 2u);  // the last plan
  ASSERT_EQ(in.viewer.t.size(), 3u);
  EXPECT_DOUBLE_EQ(in.viewer.t[2], 0.02);
  const nlohmann::json j = nlohmann::json::parse(viewer_json(in, in.viewer));
  ASSERT_EQ(j.at("plans").size(), 2u);
  EXPECT_EQ(j.at("plans")[0].size(), 3u);
  ASSERT_EQ(j.at("events").size(), 3u);
  EXPECT_EQ(j.at("events")[1].at("kind"), "alarm");
  EXPECT_EQ(j.at("events")[1].at("detail"), "wall </script>");
  EXPECT_EQ(array_of<float>(j.at("flight").at("p")).size(), 9u);
  EXPECT_NE(render_report_html(in).find("sim-drone"), std::string::npos);
}

}  // namespace
}  // namespace tubewatch
