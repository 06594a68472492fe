#pragma once
// ZonotopeClosedLoop: the closed-loop tube of the drone model (a lag model with
// latency and heading, uncertain_model.hpp) under the P law (ki = 0), as a
// zonotope that keeps the correlation between position, velocity and the
// delayed commands. Why: a box of a damped oscillator's state (position,
// velocity) wraps at every tick whatever the feedback (the box's width dynamics
// have a positive eigenvalue), so the box stepper's closed-loop tubes grow with
// the horizon (docs/identification.md). A zonotope of a linear system does not
// wrap: the feedback's contraction is kept exactly, and only the model's
// parameter spread, the latency's uncertainty, saturation and rounding are
// added each tick as fresh bounded terms.
//
// The set at a tick: x = c_b + sum_g eps_g G_g, eps_g in [-1, 1], where x is the
// state (w, v) with the ring of the commands sent, G_g the generators (shared by
// every way point branch: the linear part of the law, -kp w, is the same for all
// of them) and c_b the centre of branch b (its targets differ).
//
// One tick of length dt (nominal parameters k0, tau0, psi0: the intervals'
// midpoints):
//  1. Each branch's command u = kp (target - w - n), n in [-r, r] a fresh
//     generator per axis. Saturation: clamp(x) = lambda x + rho(x) for x in
//     [a, b], lambda the chord's slope and rho's extremes at a, b and the kinks
//     (a linear enclosure that keeps a fraction lambda of the feedback); a
//     finished branch (after the goal) has u = sigma, |sigma| <= s, a fresh
//     term. The command is pushed into the ring with its send time.
//  2. The acting command over [t, t + dt] is a command in force at some time
//     of [t - L_hi, t + dt - L_lo] (DelayLine's rule). Each kernel of step 3
//     averages it as u_first + sum_m Lambda(theta_m) (u_m - u_{m-1}), Lambda the
//     kernel's mass after the time theta_m command m takes over; u_x and u_y drive
//     both x and y (R(psi)), whose lags differ, so their Lambda is the hull over
//     the x and y kernels (tests/monitoring/test_zonotope_kernels.cpp). As a set,
//     a = u_first + delta(t),
//     delta in hull(0, u_m - u_first) over the window's commands (plus, before
//     the known commands, any |u| <= u_max): the first command exactly, the rest
//     a bounded term (its range from the correlated differences, which are small).
//     A command's private terms (its noise, its saturation residual: generators
//     zero in w and v and non-zero in one window command only) are left out of
//     the differences: the acting command is a mean of the window's commands with
//     weights >= 0 of unit mass, so its private part lies within the largest
//     command's private radius, one bounded term (counted in every difference,
//     they grew with the window: a 12 ms latency spread made the tubes diverge).
//  3. The true dynamics v' = theta (k R(psi) a - v) + d, theta = 1/tau the lag's
//     rate, differ from the nominal (k0 R0 a - v)/tau0 by eta = (theta k R - k0 R0
//     / tau0) a - (theta - 1/tau0) v, tau0 = 1/theta0 with theta0 the centre of
//     1/[tau]. The constant parameters are symbols of their own: p = p0 + D eta_p
//     for k_x, k_y, k_z, theta_x, theta_y, theta_z and psi (generators 0..6 in
//     every branch, never reduced). The rate, not tau, is the symbol because eta
//     is linear in it: with tau, 1/tau^2 over a +-37 % [tau] made the rest below
//     larger than the first-order part (the shipped drone model, data1.txt
//     held out, zonotope mode, mean width at 1 s / 3 s: 0.168 / 0.985 m with tau,
//     0.154 / 0.924 m with theta; a simulated straight flight, 3 s: 0.474 against
//     0.392 m). Averaged with a kernel, tau0 eta is its part linear
//     in eta_p at the acting command's and the velocity's centres (kept in those
//     generators, so the feedback sees a drone that is, say, 5 % faster, and
//     cancels it at the way point) plus a rest bounded by the mean value theorem
//     (sum_j |tau0 J_j(P) D_j - c_j|, J_j(P) an interval enclosure of the partial
//     derivative over the parameter box), the parameters' whole spread times the
//     command's spread and the velocity's distance to its centre, and h(p0)
//     against the nominal matrix R0 of doubles (param_effect in the .cpp). So
//     v' = (F - v)/tau0 with F = k0 R0 u_first + (first-order part) + beta(t),
//     |beta_i| <= k0_i (|R0| delta)_i + tau0_i |d_i| + (the rest), and the exact
//     solution over the tick is v+ = e v + (1 - e) avg_v(F),
//     w+ = w + g v + (dt - g) avg_w(F), e = exp(-dt/tau0), g = tau0 (1 - e), two
//     averages with positive kernels, so beta enters through two fresh
//     generators per axis, one on v ((1 - e) beta) and one on w ((dt - g) beta).
//     Each kernel's acting command is also in the hull of the window's command
//     ranges; where that hull is narrower than the decomposition, it is used
//     (uncorrelated, tighter).
//  4. Over the tick, w(t + s) = w + s m with m the mean velocity over [0, s], a
//     convex combination of v and F values: the over-tick box is
//     box(w) + [0, dt] hull(range v, range F).
// Rounding: coefficients are computed in double; every operation's error is
// bounded (|fl(x) - x| <= 2^-53 |fl(x)| per operation, summed with a factor 8 and
// an absolute 1e-300 per term for underflow) and added to the fresh generators
// of the same coordinate at that tick (a sum of independent terms along one
// coordinate is inside one term whose radius is the sum); the nominal
// coefficients' own errors (exp) are enclosed by Interval and added likewise.
// The ranges (sums of |coefficients|) are rounded up. Merging two branches with
// the same tracker state keeps their midpoint as the centre and adds one
// generator per coordinate with half their difference (a box hull: sound).
// Way points: a switch's time, not its outcome, is the uncertain quantity (the
// .cpp's switch_and_merge has the rule and its proof). A pure branch holds the
// flights of one tracker state; where it may reach its target, a pending branch
// is made in the next state that holds every flight of the pure one, switched or
// not, its command's target the old one plus s (the step) with s in [0, 1] a
// fresh symbol at each tick; the pure branch goes on with the flights that have
// not switched, and where it certainly reaches its target it is dropped and the
// switch is no longer pending. (Until 2026-12-25 a switch copied the whole set at
// every tick where it was possible and joined the copies: each copy held flights
// that could not have switched yet, and the tubes diverged.) Branches copy their
// generators (the symbols made before a split are shared, by id).
// The terms a tick adds (its measurement noise, saturation residual, disturbance
// and rounding, per axis) get the same symbol in every branch: the noise at a
// tick is one value whichever branch is the true one, and a join must not count
// it twice (with fresh symbols per branch, each join doubled every term since the
// split, and the tubes diverged). Sharing a symbol between branches is sound
// whatever it stands for: the join's enclosure below holds for any symbols.
// Two branches with the same tracker state are joined: with shared generators
// A1, A2, private ones B1, B2 and centres c1, c2, every point of either is
// c + A s + B1 e1 + B2 e2 + mu (c1 - c2)/2 + sum_g sigma_g (A1 - A2)_g / 2, with
// c = (c1 + c2)/2, A = (A1 + A2)/2, mu = +-1 and sigma_g = mu s_g (branch 1:
// mu = 1, sigma = s, e2 = 0; branch 2: mu = -1, sigma = -s, e1 = 0): the centres'
// half difference is one new generator and each shared generator's half
// difference another, whole over every coordinate (a box of them, one
// generator per coordinate, made consecutive ring entries independent, so the
// latency's term, which bounds their differences, grew with the set). Half
// differences below kJoinBoxBelow go into a box with the roundings.
// (A first version held all tracker states in one set with the targets' hull
// as a fresh bounded command each tick; that made switching more uncertain in
// turn and the tubes diverged.)
// Reduction: past max_generators the smallest half of the generators (chosen in
// the largest branch, the same symbols in every branch) is replaced by their box
// (one generator per coordinate, radius the sum of their |coefficients|, the same
// symbol per coordinate in every branch): an enclosure (Girard's order
// reduction, 2005). Reducing each branch on its own left a join with a branch's
// box and the other's originals, both counted.
//
// After the goal a branch's command is any within +-s: one fresh term per axis and
// tick, nothing of the law (written as the law plus a bounded rest, its range grew
// with the set and the set grew exponentially). Ring entries whose successor was
// certainly sent before the window's start are dropped from the loops.
//
// Tested against sampled flights of the model, the parameters at their bounds
// 40 % of the time, 1 s and 3 s tubes (test_drone_model.cpp).
// Status: experimental, off by default (ClosedLoopSettings::zonotope; `monitor
// --closed-loop-set zonotope`). With point airframe parameters (the latency
// may be an interval) it keeps the loop's contraction: tubes that stay bounded
// around the goal for as long as they are computed, and the certificates of
// docs/certification.md. With the identified intervals
// (examples/models/tello-u2is-drone.yaml, u2is-paper scene, sensor box 5 mm, 1 s,
// restart chain, 2026-12-17): data1.txt (first second dropped) mean width
// 0.354 m (boxes: 0.173 m), command.txt 0.737 m (boxes: 0.173 m), a collision
// flagged on both; 3 s diverges. What still grows: the parameters' spread times
// the set's spread (a fresh term each tick: tau's +-17-47 % above all), the many
// way point branches of a route with 0.25 m spacing, and the run time (1 ms a
// tick; boxes: a microsecond).
// Since 2026-12-22 ClosedLoopStepper runs it beside the box engine and meets each
// box branch with this engine's branch of the same way point state at every tick
// (couple_with_zonotope), so the zonotope mode is never wider than the boxes.
// What still grows, with a point airframe and no noise or disturbance at all, is
// the set along the path: a flight ahead of another switches earlier and stays
// ahead (the loop with intermediate targets is neutral along the path, while it
// contracts towards one fixed target), and each switch's fresh s adds a term as
// long as its window, which is as long as the set is wide along the path, so the
// width grows geometrically from switch to switch (docs/identification.md,
// "Pending switches"). The next step is s correlated with the set: the switch
// time to first order in the symbols.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/control/waypoint_tracker.hpp"
#include "tubewatch/models/delay_line.hpp"
#include "tubewatch/models/position_box.hpp"
#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch {

