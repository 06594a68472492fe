// The HTML report: one self-contained, well-formed file with the figures, the
// score table, the model and the settings; write_report's files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/shared_data.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/models/uncertain_model.hpp"
#include "tubewatch/report/html_report.hpp"
#include "tubewatch/report/monitor_report.hpp"
#include "tubewatch/report/viewer_assets.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "xml_check.hpp"

namespace tubewatch {
namespace {

using test::XmlParser;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

ReportInput sample_input() {
  ReportInput in;
  in.title = "Report <of> \"flight\" & co";
  in.scene.arena = {{-2, -1, 0}, {2, 3, 2.5}};
  in.scene.obstacles.push_back({"box&1", {{-1, 0, 0}, {-0.5, 1, 1}}, std::nullopt});
  in.scene.inflation = 0.12;
  in.scene.start = {-1.5, -0.5, 1};
  in.scene.goal = {1.5, 2.5, 1};
  in.path = {in.scene.start, {0, 1.5, 1.2}, in.scene.goal};
  for (int i = 0; i <= 50; ++i) in.trajectory.push_back({-1.5 + 0.06 * i, -0.5 + 0.06 * i, 1.0});
  for (const double h : {1.0, 3.0}) {
    ReportTubeSet t;
    t.horizon_s = h;
    t.mode = "open-loop";
    for (int i = 0; i < 20 * static_cast<int>(h); ++i) {
      const Vec3 c = in.trajectory[static_cast<std::size_t>(i % 50)];
      t.boxes.push_back({{c - Vec3{0.05, 0.05, 0.05}, c + Vec3{0.05, 0.05, 0.05}},
                         i % 7 == 0 ? BoxVerdict::kCollision : BoxVerdict::kFree});
    }
    in.tube_sets.push_back(t);
    ReportScoreRow r;
    r.horizon_s = h;
    r.mode = "open-loop";
    r.c_cap = 1;
    r.c_sub = 0.5;
    r.comparisons = 100;
    r.tubes = 4;
    r.collision = h > 2;
    if (r.collision) r.first_collision_t = 2.5;
    r.collision_obstacle = r.collision ? "box&1" : "";
    r.paper_c_cap = 1;
    r.paper_c_sub = 0.687;
    in.scores.push_back(r);
  }
  in.trees.push_back({"RRT*", {{in.scene.start, {0, 0, 1}}, {{0, 0, 1}, {0, 1.5, 1.2}}}, in.path});
  in.model = {{"alpha_x", "[0, 1] (m/s) per command unit"}, {"beta_x", "[-0.1, 0.1] m/s"}};
  in.model_text = "kind: affine\nalpha: [[0, 1], ...]  # <not markup>\n";
  in.settings = {{"log", "/tmp/a<b>.csv"}, {"sensor box", "0.1 m"}};
  return in;
}

TEST(HtmlReport, IsOneWellFormedSelfContainedDocument) {
  const ReportInput in = sample_input();
  const std::string html = render_report_html(in);
  auto root = XmlParser::parse(html);  // polyglot HTML: well-formed XML
  EXPECT_EQ(root->name, "html");
  // Self-contained: no URL and no external resource outside the inline scripts
  // (three.js names the XHTML namespace in a string), and every script inline.
  std::string own = html;
  for (auto at = own.find("<script"); at != std::string::npos; at = own.find("<script", at + 1)) {
    const auto open_end = own.find('>', at);
    ASSERT_NE(open_end, std::string::npos);
    EXPECT_EQ(own.substr(at, open_end - at).find("src"), std::string::npos) << "a script that is not inline";
    const auto end = own.find("</script>", open_end);
    ASSERT_NE(end, std::string::npos);
    own.erase(open_end + 1, end - open_end - 1);
  }
  for (const char* bad : {"http://", "https://", "src=", "href=", "<link", "url("}) {
    EXPECT_EQ(own.find(bad), std::string::npos) << bad;
  }
  // The viewer is there when the build bundled it, and then it is complete.
  EXPECT_EQ(html.find("id=\"tw-three\"") != std::string::npos, viewer_bundled());
  if (viewer_bundled()) {
    EXPECT_NE(html.find(std::string(viewer_three_js().substr(0, 200))), std::string::npos);
    EXPECT_NE(html.find("export async function startViewer"), std::string::npos);
  }
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  // Figures: flight (2 views) + 2 tube sets x 2 views + 1 tree x 2 views.
  EXPECT_EQ(root->find("svg").size(), 2u + 4u + 2u);
  // Every tube box of every set is drawn in both views.
  std::size_t boxes = 0;
  for (const auto& t : in.tube_sets) boxes += 2 * t.boxes.size();
  EXPECT_EQ(root->find_class("rect", "tube-box").size(), boxes);
  // The score table: one row per score, the text escaped and decoded back.
  EXPECT_EQ(root->find_class("tr", "score-row").size(), in.scores.size());
  const std::string text = root->all_text();
  EXPECT_NE(text.find("Report <of> \"flight\" & co"), std::string::npos);
  EXPECT_NE(text.find("# <not markup>"), std::string::npos);
  EXPECT_NE(text.find("/tmp/a<b>.csv"), std::string::npos);
  EXPECT_NE(text.find("0.687"), std::string::npos);  // the paper's column
  ASSERT_EQ(root->find("title").size() >= 1, true);
  EXPECT_EQ(root->find("title")[0]->text, in.title);
}

TEST(HtmlReport, WriteReportWritesTheHtmlAndEverySvg) {
  const fs::path dir = fs::path(TUBEWATCH_BINARY_DIR) / "test-html-report" / "nested";
  fs::remove_all(dir.parent_path());
  const ReportInput in = sample_input();
  const ReportFiles files = write_report(dir, in);
  EXPECT_EQ(files.html, dir / "report.html");
  ASSERT_TRUE(fs::exists(files.html));
  EXPECT_EQ(slurp(files.html), render_report_html(in));
  EXPECT_EQ(files.svgs.size(), 8u);
  for (const fs::path& p : files.svgs) {
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_EQ(p.parent_path(), dir);
    EXPECT_EQ(p.extension(), ".svg");
    auto svg = XmlParser::parse(slurp(p));
    EXPECT_EQ(svg->name, "svg");
    EXPECT_EQ(svg->attrs.at("xmlns"), "http://www.w3.org/2000/svg");
  }
  EXPECT_TRUE(fs::exists(dir / "tube-open-loop-3s-top.svg"));
  EXPECT_TRUE(fs::exists(dir / "tree-rrtstar-side.svg"));
  auto t3 = XmlParser::parse(slurp(dir / "tube-open-loop-3s-top.svg"));
  EXPECT_EQ(t3->find_class("rect", "tube-box").size(), in.tube_sets[1].boxes.size());
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_NE(e.path().extension(), ".tmp") << "temporary left behind: " << e.path();
  }
  // A directory that cannot be created: a file is in the way.
  const fs::path blocker = dir.parent_path() / "blocker";
  std::ofstream(blocker) << "x";
  EXPECT_THROW(write_report(blocker / "sub", in), SettingError);
  fs::remove_all(dir.parent_path());
}

TEST(MonitorReport, PaperRunGivesOneBoxPerStepAndThePaperColumns) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  const Scene scene = u2is_paper_scene();
  MonitorSettings st;
  st.horizons_s = {1.0, 15.0};
  st.sensor_box_m = 0.1;
  st.keep_steps = true;
  const MonitorResult r = monitor_flight(log, scene, paper_model(), st);
  const ReportInput in = report_from_monitor(r, log, scene, {}, true, "", 0);
  ASSERT_EQ(in.tube_sets.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    std::size_t steps = 0;
    for (const MonitoredTube& t : r.horizons[k].tubes) steps += t.steps.size();
    EXPECT_EQ(in.tube_sets[k].boxes.size(), steps);  // one box per step, none dropped
    EXPECT_EQ(in.scores[k].c_sub, r.horizons[k].scores.c_sub);
    EXPECT_EQ(in.scores[k].collision, r.horizons[k].collision);
  }
  ASSERT_TRUE(in.scores[0].paper_c_sub.has_value());
  EXPECT_DOUBLE_EQ(*in.scores[0].paper_c_sub, 0.687);
  EXPECT_DOUBLE_EQ(*in.scores[1].paper_c_cap, 0.786);
  EXPECT_EQ(in.trajectory.size(), log.samples.size());
  // A collision-coloured box meets an inflated obstacle; a free one is in the arena.
  std::size_t collide = 0;
  for (const FigureBox& b : in.tube_sets[1].boxes) collide += b.verdict == BoxVerdict::kCollision;
  EXPECT_EQ(collide > 0, r.horizons[1].collision);
  // Thinning keeps at most about max_boxes boxes.
  const ReportInput thin = report_from_monitor(r, log, scene, {}, true, "", 500);
  EXPECT_LE(thin.tube_sets[0].boxes.size(), 500u + r.horizons[0].tubes.size());
  auto root = XmlParser::parse(render_report_html(thin));
  EXPECT_EQ(root->find_class("tr", "score-row").size(), 2u);
}

}  // namespace
}  // namespace tubewatch
