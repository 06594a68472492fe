// The closed-loop tube's incremental core (closed_loop_stepper.hpp; the method and
// its proofs are in closed_loop_tube.hpp).
//
// Two ticks compute the same sets. tick() is the general one: the PI law on
// Intervals over the noisy box (and over both corners in the monotone case).
// tick_monotone() is the affine, ki = 0, monotone case of tick() with only the
// bounds that tick() keeps: next[i] = [lb f(x_lo), max(lb f(x_lo), ub f(x_hi))]
// needs the lower bound of f over the lower corner and the upper bound over the
// upper one, nothing else. Each of those bounds is produced by the very
// operations (add_down, mul_up, ...) that Interval's operators apply to that
// bound, in the same order, so the results are the same doubles: the helpers
// below say, for each, which Interval expression they transcribe. The
// regression test (tests/monitoring/test_closed_loop_regression.cpp) compares
// every box with the pre-change implementation kept in the tests.
#include "tubewatch/monitoring/closed_loop_stepper.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>
#include <type_traits>

#include "tubewatch/core/error.hpp"
#include "tubewatch/models/acting_commands.hpp"
#include "tubewatch/arithmetic/branchless_rounding.hpp"
#include "tubewatch/arithmetic/embedded_rounding.hpp"
#include "tubewatch/arithmetic/upward_window.hpp"