struct ClosedLoopRoute;

class ZonotopeClosedLoop {
 public:
  /// True when the engine applies: a lag model with latency or heading, ki = 0,
  /// finite settings.
  static bool applies(const UncertainModel& model, const ClosedLoopRoute& route) noexcept;

  /// The acting command's uncorrelated hull replaces its decomposition only when
  /// it is this many times narrower (tick, .cpp). 2, for the monitor and the
  /// certificates alike: with 1 (the monitor's until 2026-12-25) the correlation was
  /// given up at every tick where the hull was barely narrower, and the next ticks
  /// could not contract. Measured on the training flight (command.txt, the
  /// shipped drone model, --sensor-box 0.005, zonotope mode), mean width at
  /// 1 / 3 / 12 s: 0.152 / 0.908 / 9.00 m with 1, 0.150 / 0.817 / 8.56 m with 2
  /// (4 and never: the same as 2); docs/identification.md has the held-out figures.
  static constexpr double kDefaultHullFactor = 2.0;

  /// `model` and `route` must outlive the engine.
  ZonotopeClosedLoop(const UncertainModel& model, const ClosedLoopRoute& route, double sensor_box_m,
                     std::size_t max_branches, std::size_t max_generators = 600,
                     double hull_factor = kDefaultHullFactor);

