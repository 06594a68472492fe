// The airframe split (monitoring/airframe_split.hpp): the parts cover each [tau]
// exactly, the union keeps what each live sub-tube says, and, on the authors'
// held-out flight, every sampled flight of every sub-model (each from its own start
// set) lies in the union of the sub-tubes (an oracle for the union's soundness
// argument), while a faster drone escapes it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "support/shared_data.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/identification/identify.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/monitoring/airframe_split.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/monitoring/sampled_tube.hpp"
#include "tubewatch/scene/scene_file.hpp"

namespace tubewatch {
namespace {

const std::string kSource = TUBEWATCH_SOURCE_DIR;

UncertainModel drone() { return load_model(kSource + "/examples/models/tello-u2is-drone.yaml"); }

TEST(SplitAirframe, PartsCoverEachTauExactlyAndKeepTheRest) {
  const UncertainModel m = drone();
  const std::vector<UncertainModel> parts = split_airframe(m, 3);
  ASSERT_EQ(parts.size(), 27u);
  for (int axis = 0; axis < 3; ++axis) {
    std::set<std::pair<double, double>> seen;
    for (const UncertainModel& p : parts) {
      const LagVelocityModel& l = p.lag();
      seen.insert({l.tau[axis].lb(), l.tau[axis].ub()});
      EXPECT_EQ(l.k[axis].lb(), m.lag().k[axis].lb());
      EXPECT_EQ(l.k[axis].ub(), m.lag().k[axis].ub());
      EXPECT_EQ(l.beta_v[axis].ub(), m.lag().beta_v[axis].ub());
      EXPECT_EQ(l.latency.lb(), m.lag().latency.lb());
      EXPECT_EQ(l.heading.ub(), m.lag().heading.ub());
      EXPECT_EQ(p.variation, m.variation);
      EXPECT_EQ(p.observation, m.observation);
    }
    ASSERT_EQ(seen.size(), 3u) << axis;
    const std::vector<std::pair<double, double>> sorted(seen.begin(), seen.end());
    EXPECT_EQ(sorted.front().first, m.lag().tau[axis].lb()) << axis;
    EXPECT_EQ(sorted.back().second, m.lag().tau[axis].ub()) << axis;
    for (std::size_t i = 0; i + 1 < sorted.size(); ++i) {
      EXPECT_EQ(sorted[i].second, sorted[i + 1].first) << axis;  // no gap, no overlap beyond a point
      EXPECT_LT(sorted[i].first, sorted[i].second) << axis;
    }
  }
  ASSERT_EQ(split_airframe(m, 1).size(), 1u);
  EXPECT_EQ(split_airframe(m, 1).front().lag().tau[1].ub(), m.lag().tau[1].ub());
}

TEST(SplitAirframe, RefusesWhatItCannotSplitSoundly) {
  EXPECT_THROW(split_airframe(drone(), 0), SettingError);
  EXPECT_THROW(split_airframe(drone(), 17), SettingError);
  EXPECT_THROW(split_airframe(model_by_name("paper"), 2), SettingError);  // affine: no airframe
  UncertainModel per_sample = drone();
  per_sample.variation = ParameterVariation::kPerSample;  // a tau that changes could cross parts
  EXPECT_THROW(split_airframe(per_sample, 2), SettingError);
}

// A tube of two comparisons and one step, its boxes around x = centre.
MonitoredTube tube(double centre, double half, bool inside0, bool contradicted, double collision_t = -1.0) {
  MonitoredTube t;
  t.start_sample = 10;
  t.end_sample = 12;
  t.model_contradicted = contradicted;
  const PositionBox b{Interval(centre - half, centre + half), Interval(-half, half), Interval(1.0 - half, 1.0 + half)};
  t.comparisons.push_back({11, 0.1, true, inside0, largest_side(b), b});
  t.comparisons.push_back({12, 0.2, true, false, largest_side(b), b});
  t.steps.push_back({0.0, 0.1, b, b});
  t.reach_guaranteed = !contradicted;
  t.reach_possible = true;
  t.branches = contradicted ? 5 : 1;
  if (collision_t >= 0.0) {
    t.collision.possible = true;
    t.collision.first_t = collision_t;
    t.collision.obstacle = "post@" + std::to_string(collision_t);
    t.collision.depth_m = collision_t;
  }
  return t;
}

TEST(UniteTubes, KeepsWhatSomeLiveSubTubeSaysAndDropsRefutedOnes) {
  // Three sub-models; the third is refuted by the flight before the start.
  const std::vector<std::vector<MonitoredTube>> per_model{
      {tube(0.0, 0.1, false, false, 0.5)}, {tube(0.5, 0.2, true, false, 0.3)}, {tube(9.0, 5.0, true, true, 0.1)}};
  const std::vector<MonitoredTube> u = unite_tubes(per_model);
  ASSERT_EQ(u.size(), 1u);
  const MonitoredTube& t = u.front();
  EXPECT_FALSE(t.model_contradicted);
  EXPECT_TRUE(t.comparisons[0].inside);   // inside the second sub-tube
  EXPECT_FALSE(t.comparisons[1].inside);  // inside none
  EXPECT_TRUE(t.comparisons[1].meets);
  // The box is the hull of the live ones only: x in [-0.1, 0.7], y in [-0.2, 0.2].
  EXPECT_EQ(t.comparisons[0].box[0].lb(), -0.1);
  EXPECT_EQ(t.comparisons[0].box[0].ub(), 0.7);
  EXPECT_EQ(t.comparisons[0].box[1].ub(), 0.2);
  EXPECT_DOUBLE_EQ(t.comparisons[0].box_width_m, 0.8);
  EXPECT_EQ(t.steps[0].at_end[0].ub(), 0.7);
  // The earliest live collision, not the refuted model's at 0.1 s.
  EXPECT_TRUE(t.collision.possible);
  EXPECT_EQ(t.collision.first_t, 0.3);
  EXPECT_EQ(t.collision.obstacle, "post@" + std::to_string(0.3));
  EXPECT_EQ(t.collision.depth_m, 0.5);
  EXPECT_TRUE(t.reach_guaranteed);
  EXPECT_EQ(t.branches, 1u);

  // Every sub-model refuted: the tube is refuted, and united over all of them.
  const std::vector<MonitoredTube> all = unite_tubes({{tube(0.0, 0.1, false, true)}, {tube(0.5, 0.2, true, true)}});
  EXPECT_TRUE(all.front().model_contradicted);
  EXPECT_EQ(all.front().comparisons[0].box[0].ub(), 0.7);
  EXPECT_FALSE(all.front().reach_guaranteed);

  // Tubes that do not match are an error, never a silent union.
  std::vector<std::vector<MonitoredTube>> bad{{tube(0.0, 0.1, true, false)}, {tube(0.0, 0.1, true, false)}};
  bad[1][0].comparisons.pop_back();
  EXPECT_THROW(unite_tubes(bad), ValidationError);
  bad[1][0] = tube(0.0, 0.1, true, false);
  bad[1][0].comparisons[1].sample = 13;
  EXPECT_THROW(unite_tubes(bad), ValidationError);
  EXPECT_THROW(unite_tubes({{tube(0.0, 0.1, true, false)}, {}}), ValidationError);
}

MonitorSettings closed_loop(std::size_t splits) {
  MonitorSettings s;
  s.mode = MonitorMode::kClosedLoop;
  s.sensor_box_m = 0.005;
  s.keep_steps = true;
  s.airframe_splits = splits;
  return s;
}

// Sampled positions of the sub-models' flights, each from its own tube's start set
// (one flight a call: its "hull" is the flight itself), that lie in no live
// sub-tube's box. Each sub-model's own start set: the flight's velocity box comes
// from the velocity contractor under that sub-model's tau, which is what makes
// the union sound (airframe_split.hpp); a tau of one part with a velocity only
// another part explains is no flight the measurements allow.
std::size_t escapes_from_union(const FlightLog& log, const std::vector<UncertainModel>& models,
                               const std::vector<std::vector<MonitoredTube>>& per_model, std::size_t flights,
                               std::size_t* checked) {
  std::size_t escapes = 0;
  const MonitorSettings st = closed_loop(1);
  for (std::size_t i = 0; i < per_model.front().size(); i += 3) {
    for (std::size_t m = 0; m < models.size(); ++m) {
      const MonitoredTube& own = per_model[m][i];
      if (own.model_contradicted) continue;  // no flight of this sub-model explains the start
      for (std::uint64_t seed = 1; seed <= flights; ++seed) {
        const SampledTube s =
            sample_closed_loop_tube(log, models[m], st, own.start_sample, own.end_sample, 1, seed + 100 * m);
        for (std::size_t k = 0; k < s.samples.size(); ++k) {
          bool in_some = false;
          for (const auto& tubes : per_model) {
            if (tubes[i].model_contradicted) continue;
            for (const Comparison& c : tubes[i].comparisons) {
              if (c.sample == s.samples[k] && box_inside(s.hull[k], c.box)) in_some = true;
            }
          }
          ++*checked;
          if (!in_some) ++escapes;
        }
      }
    }
  }
  return escapes;
}

// data1.txt is held out (the model was identified on command.txt only).
TEST(AirframeSplit, SampledFlightsStayInTheUnionOnAHeldOutFlightAndItIsNarrower) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/data1.txt");
  const FlightLog log = drop_first_seconds(read_flight_log(path), 1.0);
  const Scene scene = load_scene(kSource + "/examples/scenes/u2is-paper.yaml");
  const UncertainModel m = drone();
  const HorizonResult whole = monitor_horizon(log, scene, m, closed_loop(1), 1.0);
  const HorizonResult split = monitor_horizon(log, scene, m, closed_loop(2), 1.0);
  // The sub-models' own tubes, as monitor_horizon computes them for the union.
  MonitorSettings one = closed_loop(1);
  one.warm_up_s = warm_up_for(m);
  const std::vector<UncertainModel> subs = split_airframe(m, 2);
  std::vector<std::vector<MonitoredTube>> per_model;
  for (const UncertainModel& sub : subs) per_model.push_back(monitor_horizon(log, scene, sub, one, 1.0).tubes);
  ASSERT_EQ(per_model.size(), 8u);
  ASSERT_EQ(split.tubes.size(), whole.tubes.size());

  std::size_t checked = 0;
  EXPECT_EQ(escapes_from_union(log, subs, per_model, 3, &checked), 0u);
  EXPECT_GT(checked, 10000u);
  // Measured 2026-12-22: mean width 0.173 m whole, 0.146 m split in 2; c_sub 1.000 both.
  EXPECT_LT(split.scores.mean_width_m, 0.95 * whole.scores.mean_width_m);
  EXPECT_EQ(split.scores.inclusions, split.scores.comparisons);
  EXPECT_FALSE(split.collision);

  // A drone 40 % faster than the model leaves the union: the check can fail.
  std::vector<UncertainModel> fast = subs;
  for (UncertainModel& f : fast) {
    for (Interval& k : std::get<LagVelocityModel>(f.dynamics).k) k = Interval(k.ub() * 1.4, k.ub() * 1.5);
  }
  std::size_t fast_checked = 0;
  EXPECT_GT(escapes_from_union(log, fast, per_model, 1, &fast_checked), 0u);
}

}  // namespace
}  // namespace tubewatch