namespace tubewatch {
namespace {

// The rounding:: functions' results without their data-dependent branch
// (branchless_rounding.hpp: the same doubles for every input).
using branchless::add_down;
using branchless::add_up;
using branchless::mul_down;
using branchless::mul_up;
using branchless::sub_down;
using branchless::sub_up;

// The relative slack of the switching test for the controller's own double
// rounding (closed_loop_tube.hpp).
constexpr double kSwitchSlack = 1e-12;

// Outward-rounded bounds of the squared Euclidean distance from the box (plus
// the noise) to p: [min over the box, max over the box]. Used by the switching
// test when a bound is not finite (never in practice; the fast test below
// assumes finite bounds).
Interval squared_distance(const PositionBox& b, Vec3 p) {
  Interval lo(0.0), hi(0.0);
  for (std::size_t i = 0; i < 3; ++i) {
    const Interval d = b[i] - Interval(p[static_cast<int>(i)]);
    lo += sqr(Interval(d.mig()));
    hi += sqr(Interval(d.mag()));
  }
  return Interval(lo.lb(), hi.ub());
}

PositionBox with_noise(const PositionBox& b, double r) {
  return {b[0].inflate(r), b[1].inflate(r), b[2].inflate(r)};
}

std::array<Interval, 3> as_array(const PositionBox& b) { return {b[0], b[1], b[2]}; }

bool finite_box(const PositionBox& b) noexcept {
  return std::isfinite(b[0].lb()) && std::isfinite(b[0].ub()) && std::isfinite(b[1].lb()) &&
         std::isfinite(b[1].ub()) && std::isfinite(b[2].lb()) && std::isfinite(b[2].ub());
}

bool finite_point(Vec3 p) noexcept { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

// The rounded operations the monotone tick is compiled with
// (tick_monotone_with(ops, ...)): PortableRounding below, EmbeddedRounding
// (embedded_rounding.hpp) and UpwardWindow (upward_window.hpp). Each gives the
// bounds rounding.hpp gives, as values, for the tick's operands (finite,
// moderate: the preconditions of tick_monotone): PortableRounding bit for bit
// on every input (branchless_rounding.hpp); the other two by the hardware's
// own directed rounding (the same values except, for products below 2^-960
// or sums near DBL_MAX, tighter bounds that are still bounds; the sign of a
// zero may differ, which no operation below depends on: comparisons, min and
// max see -0 == +0, and a zero factor or addend gives a zero product or an
// unchanged sum either way).
struct PortableRounding {
  [[gnu::always_inline]] static double add_down(double x, double y) noexcept { return branchless::add_down(x, y); }
  [[gnu::always_inline]] static double add_up(double x, double y) noexcept { return branchless::add_up(x, y); }
  [[gnu::always_inline]] static double sub_down(double x, double y) noexcept { return branchless::sub_down(x, y); }
  [[gnu::always_inline]] static double sub_up(double x, double y) noexcept { return branchless::sub_up(x, y); }
  [[gnu::always_inline]] static double mul_down(double x, double y) noexcept { return branchless::mul_down(x, y); }
  [[gnu::always_inline]] static double mul_up(double x, double y) noexcept { return branchless::mul_up(x, y); }
};

// In an UpwardWindow every plain floating-point operation that rounds would
// round upward: tick_monotone_with does none there (comparisons, std::min/max,
// negation and Interval's bound constructor and hull only, all exact in any
// mode), and leaves out the cross-axis terms, which are Interval arithmetic.
template <class R>
inline constexpr bool kInWindow = std::is_same_v<R, UpwardWindow>;

// The lower bound of Interval [a, b] * [c, d] (non-empty operands), the same
// case analysis and the same mul_down calls as operator* in interval.hpp.
template <class R>
[[gnu::always_inline]] inline double product_lb(R& ops, double a, double b, double c, double d) noexcept {
  if ((a == 0.0 && b == 0.0) || (c == 0.0 && d == 0.0)) return 0.0;
  if (a >= 0.0) {
    if (c >= 0.0) return ops.mul_down(a, c);
    return ops.mul_down(b, c);  // d <= 0 and c < 0 < d both give b * c
  }
  if (b <= 0.0) {
    if (c >= 0.0) return ops.mul_down(a, d);
    if (d <= 0.0) return ops.mul_down(b, d);
    return ops.mul_down(a, d);
  }
  if (c >= 0.0) return ops.mul_down(a, d);
  if (d <= 0.0) return ops.mul_down(b, c);
  return std::min(ops.mul_down(a, d), ops.mul_down(b, c));
}

// The upper bound of Interval [a, b] * [c, d], as operator* computes it.
template <class R>
[[gnu::always_inline]] inline double product_ub(R& ops, double a, double b, double c, double d) noexcept {
  if ((a == 0.0 && b == 0.0) || (c == 0.0 && d == 0.0)) return 0.0;
  if (a >= 0.0) {
    if (c >= 0.0) return ops.mul_up(b, d);
    if (d <= 0.0) return ops.mul_up(a, d);
    return ops.mul_up(b, d);
  }
  if (b <= 0.0) {
    if (c >= 0.0) return ops.mul_up(b, c);
    return ops.mul_up(a, c);  // d <= 0 and c < 0 < d both give a * c
  }
  if (c >= 0.0) return ops.mul_up(b, d);
  if (d <= 0.0) return ops.mul_up(a, c);
  return std::max(ops.mul_up(a, c), ops.mul_up(b, d));
}

// The saturated P command over the corner [x] +- r, as pi_step<Interval> with
// ki = 0 computes it (pi_controller.hpp):
//   corner = Interval(x).inflate(r)       = [sub_down(x, r), add_up(x, r)]
//   e      = Interval(w) - corner         = [sub_down(w, corner.ub), sub_up(w, corner.lb)]
//   kp * e = Interval(kp) * e             = [mul_down(kp, e.lb), mul_up(kp, e.ub)]
//            (kp >= 0 finite: operator*'s case a = b = kp >= 0 takes mul_down(kp, c)
//            and mul_up(kp, d) whatever the signs of e; kp = 0 or e = [0, 0] give
//            [0, 0], and so do mul_down/mul_up, which return 0 for a zero factor)
//   clamp  = min(max(u, [-s, -s]), [s, s]) = bound-wise std::max then std::min
//            (tubewatch::max/min on non-empty intervals).
// Each bound depends on one end of the corner only, so each is computed alone.
// Preconditions: x, w, r, kp, s finite, r >= 0, kp >= 0, s > 0.
template <class R>
struct Law {
  R& ops;
  double w, r, kp, s;
  [[gnu::always_inline]] double clamp(double u) const noexcept { return std::min(std::max(u, -s), s); }
  [[gnu::always_inline]] double lo(double x) const noexcept {
    return clamp(ops.mul_down(kp, ops.sub_down(w, ops.add_up(x, r))));
  }
  [[gnu::always_inline]] double hi(double x) const noexcept {
    return clamp(ops.mul_up(kp, ops.sub_up(w, ops.sub_down(x, r))));
  }
};

// product_lb(alpha, u) with u the command over the corner at x. When alpha
// does not straddle 0 one end of u suffices: for a >= 0 product_lb is
// mul_down(a, c) if c >= 0 else mul_down(b, c) (its zero shortcut for
// c = d = 0 gives 0, and so does mul_down(a, 0)); for b <= 0 it is
// mul_down(b, d) if d <= 0 else mul_down(a, d) (c >= 0 with d <= 0 means
// c = d = 0: 0 either way).
template <class R>
[[gnu::always_inline]] inline double lower_product(double a, double b, const Law<R>& law, double x) noexcept {
  if (a == 0.0 && b == 0.0) return 0.0;
  if (a >= 0.0) {
    const double c = law.lo(x);
    return c >= 0.0 ? law.ops.mul_down(a, c) : law.ops.mul_down(b, c);
  }
  if (b <= 0.0) {
    const double d = law.hi(x);
    return d <= 0.0 ? law.ops.mul_down(b, d) : law.ops.mul_down(a, d);
  }
  return product_lb(law.ops, a, b, law.lo(x), law.hi(x));
}

// product_ub(alpha, u), likewise: for a >= 0 it is mul_up(b, d) if d > 0 else
// mul_up(a, d) (d = 0 gives 0 both ways); for b <= 0 mul_up(b, c) if c >= 0
// else mul_up(a, c).
template <class R>
[[gnu::always_inline]] inline double upper_product(double a, double b, const Law<R>& law, double x) noexcept {
  if (a == 0.0 && b == 0.0) return 0.0;
  if (a >= 0.0) {
    const double d = law.hi(x);
    return d > 0.0 ? law.ops.mul_up(b, d) : law.ops.mul_up(a, d);
  }
  if (b <= 0.0) {
    const double c = law.lo(x);
    return c >= 0.0 ? law.ops.mul_up(b, c) : law.ops.mul_up(a, c);
  }
  return product_ub(law.ops, a, b, law.lo(x), law.hi(x));
}

}  // namespace

ClosedLoopStepper::ClosedLoopStepper(const ClosedLoopStepper& o)
    : model_(o.model_), route_(o.route_), sensor_r_(o.sensor_r_), max_branches_(o.max_branches_),
      proportional_affine_(o.proportional_affine_), rounding_(o.rounding_), delayed_(o.delayed_), t_lo_(o.t_lo_),
      t_hi_(o.t_hi_), branches_(o.branches_),
      zono_(o.zono_ ? std::make_unique<ZonotopeClosedLoop>(*o.zono_) : nullptr) {
  branches_.reserve(2 * max_branches_ + 2);
}

ClosedLoopStepper& ClosedLoopStepper::operator=(const ClosedLoopStepper& o) {
  if (this != &o) *this = ClosedLoopStepper(o);
  return *this;
}

ClosedLoopStepper::~ClosedLoopStepper() = default;

ClosedLoopStepper::ClosedLoopStepper(const UncertainModel& model, const ClosedLoopRoute& route,
                                     double sensor_box_m, std::size_t max_branches, bool zonotope,
                                     double zonotope_hull_factor)
    : model_(&model), route_(&route), sensor_r_(sensor_box_m), max_branches_(max_branches) {
  branches_.reserve(2 * max_branches + 2);
  rounding_ = tick_rounding_in_use();
  const PiSettings& pi = route.pi;
  proportional_affine_ = model.is_affine() && pi.ki == 0.0 && std::isfinite(pi.kp) && pi.kp >= 0.0 &&
                         std::isfinite(pi.saturation) && pi.saturation > 0.0 && std::isfinite(sensor_box_m) &&
                         sensor_box_m >= 0.0;
  if (proportional_affine_) {
    const AffineVelocityModel& a = model.affine();
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        const Interval& c = a.alpha[i][j];
        if (c.is_empty() || !std::isfinite(c.lb()) || !std::isfinite(c.ub())) proportional_affine_ = false;
      }
      if (a.beta[i].is_empty() || !std::isfinite(a.beta[i].lb()) || !std::isfinite(a.beta[i].ub())) {
        proportional_affine_ = false;
      }
    }
    if (rounding_ == TickRounding::kUpwardWindow && !a.diagonal) rounding_ = TickRounding::kBranchless;
  }
  delayed_ = model.is_lag() && model.lag().delayed();
  if (zonotope && ZonotopeClosedLoop::applies(model, route) && std::isfinite(sensor_box_m) && sensor_box_m >= 0.0) {
    zono_ = std::make_unique<ZonotopeClosedLoop>(model, route, sensor_box_m, max_branches, 600, zonotope_hull_factor);
  }
}

