// RRT and RRT* tree growth (rrt.hpp, rrt_star.hpp). One loop for both: RRT*
// adds the choice of parent among the neighbours and the rewiring.
#include "tree_growth.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "tubewatch/core/error.hpp"
#include "tubewatch/planning/path_postprocess.hpp"
#include "tubewatch/planning/grid_point_index.hpp"

namespace tubewatch::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check_settings(const PlannerSettings& s) {
  if (!(s.step > 0) || !std::isfinite(s.step)) throw SettingError("planner: step must be > 0 and finite");
  if (!(s.goal_bias >= 0 && s.goal_bias <= 1)) throw SettingError("planner: goal_bias must be in [0, 1]");
  if (!(s.goal_tolerance >= 0) || !std::isfinite(s.goal_tolerance)) {
    throw SettingError("planner: goal_tolerance must be >= 0 and finite");
  }
  if (!(s.time_budget_s > 0)) throw SettingError("planner: time_budget_s must be > 0");
  if (std::isnan(s.gamma) || std::isinf(s.gamma)) throw SettingError("planner: gamma must be finite");
}

// Draws the random samples: the goal at rate goal_bias, else uniform in the
// arena, or (informed) uniform in the prolate spheroid {x : |x - start| +
// |x - goal| <= c_best} intersected with the arena (Gammell et al. 2014).
class Sampler {
 public:
  Sampler(const AlignedBox& arena, Vec3 start, Vec3 goal, const PlannerSettings& s)
      : arena_(arena), start_(start), goal_(goal), bias_(s.goal_bias), rng_(s.seed) {
    c_min_ = distance(start, goal);
    if (c_min_ > 0) {
      // Orthonormal frame whose first axis is start -> goal.
      e1_ = (goal - start) / c_min_;
      const Vec3 helper = std::fabs(e1_.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
      e2_ = helper - dot(helper, e1_) * e1_;
      e2_ = e2_ / norm(e2_);
      e3_ = {e1_.y * e2_.z - e1_.z * e2_.y, e1_.z * e2_.x - e1_.x * e2_.z, e1_.x * e2_.y - e1_.y * e2_.x};
    }
  }

  Vec3 sample(double c_best, bool informed) {
    if (unit_(rng_) < bias_) return goal_;
    if (informed && c_min_ > 0 && c_best < kInf && c_best > c_min_) {
      // Uniform in spheroid ∩ arena by rejection from the smaller of the two
      // (both give the same distribution; the smaller one wastes fewer draws).
      const double a = c_best / 2;
      const double b = std::sqrt(c_best * c_best - c_min_ * c_min_) / 2;
      const double spheroid_volume = 4.0 / 3.0 * 3.141592653589793 * a * b * b;
      const Vec3 sz = arena_.size();
      const bool from_spheroid = spheroid_volume < sz.x * sz.y * sz.z;
      for (int attempt = 0; attempt < 64; ++attempt) {
        if (from_spheroid) {
          const Vec3 p = in_spheroid(a, b);
          if (arena_.contains(p)) return p;
        } else {
          const Vec3 p = in_arena();
          if (distance(p, start_) + distance(p, goal_) <= c_best) return p;
        }
      }
    }
    return in_arena();
  }

 private:
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit_(rng_); }
  Vec3 in_arena() {
    return {uniform(arena_.min.x, arena_.max.x), uniform(arena_.min.y, arena_.max.y),
            uniform(arena_.min.z, arena_.max.z)};
  }

  // Uniform in the spheroid of semi-axes a (along start -> goal), b, b.
  Vec3 in_spheroid(double a, double b) {
    // Uniform in the unit ball: a normal direction, radius u^(1/3).
    Vec3 g{normal_(rng_), normal_(rng_), normal_(rng_)};
    const double n = norm(g);
    if (n == 0) g = {1, 0, 0};
    const double r = std::cbrt(unit_(rng_));
    g = (n == 0 ? g : g / n) * r;
    const Vec3 centre = (start_ + goal_) / 2;
    return centre + (a * g.x) * e1_ + (b * g.y) * e2_ + (b * g.z) * e3_;
  }