  /// Starts a tube at t0 from the position box w0 and velocity box v0, with the
  /// commands sent before (time order; one sent exactly at t0 is that tick's).
  void reset(const PositionBox& w0, const IntervalVector3& v0, const TrackerState& tracker, double t0,
             std::span<const SentCommand> sent);
  /// ClosedLoopStepper::rebind (the caller checked the route): the switch
  /// thresholds recomputed on `route`.
  void rebind(const ClosedLoopRoute& route);
  /// One control period of length [dt]: an enclosure of the positions over it.
  PositionBox advance(const Interval& dt, bool allow_switch);
  /// The hull of the branches' position boxes now.
  PositionBox hull() const;
  std::size_t branches() const noexcept { return branches_.size(); }
  const TrackerState& tracker(std::size_t b) const { return branches_.at(b).tracker; }
  /// ClosedLoopStepper::drop_finished_branches(). A branch whose switch to the
  /// goal is still pending holds flights that have not finished: kept.
  std::size_t drop_finished_branches() {
    if (all_finished()) return 0;
    const std::size_t before = branches_.size();
    std::erase_if(branches_, [](const Branch& b) { return b.tracker.finished && b.pure(); });
    return before - branches_.size();
  }
  bool all_finished() const noexcept {
    for (const Branch& b : branches_) {
      if (!b.tracker.finished || !b.pure()) return false;
    }
    return true;
  }
  /// True when every flight of branch b is in state tracker(b); false when the
  /// branch also holds flights of earlier states (their switch is pending).
  bool pure(std::size_t b) const { return branches_.at(b).pure(); }
  /// The states below tracker(b) whose flights branch b may still hold.
  const std::vector<TrackerState>& pending(std::size_t b) const { return branches_.at(b).lower; }
  /// Branch b's flights have all left the state `left` (the box engine holds no
  /// flight in it, and states only advance): when it is its oldest pending state,
  /// that switch is no longer pending (.cpp). Returns true when it was removed.
  bool close_pending(std::size_t b, const TrackerState& left);
  /// Branch b's ranges of position and velocity (outward).
  PositionBox position_range(std::size_t b) const;
  IntervalVector3 velocity_range(std::size_t b) const;
  /// Removes branch b (ClosedLoopStepper: the box engine proved it holds no state).
  void erase_branch(std::size_t b) { branches_.erase(branches_.begin() + static_cast<std::ptrdiff_t>(b)); }
  /// The generators of the largest branch.
  std::size_t generators() const noexcept {
    std::size_t g = 0;
    for (const Branch& b : branches_) g = std::max(g, b.z.size());
    return g;
  }