void ClosedLoopStepper::rebind(const ClosedLoopRoute& route) {
  const ClosedLoopRoute& old = *route_;
  if (!(route.pi == old.pi)) throw SettingError("closed loop: rebind needs the same PI settings");
  std::size_t flown = 0;  // the largest planned index of any branch
  for (const Branch& br : branches_) flown = std::max(flown, br.tracker.planned_index);
  if (zono_) {
    for (std::size_t b = 0; b < zono_->branches(); ++b) flown = std::max(flown, zono_->tracker(b).planned_index);
  }
  if (route.path.size() <= flown || old.path.size() <= flown) {
    throw SettingError("closed loop: rebind to a route shorter than the way points flown to");
  }
  for (std::size_t i = 0; i <= flown; ++i) {
    if (!(route.path[i] == old.path[i])) {
      throw SettingError("closed loop: rebind to a route whose way point " + std::to_string(i) +
                         " differs from the one flown to");
    }
  }
  route_ = &route;
  for (Branch& br : branches_) set_tracker(br, br.tracker);
  if (zono_) zono_->rebind(route);
}

void ClosedLoopStepper::thresholds(const TrackerState& tracker, double* possibly_below,
                                   double* certainly_below) const {
  const double margin = target_margin(route_->path, route_->pi, tracker);
  const Interval m2 = sqr(Interval(margin));
  *possibly_below = m2.ub() * (1.0 + kSwitchSlack);
  *certainly_below = m2.lb() * (1.0 - kSwitchSlack);
}

void ClosedLoopStepper::set_tracker(Branch& br, const TrackerState& tracker) const {
  br.tracker = tracker;
  thresholds(tracker, &br.possibly_below, &br.certainly_below);
  br.has_next = false;
}

void ClosedLoopStepper::reset(const OpenLoopPropagator& start, const PiState<Interval>& pi,
                              const TrackerState& tracker, double t0, std::span<const SentCommand> sent) {
  if (zono_) zono_->reset(start.position(), start.velocity(), tracker, t0, sent);
  branches_.clear();
  branches_.push_back({start, start.position(), pi, tracker, DelayLine{}});
  set_tracker(branches_.back(), tracker);
  t_lo_ = t_hi_ = t0;
  if (delayed_) {
    const double keep_after = (Interval(t0) - Interval(model_->lag().latency.ub())).lb();
    for (const SentCommand& c : sent) branches_.back().line.push(c.t, c.t, c.u, keep_after);
  }
}

// One control tick for one branch: the command from the box, then the step.
// Returns the enclosure over the tick.
PositionBox ClosedLoopStepper::tick(Branch& br, const Interval& dt) const {
  const UncertainModel& model = *model_;
  const ClosedLoopRoute& route = *route_;
  const double sensor_r = sensor_r_;
  const PositionBox measured = with_noise(br.position, sensor_r);
  const bool finished = br.tracker.finished;
  PiStep<Interval> whole{};
  if (finished) {
    // After the goal the drone lands: any saturated command.
    const Interval any(-route.pi.saturation, route.pi.saturation);
    whole.command = {any, any, any};
    whole.state = br.pi;
  } else {
    whole = pi_step<Interval>(route.pi, br.pi, as_array(measured), br.tracker.target);
  }
  const IntervalVector3 u_box{whole.command[0], whole.command[1], whole.command[2]};

  if (model.is_affine() && route.pi.ki == 0.0 && !finished) {
    const AffineVelocityModel& a = model.affine();
    bool monotone = true;
    for (std::size_t i = 0; i < 3; ++i) {
      // dt * |alpha_ii| * kp <= 1, checked with upward rounding.
      if ((Interval(dt.ub()) * a.alpha[i][i].mag() * route.pi.kp).ub() > 1.0) monotone = false;
    }
    if (monotone) {
      PositionBox lo_corner{}, hi_corner{};
      for (std::size_t i = 0; i < 3; ++i) {
        lo_corner[i] = Interval(br.position[i].lb()).inflate(sensor_r);
        hi_corner[i] = Interval(br.position[i].ub()).inflate(sensor_r);
      }
      const auto u_lo = pi_step<Interval>(route.pi, br.pi, as_array(lo_corner), br.tracker.target).command;
      const auto u_hi = pi_step<Interval>(route.pi, br.pi, as_array(hi_corner), br.tracker.target).command;
      PositionBox next{};
      for (std::size_t i = 0; i < 3; ++i) {
        Interval cross(0.0);
        if (!a.diagonal) {
          for (std::size_t j = 0; j < 3; ++j) {
            if (j != i) cross += a.alpha[i][j] * u_box[j];
          }
        }
        const Interval f_lo = Interval(br.position[i].lb()) + dt * (a.alpha[i][i] * u_lo[i] + a.beta[i] + cross);
        const Interval f_hi = Interval(br.position[i].ub()) + dt * (a.alpha[i][i] * u_hi[i] + a.beta[i] + cross);
        next[i] = Interval(f_lo.lb(), std::max(f_lo.lb(), f_hi.ub()));
      }
      const PositionBox over = box_hull(br.position, next);
      br.position = next;
      br.pi = whole.state;
      return over;
    }
  }
  if (model.is_affine()) {
    // (H6) The whole command box held: the per-sample open-loop set, from the
    // branch's own position box (the propagator is not updated for affine branches).
    const IntervalVector3 v = model.affine().velocity(u_box);
    PositionBox next{};
    for (std::size_t i = 0; i < 3; ++i) next[i] = br.position[i] + dt * v[i];
    const PositionBox over = box_hull(br.position, next);
    br.position = next;
    br.pi = whole.state;
    return over;
  }
  if (!delayed_) {
    const PositionBox over = br.prop.step(dt, u_box);
    br.position = br.prop.position();
    br.pi = whole.state;
    return over;
  }
  // The drone model: the command computed now is sent now (unless the caller
  // gave the one sent at this very time, reset()); what acts over the tick is
  // every command in force at some time of [t - L_hi, t + dt - L_lo], turned by
  // the heading (DelayLine::acting and rotate_command: enclosures; the window's
  // ends outward-rounded).
  const LagVelocityModel& lag = model.lag();
  const double keep_after = (Interval(t_lo_) - Interval(lag.latency.ub())).lb();
  if (br.line.newest_t_hi() < t_lo_) br.line.push(t_lo_, t_hi_, u_box, keep_after);
  const IntervalVector3 acting =
      acting_command(br.line, lag, t_lo_, (Interval(t_hi_) + Interval(dt.ub())).ub());
  const PositionBox over = br.prop.step(dt, acting);
  br.position = br.prop.position();
  br.pi = whole.state;
  return over;
}

