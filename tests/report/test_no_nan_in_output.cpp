// Nothing infinite or NaN reaches a score cell, a JSON field or a report (issue 13,
// item 4): a horizon without a single comparison has undefined scores, a diverged
// tube an unbounded width; the terminal table and the HTML say "-" and
// "unbounded", the CLI's JSON says null.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "support/cli_runner.hpp"
#include "tubewatch/report/html_report.hpp"
#include "tubewatch/report/score_table.hpp"

namespace tubewatch {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// No nan, inf or Infinity as a word (inflation_m is fine). A plain scan: GCC 12
// warns inside std::regex under the sanitizer build.
void expect_no_nan_or_inf(const std::string& text) {
  auto word_char = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  for (const std::string bad : {"nan", "inf", "NaN", "Infinity"}) {
    for (std::size_t at = text.find(bad); at != std::string::npos; at = text.find(bad, at + 1)) {
      const bool before = at > 0 && word_char(text[at - 1]);
      const bool after = at + bad.size() < text.size() && word_char(text[at + bad.size()]);
      EXPECT_TRUE(before || after) << "'" << bad << "' at " << at << " in:\n" << text;
    }
  }
}

TEST(NoNanInOutput, TheScoreTableSaysDashAndUnbounded) {
  HorizonResult none;  // no comparison at all
  none.horizon_s = 1.0;
  none.scores.c_cap = none.scores.c_sub = none.scores.mean_width_m = kNaN;
  HorizonResult diverged;
  diverged.horizon_s = 3.0;
  diverged.scores.comparisons = 10;
  diverged.scores.c_cap = diverged.scores.c_sub = 1.0;
  diverged.scores.mean_width_m = 2e12;
  diverged.scores.max_width_m = kInf;
  diverged.collision = true;
  diverged.first_collision_t = 4.0;
  diverged.max_depth_m = 0.8;
  const std::string t = format_score_table({none, diverged}, false);
  expect_no_nan_or_inf(t);
  EXPECT_NE(t.find("unbounded"), std::string::npos) << t;
  EXPECT_NE(t.find("2.000e+12"), std::string::npos) << t;  // not 2000000000000.000 run into the next column
}

TEST(NoNanInOutput, TheReportSaysDashAndUnbounded) {
  ReportInput in;
  in.scene.arena = {{-1, -1, 0}, {1, 1, 2}};
  ReportScoreRow none;
  none.c_cap = none.c_sub = none.mean_width_m = kNaN;
  ReportScoreRow diverged;
  diverged.comparisons = 3;
  diverged.max_width_m = kInf;
  in.scores = {none, diverged};
  const std::string html = render_report_html(in);
  // The report's own text: the bundled three.js (inline script) says NaN itself.
  std::string own = html;
  for (auto at = own.find("<script"); at != std::string::npos; at = own.find("<script", at)) {
    const auto end = own.find("</script>", at);
    own.erase(at, end == std::string::npos ? std::string::npos : end + 9 - at);
  }
  expect_no_nan_or_inf(own);
  EXPECT_NE(html.find("unbounded"), std::string::npos);
}

// Through the CLI: a warm-up longer than the log starts no tube, so nothing is
// compared: exit 0, the scores null in the JSON (never 0) and "-" in the table.
TEST(NoNanInOutput, UndefinedScoresAreNullInTheJson) {
  const std::filesystem::path dir = test::cli_temp_dir("no_nan");
  const std::filesystem::path log = dir / "two.csv";
  std::ofstream(log) << "t,x,y,z,ux,uy,uz,wx,wy,wz,wp_index\n"
                        "0,0,0,1,0,0,0,1,0,1,0\n"
                        "0.01,0,0,1,0,0,0,1,0,1,0\n";
  const std::string cmd = "monitor --log '" + log.string() + "' --horizons 1 --warm-up 5";
  const test::CliRun r = test::run_tubewatch(cmd + " --json", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& h = j.at("horizons").at(0);
  ASSERT_EQ(h.at("comparisons").get<int>(), 0) << h.dump();
  EXPECT_TRUE(h.at("c_cap").is_null()) << h.dump();
  EXPECT_TRUE(h.at("c_sub").is_null()) << h.dump();
  EXPECT_TRUE(h.at("mean_width_m").is_null()) << h.dump();
  expect_no_nan_or_inf(r.out);
  const test::CliRun table = test::run_tubewatch(cmd, dir);
  ASSERT_EQ(table.status, 0) << table.err;
  expect_no_nan_or_inf(table.out);
}

}  // namespace
}  // namespace tubewatch