 private:
  static constexpr std::size_t kRing = 64;  // commands kept (send times)
  // One way point branch's set: centre, generators and their symbols' ids (shared
  // by two branches for the generators made before they split).
  struct Zono {
    std::array<double, 3> w{}, v{};
    std::array<std::array<double, 3>, kRing> u{};  // centre of each ring entry
    std::array<std::vector<double>, 3> gw, gv;
    std::vector<double> gu;                        // gu[g * kRing * 3 + slot * 3 + axis]
    std::vector<std::uint64_t> id;
    std::size_t size() const noexcept { return id.size(); }
  };
  struct Branch {
    Zono z;
    TrackerState tracker;
    double possibly_below = 0.0, certainly_below = 0.0;
    // The switches this branch's flights may not have made yet (.cpp,
    // switch_and_merge: the switch time as the uncertain quantity): the tracker
    // states below `tracker`, oldest first. Empty: every flight of the branch is
    // in state `tracker`. Otherwise the branch holds every flight in a state of
    // lower or `tracker`, and its command's target is tracker.target minus, for
    // each step k (lower[k] -> the next state), (1 - s_k) times the step, s_k in
    // [0, 1] a fresh symbol at every tick.
    std::vector<TrackerState> lower;
    bool pure() const noexcept { return lower.empty(); }
  };
  void set_tracker(Branch& b, const TrackerState& t) const;
  // A generator with a fresh unique symbol, or with `id` (kTickId: the symbols of a
  // tick's noise, saturation and disturbance terms, the same in every branch).
  void add_generator(Zono& z, const std::array<double, 3>& w, const std::array<double, 3>& v,
                     std::uint64_t id = kFresh);
  void add_command_generator(Zono& z, std::size_t slot, std::size_t axis, double coef, std::uint64_t id = kFresh);
  static constexpr std::uint64_t kFresh = ~std::uint64_t{0};
  // The constant parameters' symbols: k_x, k_y, k_z, tau_x, tau_y, tau_z, psi
  // (p = p0 + radius * symbol), the same ids in every branch and every tube.
  static constexpr std::size_t kParams = 7;
  static constexpr std::uint64_t kParamId = std::uint64_t{1} << 61;
  std::uint64_t tick_id(std::size_t code) const noexcept { return (ticks_ << 4) | code; }
  static std::array<double, 3> radius(const std::array<std::vector<double>, 3>& coefficients);
  static std::array<double, 3> radius_w(const Zono& z) { return radius(z.gw); }
  static std::array<double, 3> radius_v(const Zono& z) { return radius(z.gv); }
  void switch_and_merge();
  void join(Zono& into, const Zono& from);
  // Terms of one coordinate each (w, v, the ring's entries: radii, rounded up),
  // added to a generator already aligned with that coordinate where there is one
  // (.cpp: why sound), else as a new generator.
  void add_axis_terms(Zono& z, const std::array<double, 3>& bw, const std::array<double, 3>& bv,
                      const std::vector<double>& bu);
  // Reduction: the same symbols in every branch (chosen in the largest), boxed
  // into generators with the same ids (base + coordinate).
  void reduce_all();
  bool reduce_largest();  // false when no branch is over max_generators_
  void reduce(Zono& z, const std::vector<std::uint64_t>& ids, std::uint64_t base);
  // One branch's tick after the command push: returns its over-tick box.
  PositionBox tick(Branch& b, const Interval& dt, const std::vector<std::size_t>& window, bool unknown);

  const UncertainModel* model_;
  const ClosedLoopRoute* route_;
  double r_;
  std::size_t max_branches_, max_generators_;
  double hull_factor_;  // the acting command's uncorrelated hull is used when this much tighter (>= 1)
  std::array<double, 3> k0_{}, tau0_{}, dmid_{}, drad_{};
  double psi0_ = 0.0, c0_ = 1.0, s0_ = 0.0;
  std::array<double, 3> dk_{};  // k's radii around k0_ (rounded up)
  // The lag's rate theta = 1/tau: centre and radius (rounded up); tau0_ = 1/theta0_.
  std::array<double, 3> theta0_{}, dtheta_{};
  double dpsi_ = 0.0;
  std::uint64_t next_id_ = std::uint64_t{1} << 62;  // unique symbols (joins, reductions, starts)
  std::uint64_t ticks_ = 0;                          // ticks since reset, for tick_id
  // The ring's send times (the same for every branch), entries e_first_ .. e_next_ - 1.
  std::array<double, kRing> t_lo_{}, t_hi_{};
  std::size_t e_first_ = 0, e_next_ = 0;
  double now_lo_ = 0.0, now_hi_ = 0.0;
  std::vector<Branch> branches_;
};

}  // namespace tubewatch
