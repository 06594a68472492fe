// Planning benchmarks: tubewatch's RRT / RRT* alone, and against OMPL's RRT*
// (Debian libompl-dev 1.5.2, bench only) on the same worlds with the same
// step (0.5), goal bias (0.05), iteration budgets (1k, 5k, 20k) and an exact
// motion validator (our slab test), 10 seeds each: median wall time and path
// cost of both and their ratios, as counters of
//   tubewatch_bench --benchmark_filter=PlanningVsOmpl
// (tw_* = tubewatch, ompl_*; time_ratio = ompl / tubewatch, > 1 means we are
// faster; cost_ratio = tubewatch / ompl, <= 1 means our paths are no longer).
// Costs are lengths from the start to the goal itself (OMPL's path gets its
// last step to the goal added). OMPL's RRT* runs with a radius neighbourhood (setKNearest(false)), the same
// rewire factor 1.1 as our automatic gamma, no pruning, no informed sampling.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "tubewatch/planning/path_postprocess.hpp"
#include "tubewatch/planning/planner.hpp"
#include "tubewatch/planning/grid_point_index.hpp"
#include "tubewatch/planning/point_index.hpp"
#include "tubewatch/planning/rrt_star.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_checker.hpp"

#ifdef TUBEWATCH_HAVE_OMPL
#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#endif

#include <chrono>
#include <functional>
#include <limits>
#include <ctime>

