#pragma once
// The planners' one small interface (OMPL-style): settings with documented
// defaults, a result with the path and the tree, and `Planner::plan`.
// Implementations: Rrt (rrt.hpp, the paper's Algorithm 1) and RrtStar
// (rrt_star.hpp, Algorithm 2). make_planner("rrt" | "rrtstar") picks one.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "tubewatch/geometry/collision_checker.hpp"
#include "tubewatch/geometry/vec3.hpp"
#include "tubewatch/scene/scene.hpp"

namespace tubewatch {

struct PlannerSettings {
  /// eta: the longest edge added per iteration (m). 0.5 m: a sixth of the
  /// U2IS arena's width, a step the authors' OMPL comparison (issue 4) also
  /// uses; the paper's code took smaller steps (about 0.1 m, trajectory.txt),
  /// which makes denser trees and slower growth for the same budget.
  double step = 0.5;
  /// gamma of RRT*'s radius min(gamma (log n / n)^(1/3), eta). <= 0: automatic,
  /// 1.1 times Karaman & Frazzoli's bound (2 (1 + 1/d))^(1/d) (mu(X) / zeta_d)^(1/d)
  /// with d = 3, mu(X) the arena volume, zeta_3 = 4 pi / 3 (the same rule and
  /// factor as OMPL's RRTstar, so both search the same neighbourhoods). With
  /// informed sampling and a solution of cost c, mu is the smaller of the arena
  /// volume and the informed spheroid's (Gammell et al. 2014, as OMPL's
  /// InformedRRTstar): the samples then fill that set, and the arena's measure
  /// would make neighbourhoods needlessly crowded.
  double gamma = 0.0;
  /// Rate at which the goal itself is taken as the random sample (paper III-A).
  /// RRT*: once the goal is a vertex, drawing it again makes the goal vertex
  /// choose again its cheapest parent among its current neighbours (OMPL's
  /// RRTstar does the same by adding a duplicate goal state), instead of a
  /// wasted sample.
  double goal_bias = 0.05;
  /// Iterations (samples drawn). RRT stops at its first solution when
  /// stop_at_first_solution; RRT* uses the whole budget.
  std::size_t max_iterations = 5000;
  /// Wall-clock budget (s); infinity = none. With a binding budget the result
  /// depends on the machine's speed (the seed alone no longer fixes it).
  double time_budget_s = std::numeric_limits<double>::infinity();
  /// Seed of the std::mt19937_64 that draws every sample.
  std::uint64_t seed = 1;
  /// A vertex within this distance of the goal reaches it (m); the goal itself
  /// is then appended when the last segment is free, so paths end exactly at the
  /// goal in practice. 0.1 m: inside the controller's 0.18 m final reach margin.
  double goal_tolerance = 0.1;
  /// RRT: stop at the first vertex that reaches the goal (the paper's driver).
  bool stop_at_first_solution = true;
  /// RRT*: once a solution of cost c exists, draw samples (other than the goal
  /// bias) in the prolate spheroid of points whose start + goal distance is
  /// below c (Gammell et al., Informed RRT*, IROS 2014), clipped to the arena.
  bool informed_sampling = true;
  /// RRT*: every this many iterations once a solution exists (at iterations
  /// that are multiples of it, so that a run of N iterations is the first N of
  /// a longer one with the same seed), each vertex of the best path, from the start side, chooses again
  /// its cheapest parent with a free segment among its current neighbours
  /// (radius as above). Rewiring lowers the costs in x_new's neighbours'
  /// subtrees but never tells the vertices beside them, so a path vertex can keep
  /// a parent that has become the dearer choice. 100: about one radius query per
  /// path vertex per 100 iterations (a few per cent of the time), which lowers
  /// the median cost on the wall-gap world by 1 to 2 % at 1k-20k iterations
  /// (BM_OmplCostOn40Seeds). 0: never. Costs only decrease.
  std::size_t path_reconnect_period = 100;
};

/// Called at every iteration with the iteration count (1-based) and the best
/// solution cost so far (+infinity before the first). Used for progress output
/// and by tests; keep it cheap.
using PlanObserver = std::function<void(std::size_t iteration, double best_cost)>;

struct PlanResult {
  bool success = false;          ///< a path from start to (within tolerance of) goal
  std::vector<Vec3> path;        ///< start ... goal; every segment collision-free
  double cost = std::numeric_limits<double>::infinity();  ///< path length (m)
  std::size_t iterations = 0;    ///< iterations run
  std::size_t vertices = 0;      ///< tree size at the end
  double time_s = 0.0;           ///< wall time of plan()
  std::vector<Vec3> tree_nodes;  ///< tree vertices (for figures)
  std::vector<int> tree_parents; ///< parent index per vertex, -1 for the root
};

class Planner {
 public:
  virtual ~Planner() = default;
  /// Plans from `start` to `goal` in `checker`'s free space with `settings`.
  /// Throws SettingError on a bad setting (step <= 0, goal_bias outside [0, 1],
  /// negative tolerance) and InputError when start or goal is not free. An
  /// unreached goal is not an error: success = false.
  virtual PlanResult plan(const CollisionChecker& checker, Vec3 start, Vec3 goal,
                          const PlannerSettings& settings, const PlanObserver& observer = {}) const = 0;
  /// "rrt" or "rrtstar".
  virtual std::string name() const = 0;

  /// Convenience: plan in a Scene (its inflated obstacles, start and goal).
  PlanResult plan(const Scene& scene, const PlannerSettings& settings,
                  const PlanObserver& observer = {}) const;
};

/// "rrt" -> Rrt, "rrtstar" (or "rrt*") -> RrtStar; SettingError otherwise.
std::unique_ptr<Planner> make_planner(const std::string& name);

/// The automatic gamma of PlannerSettings::gamma for an arena (see there).
double default_rrt_star_gamma(const AlignedBox& arena);

/// 1.1 (2 (1 + 1/3))^(1/3) (volume / (4 pi / 3))^(1/3): the automatic gamma for
/// a search set of the given volume (m^3).
double rrt_star_gamma_for_volume(double volume);

}  // namespace tubewatch
