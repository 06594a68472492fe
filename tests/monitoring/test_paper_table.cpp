// The paper's table (section V-B) against the authors' real flight: the oracle is
// the published table and the README's statements about the authors' run, not our
// own output. docs/paper-table.md explains each hypothesis tested here.
#include <gtest/gtest.h>

#include <cmath>

#include "support/shared_data.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/monitoring/paper_reference.hpp"
#include "tubewatch/scene/default_scene.hpp"

namespace tubewatch {
namespace {

MonitorSettings paper_settings() {
  MonitorSettings st;
  st.horizons_s = {1.0, 3.0, 12.0, 15.0};
  st.sensor_box_m = 0.1;
  st.keep_steps = false;
  return st;
}

double round3(double x) { return std::round(x * 1000.0) / 1000.0; }

TEST(PaperTable, AuthorsLoopWithAlphaZ03ReproducesEveryPrintedNumber) {
  TW_REQUIRE_SHARED(log_path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(log_path);
  const UncertainModel model =
      load_model(std::filesystem::path(TUBEWATCH_SOURCE_DIR) / "examples/models/paper-table.yaml");
  MonitorSettings st = paper_settings();
  st.variant.authors_loop = true;
  const MonitorResult r = monitor_flight(log, u2is_paper_scene(), model, st);
  ASSERT_EQ(r.horizons.size(), kPaperTable.size());
  for (std::size_t i = 0; i < kPaperTable.size(); ++i) {
    const HorizonResult& h = r.horizons[i];
    EXPECT_EQ(round3(h.scores.c_cap), kPaperTable[i].c_cap) << h.horizon_s;
    EXPECT_EQ(round3(h.scores.c_sub), kPaperTable[i].c_sub) << h.horizon_s;
    EXPECT_EQ(h.collision, kPaperTable[i].collision) << h.horizon_s;
  }
}

TEST(PaperTable, TheAuthorsInflationOf025ReportsACollisionOnEveryHorizon) {
  // README: "with that inflation every horizon reports a collision".
  TW_REQUIRE_SHARED(log_path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(log_path);
  MonitorSettings st = paper_settings();
  st.variant.authors_loop = true;
  st.inflation_m = 0.25;
  for (const HorizonResult& h : monitor_flight(log, u2is_paper_scene(), paper_model(), st).horizons) {
    EXPECT_TRUE(h.collision) << h.horizon_s;
  }
}

TEST(PaperTable, ExactSemanticsKeepThePapersVerdictsButNotItsScores) {
  TW_REQUIRE_SHARED(log_path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(log_path);
  const MonitorResult r = monitor_flight(log, u2is_paper_scene(), paper_model(), paper_settings());
  ASSERT_EQ(r.horizons.size(), 4u);
  // Collision verdicts with the raw boxes are the paper's ...
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(r.horizons[i].collision, kPaperTable[i].collision);
  // ... but the 15 s column's c_cap < 1 is an artefact of the authors' loop: a tube
  // started from the right measurement meets every measurement box.
  EXPECT_LT(kPaperTable[3].c_cap, 1.0);
  EXPECT_EQ(r.horizons[3].scores.c_cap, 1.0);
  // Every measurement after the first is compared once.
  for (const HorizonResult& h : r.horizons) EXPECT_EQ(h.scores.comparisons, log.samples.size() - 1);
}

TEST(PaperTable, TheAuthorsLoopMisplacesTheLastTube) {
  // At 15 s (R = 1500 samples) the last tube starts from measurement N - R = 894
  // but replays the commands from sample 1500: its start box is ~6.4 s stale, the
  // only way the measured trajectory can leave an enclosing tube in their run.
  TW_REQUIRE_SHARED(log_path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(log_path);
  MonitorSettings st = paper_settings();
  st.horizons_s = {15.0};
  st.variant.authors_loop = true;
  const HorizonResult h = monitor_horizon(log, u2is_paper_scene(), paper_model(), st, 15.0);
  ASSERT_EQ(h.tubes.size(), 2u);
  EXPECT_EQ(h.tubes[1].start_sample, 1500u);
  const Vec3 stale = log.samples[log.samples.size() - 1500].position;
  EXPECT_DOUBLE_EQ(h.tubes[1].start_box[0].mid(), stale.x);
  std::size_t missed = 0;
  for (const Comparison& c : h.tubes[1].comparisons) missed += c.meets ? 0 : 1;
  EXPECT_GT(missed, 0u);
  for (const Comparison& c : h.tubes[0].comparisons) EXPECT_TRUE(c.meets);
}

}  // namespace
}  // namespace tubewatch
