// The certifying tree (certifying_tree.hpp: the method and why it is sound).
#include "tubewatch/certification/certifying_tree.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <random>

#include "tubewatch/certification/certificate_stepper.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/geometry/collision_checker.hpp"
#include "tubewatch/scene/scene_checker.hpp"

namespace tubewatch {
namespace {

using Clock = std::chrono::steady_clock;

void validate(const CertifyingTreeSettings& s) {
  auto positive = [](double x, const char* name) {
    if (!(x > 0.0) || !std::isfinite(x)) throw SettingError(std::string("certifying tree: ") + name + " must be finite and > 0");
  };
  positive(s.step, "step");
  positive(s.radius, "radius");
  positive(s.goal_radius, "goal_radius");
  positive(s.max_edge_s, "max_edge_s");
  if (!(s.goal_bias >= 0.0 && s.goal_bias <= 1.0)) throw SettingError("certifying tree: goal_bias must be in [0, 1]");
  if (!(s.time_budget_s > 0.0)) throw SettingError("certifying tree: time_budget_s must be > 0");
  if (s.max_parent_tries == 0) throw SettingError("certifying tree: max_parent_tries must be >= 1");
}

// The part of a refusal's reason that names its kind: up to " at t =" (the
// obstacle or the arena), or the whole reason.
std::string kind_of(const std::string& reason) {
  const auto at = reason.find(" at t =");
  return at == std::string::npos ? reason : reason.substr(0, at);
}

struct Node {
  Vec3 p;
  int parent = -1;
  double cost = 0.0;  // length of the tree path root ... p
  // The tube of root ... p up to the first period at which every branch flies to
  // p; none for the root (its edges start the tube from the start set).
  std::optional<CertificateStepper> proof;
  std::vector<int> children;
  bool goal_tried = false;
  bool goal_connected = false;  // a certified connection to the goal
};

class Search {
 public:
  Search(const Scene& scene, const UncertainModel& model, const PiSettings& pi, const CertificateSettings& cs,
         const CertifyingTreeSettings& s)
      : scene_(scene), model_(model), pi_(pi), cs_caller_(cs), cs_(cs), s_(s), free_(make_collision_checker(scene)) {
    cs_.keep_boxes = false;  // the search needs verdicts, not boxes
  }

  CertifyingTreeResult run(const CertifyingTreeObserver& observer) {
    const auto wall0 = Clock::now();
    if (!free_.is_free(scene_.start)) {
      throw InputError({"", 0, "start"}, "start is not free (outside the arena or in an inflated obstacle)");
    }
    if (!free_.is_free(scene_.goal)) {
      throw InputError({"", 0, "goal"}, "goal is not free (outside the arena or in an inflated obstacle)");
    }
    nodes_.push_back(Node{scene_.start, -1, 0.0, std::nullopt, {}, false, false});
    const AlignedBox box = scene_.planning_arena();
    std::mt19937_64 rng(s_.seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    CertifyingTreeResult r;
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - wall0).count(); };
    // The goal straight from the start first: a free line may already be certified.
    if (free_.is_free(scene_.start, scene_.goal)) try_goal(0);
    for (r.iterations = 0; r.iterations < s_.max_iterations;) {
      if (s_.stop_at_first_solution && std::isfinite(best_)) break;
      if (elapsed() > s_.time_budget_s) break;
      ++r.iterations;
      const double pick = u01(rng);
      if (pick < s_.goal_bias) {
        goal_sample();
      } else {
        const Vec3 x{box.min.x + (box.max.x - box.min.x) * u01(rng), box.min.y + (box.max.y - box.min.y) * u01(rng),
                     box.min.z + (box.max.z - box.min.z) * u01(rng)};
        extend_towards(x);
      }
      if (observer) observer(r.iterations, best_);
    }
    finish(&r);
    r.time_s = elapsed();
    return r;
  }

 private:
  bool live(int n) const {
    const Node& node = nodes_[static_cast<std::size_t>(n)];
    return !std::isfinite(best_) || node.cost + distance(node.p, scene_.goal) < best_;
  }

  std::vector<Vec3> path_to(int n) const {
    std::vector<Vec3> path;
    for (int k = n; k >= 0; k = nodes_[static_cast<std::size_t>(k)].parent) path.push_back(nodes_[static_cast<std::size_t>(k)].p);
    std::reverse(path.begin(), path.end());
    return path;
  }