  AlignedBox arena_;
  Vec3 start_, goal_;
  double bias_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::normal_distribution<double> normal_{0.0, 1.0};
  double c_min_ = 0;
  Vec3 e1_, e2_, e3_;
};

struct GoalVertex {
  std::size_t v;
  double tail;  // length of the appended segment v -> goal (0 when not appended)
};

}  // namespace

PlanResult grow_tree(const CollisionChecker& checker, Vec3 start, Vec3 goal,
                     const PlannerSettings& s, const PlanObserver& observer, bool optimal) {
  check_settings(s);
  if (!checker.is_free(start)) throw InputError({"", 0, "start"}, "start is not free (outside the arena or in an inflated obstacle)");
  if (!checker.is_free(goal)) throw InputError({"", 0, "goal"}, "goal is not free (outside the arena or in an inflated obstacle)");
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };

  double gamma = s.gamma > 0 ? s.gamma : default_rrt_star_gamma(checker.arena());
  const Vec3 arena_size = checker.arena().size();
  const double arena_volume = arena_size.x * arena_size.y * arena_size.z;
  const double c_min = distance(start, goal);
  double gamma_cost = kInf;  // the solution cost gamma was last computed for
  // At most one vertex per iteration; reserve up to 2^16 (storage grows beyond).
  const std::size_t cap = std::min<std::size_t>(s.max_iterations + 1, std::size_t{1} << 16);
  // Cells of the side of the radius the tree will query once it holds `cap`
  // vertices (never above the step): the radius only shrinks as the tree grows,
  // so a query scans the 3^3 cells around it at the end and a few more before,
  // when the cells hold fewer points (grid_point_index.hpp; a cell of the step
  // in a small arena held ~80 points a cell at 20k vertices).
  const double cap_n = static_cast<double>(cap + 1);
  GridPointIndex index(checker.arena(), std::min(s.step, gamma * std::cbrt(std::log(cap_n) / cap_n)), cap);
  std::vector<int> parent;
  std::vector<double> cost, edge_len;
  // Children as intrusive singly linked lists (first child, next sibling): no
  // allocation per vertex, unlike a vector of child vectors.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> first_child, next_sibling;
  parent.reserve(cap);
  cost.reserve(cap);
  edge_len.reserve(cap);
  first_child.reserve(cap);
  next_sibling.reserve(cap);
  const auto link_child = [&](std::size_t par, std::uint32_t v) {
    next_sibling[v] = first_child[par];
    first_child[par] = v;
  };
  const auto unlink_child = [&](std::size_t par, std::uint32_t v) {
    std::uint32_t* at = &first_child[par];
    while (*at != v) at = &next_sibling[*at];  // v is a child of par
    *at = next_sibling[v];
  };

  std::vector<GoalVertex> goal_vertices;
  const auto add_vertex = [&](Vec3 p, int par, double len) {
    const std::size_t v = index.add(p);
    parent.push_back(par);
    edge_len.push_back(len);
    cost.push_back(par < 0 ? 0.0 : cost[static_cast<std::size_t>(par)] + len);
    first_child.push_back(kNone);
    next_sibling.push_back(kNone);
    if (par >= 0) link_child(static_cast<std::size_t>(par), static_cast<std::uint32_t>(v));
    const double dg = distance(p, goal);
    if (dg <= s.goal_tolerance) {
      // End exactly at the goal when the last segment is free; else at p.
      const bool append = dg > 0 && checker.is_free(p, goal);
      goal_vertices.push_back({v, append ? dg : 0.0});
    }
    return v;
  };
  add_vertex(start, -1, 0.0);

  const auto best_solution = [&](std::size_t* which) {
    double best = kInf;
    for (std::size_t i = 0; i < goal_vertices.size(); ++i) {
      const double c = cost[goal_vertices[i].v] + goal_vertices[i].tail;
      if (c < best) {
        best = c;
        if (which) *which = i;
      }
    }
    return best;
  };

  Sampler sampler(checker.arena(), start, goal, s);
  std::vector<std::pair<std::size_t, double>> near;
  struct Candidate {
    std::size_t v;
    double d, c;        // distance to x_new, cost through v
    signed char free;   // -1 unknown, 0 blocked, 1 free
  };
  std::vector<Candidate> cands;
  std::vector<std::uint32_t> stack;
  // Near(V, x, min(gamma (log n / n)^(1/d), eta)), n = card(V) + 1 as in OMPL.
  const auto radius = [&] {
    const double n = static_cast<double>(index.size() + 1);
    return std::min(gamma * std::cbrt(std::log(n) / n), s.step);
  };
  // Makes `par` the parent of v over an edge of length len, and propagates the
  // new cost-to-come to v's whole subtree. Callers only call it when
  // cost[par] + len < cost[v]: then par is not in v's subtree (every vertex
  // there costs at least cost[v], floating-point sums of non-negative terms
  // being monotone), so the result is still a tree.
  const auto reparent = [&](std::size_t v, std::size_t par, double len) {
    unlink_child(static_cast<std::size_t>(parent[v]), static_cast<std::uint32_t>(v));
    parent[v] = static_cast<int>(par);
    edge_len[v] = len;
    link_child(par, static_cast<std::uint32_t>(v));
    stack.assign(1, static_cast<std::uint32_t>(v));
    while (!stack.empty()) {
      const std::uint32_t w = stack.back();
      stack.pop_back();
      cost[w] = cost[static_cast<std::size_t>(parent[w])] + edge_len[w];
      for (std::uint32_t ch = first_child[w]; ch != kNone; ch = next_sibling[ch]) stack.push_back(ch);
    }
  };

  // The cheapest parent with a free segment for the existing vertex g among
  // its neighbours, when cheaper than its current one (then rewired).
  const auto reconnect = [&](std::size_t g) {
    const Vec3 x = index.point(g);
    index.within(x, radius(), near);
    cands.clear();
    for (const auto& [v, d2] : near) {
      const double dv = std::sqrt(d2);
      if (dv == 0) continue;
      const double c = cost[v] + dv;
      if (c < cost[g]) cands.push_back({v, dv, c, -1});
    }
    std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) {
      return a.c < b.c || (a.c == b.c && a.v < b.v);
    });
    for (const Candidate& c : cands) {
      if (checker.is_free(index.point(c.v), x)) {
        reparent(g, c.v, c.d);
        return;
      }
    }
  };

  std::vector<std::size_t> path_vertices;
  PlanResult result;
  double best = best_solution(nullptr);
  std::size_t it = 0;
  while (it < s.max_iterations) {
    if ((it & 31) == 0 && std::isfinite(s.time_budget_s) && elapsed() > s.time_budget_s) break;
    ++it;
    const Vec3 x_rand = sampler.sample(best, optimal && s.informed_sampling);
    const std::size_t nearest = index.nearest(x_rand);
    const Vec3 x_near = index.point(nearest);
    const double d = distance(x_near, x_rand);
    if (d > 0) {
      const Vec3 x_new = d > s.step ? x_near + (x_rand - x_near) * (s.step / d) : x_rand;
      const double d_new = distance(x_near, x_new);
      if (d_new > 0 && checker.is_free(x_near, x_new)) {
        if (!optimal) {
          add_vertex(x_new, static_cast<int>(nearest), d_new);
        } else {
          if (s.gamma <= 0 && s.informed_sampling && best < gamma_cost && best > c_min) {
            // Automatic gamma over the informed set (see PlannerSettings::gamma).
            const double a = best / 2, b = std::sqrt(best * best - c_min * c_min) / 2;
            const double spheroid = 4.0 / 3.0 * 3.141592653589793 * a * b * b;
            gamma = rrt_star_gamma_for_volume(std::min(arena_volume, spheroid));
            gamma_cost = best;
          }
          index.within(x_new, radius(), near);
          cands.clear();
          bool has_nearest = false;
          for (const auto& [v, d2] : near) {
            const double dv = std::sqrt(d2);
            if (dv == 0) continue;  // a duplicate point cannot be a parent
            const bool is_nearest = v == nearest;
            has_nearest |= is_nearest;
            cands.push_back({v, dv, cost[v] + dv, static_cast<signed char>(is_nearest ? 1 : -1)});
          }
          // The nearest vertex is always a valid parent (its edge was checked).
          if (!has_nearest) cands.push_back({nearest, d_new, cost[nearest] + d_new, 1});
          // First For loop: the cheapest parent with a free segment; checks in
          // order of cost so that most candidates are never checked.
          std::sort(cands.begin(), cands.end(), [](const Candidate& a, const Candidate& b) {
            return a.c < b.c || (a.c == b.c && a.v < b.v);
          });
          std::size_t chosen = cands.size();
          for (std::size_t k = 0; k < cands.size(); ++k) {
            if (cands[k].free < 0) cands[k].free = checker.is_free(index.point(cands[k].v), x_new) ? 1 : 0;
            if (cands[k].free == 1) {
              chosen = k;
              break;
            }
          }
          const std::size_t v_new = add_vertex(x_new, static_cast<int>(cands[chosen].v), cands[chosen].d);
          // Second For loop: rewire neighbours that get cheaper through x_new.
          for (std::size_t k = 0; k < cands.size(); ++k) {
            if (k == chosen) continue;
            Candidate& c = cands[k];
            const double through = cost[v_new] + c.d;
            if (!(through < cost[c.v])) continue;
            if (c.free < 0) c.free = checker.is_free(index.point(c.v), x_new) ? 1 : 0;
            if (c.free != 1) continue;
            // An ancestor of x_new never passes the test above (costs grow
            // along tree paths), so this keeps a tree.
            reparent(c.v, v_new, c.d);
          }
        }
        best = best_solution(nullptr);
      }
    } else if (optimal && x_rand == goal && best < kInf) {
      // The goal drawn again (goal bias) once it is a vertex: x_near is the goal
      // vertex itself. Choose its parent again among its current neighbours:
      // their costs may have dropped by rewiring since the goal was connected,
      // and a rewire only ever looks at the new vertex's neighbourhood. (OMPL's
      // RRTstar gets the same effect by adding the goal again as a duplicate
      // state, which picks the cheapest parent.) Costs only decrease.
      reconnect(nearest);
      best = best_solution(nullptr);
    }
    if (optimal && best < kInf && s.path_reconnect_period > 0 && it % s.path_reconnect_period == 0) {
      // Path reconnection: each vertex of the best path, from the start
      // side to the goal, chooses again its cheapest parent among its current
      // neighbours. Rewiring lowers the costs of x_new's neighbours' subtrees but
      // never tells the vertices beside them, so a path vertex may keep a parent
      // that has become the dearer choice; this catches those along the one path
      // that matters, for about one radius query per path vertex every
      // path_reconnect_period iterations. Costs only decrease.
      std::size_t which = 0;
      (void)best_solution(&which);
      path_vertices.clear();
      for (int v = static_cast<int>(goal_vertices[which].v); v > 0; v = parent[static_cast<std::size_t>(v)]) {
        path_vertices.push_back(static_cast<std::size_t>(v));
      }
      for (auto v = path_vertices.rbegin(); v != path_vertices.rend(); ++v) reconnect(*v);
      best = best_solution(nullptr);
    }
    if (observer) observer(it, best);
    if (!optimal && s.stop_at_first_solution && best < kInf) break;
  }

  std::size_t which = 0;
  best = best_solution(&which);
  result.iterations = it;
  result.vertices = index.size();
  result.tree_nodes.reserve(index.size());
  for (std::size_t v = 0; v < index.size(); ++v) result.tree_nodes.push_back(index.point(v));
  result.tree_parents = parent;
  if (best < kInf) {
    result.success = true;
    for (int v = static_cast<int>(goal_vertices[which].v); v >= 0; v = parent[static_cast<std::size_t>(v)]) {
      result.path.push_back(index.point(static_cast<std::size_t>(v)));
    }
    std::reverse(result.path.begin(), result.path.end());
    if (goal_vertices[which].tail > 0) result.path.push_back(goal);
    result.cost = path_length(result.path);
  }
  result.time_s = elapsed();
  return result;
}

}  // namespace tubewatch::detail
