// tubewatch_node's logic without ROS: the commands are the PI law (PathFollower) along the
// plan, the predicted tube encloses the model's trajectories under the held
// command, alarms hold the drone, monitor-only mode publishes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "tubewatch/control/path_follower.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/models/position_box.hpp"
#include "tubewatch_ros/node_core.hpp"
#include "tubewatch_ros/node_facade.hpp"

namespace tubewatch::rosbridge {
namespace {

Scene open_arena() {
  Scene s;
  s.arena = {{-5, -5, 0}, {5, 5, 4}};
  s.inflation = 0.1;
  s.start = {0, 0, 1};
  s.goal = {2, 0, 1};
  return s;
}

std::unique_ptr<TubePredictor> predictor(const Scene& scene, double horizon = 1.0) {
  HeldCommandSettings hs;
  hs.horizon_s = horizon;
  hs.step_s = 0.01;
  hs.sensor_box_m = 0.01;
  return std::make_unique<HeldCommandPredictor>(paper_model(), scene, hs);
}

NodeSettings straight_plan() {
  NodeSettings ns;
  ns.path = {{0, 0, 1}, {2, 0, 1}};
  return ns;
}

TEST(NodeCore, CommandsAreThePiLawAlongThePlan) {
  const Scene scene = open_arena();
  NodeCore core(straight_plan(), predictor(scene));
  PathFollower oracle(straight_plan().path, PiSettings{});  // the same law, run independently
  Vec3 p{0, 0, 1};
  for (int k = 0; k < 3000 && !core.finished(); ++k) {
    const double t = 0.01 * k;
    const auto step = core.on_pose(t, p);
    ASSERT_TRUE(step.has_value());
    const FollowerOutput f = oracle.step(p);
    ASSERT_TRUE(step->command.has_value());
    EXPECT_EQ(*step->command, f.command) << "k=" << k;
    EXPECT_FALSE(step->alarm);
    EXPECT_NE(step->verdict.find("verdict="), std::string::npos);
    p += 0.01 * 0.5 * *step->command;  // a drone with half the commanded speed
  }
  EXPECT_TRUE(core.finished());  // it does get to the goal
}

TEST(NodeCore, IgnoresOldRepeatedAndNonFinitePoses) {
  const Scene scene = open_arena();
  NodeCore core(straight_plan(), predictor(scene));
  EXPECT_TRUE(core.on_pose(1.0, {0, 0, 1}).has_value());
  EXPECT_FALSE(core.on_pose(1.0, {0, 0, 1}).has_value());
  EXPECT_FALSE(core.on_pose(0.5, {0, 0, 1}).has_value());
  EXPECT_FALSE(core.on_pose(2.0, {std::nan(""), 0, 1}).has_value());
  EXPECT_TRUE(core.on_pose(2.0, {0, 0, 1}).has_value());
}

TEST(NodeCore, TubeEnclosesSampledTrajectoriesUnderTheHeldCommand) {
  const Scene scene = open_arena();
  auto pred = predictor(scene, 0.5);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0), sym(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    PredictionRequest r;
    r.t = trial;
    r.position = {sym(rng), sym(rng), 1 + 0.5 * sym(rng)};
    r.command = {0.8 * sym(rng), 0.8 * sym(rng), 0.8 * sym(rng)};
    r.waypoint = {2, 0, 1};
    const MonitoredTube tube = pred->predict(r);
    ASSERT_FALSE(tube.steps.empty());
    for (int s = 0; s < 50; ++s) {
      // A start inside the sensor box and parameters drawn per step from the paper
      // model (alpha = ([0,1], [-0.4,0.4], [-0.4,0.4]), beta = ([-0.1,0.1], [-0.1,0.1], [0,0.1])).
      Vec3 w = r.position + Vec3{0.01 * sym(rng), 0.01 * sym(rng), 0.01 * sym(rng)};
      for (const PositionStep& st : tube.steps) {
        const double dt = st.t1 - st.t0;
        const Vec3 v{unit(rng) * r.command.x + 0.1 * sym(rng), 0.4 * sym(rng) * r.command.y + 0.1 * sym(rng),
                     0.4 * sym(rng) * r.command.z + 0.1 * unit(rng)};
        const Vec3 mid = w + 0.5 * dt * v;
        w += dt * v;
        ASSERT_TRUE(box_contains(st.over_step, mid)) << "trial " << trial;
        ASSERT_TRUE(box_contains(st.at_end, w)) << "trial " << trial;
      }
    }
  }
}

TEST(NodeCore, AnObstacleAheadRaisesTheAlarmAndHolds) {
  Scene scene = open_arena();
  scene.obstacles.push_back({"wall", {{0.6, -1, 0}, {0.8, 1, 3}}, std::nullopt});
  NodeCore core(straight_plan(), predictor(scene, 1.0));
  const auto step = core.on_pose(0.0, {0.3, 0, 1});  // 0.3 m from the inflated wall
  ASSERT_TRUE(step.has_value());
  EXPECT_TRUE(step->alarm);
  EXPECT_TRUE(step->tube.collision.possible);
  EXPECT_EQ(step->tube.collision.obstacle, "wall");
  ASSERT_TRUE(step->command.has_value());
  EXPECT_EQ(*step->command, (Vec3{0, 0, 0}));
  EXPECT_NE(step->verdict.find("verdict=collision-possible obstacle=wall"), std::string::npos) << step->verdict;
  EXPECT_NE(step->verdict.find("command=hold-on-alarm"), std::string::npos);

  NodeSettings go_on = straight_plan();
  go_on.hold_on_alarm = false;
  NodeCore core2(go_on, predictor(scene, 1.0));
  const auto s2 = core2.on_pose(0.0, {0.3, 0, 1});
  ASSERT_TRUE(s2 && s2->command);
  EXPECT_GT(s2->command->x, 0.0);  // the PI command, alarm or not
}

TEST(NodeCore, MonitorOnlyUsesTheOtherControllersCommand) {
  const Scene scene = open_arena();
  NodeSettings ns = straight_plan();
  ns.mode = NodeMode::kMonitorOnly;
  NodeCore core(ns, predictor(scene));
  auto s = core.on_pose(0.0, {0, 0, 1});
  ASSERT_TRUE(s.has_value());
  EXPECT_FALSE(s->command.has_value());
  EXPECT_NE(s->verdict.find("verdict=no-command"), std::string::npos);
  core.on_external_command({0.5, 0, 0});
  s = core.on_pose(0.1, {0, 0, 1});
  ASSERT_TRUE(s.has_value());
  EXPECT_FALSE(s->command.has_value());
  EXPECT_NE(s->verdict.find("verdict=safe"), std::string::npos) << s->verdict;
  // The tube moves along +x only as far as alpha_x = [0,1] times 0.5 allows.
  const auto& end = s->tube.steps.back().at_end;
  EXPECT_LE(end[0].ub(), 0.0 + 0.01 + 1.0 * (0.5 * 1.0 + 0.1) + 1e-9);
  EXPECT_GE(end[0].ub(), 0.5);
}

TEST(NodeCore, SettingsAreChecked) {
  const Scene scene = open_arena();
  EXPECT_THROW(parse_node_mode("fly"), SettingError);
  NodeSettings empty;
  EXPECT_THROW(NodeCore(empty, predictor(scene)), SettingError);
  EXPECT_THROW(NodeCore(straight_plan(), nullptr), SettingError);
  HeldCommandSettings bad;
  bad.horizon_s = 0.0;
  EXPECT_THROW(HeldCommandPredictor(paper_model(), scene, bad), SettingError);
}

TEST(NodeFacade, LoadsTheBuiltInSceneAndAGivenPlan) {
  NodeFacadeSettings s;
  s.waypoints = {0.0, 0.0, 1.0, 0.5, 0.0, 1.0};
  s.horizon = 0.5;
  NodeFacade f(s);
  EXPECT_FALSE(f.monitor_only());
  EXPECT_EQ(f.plan().size(), 2u);
  EXPECT_GE(f.scene_boxes().size(), 2u);  // obstacles + the arena
  NodeFacadeStep step;
  ASSERT_TRUE(f.on_pose(0.0, {0.0, 0.0, 1.0}, true, &step));
  EXPECT_TRUE(step.has_command);
  EXPECT_EQ(step.boxes.size(), 50u);  // 0.5 s at the 100 Hz default control rate
  s.waypoints = {1.0, 2.0};
  EXPECT_THROW(NodeFacade{s}, SettingError);
}

}  // namespace
}  // namespace tubewatch::rosbridge