  void refused(const FlightCertificate& c) { refused(c.reason); }
  void refused(const std::string& reason) {
    const std::string k = kind_of(reason);
    ++refusals_[k];
    examples_.emplace(k, reason);
  }

  // A node's tube (`from`; none for the root: a fresh one from the start set)
  // continued along `path`.
  std::optional<CertificateStepper> continued(const std::optional<CertificateStepper>& from,
                                              const std::vector<Vec3>& path) const {
    std::optional<CertificateStepper> s;
    if (from) {
      s = *from;
      s->extend(path);
    } else {
      s.emplace(scene_, model_, pi_, path, cs_);
    }
    return s;
  }

  // n's tube (`from`, on the path `prefix` = root ... n; none for the root)
  // continued towards q, as the node q's tube: stopped before the first control
  // period at which a branch may switch past q (CertificateStepper::may_pass), so
  // the way point x beyond q is never flown: the tube depends on root ... q only,
  // and continues towards any child. nullopt when a period before that fails the
  // certificate's tests, or no branch comes near q within max_edge_s. When the
  // guess misses (a branch passed q at a period may_pass let through), the tube
  // is computed again from `from` and stopped one period earlier.
  std::optional<CertificateStepper> prove_edge(const std::vector<Vec3>& prefix,
                                               const std::optional<CertificateStepper>& from, Vec3 q) {
    ++tried_;
    std::vector<Vec3> path = prefix;
    path.push_back(q);
    path.push_back(2.0 * q - prefix.back());  // x, beyond q, never flown (file comment)
    auto start = [&]() { return continued(from, path); };
    const std::size_t idx = prefix.size();
    std::optional<CertificateStepper> s = start();
    const double t0 = s->elapsed_s();
    std::size_t periods = 0;  // periods stepped, none of them past q
    for (;;) {
      if (s->may_pass(idx)) {
        ++proved_;
        return s;
      }
      const CertificateStepper::Status st = s->step();
      // A period in which a branch flies beyond q depends on x: its
      // verdict is not q's (the children's extensions check that period again).
      if (s->max_planned_index() > idx || st == CertificateStepper::Status::kCertified) break;
      if (st == CertificateStepper::Status::kFailed) {
        refused(s->certificate());
        return std::nullopt;
      }
      ++periods;
      if (s->elapsed_s() - t0 > s_.max_edge_s) {
        refused("no branch came near the way point within max_edge_s");
        return std::nullopt;
      }
    }
    s = start();
    for (std::size_t k = 0; k < periods; ++k) s->step();
    ++proved_;
    return s;
  }

  // The flight `prefix` + goal from n's tube, to a verdict.
  FlightCertificate prove_goal(const std::vector<Vec3>& prefix, const std::optional<CertificateStepper>& from) {
    ++tried_;
    std::vector<Vec3> path = prefix;
    path.push_back(scene_.goal);
    std::optional<CertificateStepper> s = continued(from, path);
    while (s->step() == CertificateStepper::Status::kFlying) {
    }
    if (s->certificate().certified) {
      ++proved_;
    } else {
      refused(s->certificate());
      if (!closest_goal_ || s->elapsed_s() > closest_goal_t_) {
        closest_goal_ = s->certificate().reason;
        closest_goal_t_ = s->elapsed_s();
      }
    }
    return std::move(s->certificate());
  }

  void try_goal(int n) {
    Node& node = nodes_[static_cast<std::size_t>(n)];
    node.goal_tried = true;
    const FlightCertificate c = prove_goal(path_to(n), node.proof);
    if (!c.certified) return;
    node.goal_connected = true;
    ++solutions_;
    best_ = std::min(best_, node.cost + distance(node.p, scene_.goal));
  }

  // The goal drawn: tried from the cheapest live nodes near it not tried yet.
  void goal_sample() {
    std::vector<std::pair<double, int>> near;
    for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
      const Node& node = nodes_[static_cast<std::size_t>(n)];
      if (node.goal_tried || !live(n)) continue;
      const double d = distance(node.p, scene_.goal);
      if (d <= s_.goal_radius && free_.is_free(node.p, scene_.goal)) near.emplace_back(node.cost + d, n);
    }
    std::sort(near.begin(), near.end());
    for (std::size_t k = 0; k < near.size() && k < s_.max_parent_tries; ++k) try_goal(near[k].second);
  }