// tick()'s monotone test, the same Interval expression, once per period instead
// of once per branch and tick; a plain double product decides it when it is far
// from 1. Why that is the same decision: for finite d, m, kp >= 0,
// V = (Interval(d) * m * kp).ub() = mul_up(mul_up(d, m), kp) (or 0 for a zero
// factor), and mul_up(x, y) is RN(x y) or next_up(RN(x y)), so with
// q = RN(RN(d m) kp): q <= 0.99 gives V <= 0.99 (1 + 2^-52)^4 < 1 (monotone), and
// V >= d m kp >= q / (1 + 2^-53)^2, so q >= 1.01 gives V > 1 (not monotone);
// subnormal products are far below 1 on the first side. In between, the
// Interval expression itself is evaluated.
bool ClosedLoopStepper::monotone_period(const Interval& dt) const {
  if (!proportional_affine_) return false;
  // tick_monotone's dt products assume [dt] non-empty, finite and >= 0.
  if (!(dt.lb() >= 0.0 && dt.lb() <= dt.ub() && std::isfinite(dt.ub()))) return false;
  const AffineVelocityModel& a = model_->affine();
  const double kp = route_->pi.kp;
  for (std::size_t i = 0; i < 3; ++i) {
    const double m = a.alpha[i][i].mag();
    const double q = dt.ub() * m * kp;
    if (q <= 0.99) continue;
    if (q >= 1.01) return false;
    if ((Interval(dt.ub()) * m * kp).ub() > 1.0) return false;
  }
  return true;
}

// tick() when monotone_period(dt) holds and the branch is not finished, with
// finite bounds and target. Transcription, per axis i, with x_lo, x_hi the
// position bounds and u_lo, u_hi the corner commands (p_command):
//   tick():  f_lo = Interval(x_lo) + dt * (alpha_ii * u_lo + beta_i + cross_i)
//   here:    v_lo = add_down(add_down(product_lb(alpha_ii, u_lo), beta_i.lb), cross_i.lb)
//            f_lo.lb = add_down(x_lo, lb(dt * [v_lo, .]))
// operator+ gives the lower bound of a sum from the two lower bounds only
// (add_down), so the upper bounds tick() also computes are never needed; and for
// dt = [a, b] with a >= 0, operator*'s lower bound of dt * [c, d] is
// mul_down(a, c) when c >= 0 and mul_down(b, c) when c < 0 (its zero shortcut
// gives 0, as mul_down does with a zero factor), which needs c only. The upper
// side is symmetric (add_up; mul_up(b, d) when d >= 0, mul_up(a, d) when d < 0).
// cross_i: for a per-axis alpha, tick() adds Interval(0.0), which leaves every
// value unchanged (x + 0 = x, up to the sign of a zero; no later operation here
// depends on that sign), so it is left out; for a full alpha it is the same
// Interval sum over the command box of the noisy position box.
// The integral term is not updated: with ki = 0 pi_step<Interval> leaves it out
// of the command, and no other code reads it.
template <class R>
PositionBox ClosedLoopStepper::tick_monotone_with(R& ops, Branch& br, const Interval& dt) const {
  const AffineVelocityModel& a = model_->affine();
  const PiSettings& pi = route_->pi;
  const double r = sensor_r_, kp = pi.kp, s = pi.saturation;
  const Vec3 w = br.tracker.target;
  const double dt_lo = dt.lb(), dt_hi = dt.ub();

  IntervalVector3 u_box{};
  // (The window path is for per-axis alpha only: its cross terms would be
  // Interval arithmetic, which rounds to nearest.)
  if (!kInWindow<R> && !a.diagonal) {
    // The command over the whole noisy box, as tick()'s pi_step<Interval> (the
    // integral term left out: ki = 0).
    const Interval lo(-s), hi(s);
    for (std::size_t j = 0; j < 3; ++j) {
      const Interval e = Interval(w[static_cast<int>(j)]) - br.position[j].inflate(r);
      u_box[j] = min(max(kp * e, lo), hi);
    }
  }

  PositionBox next{};
  for (std::size_t i = 0; i < 3; ++i) {
    const double x_lo = br.position[i].lb(), x_hi = br.position[i].ub();
    const Law<R> law{ops, w[static_cast<int>(i)], r, kp, s};
    const Interval& alpha = a.alpha[i][i];
    double v_lo = ops.add_down(lower_product(alpha.lb(), alpha.ub(), law, x_lo), a.beta[i].lb());
    double v_hi = ops.add_up(upper_product(alpha.lb(), alpha.ub(), law, x_hi), a.beta[i].ub());
    if (!kInWindow<R> && !a.diagonal) {
      Interval cross(0.0);
      for (std::size_t j = 0; j < 3; ++j) {
        if (j != i) cross += a.alpha[i][j] * u_box[j];
      }
      v_lo = ops.add_down(v_lo, cross.lb());
      v_hi = ops.add_up(v_hi, cross.ub());
    }
    const double step_lo = v_lo >= 0.0 ? ops.mul_down(dt_lo, v_lo) : ops.mul_down(dt_hi, v_lo);
    const double step_hi = v_hi >= 0.0 ? ops.mul_up(dt_hi, v_hi) : ops.mul_up(dt_lo, v_hi);
    const double f_lo = ops.add_down(x_lo, step_lo);
    const double f_hi = ops.add_up(x_hi, step_hi);
    next[i] = Interval(f_lo, std::max(f_lo, f_hi));
  }
  const PositionBox over = box_hull(br.position, next);
  br.position = next;
  return over;
}

