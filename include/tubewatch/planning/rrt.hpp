#pragma once
// RRT: the paper's Algorithm 1 (LaValle, "Rapidly-exploring random trees: a
// new tool for path planning", TR 98-11, 1998; as stated in Karaman & Frazzoli,
// "Sampling-based algorithms for optimal motion planning", IJRR 2011), with the
// paper's goal bias. Each iteration: sample (the goal at rate goal_bias, else
// uniform in the arena), nearest vertex (GridPointIndex), steer by at most eta, add
// the edge when the exact segment check says it is free.
#include "tubewatch/planning/planner.hpp"

namespace tubewatch {

class Rrt final : public Planner {
 public:
  using Planner::plan;
  PlanResult plan(const CollisionChecker& checker, Vec3 start, Vec3 goal,
                  const PlannerSettings& settings, const PlanObserver& observer = {}) const override;
  std::string name() const override { return "rrt"; }
};

}  // namespace tubewatch
