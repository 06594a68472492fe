#pragma once
// CertifyingTree: a planner that returns a plan with its proof (issue 15). An
// RRT*-style tree (Karaman & Frazzoli, IJRR 2011; the paper's Algorithm 2) whose
// nodes carry closed-loop sets, as proposed by Pepy, Kieffer & Walter ("Reliable
// robust path planning", IJAMCS 2009) and Panchea, Chapoutot, Filliat et al.
// (CDC 2017, the paper's reference [12]), here with the monitor's own
// closed-loop engine: an edge is kept only when the closed-loop tube of the
// flight along it is proved.
//
// A node is a way point p with the certificate's tube of the flight root ... p
// so far (a CertificateStepper), stopped just before the first control period
// at which a branch may switch past p (CertificateStepper::may_pass). An edge
// n -> q is proved by continuing n's tube (a copy) along the path
// root ... n, q, x, where x = 2q - n is a way point beyond q that is never
// flown: every period passes the certificate's tests (no inflated obstacle,
// inside the shrunk arena; flight_certificate.hpp) until that stop. Why x: a way
// point's reach margin depends on whether it is the last one before the goal
// (waypoint_tracker.hpp), so n must be flown as an inner way point; q's own
// margin is not used before the stop. The goal is tried from a node n along
// root ... n, goal, until every branch has reached it.
//
// Why a node's tube can be continued towards any child: the tube is a function
// of the path only through the way points at or before every branch's planned
// index, and of the current targets' margins, which ClosedLoopStepper::rebind
// recomputes for the new path; so the continued tube is exactly the one a fresh
// certification of the child's path would compute (tested: the tree's flight
// time and boxes equal certify_flight's on the returned path).
//
// The search:
//  1. Sample a point (the goal with probability goal_bias; else uniform in the
//     planning arena), steer from the nearest live node by at most `step`.
//  2. Parent choice: the nodes within `radius` whose segment to the point is
//     free (CollisionChecker, the inflated scene), by cost-to-come plus the
//     segment's length, cheapest first; the first proved extension is kept (so
//     the parent is the cheapest among the proved extensions tried), at most
//     max_parent_tries tries.
//  3. The goal is tried from every new node within goal_radius of it (free
//     segment); a certified connection is a solution of cost cost(n) + |goal - n|.
//  4. Rewiring, where it stays sound: a node m within `radius` that would be
//     cheaper through the new node q is moved under q only if its whole subtree
//     (at most max_rewire_subtree nodes) is proved again from q's tube, and
//     every goal connection in it is proved again (else nothing moves: a
//     certified plan is never lost).
//  5. Pruning: once a solution of cost c exists, a node with cost(n) + |goal - n|
//     >= c is dominated (it cannot lead to a cheaper plan) and is never
//     extended again.
// Cost: the path's length (as RRT*); the certified flight time is reported.
//
// Soundness. The tree only proposes paths. The result's certificate is
// certify_flight's on the returned path, from the start set, with the caller's
// settings: it holds by flight_certificate.hpp's argument whatever the search
// did, and `tubewatch monitor --certificate` re-checks it. A plan is returned as
// certified only when that certificate is.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "tubewatch/certification/flight_certificate.hpp"

namespace tubewatch {

/// Named settings of the certifying tree, with their defaults.
struct CertifyingTreeSettings {
  /// Longest edge (m). Long: every way point adds a switch, and the tube grows
  /// at each (docs/certification.md); 0.8 m needed 3 to 10 times more time to a
  /// first certified plan than 1.2 m around a post in the hall.
  double step = 1.2;
  /// Rate at which the goal is the sample (then tried from the cheapest nodes near it).
  double goal_bias = 0.1;
  /// Neighbourhood radius for the parent choice and rewiring (m).
  double radius = 2.0;
  /// The goal is tried from a new node this close to it (m).
  double goal_radius = 2.5;
  /// Proved extensions tried per sample, cheapest first.
  std::size_t max_parent_tries = 3;
  /// Samples drawn.
  std::size_t max_iterations = 200;
  /// Wall-clock budget (s); infinity = none (then the seed alone fixes the result).
  double time_budget_s = std::numeric_limits<double>::infinity();
  /// Stop at the first certified solution.
  bool stop_at_first_solution = false;
  /// Rewire (step 4); false: a plain tree of proved edges.
  bool rewire = true;
  /// Largest subtree proved again for one rewire.
  std::size_t max_rewire_subtree = 16;
  /// One edge may take at most this long to bring every branch to the next way point (s).
  double max_edge_s = 10.0;
  /// Seed of the std::mt19937_64 that draws the samples.
  std::uint64_t seed = 1;
};

struct CertifyingTreeResult {
  bool certified = false;   ///< certificate.certified
  std::string reason;       ///< why not, when not certified
  std::vector<Vec3> path;   ///< the plan (start ... goal); empty when none was certified
  FlightCertificate certificate;  ///< certify_flight of `path`: the proof
  double cost_m = std::numeric_limits<double>::infinity();  ///< the path's length
  std::size_t iterations = 0;
  std::size_t nodes = 0;               ///< tree nodes (the root included)
  std::size_t extensions_tried = 0;    ///< edges tried (goal connections included)
  std::size_t extensions_proved = 0;
  std::size_t rewires = 0;             ///< subtrees moved under a cheaper parent
  std::size_t solutions = 0;           ///< certified goal connections found
  double time_s = 0.0;                 ///< wall time of plan() (the final certification included)
  std::vector<Vec3> tree_nodes;        ///< for figures
  std::vector<int> tree_parents;       ///< -1 for the root
};

/// Called after each iteration with the iteration count and the best cost so far.
using CertifyingTreeObserver = std::function<void(std::size_t iteration, double best_cost)>;

class CertifyingTree {
 public:
  /// Plans from scene.start to scene.goal in `scene` under `model`, flown by
  /// `pi`, with the start set and limits of `certificate` (its keep_boxes
  /// applies to the result's certificate). Throws SettingError for invalid
  /// settings and InputError when the start or the goal is not free. No plan is
  /// not an error: certified = false and the reason.
  CertifyingTreeResult plan(const Scene& scene, const UncertainModel& model, const PiSettings& pi,
                            const CertificateSettings& certificate = {}, const CertifyingTreeSettings& settings = {},
                            const CertifyingTreeObserver& observer = {}) const;
};

}  // namespace tubewatch
