#pragma once
// Automatic subdivision of the initial set: when one enclosure of the whole set
// loses control (the integrator cannot validate a step, or the tube breaks the
// property asked of it), the set is bisected and each half integrated again,
// recursively, down to a depth limit. The pieces run on plain threads.
//
// Soundness. A bisection splits one component [a, b] of the initial state (or of
// the parameters) at a double m inside it into [a, m] and [m, b]: their union is
// [a, b], so the pieces' initial sets cover the original one and every solution
// from it starts in some piece. Each piece's tube encloses every solution from its
// piece (integrate's guarantee), so the pieces' tubes together enclose every
// solution of the problem: their hull at a time is an enclosure of the reachable
// set then (hull_at). The result is `complete` only when every leaf piece was
// integrated to the end and accepted; an incomplete result proves nothing about
// the pieces that failed (`failed` lists them), and says so.
//
// Which component: the widest of the state and the parameters, each width
// relative to the same component of the original problem (so that a narrow but
// sensitive component is split too once the wide ones have been).
// Determinism: the pieces are returned in the order of their position in the
// bisection tree (left before right), whatever the threads' schedule.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "tubewatch/core/error.hpp"
#include "tubewatch/integration/validated_integrator.hpp"

namespace tubewatch {

struct SubdivisionSettings {
  std::size_t max_depth = 10;     ///< a piece is bisected at most this many times (<= 62)
  std::size_t max_pieces = 4096;  ///< no more leaf pieces than this (then incomplete)
  unsigned threads = 1;           ///< worker threads (1: this thread only)
  /// A property each piece's tube must have (for example "y < 2.75 throughout");
  /// a piece whose tube lacks it is bisected like one that failed. Empty: any tube.
  std::function<bool(const Tube&)> accept;
};

/// One leaf of the bisection tree.
struct SubdivisionPiece {
  InitialValueProblem problem;  ///< the piece's initial set and parameters
  std::size_t depth = 0;
  std::uint64_t path = 0;       ///< its position: bit k = right (1) or left (0) at depth k
  Tube tube;                    ///< empty when it failed
};

struct SubdividedTube {
  std::vector<SubdivisionPiece> pieces;  ///< accepted leaves, in tree order
  std::vector<SubdivisionPiece> failed;  ///< leaves that failed at max_depth (or past max_pieces)
  std::size_t attempts = 0;              ///< integrations run, failed ones included
  /// Every leaf integrated to the end and accepted: the pieces' tubes together
  /// enclose every solution of the problem.
  bool complete() const noexcept { return failed.empty() && !pieces.empty(); }
  /// The hull of the pieces' final boxes (an enclosure of the final reachable set
  /// when complete()).
  IntervalBox final_hull() const {
    IntervalBox h;
    for (const SubdivisionPiece& p : pieces) h = hull(h, p.tube.final_box());
    return h;
  }
};

namespace detail {

// The component to bisect: the widest relative to the original problem's.
inline std::pair<bool, std::size_t> split_component(const InitialValueProblem& piece, const InitialValueProblem& whole) {
  bool in_parameters = false;
  std::size_t best = 0;
  double best_ratio = -1.0;
  auto consider = [&](const std::vector<Interval>& a, const std::vector<Interval>& w, bool params) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double ww = w[i].diam();
      if (!(ww > 0.0)) continue;
      const double r = a[i].diam() / ww;
      if (r > best_ratio) {
        best_ratio = r;
        best = i;
        in_parameters = params;
      }
    }
  };
  consider(piece.initial_state, whole.initial_state, false);
  consider(piece.parameters, whole.parameters, true);
  if (best_ratio < 0.0) throw SettingError("subdivision: the initial set and the parameters are points: nothing to split");
  return {in_parameters, best};
}

}  // namespace detail

/// Integrates `problem` from problem.t0 to t_end, subdividing as the file comment
/// says. Throws SettingError on bad settings; a piece's ValidationError is what
/// makes it split, never thrown.
template <class Num = AffineForm, class Field>
SubdividedTube integrate_subdivided(const Field& field, const InitialValueProblem& problem, double t_end,
                                    const IntegratorSettings& settings, const SubdivisionSettings& sub) {
  if (sub.max_depth > 62) throw SettingError("subdivision: max_depth must be at most 62");
  if (sub.threads == 0) throw SettingError("subdivision: threads must be at least 1");
  struct Job {
    InitialValueProblem problem;
    std::size_t depth;
    std::uint64_t path;
  };
  std::mutex mu;
  std::condition_variable cv;
  std::vector<Job> queue{{problem, 0, 0}};
  std::size_t busy = 0, leaves = 1;
  SubdividedTube out;

  auto worker = [&] {
    std::unique_lock<std::mutex> lock(mu);
    for (;;) {
      cv.wait(lock, [&] { return !queue.empty() || busy == 0; });
      if (queue.empty()) return;  // nothing queued and no one who could queue more
      Job job = std::move(queue.back());
      queue.pop_back();
      ++busy;
      ++out.attempts;
      lock.unlock();
      SubdivisionPiece piece{job.problem, job.depth, job.path, Tube()};
      bool ok = false;
      try {
        piece.tube = integrate<Num>(field, job.problem, t_end, settings);
        ok = !sub.accept || sub.accept(piece.tube);
      } catch (const ValidationError&) {
        ok = false;
      }
      lock.lock();
      --busy;
      if (ok) {
        out.pieces.push_back(std::move(piece));
      } else if (job.depth < sub.max_depth && leaves < sub.max_pieces) {
        const auto [in_params, i] = detail::split_component(job.problem, problem);
        Job left{job.problem, job.depth + 1, job.path}, right{job.problem, job.depth + 1, job.path | (std::uint64_t{1} << job.depth)};
        Interval& l = in_params ? left.problem.parameters[i] : left.problem.initial_state[i];
        Interval& r = in_params ? right.problem.parameters[i] : right.problem.initial_state[i];
        const double m = l.mid();  // a double inside [a, b]: [a, m] u [m, b] = [a, b]
        l = Interval(l.lb(), m);
        r = Interval(m, r.ub());
        queue.push_back(std::move(right));
        queue.push_back(std::move(left));
        ++leaves;
      } else {
        piece.tube = Tube();
        out.failed.push_back(std::move(piece));
      }
      cv.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < sub.threads; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  // Tree order: compare the paths bit by bit from the root (bit k = depth k).
  auto tree_less = [](const SubdivisionPiece& a, const SubdivisionPiece& b) {
    const std::size_t d = std::min(a.depth, b.depth);
    for (std::size_t k = 0; k < d; ++k) {
      const auto ba = (a.path >> k) & 1u, bb = (b.path >> k) & 1u;
      if (ba != bb) return ba < bb;
    }
    return a.depth < b.depth;
  };
  std::sort(out.pieces.begin(), out.pieces.end(), tree_less);
  std::sort(out.failed.begin(), out.failed.end(), tree_less);
  return out;
}

}  // namespace tubewatch