PositionBox ClosedLoopStepper::tick_monotone(Branch& br, const Interval& dt) const {
  PortableRounding ops;
  return tick_monotone_with(ops, br, dt);
}

// The same tick with the instruction's own directed rounding. target("avx512f")
// lets the compiler use the EVEX encoding for the rest of the function too; it
// is called only when EmbeddedRounding::available() (the constructor).
#if defined(__x86_64__)
#define TUBEWATCH_TARGET_AVX512F [[gnu::target("avx512f")]]
#else
#define TUBEWATCH_TARGET_AVX512F
#endif
TUBEWATCH_TARGET_AVX512F PositionBox ClosedLoopStepper::tick_monotone_evex(Branch& br, const Interval& dt) const {
  EmbeddedRounding ops;
  return tick_monotone_with(ops, br, dt);
}

// The same tick with MXCSR rounding upward for its duration (the window's
// constructor and destructor; the stepper's advance() only calls this for a
// per-axis alpha, where tick_monotone_with does no rounding plain arithmetic).
// Not inlined: the window is this function's whole body, so no arithmetic of
// the caller can be scheduled inside it (upward_window.hpp).
// (clang has no noclone: it does not clone functions across call sites.)
#if defined(__clang__)
#define TUBEWATCH_NOINLINE_NOCLONE [[gnu::noinline]]
#else
#define TUBEWATCH_NOINLINE_NOCLONE [[gnu::noinline, gnu::noclone]]
#endif
TUBEWATCH_NOINLINE_NOCLONE PositionBox ClosedLoopStepper::tick_monotone_window(Branch& br,
                                                                            const Interval& dt) const {
  UpwardWindow ops;
  return tick_monotone_with(ops, br, dt);
}

namespace {

std::atomic<TickRounding> g_tick_rounding{TickRounding::kAuto};
std::once_flag g_env_once;

// TUBEWATCH_TICK_ROUNDING, read before the first choice is used.
void read_environment() {
  std::call_once(g_env_once, [] {
    const char* v = std::getenv("TUBEWATCH_TICK_ROUNDING");
    if (v == nullptr) return;
    const std::string s(v);
    TickRounding r = TickRounding::kAuto;
    if (s == "avx512") {
      r = TickRounding::kEmbedded;
    } else if (s == "mxcsr") {
      r = TickRounding::kUpwardWindow;
    } else if (s == "branchless") {
      r = TickRounding::kBranchless;
    } else if (s != "auto" && !s.empty()) {
      // A typo must not pass for a measurement of the path it meant.
      std::fprintf(stderr, "tubewatch: TUBEWATCH_TICK_ROUNDING=%s is not auto, avx512, mxcsr or branchless; using auto\n",
                   s.c_str());
    }
    TickRounding expected = TickRounding::kAuto;
    g_tick_rounding.compare_exchange_strong(expected, r);
  });
}

}  // namespace

void set_tick_rounding(TickRounding choice) noexcept {
  read_environment();
  g_tick_rounding.store(choice);
}

TickRounding tick_rounding_in_use() noexcept {
  read_environment();
  const TickRounding r = g_tick_rounding.load();
  const bool evex = EmbeddedRounding::kCompiled && EmbeddedRounding::available();
  switch (r) {
    case TickRounding::kAuto:
      if (evex) return TickRounding::kEmbedded;
      return UpwardWindow::kCompiled ? TickRounding::kUpwardWindow : TickRounding::kBranchless;
    case TickRounding::kEmbedded:
      return evex ? r : TickRounding::kBranchless;
    case TickRounding::kUpwardWindow:
      return UpwardWindow::kCompiled ? r : TickRounding::kBranchless;
    case TickRounding::kBranchless:
      return r;
  }
  return TickRounding::kBranchless;
}

const char* to_string(TickRounding r) noexcept {
  switch (r) {
    case TickRounding::kAuto: return "auto";
    case TickRounding::kEmbedded: return "avx512";
    case TickRounding::kUpwardWindow: return "mxcsr";
    case TickRounding::kBranchless: return "branchless";
  }
  return "?";
}