  void extend_towards(Vec3 x) {
    int nearest = -1;
    double dn = std::numeric_limits<double>::infinity();
    for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
      if (!live(n)) continue;
      const double d = distance(nodes_[static_cast<std::size_t>(n)].p, x);
      if (d < dn) {
        dn = d;
        nearest = n;
      }
    }
    if (nearest < 0 || !(dn > 0.0)) return;
    const Vec3 from = nodes_[static_cast<std::size_t>(nearest)].p;
    const Vec3 q = dn <= s_.step ? x : from + (s_.step / dn) * (x - from);
    if (!free_.is_free(q)) return;
    // Parent candidates: near q with a free segment, cheapest cost-to-come first.
    std::vector<std::pair<double, int>> near;
    for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
      if (!live(n)) continue;
      const Node& node = nodes_[static_cast<std::size_t>(n)];
      const double d = distance(node.p, q);
      if ((d <= s_.radius || n == nearest) && d > 0.0 && free_.is_free(node.p, q)) near.emplace_back(node.cost + d, n);
    }
    std::sort(near.begin(), near.end());
    for (std::size_t k = 0; k < near.size() && k < s_.max_parent_tries; ++k) {
      const int m = near[k].second;
      std::optional<CertificateStepper> proof = prove_edge(path_to(m), nodes_[static_cast<std::size_t>(m)].proof, q);
      if (!proof) continue;
      const int qi = static_cast<int>(nodes_.size());
      nodes_.push_back(Node{q, m, near[k].first, std::move(proof), {}, false, false});
      nodes_[static_cast<std::size_t>(m)].children.push_back(qi);
      if (distance(q, scene_.goal) <= s_.goal_radius && free_.is_free(q, scene_.goal)) try_goal(qi);
      if (s_.rewire) {
        for (const auto& [c, n] : near) {
          (void)c;
          if (n == m || n == 0) continue;
          const Node& other = nodes_[static_cast<std::size_t>(n)];
          if (nodes_[static_cast<std::size_t>(qi)].cost + distance(q, other.p) < other.cost - 1e-9) rewire(n, qi);
        }
      }
      return;
    }
  }

  bool is_ancestor(int a, int n) const {
    for (int k = n; k >= 0; k = nodes_[static_cast<std::size_t>(k)].parent) {
      if (k == a) return true;
    }
    return false;
  }

  // Moves node m under q when its whole subtree is proved again from q's tube.
  void rewire(int m, int q) {
    if (is_ancestor(m, q)) return;
    std::vector<int> sub{m};  // BFS order: a node after its parent
    for (std::size_t k = 0; k < sub.size(); ++k) {
      for (int c : nodes_[static_cast<std::size_t>(sub[k])].children) sub.push_back(c);
      if (sub.size() > s_.max_rewire_subtree) return;
    }
    std::map<int, std::size_t> at;  // node -> position in sub
    for (std::size_t k = 0; k < sub.size(); ++k) at[sub[k]] = k;
    std::vector<std::optional<CertificateStepper>> proof(sub.size());
    std::vector<std::vector<Vec3>> path(sub.size());
    for (std::size_t k = 0; k < sub.size(); ++k) {
      const Node& node = nodes_[static_cast<std::size_t>(sub[k])];
      const bool top = k == 0;
      const std::vector<Vec3> prefix = top ? path_to(q) : path[at.at(node.parent)];
      const std::optional<CertificateStepper>& from =
          top ? nodes_[static_cast<std::size_t>(q)].proof : proof[at.at(node.parent)];
      proof[k] = prove_edge(prefix, from, node.p);
      if (!proof[k]) return;
      path[k] = prefix;
      path[k].push_back(node.p);
    }
    // The goal connections in the subtree, proved again from the new tubes; one
    // that no longer holds keeps the tree as it was (a certified plan is never
    // lost, so the best cost only decreases).
    for (std::size_t k = 0; k < sub.size(); ++k) {
      if (nodes_[static_cast<std::size_t>(sub[k])].goal_connected && !prove_goal(path[k], proof[k]).certified) return;
    }
    // Commit.
    Node& top = nodes_[static_cast<std::size_t>(m)];
    std::vector<int>& siblings = nodes_[static_cast<std::size_t>(top.parent)].children;
    siblings.erase(std::remove(siblings.begin(), siblings.end(), m), siblings.end());
    const double delta = nodes_[static_cast<std::size_t>(q)].cost + distance(nodes_[static_cast<std::size_t>(q)].p, top.p) - top.cost;
    top.parent = q;
    nodes_[static_cast<std::size_t>(q)].children.push_back(m);
    for (std::size_t k = 0; k < sub.size(); ++k) {
      Node& node = nodes_[static_cast<std::size_t>(sub[k])];
      node.cost += delta;
      node.proof = std::move(proof[k]);
      if (node.goal_connected) best_ = std::min(best_, node.cost + distance(node.p, scene_.goal));
    }
    ++rewires_;
  }

  void finish(CertifyingTreeResult* r) {
    r->nodes = nodes_.size();
    for (const Node& n : nodes_) {
      r->tree_nodes.push_back(n.p);
      r->tree_parents.push_back(n.parent);
    }
    r->extensions_tried = tried_;
    r->extensions_proved = proved_;
    r->rewires = rewires_;
    r->solutions = solutions_;
    // The solutions, cheapest first; the first whose fresh certificate holds is
    // the plan (the search's own tubes are only its guide: file comment).
    std::vector<std::pair<double, int>> sol;
    for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
      const Node& node = nodes_[static_cast<std::size_t>(n)];
      if (node.goal_connected) sol.emplace_back(node.cost + distance(node.p, scene_.goal), n);
    }
    std::sort(sol.begin(), sol.end());
    for (const auto& [cost, n] : sol) {
      std::vector<Vec3> path = path_to(n);
      path.push_back(scene_.goal);
      FlightCertificate c = certify_flight(scene_, model_, pi_, path, cs_caller_);
      if (!c.certified) continue;  // never expected (the tests check the two agree)
      r->certified = true;
      r->path = std::move(path);
      r->certificate = std::move(c);
      r->cost_m = cost;
      return;
    }
    std::string why = "no certified plan in " + std::to_string(r->iterations) + " iterations (" +
                      std::to_string(nodes_.size()) + " nodes, " + std::to_string(proved_) + " of " +
                      std::to_string(tried_) + " extensions proved)";
    if (closest_goal_) {
      why += "; the goal attempt that flew longest: " + *closest_goal_;
    } else {
      why += "; the goal was never tried (no node within goal_radius with a free line to it)";
    }
    if (!refusals_.empty()) {
      const auto most = std::max_element(refusals_.begin(), refusals_.end(),
                                         [](const auto& a, const auto& b) { return a.second < b.second; });
      why += "; most refusals (" + std::to_string(most->second) + "): " + examples_.at(most->first);
    }
    r->reason = why;
    r->certificate.certified = false;
    r->certificate.reason = why;
  }

  const Scene& scene_;
  const UncertainModel& model_;
  const PiSettings& pi_;
  const CertificateSettings cs_caller_;  // the result's certificate: the caller's settings
  CertificateSettings cs_;               // the search's: no boxes kept
  const CertifyingTreeSettings& s_;
  const CollisionChecker free_;
  std::vector<Node> nodes_;
  double best_ = std::numeric_limits<double>::infinity();
  std::size_t tried_ = 0, proved_ = 0, rewires_ = 0, solutions_ = 0;
  std::map<std::string, std::size_t> refusals_;
  std::map<std::string, std::string> examples_;
  std::optional<std::string> closest_goal_;
  double closest_goal_t_ = -1.0;
};

}  // namespace

CertifyingTreeResult CertifyingTree::plan(const Scene& scene, const UncertainModel& model, const PiSettings& pi,
                                          const CertificateSettings& certificate,
                                          const CertifyingTreeSettings& settings,
                                          const CertifyingTreeObserver& observer) const {
  validate(settings);
  validate(pi);
  Search search(scene, model, pi, certificate, settings);
  return search.run(observer);
}

}  // namespace tubewatch
