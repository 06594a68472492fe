#pragma once
// RRT*: the paper's Algorithm 2 (Karaman & Frazzoli, "Sampling-based
// algorithms for optimal motion planning", IJRR 2011; RRT from LaValle 1998).
// After steering to x_new: the neighbours within r = min(gamma (log n / n)^(1/3),
// eta) (a GridPointIndex radius query), the parent that minimises cost-to-come among
// those with a free segment, then rewiring of every neighbour that gets cheaper
// through x_new, with the new costs propagated to the rewired subtrees (so every
// vertex's cost is always the length of its tree path). Vertex costs only
// decrease, hence the best solution cost never increases with iterations.
// Two additions that only ever lower costs (PlannerSettings::goal_bias and
// path_reconnect_period): a goal drawn again once it is a vertex re-chooses the
// goal vertex's parent among its neighbours, and every 100 iterations each
// vertex of the best path does the same. Optional informed sampling once a
// solution exists (PlannerSettings). Nearest and radius queries: GridPointIndex
// (a uniform grid over the arena, cells of the final radius; a linear scan while
// the tree has at most 128 vertices).
#include "tubewatch/planning/planner.hpp"

namespace tubewatch {

class RrtStar final : public Planner {
 public:
  using Planner::plan;
  PlanResult plan(const CollisionChecker& checker, Vec3 start, Vec3 goal,
                  const PlannerSettings& settings, const PlanObserver& observer = {}) const override;
  std::string name() const override { return "rrtstar"; }
};

}  // namespace tubewatch