// Way point switching before the command (WaypointTracker::update order):
// certainly reached -> switch; possibly -> split; else stay.
//
// The squared distance's lower bound decides "possibly" and is computed alone
// first (most ticks are far from the target); its upper bound only when the
// branch may switch. Both are the bounds of squared_distance(with_noise(...)):
// per axis d = [sub_down(x_lo, r), add_up(x_hi, r)] - Interval(p) =
// [sub_down(., p), sub_up(., p)]; lo += sqr(Interval(mig d)) adds, by add_down,
// 0 for mig = 0 and mul_down(mig, mig) otherwise; hi += sqr(Interval(mag d))
// adds mul_up(mag, mag) by add_up; both start from 0 (Interval(0.0)). The
// finite-bounds precondition keeps every Interval(.) there non-empty; without
// it the Interval code itself runs.
void ClosedLoopStepper::switch_waypoints() {
  const ClosedLoopRoute& route = *route_;
  const std::size_t n = branches_.size();
  for (std::size_t b = 0; b < n; ++b) {
    Branch& br = branches_[b];
    if (br.tracker.finished) continue;
    const Vec3 p = br.tracker.target;
    bool possibly = false, certainly = false;
    if (finite_box(br.position) && finite_point(p) && std::isfinite(sensor_r_)) {
      const double r = sensor_r_;
      // The exact bounds (squared_distance's), each computed only when the
      // estimate below cannot decide.
      double d_lo[3], d_hi[3];
      auto exact_ends = [&] {
        for (std::size_t i = 0; i < 3; ++i) {
          const double pi = p[static_cast<int>(i)];
          d_lo[i] = sub_down(sub_down(br.position[i].lb(), r), pi);
          d_hi[i] = sub_up(add_up(br.position[i].ub(), r), pi);
        }
      };
      auto exact_lo = [&] {
        double lo = 0.0;
        for (std::size_t i = 0; i < 3; ++i) {
          const double mig =
              (d_lo[i] <= 0.0 && d_hi[i] >= 0.0) ? 0.0 : std::min(std::fabs(d_lo[i]), std::fabs(d_hi[i]));
          lo = add_down(lo, mig == 0.0 ? 0.0 : mul_down(mig, mig));
        }
        return lo;
      };
      auto exact_hi = [&] {
        // squared_distance returns Interval(lo, hi): empty (ub = -inf) if lo > hi,
        // which outward rounding of a finite box cannot produce (mig <= mag).
        double hi = 0.0;
        for (std::size_t i = 0; i < 3; ++i) {
          const double mag = std::max(std::fabs(d_lo[i]), std::fabs(d_hi[i]));
          hi = add_up(hi, mul_up(mag, mag));
        }
        return hi;
      };
      // The estimate (round to nearest): g2 ~ sum mig^2, m2 ~ sum mag^2 of
      // D_i = [x_lo - r - p_i, x_hi + r - p_i]. Why it decides the same as the
      // exact bounds lo, hi when it is more than eps from a threshold: with
      // K >= every |x|, |p_i|, r and u = 2^-53, each end of the estimated
      // D_i is within 5.01 u K of the exact real one (two RN subtractions),
      // and the directed ends d_lo, d_hi within 10.1 u K; mig and mag are
      // 1-Lipschitz in the ends, the values are <= 3.01 K, so (squares and
      // two sums, each rounding at most 2u relative) g2 and lo are both within
      // 4e-14 K^2 (+ 1e-321 for subnormal steps) of G = the exact sum of mig^2,
      // and m2 and hi within the same of H; besides lo <= G and hi >= H
      // (every rounding in lo is downward, in hi upward, and [d_lo, d_hi]
      // contains D_i). eps = 1e-12 K^2 + 1e-300 exceeds these errors and the
      // rounding of g2 +- eps (<= 3.1e-15 K^2) by far, so g2 + eps < t gives
      // lo < t, g2 - eps >= t gives lo >= t, and the same for m2 and hi.
      // Otherwise (near a threshold, or K > 1e150 where K^2 could overflow)
      // the exact bounds decide.
      double K = r, g2 = 0.0, m2 = 0.0;
      for (std::size_t i = 0; i < 3; ++i) {
        const double a = br.position[i].lb(), b = br.position[i].ub(), pi = p[static_cast<int>(i)];
        K = std::max({K, std::fabs(a), std::fabs(b), std::fabs(pi)});
        const double t_lo = (a - r) - pi, t_hi = (b + r) - pi;  // t_lo <= t_hi: RN is monotone
        const double g = (t_lo <= 0.0 && t_hi >= 0.0) ? 0.0 : std::min(std::fabs(t_lo), std::fabs(t_hi));
        const double m = std::max(std::fabs(t_lo), std::fabs(t_hi));
        g2 += g * g;
        m2 += m * m;
      }
      const bool estimate = K <= 1e150;
      const double eps = 1e-12 * K * K + 1e-300;
      bool have_ends = false;
      if (estimate && g2 + eps < br.possibly_below) {
        possibly = true;
      } else if (estimate && g2 - eps >= br.possibly_below) {
        possibly = false;
      } else {
        exact_ends();
        have_ends = true;
        possibly = exact_lo() < br.possibly_below;
      }
      if (possibly) {
        if (estimate && m2 - eps >= br.certainly_below) {
          certainly = false;
        } else if (estimate && m2 + eps < br.certainly_below) {
          certainly = true;
        } else {
          if (!have_ends) exact_ends();
          certainly = exact_hi() < br.certainly_below;
        }
      }
    } else {
      const Interval d2 = squared_distance(with_noise(br.position, sensor_r_), p);
      certainly = d2.ub() < br.certainly_below;
      possibly = d2.lb() < br.possibly_below;
    }
    if (!possibly) continue;
    if (!br.has_next) {
      br.next = tubewatch::advance(route.path, route.pi, br.tracker);
      thresholds(br.next, &br.next_possibly_below, &br.next_certainly_below);
      br.has_next = true;
    }
    // The switched branch: br with the next tracker state, its thresholds and
    // the integral reset. "Certainly" replaces br by it (done in place);
    // "possibly" adds it after the others (a copy of br, then changed: no
    // reallocation, the constructor reserved room for a switch of every
    // branch, so br stays valid). A Branch is some 600 bytes (the lag model's
    // propagator), so each copy saved counts at this rate.
    const double reach_sq = br.possibly_below;  // br's thresholds before sw may overwrite them
    Branch& sw = certainly ? br : branches_.emplace_back(br);
    restrict_to_reach(sw, p, reach_sq);
    sw.tracker = sw.next;
    sw.possibly_below = sw.next_possibly_below;
    sw.certainly_below = sw.next_certainly_below;
    sw.has_next = false;
    sw.pi = PiState<Interval>{};
  }
}