namespace {

using namespace tubewatch;

constexpr int kSeeds = 10;      // BM_PlanningVsOmpl
constexpr int kManySeeds = 40;  // BM_OmplCostOn40Seeds (costs only)

Scene world(int id) { return id == 0 ? u2is_scene() : wall_gap_scene(); }
const char* world_name(int id) { return id == 0 ? "u2is" : "wall-gap"; }

PlannerSettings comparison_settings(std::size_t iterations, std::uint64_t seed) {
  PlannerSettings s;
  s.step = 0.5;
  s.goal_bias = 0.05;
  s.max_iterations = iterations;
  s.seed = seed;
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

struct Runs {
  std::vector<double> time_s, cpu_s, cost, shortcut_cost;
  int failures = 0;
};

// CPU time of this thread: on a shared, loaded machine the wall time of a
// single-threaded run also counts the time other processes held the core.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Runs run_tubewatch(const Scene& scene, std::size_t iterations, bool informed, int seeds = kSeeds) {
  Runs r;
  const CollisionChecker checker = make_collision_checker(scene);
  const RrtStar planner;
  for (int k = 0; k < seeds; ++k) {
    PlannerSettings s = comparison_settings(iterations, 1000 + static_cast<std::uint64_t>(k));
    s.informed_sampling = informed;
    const double c0 = thread_cpu_s();
    const PlanResult res = planner.plan(checker, scene.start, scene.goal, s);
    r.cpu_s.push_back(thread_cpu_s() - c0);
    r.time_s.push_back(res.time_s);
    if (res.success) {
      r.cost.push_back(res.cost);
      r.shortcut_cost.push_back(path_length(shortcut_path(res.path, checker)));
    } else {
      ++r.failures;
    }
  }
  return r;
}

void BM_RrtStar(benchmark::State& state) {
  const Scene scene = world(static_cast<int>(state.range(0)));
  const CollisionChecker checker = make_collision_checker(scene);
  std::uint64_t seed = 1;
  double cost = 0;
  for (auto _ : state) {
    const PlanResult r = RrtStar().plan(checker, scene.start, scene.goal,
                                        comparison_settings(static_cast<std::size_t>(state.range(1)), seed++));
    cost = r.cost;
    benchmark::DoNotOptimize(cost);
  }
  state.counters["cost_m"] = cost;
  state.SetLabel(world_name(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_RrtStar)->ArgsProduct({{0, 1}, {1000, 5000, 20000}})->Unit(benchmark::kMillisecond);

void BM_Rrt(benchmark::State& state) {
  const Scene scene = world(static_cast<int>(state.range(0)));
  const CollisionChecker checker = make_collision_checker(scene);
  const auto rrt = make_planner("rrt");
  std::uint64_t seed = 1;
  for (auto _ : state) {
    const PlanResult r = rrt->plan(checker, scene.start, scene.goal, comparison_settings(20000, seed++));
    benchmark::DoNotOptimize(r.cost);
  }
  state.SetLabel(world_name(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_Rrt)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// RRT* and string pulling (tighten_path) on the wall-gap world against its
// optimum, 19.53 m (../shared/anchors/ompl/README.md): seeds 1..5, the median
// cost, the worst ratio to the optimum and the median time of plan + tighten
// (issue 17: within 2 % in at most 0.1 s of one core).
void BM_RrtStarTightened(benchmark::State& state) {
  const Scene scene = wall_gap_scene();
  const CollisionChecker checker = make_collision_checker(scene);
  const auto iterations = static_cast<std::size_t>(state.range(0));
  std::vector<double> costs, times;
  for (auto _ : state) {
    costs.clear();
    times.clear();
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const auto t0 = std::chrono::steady_clock::now();
      const PlanResult r = RrtStar().plan(checker, scene.start, scene.goal, comparison_settings(iterations, seed));
      const std::vector<Vec3> p = r.success ? tighten_path(r.path, checker) : std::vector<Vec3>{};
      times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      costs.push_back(r.success ? path_length(p) : std::numeric_limits<double>::infinity());
    }
  }
  state.counters["cost_m"] = median(costs);
  state.counters["worst_to_optimum"] = *std::max_element(costs.begin(), costs.end()) / 19.53;
  state.counters["time_ms"] = 1e3 * median(times);
  state.SetLabel("wall-gap, seeds 1..5, medians");
}
BENCHMARK(BM_RrtStarTightened)->Arg(5000)->Arg(10000)->Arg(20000)->Unit(benchmark::kMillisecond);

// n uniform points in the wall-gap world's box, each after one nearest query
// and one radius query of 0.5 m at it: the planners' mix on any index.
template <class Index>
void run_index_mix(benchmark::State& state, std::size_t n, const std::function<Index()>& make) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(0, 10), uz(0, 3);
  std::vector<Vec3> qs(n);
  for (Vec3& q : qs) q = {ux(rng), ux(rng), uz(rng)};
  std::vector<std::pair<std::size_t, double>> near;
  for (auto _ : state) {
    Index index = make();
    index.add({5, 5, 1.5});
    std::size_t sink = 0;
    for (const Vec3& q : qs) {
      sink += index.nearest(q);
      index.within(q, 0.5, near);
      sink += near.size();
      index.add(q);
    }
    benchmark::DoNotOptimize(sink);
  }
}

// The crossover of PointIndex's linear batch (point_index.hpp): n rounds of the
// planners' mix (one nearest query, one radius query of 0.5 m, one insertion)
// with uniform points in the wall-gap world's 10 x 10 x 3 m box, for linear
// batches of 1 (every point in nanoflann's dynamic k-d tree at once), 32, 128,
// 512 and "all" (a pure linear scan, which loses at scale).
void BM_PointIndex(benchmark::State& state) {
  const auto batch = static_cast<std::size_t>(state.range(0));
  const auto n = static_cast<std::size_t>(state.range(1));
  run_index_mix<PointIndex>(state, n, [&] { return PointIndex(n + 1, batch); });
  state.SetLabel(batch >= n ? "linear scan only" : "linear batch " + std::to_string(batch));
}
BENCHMARK(BM_PointIndex)
    ->ArgsProduct({{1, 32, 128, 512, 1 << 30}, {1000, 5000, 20000}})
    ->Unit(benchmark::kMillisecond);

// The same mix on GridPointIndex (grid_point_index.hpp), the planners' index, with
// cells of 0.5 m (the step) over the same box: to compare with BM_PointIndex/128.
void BM_GridPointIndex(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  run_index_mix<GridPointIndex>(state, n, [&] { return GridPointIndex({{0, 0, 0}, {10, 10, 3}}, 0.5, n + 1); });
  state.SetLabel("grid, 0.5 m cells");
}
BENCHMARK(BM_GridPointIndex)->Arg(1000)->Arg(5000)->Arg(20000)->Unit(benchmark::kMillisecond);

#ifdef TUBEWATCH_HAVE_OMPL
namespace ob = ompl::base;
namespace og = ompl::geometric;

Vec3 to_vec(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

// OMPL's default DiscreteMotionValidator samples along the segment and lets
// paths cut box corners; this one is the exact slab test of CollisionChecker.
class ExactMotionValidator : public ob::MotionValidator {
 public:
  ExactMotionValidator(const ob::SpaceInformationPtr& si, const CollisionChecker& c) : ob::MotionValidator(si), c_(c) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = c_.is_free(to_vec(s1), to_vec(s2));
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    const bool ok = checkMotion(s1, s2);
    if (!ok) {  // conservative: no valid prefix claimed
      if (last.first) si_->copyState(last.first, s1);
      last.second = 0.0;
    }
    return ok;
  }

 private:
  const CollisionChecker& c_;
};

// OMPL's planners compared: RRT* with the settings of ours, and its own
// asymptotically optimal ones with their defaults (issue 17).
enum class OmplPlanner { kRrtStar, kInformedRrtStar, kBitStar };

// `iterations` > 0: that many iterations; else `seconds` of wall time.
Runs run_ompl(const Scene& scene, std::size_t iterations, int* invalid_paths, int seeds = kSeeds,
              OmplPlanner kind = OmplPlanner::kRrtStar, double seconds = 0.0) {
  Runs r;
  const CollisionChecker checker = make_collision_checker(scene);
  for (int k = 0; k < seeds; ++k) {
    auto space = std::make_shared<ob::RealVectorStateSpace>(3);
    // The same free space as ours: the arena shrunk by the arena margin (the
    // state space's bounds, hence also OMPL's sampling set and space measure).
    const AlignedBox arena = scene.planning_arena();
    ob::RealVectorBounds bounds(3);
    for (int i = 0; i < 3; ++i) {
      bounds.setLow(static_cast<unsigned>(i), arena.min[i]);
      bounds.setHigh(static_cast<unsigned>(i), arena.max[i]);
    }
    space->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([&checker](const ob::State* s) { return checker.is_free(to_vec(s)); });
    si->setMotionValidator(std::make_shared<ExactMotionValidator>(si, checker));
    si->setup();
    ob::ScopedState<ob::RealVectorStateSpace> start(space), goal(space);
    for (int i = 0; i < 3; ++i) {
      start[static_cast<unsigned>(i)] = scene.start[i];
      goal[static_cast<unsigned>(i)] = scene.goal[i];
    }
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, goal, PlannerSettings{}.goal_tolerance);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    ob::PlannerPtr planner;
    if (kind == OmplPlanner::kBitStar) {
      planner = std::make_shared<og::BITstar>(si);
    } else {
      auto rrt = kind == OmplPlanner::kInformedRrtStar ? std::make_shared<og::InformedRRTstar>(si)
                                                       : std::make_shared<og::RRTstar>(si);
      rrt->setRange(0.5);
      rrt->setGoalBias(0.05);
      rrt->setKNearest(false);
      planner = rrt;
    }
    planner->setProblemDefinition(pdef);
    planner->setup();
    // The iteration condition's conversion refers to the object: it must outlive solve().
    ob::IterationTerminationCondition itc(static_cast<unsigned>(iterations));
    const ob::PlannerTerminationCondition ptc =
        iterations > 0 ? ob::PlannerTerminationCondition(itc) : ob::timedPlannerTerminationCondition(seconds);
    const double c0 = thread_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerStatus status = planner->solve(ptc);
    r.cpu_s.push_back(thread_cpu_s() - c0);
    r.time_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution()) {
      const auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
      // OMPL's path ends at a vertex within the goal tolerance; ours ends at the
      // goal itself (PlannerSettings::goal_tolerance): add OMPL's last step to
      // the goal so both costs are lengths from start to goal.
      const Vec3 last = to_vec(path->getState(path->getStateCount() - 1));
      r.cost.push_back(path->length() + distance(last, scene.goal));
      for (std::size_t i = 1; i < path->getStateCount(); ++i) {
        if (!checker.is_free(to_vec(path->getState(i - 1)), to_vec(path->getState(i)))) {
          ++*invalid_paths;
          break;
        }
      }
    } else {
      ++r.failures;
    }
  }
  return r;
}

void BM_PlanningVsOmpl(benchmark::State& state) {
  static const bool quiet = [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(20261213);  // OMPL's global seed, once per process
    return true;
  }();
  (void)quiet;
  const int w = static_cast<int>(state.range(0));
  const auto iterations = static_cast<std::size_t>(state.range(1));
  const Scene scene = world(w);
  Runs tw, tw_plain, om;
  int invalid = 0;
  for (auto _ : state) {
    tw = run_tubewatch(scene, iterations, /*informed=*/true);
    tw_plain = run_tubewatch(scene, iterations, /*informed=*/false);
    om = run_ompl(scene, iterations, &invalid);
  }
  const double tt = median(tw.time_s), ot = median(om.time_s), tc = median(tw.cost), oc = median(om.cost);
  state.counters["tw_time_ms"] = 1e3 * tt;
  state.counters["ompl_time_ms"] = 1e3 * ot;
  state.counters["time_ratio"] = ot / tt;
  state.counters["tw_cpu_ms"] = 1e3 * median(tw.cpu_s);
  state.counters["ompl_cpu_ms"] = 1e3 * median(om.cpu_s);
  state.counters["cpu_ratio"] = median(om.cpu_s) / median(tw.cpu_s);
  state.counters["tw_cost_m"] = tc;
  state.counters["ompl_cost_m"] = oc;
  state.counters["cost_ratio"] = tc / oc;
  state.counters["tw_shortcut_cost_m"] = median(tw.shortcut_cost);  // after shortcut_path (not in cost_ratio)
  state.counters["tw_uninformed_cost_m"] = median(tw_plain.cost);
  state.counters["tw_uninformed_time_ms"] = 1e3 * median(tw_plain.time_s);
  state.counters["tw_uninformed_cpu_ms"] = 1e3 * median(tw_plain.cpu_s);
  state.counters["tw_fail"] = tw.failures;
  state.counters["ompl_fail"] = om.failures;
  state.counters["ompl_invalid"] = invalid;
  state.SetLabel(std::string(world_name(w)) + ", 10 seeds, medians");
}
BENCHMARK(BM_PlanningVsOmpl)
    ->ArgsProduct({{0, 1}, {1000, 5000, 20000}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// 0.1 s of one core on the wall-gap world, seeds 1..5, median costs and the worst
// against the optimum (19.53 m): our RRT* then tighten_path (the planner given
// 0.09 s, the rest left to the tightening, a few ms) beside OMPL's informed
// RRT* and BIT* given the whole 0.1 s (issue 17's target: within 2 %).
void BM_OptimalIn100ms(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const Scene scene = wall_gap_scene();
  const CollisionChecker checker = make_collision_checker(scene);
  std::vector<double> tw, tw_time;
  Runs inf, bit;
  int invalid = 0;
  for (auto _ : state) {
    tw.clear();
    tw_time.clear();
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      PlannerSettings s = comparison_settings(1000000, seed);
      s.time_budget_s = 0.09;
      const auto t0 = std::chrono::steady_clock::now();
      const PlanResult r = RrtStar().plan(checker, scene.start, scene.goal, s);
      tw.push_back(r.success ? path_length(tighten_path(r.path, checker)) : std::numeric_limits<double>::infinity());
      tw_time.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    inf = run_ompl(scene, 0, &invalid, 5, OmplPlanner::kInformedRrtStar, 0.1);
    bit = run_ompl(scene, 0, &invalid, 5, OmplPlanner::kBitStar, 0.1);
  }
  const auto worst = [](const std::vector<double>& c) { return c.empty() ? 0.0 : *std::max_element(c.begin(), c.end()) / 19.53; };
  state.counters["tw_cost_m"] = median(tw);
  state.counters["tw_worst_to_optimum"] = worst(tw);
  state.counters["tw_time_ms"] = 1e3 * median(tw_time);
  state.counters["informed_rrtstar_cost_m"] = median(inf.cost);
  state.counters["informed_rrtstar_worst_to_optimum"] = worst(inf.cost);
  state.counters["informed_rrtstar_fail"] = inf.failures;
  state.counters["bitstar_cost_m"] = median(bit.cost);
  state.counters["bitstar_worst_to_optimum"] = worst(bit.cost);
  state.counters["bitstar_fail"] = bit.failures;
  state.counters["ompl_invalid"] = invalid;
  state.SetLabel("wall-gap, 0.1 s, seeds 1..5, medians");
}
BENCHMARK(BM_OptimalIn100ms)->Iterations(1)->Unit(benchmark::kMillisecond);

// Median costs on 40 seeds (1000 ... 1039 for us; OMPL continues its global
// seed's stream), same settings as BM_PlanningVsOmpl; times are not reported.
void BM_OmplCostOn40Seeds(benchmark::State& state) {
  static const bool quiet = [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(20261213);
    return true;
  }();
  (void)quiet;
  const int w = static_cast<int>(state.range(0));
  const auto iterations = static_cast<std::size_t>(state.range(1));
  const Scene scene = world(w);
  Runs tw, om;
  int invalid = 0;
  for (auto _ : state) {
    tw = run_tubewatch(scene, iterations, /*informed=*/true, kManySeeds);
    om = run_ompl(scene, iterations, &invalid, kManySeeds);
  }
  state.counters["tw_cost_m"] = median(tw.cost);
  state.counters["ompl_cost_m"] = median(om.cost);
  state.counters["cost_ratio"] = median(tw.cost) / median(om.cost);
  state.counters["tw_fail"] = tw.failures;
  state.counters["ompl_fail"] = om.failures;
  state.counters["ompl_invalid"] = invalid;
  state.SetLabel(std::string(world_name(w)) + ", 40 seeds, medians");
}
BENCHMARK(BM_OmplCostOn40Seeds)
    ->ArgsProduct({{0, 1}, {1000, 5000, 20000}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
#endif

}  // namespace
