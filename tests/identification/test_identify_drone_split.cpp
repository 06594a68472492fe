// The drone model identified under the monitor's airframe split
// (DroneIdentifySettings::airframe_splits, identification/identify_drone.hpp):
// proved on its training flight by the monitor's own split open loop, wider in its
// disturbance than the unsplit fit (the split tube no longer holds the slack of a
// tau that may change at every step), and holding on the flight it was not fitted
// to with the same split, in closed loop, narrower than the unsplit model there.
#include <gtest/gtest.h>

#include <string>

#include "support/shared_data.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/identification/identify.hpp"
#include "tubewatch/identification/identify_drone.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/scene/scene_file.hpp"

namespace tubewatch {
namespace {

const std::string kSource = TUBEWATCH_SOURCE_DIR;

DroneIdentifySettings settings(std::size_t splits) {
  DroneIdentifySettings st;
  st.horizon_s = 1.0;
  st.sensor_box_m = 0.005;
  st.stride = 0;  // the restart chain only: the same procedure, fewer tubes
  st.airframe_splits = splits;
  return st;
}

MonitorSettings monitoring(MonitorMode mode, std::size_t splits) {
  MonitorSettings s;
  s.mode = mode;
  s.sensor_box_m = 0.005;
  s.keep_steps = false;
  s.airframe_splits = splits;
  return s;
}

TEST(IdentifyDroneSplit, ProvedUnderTheSplitMonitorAndHoldsOnAFlightItWasNotFittedTo) {
  TW_REQUIRE_SHARED(train_path, "data/tello-u2is/command.txt");
  TW_REQUIRE_SHARED(held_path, "data/tello-u2is/data1.txt");
  const FlightLog train = read_flight_log(train_path);
  const FlightLog held = drop_first_seconds(read_flight_log(held_path), 1.0);  // its take-off climb
  const DroneIdentification whole = identify_drone({train}, settings(1));
  const DroneIdentification split = identify_drone({train}, settings(2));
  // identify_drone proves c_sub = 1 with the split monitor (it throws otherwise);
  // the monitor says so again here, on its own.
  Scene open;
  open.arena = {{-1e6, -1e6, -1e6}, {1e6, 1e6, 1e6}};
  const HorizonResult proof = monitor_horizon(train, open, split.model, monitoring(MonitorMode::kOpenLoop, 2), 1.0);
  EXPECT_GT(proof.scores.comparisons, 2000u);
  EXPECT_EQ(proof.scores.inclusions, proof.scores.comparisons);
  EXPECT_EQ(split.training.inclusions, split.training.comparisons);
  // The same airframe, a wider disturbance: measured 2026-12-22, +-0.126 against
  // +-0.061 m/s^2 on y, the axis with the widest tau interval.
  EXPECT_EQ(split.model.lag().tau[1].ub(), whole.model.lag().tau[1].ub());
  EXPECT_EQ(split.model.lag().k[0].lb(), whole.model.lag().k[0].lb());
  EXPECT_GT(split.model.lag().beta_v[1].ub(), 1.5 * whole.model.lag().beta_v[1].ub());

  // Held out, closed loop, 1 s, the authors' raw boxes: measured c_sub 1.000 for
  // both, mean width 0.1659 m split against 0.1698 m.
  const Scene scene = load_scene(kSource + "/examples/scenes/u2is-paper.yaml");
  const HorizonResult a = monitor_horizon(held, scene, whole.model, monitoring(MonitorMode::kClosedLoop, 1), 1.0);
  const HorizonResult b = monitor_horizon(held, scene, split.model, monitoring(MonitorMode::kClosedLoop, 2), 1.0);
  EXPECT_GT(b.scores.comparisons, 3000u);
  EXPECT_EQ(b.scores.inclusions, b.scores.comparisons);
  EXPECT_FALSE(b.collision);
  EXPECT_LT(b.scores.mean_width_m, a.scores.mean_width_m);

  DroneIdentifySettings bad = settings(0);
  EXPECT_THROW(bad.validate(), SettingError);
  bad.airframe_splits = 17;
  EXPECT_THROW(identify_drone({train}, bad), SettingError);
}

}  // namespace
}  // namespace tubewatch