// The switched branch's controller measured m with |m - p| (as it computes it)
// below the margin: possibly_below = margin^2 (1 + slack) bounds the true
// squared distance whatever the controller's rounding (thresholds()), so every
// |m_i - p_i| <= sqrt(possibly_below), and the measurement is within the sensor
// box, |m_i - w_i| <= r: the true position is in p_i +- (sqrt(possibly_below) + r)
// per axis (ends rounded outward). Intersecting the branch's box with it keeps
// every state that can switch, so the switched branch stays an enclosure; it
// is where the feedback's contraction, lost by the box's wrapping between way
// points, is recovered. Not empty: `possibly` means some w of the box and some
// noise within r pass the test, and that w is in the box of this bound.
void ClosedLoopStepper::restrict_to_reach(Branch& br, const Vec3& p, double reach_sq) const {
  if (!(reach_sq >= 0.0) || !std::isfinite(reach_sq) || !finite_point(p) || !std::isfinite(sensor_r_)) return;
  const double rad = add_up(rounding::sqrt_up(reach_sq), sensor_r_);
  PositionBox reach{};
  for (std::size_t i = 0; i < 3; ++i) {
    const double c = p[static_cast<int>(i)];
    reach[i] = Interval(sub_down(c, rad), add_up(c, rad));
  }
  PositionBox cut = br.position;
  for (std::size_t i = 0; i < 3; ++i) {
    cut[i] &= reach[i];
    if (cut[i].is_empty()) return;  // cannot happen (see above); never narrow to nothing
  }
  br.position = cut;
  if (!model_->is_affine()) br.prop.restrict_position(reach);
}

// In place: the first branch of each tracker state keeps its position in the
// order and absorbs (hull) every later branch with the same state. Equal tracker
// states have equal switch thresholds (set_tracker is a function of the state).
void ClosedLoopStepper::merge_equal_trackers() {
  if (branches_.size() > 1) {
    // The affine model's propagator is never stepped (its state is the start):
    // only the lag model's needs merging.
    const bool merge_prop = !model_->is_affine();
    std::size_t kept = 0;
    for (std::size_t i = 0; i < branches_.size(); ++i) {
      std::size_t j = 0;
      while (j < kept && !(branches_[j].tracker == branches_[i].tracker)) ++j;
      if (j == kept) {
        if (i != kept) branches_[kept] = branches_[i];
        ++kept;
        continue;
      }
      Branch& into = branches_[j];
      const Branch& b = branches_[i];
      into.position = box_hull(into.position, b.position);
      if (merge_prop) into.prop.hull_with(b.prop);
      if (delayed_ && !into.line.hull_with(b.line)) {
        // Every branch pushes at the same ticks, so the send times agree; a
        // mismatch is a bug, never a reason to guess.
        throw ValidationError("closed loop: way point branches with different command histories cannot be merged");
      }
      for (std::size_t a = 0; a < 3; ++a) into.pi.integral[a] |= b.pi.integral[a];
    }
    branches_.erase(branches_.begin() + static_cast<std::ptrdiff_t>(kept), branches_.end());
  }
  if (branches_.size() > max_branches_) {
    throw ValidationError("closed loop: more than " + std::to_string(max_branches_) +
                          " way point branches in one tube; raise max_branches or shorten the horizon");
  }
}

PositionBox ClosedLoopStepper::advance(const Interval& dt, bool allow_switch) {
  PositionBox over = advance_boxes(dt, allow_switch);
  if (zono_) {
    const PositionBox z = zono_->advance(dt, allow_switch);
    couple_with_zonotope();
    over = meet_or_first(over, z);
  }
  return over;
}

PositionBox ClosedLoopStepper::meet_or_first(const PositionBox& a, const PositionBox& b) {
  PositionBox m{};
  for (std::size_t i = 0; i < 3; ++i) {
    m[i] = a[i] & b[i];
    if (m[i].is_empty()) return a;
  }
  return m;
}

// The box branches and the zonotope's are two enclosures of the same flights.
// A box branch in state T holds flights in state T; a zonotope branch in state T
// holds every flight in T or in one of its pending states (a pure one: exactly
// the flights in T; zonotope_closed_loop.cpp, switch_and_merge). So every true
// flight in state T lies in the box branch T and in every zonotope branch that
// holds T, and (i) a box branch no zonotope branch holds holds no flight and is
// dropped, as is one whose position or velocity ranges miss those of a
// zonotope branch that holds it; (ii) a zonotope branch none of whose states is
// a box branch's holds no flight and is dropped; (iii) a zonotope branch's
// oldest pending state no box branch is in has been left by every flight
// (states only advance, and its flights are in that state or later ones): it is
// no longer pending (close_pending), and so on for the next; (iv) each box
// branch is met with the ranges of the zonotope branch in its own state, or
// else with those of each branch that holds it (exact intersections). Why: the
// zonotope keeps the feedback's correlation where boxes wrap, the boxes bound
// what the zonotope lets grow, and the box engine's switch tests, which run on
// the narrower boxes, close the zonotope's pending switches. The zonotope
// itself is not cut: meeting it with the boxes (Alamo, Bravo and Camacho's
// strip intersection, Automatica 2005) was tried and made the tubes wider,
// since the cut coordinate loses its correlation with the others. If every box
// branch would be dropped (the model contradicted by its own bounds, never for
// sound engines), nothing is changed: larger sets are still enclosures.
void ClosedLoopStepper::couple_with_zonotope() {
  const std::size_t nz = zono_->branches();
  auto holds = [&](std::size_t zb, const TrackerState& t) {
    if (zono_->tracker(zb) == t) return true;
    const std::vector<TrackerState>& p = zono_->pending(zb);
    return std::find(p.begin(), p.end(), t) != p.end();
  };
  std::vector<PositionBox> zw_of(nz);
  std::vector<IntervalVector3> zv_of(nz);
  for (std::size_t zb = 0; zb < nz; ++zb) {
    zw_of[zb] = zono_->position_range(zb);
    zv_of[zb] = zono_->velocity_range(zb);
  }
  std::vector<char> keep_box(branches_.size(), 0);
  std::size_t kept_boxes = 0;
  for (std::size_t bb = 0; bb < branches_.size(); ++bb) {
    bool held = false, empty = false;
    for (std::size_t zb = 0; zb < nz && !empty; ++zb) {
      if (!holds(zb, branches_[bb].tracker)) continue;
      held = true;
      for (std::size_t i = 0; i < 3; ++i) {
        empty = empty || (zw_of[zb][i] & branches_[bb].position[i]).is_empty() ||
                (zv_of[zb][i] & branches_[bb].prop.velocity()[i]).is_empty();
      }
    }
    if (!held || empty) continue;
    keep_box[bb] = 1;
    ++kept_boxes;
  }
  if (kept_boxes == 0) return;
  auto box_in = [&](const TrackerState& t) {
    for (std::size_t bb = 0; bb < branches_.size(); ++bb) {
      if (keep_box[bb] && branches_[bb].tracker == t) return true;
    }
    return false;
  };
  // A zonotope branch dropped, with its ranges.
  auto drop_zonotope_branch = [&](std::size_t zb) {
    zono_->erase_branch(zb);
    zw_of.erase(zw_of.begin() + static_cast<std::ptrdiff_t>(zb));
    zv_of.erase(zv_of.begin() + static_cast<std::ptrdiff_t>(zb));
  };
  // (ii) and (iii), then (v), then (iv) on the zonotope branches that are left.
  for (std::size_t zb = nz; zb-- > 0;) {
    bool any = box_in(zono_->tracker(zb));
    for (const TrackerState& p : zono_->pending(zb)) any = any || box_in(p);
    if (!any) {
      drop_zonotope_branch(zb);
      continue;
    }
    while (!zono_->pending(zb).empty() && !box_in(zono_->pending(zb).front())) {
      zono_->close_pending(zb, zono_->pending(zb).front());
    }
  }
  // (v) A pending zonotope branch whose own state no box branch is in, and whose
  // pending states' flights are each held by the zonotope branch in that state,
  // holds no flight the others do not: dropped (a switch the boxes have not seen
  // yet; the zonotope opens it again, from the branch in the earlier state, when
  // it may happen). The route's way points beyond the boxes' are then unused
  // (rebind's rule).
  auto own_branch = [&](const TrackerState& t, std::size_t except) {
    for (std::size_t zb = 0; zb < zono_->branches(); ++zb) {
      if (zb != except && zono_->tracker(zb) == t) return true;
    }
    return false;
  };
  for (std::size_t zb = zono_->branches(); zb-- > 0;) {
    if (zono_->pure(zb) || box_in(zono_->tracker(zb))) continue;
    bool redundant = true;
    for (const TrackerState& p : zono_->pending(zb)) redundant = redundant && (!box_in(p) || own_branch(p, zb));
    if (redundant) drop_zonotope_branch(zb);
  }
  for (std::size_t bb = 0; bb < branches_.size(); ++bb) {
    if (!keep_box[bb]) continue;
    Branch& br = branches_[bb];
    // The zonotope branch in br's own state if there is one, else every branch
    // that holds that state.
    const bool has_own = own_branch(br.tracker, zono_->branches());
    IntervalVector3 v = br.prop.velocity();
    for (std::size_t zb = 0; zb < zono_->branches(); ++zb) {
      if (has_own ? !(zono_->tracker(zb) == br.tracker) : !holds(zb, br.tracker)) continue;
      for (std::size_t i = 0; i < 3; ++i) {
        br.position[i] &= zw_of[zb][i];
        v[i] &= zv_of[zb][i];
      }
    }
    br.prop.restrict_position(br.position);
    br.prop.restrict_velocity(v);
  }
  std::size_t out = 0;
  for (std::size_t bb = 0; bb < branches_.size(); ++bb) {
    if (!keep_box[bb]) continue;
    if (out != bb) branches_[out] = std::move(branches_[bb]);
    ++out;
  }
  branches_.erase(branches_.begin() + static_cast<std::ptrdiff_t>(out), branches_.end());
}

PositionBox ClosedLoopStepper::advance_boxes(const Interval& dt, bool allow_switch) {
  if (allow_switch) {
    switch_waypoints();
    merge_equal_trackers();
  }
  const bool monotone = monotone_period(dt);
  PositionBox over{};
  bool first = true;
  for (Branch& b : branches_) {
    const bool fast = monotone && !b.tracker.finished && finite_box(b.position) && finite_point(b.tracker.target);
    PositionBox o;
    if (!fast) {
      o = tick(b, dt);
    } else if (rounding_ == TickRounding::kEmbedded) {
      o = tick_monotone_evex(b, dt);
    } else if (rounding_ == TickRounding::kUpwardWindow) {
      o = tick_monotone_window(b, dt);
    } else {
      o = tick_monotone(b, dt);
    }
    over = first ? o : box_hull(over, o);
    first = false;
  }
  merge_equal_trackers();
  t_lo_ = (Interval(t_lo_) + Interval(dt.lb())).lb();
  t_hi_ = (Interval(t_hi_) + Interval(dt.ub())).ub();
  return over;
}

PositionBox ClosedLoopStepper::hull() const {
  // With the zonotope, each box branch was met with its zonotope branch at the
  // tick's end (couple_with_zonotope): their hull is already inside the
  // zonotope's.
  PositionBox h = branches_.front().position;
  for (const Branch& b : branches_) h = box_hull(h, b.position);
  return h;
}

TrackerState ClosedLoopStepper::branch_tracker(std::size_t b) const { return branches_.at(b).tracker; }

std::size_t ClosedLoopStepper::drop_finished_branches() {
  if (zono_) zono_->drop_finished_branches();
  if (all_finished()) return 0;
  const std::size_t before = branches_.size();
  std::erase_if(branches_, [](const Branch& b) { return b.tracker.finished; });
  return before - branches_.size();
}

bool ClosedLoopStepper::all_finished() const noexcept {
  return std::all_of(branches_.begin(), branches_.end(), [](const Branch& b) { return b.tracker.finished; });
}

}  // namespace tubewatch
