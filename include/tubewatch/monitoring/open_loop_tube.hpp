#pragma once
// One open-loop tube, step by step: the enclosure of every position an
// UncertainModel allows when a known command is held over each step.
//
// Affine model, w' = [alpha] u + [beta] with u constant over a step of length dt:
//  * kPerSample: the parameters may change at every step, so the reachable set
//    after the step is exactly B + dt * ([alpha] u + [beta]) (Minkowski sum of
//    boxes; each parameter occurs once per component, so the interval evaluation
//    is the exact range up to outward rounding). This is the authors' semantics:
//    their DynIbex Heun step of a right-hand side that does not depend on w is
//    w + dt/2 (f + f) = w + dt f, the same set.
//  * kConstant: one parameter value for the whole tube, so
//    w(t) = w0 + [alpha] U(t) + [beta] T(t) with U = integral of u and T the
//    elapsed time, both enclosed by outward-rounded sums; again each parameter
//    occurs once per component: an enclosure that is exact up to rounding for
//    each axis.
//  Over the step, for tau in [0, dt], the set is w_k + tau * V (kPerSample) which
//  lies in the hull of the boxes at both ends (tau * [a, b] is inside
//  [min(0, dt a), max(0, dt b)]); for kConstant the enclosure evaluates the
//  closed form with tau = [0, dt] (an interval evaluation: sound).
//
// Lag model, v' = ([k] u - v) / [tau] + [beta_v], w' = v, per axis, parameters
// constant over a step: with v_inf = k u + tau beta_v and e = exp(-dt / tau),
//     v(dt) = e v0 + (1 - e) v_inf,
//     w(dt) = w0 + g v0 + (dt - g) v_inf,   g = tau (1 - e),
// the exact solution of the linear ODE. g and e are monotone in tau and dt
// (dg/dtau = 1 - e (1 + dt/tau) >= 0 because e^x >= 1 + x; dg/d dt = e > 0), so
// their ranges come from the end points; the rest is an interval evaluation
// (inclusion monotonicity: an enclosure). Over the step the velocity of a fixed
// parameter value moves monotonically from v0 to v(dt), so the mean velocity lies
// in hull(v0, v(dt)) and w(t) is in w0 + [0, dt] * hull([v0], [v(dt)]) (mean value
// theorem). Box propagation gives a new value to the parameters at every step, so
// the same tube is used for kConstant and kPerSample (kConstant is not tighter here).
//
// exp comes from glibc, whose documented maximum error for exp on x86-64 is 1 ulp
// (glibc manual, "Known Maximum Errors in Math Functions"); we widen its result
// by 2 ulps on each side.
#include <array>
#include <cstddef>
#include <vector>

#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/monitoring/delay_line.hpp"
#include "tubewatch/monitoring/position_box.hpp"
#include "tubewatch/monitoring/uncertain_model.hpp"

namespace tubewatch {

/// An enclosure of exp(x) for every x in [x] (2 ulps outward of glibc's exp).
Interval exp_enclosure(const Interval& x) noexcept;

/// The step's coefficients of the closed form, e = exp(-dt/tau), g = tau (1 - e) and
/// dt - g, enclosed over [dt] and [tau] (outward-rounded; from the end points, by the
/// monotonicity shown in the file comment). They depend on dt and tau only, so a
/// search over the other parameters can reuse them.
struct LagStepCoefficients {
  Interval e, g, rest;
};
LagStepCoefficients lag_step_coefficients(const Interval& dt, const Interval& tau) noexcept;
/// lag_axis_step with its coefficients given (c = lag_step_coefficients(dt, tau)).
Interval lag_axis_advance(const Interval& dt, const LagStepCoefficients& c, const Interval& ku, const Interval& tau,
                          const Interval& beta_v, Interval& w, Interval& v) noexcept;
/// One axis of the lag model's step (the closed form of the file comment): advances
/// the position enclosure w and the velocity enclosure v over a step of length [dt]
/// with the forcing [ku] (the enclosure of k * u over the step's commands) and returns
/// the enclosure of the positions over the step. Outward-rounded: an enclosure.
/// OpenLoopPropagator uses it on each axis; identification calls it on one axis.
Interval lag_axis_step(const Interval& dt, const Interval& ku, const Interval& tau, const Interval& beta_v,
                       Interval& w, Interval& v) noexcept;

/// R([psi]) [u]: the command box turned by the heading offset about z (x' = c u_x - s u_y,
/// y' = s u_x + c u_y, z' = u_z with c, s the enclosures of cos and sin over [psi]):
/// an outward-rounded enclosure of R(psi) u for every psi in [psi] and u in [u].
IntervalVector3 rotate_command(const Interval& heading, const IntervalVector3& u) noexcept;

/// The commands of a log as the drone feels them under the lag model's latency and
/// heading: element k (k < samples) encloses R(psi) u(t - L) for every t in
/// [t_k, t_{k+1}] (the last sample: t = t_k), every L in [L] and psi in [psi], where
/// u(s) is the logged command j on [t_j, t_{j+1}) and, before t_0, any command with
/// |u_i| <= u_max. Proof: s = t - L ranges over [t_k - L_hi, t_{k+1} - L_lo], whose
/// ends are computed outward (a wider range only adds commands); u is piecewise
/// constant, so u(s) is one of the commands active somewhere in that range, all of
/// which the hull holds; rotate_command then encloses R(psi) of the hull. A
/// command that changes within the step is covered too: the lag's closed form with
/// an interval forcing encloses every forcing function with values in it
/// (lag_axis_advance: the weights of the convolution are positive). Without
/// latency or heading (model.delayed() false) the logged command itself, exactly.
std::vector<IntervalVector3> acting_commands(const FlightLog& log, const LagVelocityModel& model);

/// The command acting over [t0, t1] from the commands sent in `line` (DelayLine):
/// every command in force at some time of [t0 - L_hi, t1 - L_lo] (ends rounded
/// outward), turned by R([psi]) (rotate_command). An enclosure for every L in [L]
/// and psi in [psi]; before the line's oldest command, any |u_i| <= u_max.
IntervalVector3 acting_command(const DelayLine& line, const LagVelocityModel& model, double t0, double t1) noexcept;

/// The set of positions (and, for the lag model, velocities) of a tube at the
/// current time, advanced one held command at a time.
class OpenLoopPropagator {
 public:
  /// Starts from `start` (positions) and, for the lag model, the velocity
  /// enclosure `start_velocity` (ignored for the affine model).
  OpenLoopPropagator(const UncertainModel& model, const PositionBox& start,
                     const IntervalVector3& start_velocity = {});

  /// Advance over a step of length [dt] (an interval that contains the true
  /// length, lb >= 0) with the command u held. Returns the enclosure of the
  /// positions over the whole step; position() is then the enclosure at its end.
  PositionBox step(const Interval& dt, const std::array<double, 3>& u);
  /// The same for a command known only to lie in [u] (closed loop): every command
  /// of the box may be held, so the result encloses all of them.
  PositionBox step(const Interval& dt, const IntervalVector3& u);

  const PositionBox& position() const noexcept { return position_; }
  /// Replace the state by the hull of this state and `other`'s (same model and
  /// start): an enclosure of both (used to merge closed-loop branches).
  void hull_with(const OpenLoopPropagator& other) noexcept;
  /// Lag model: the velocity enclosure at the current time (affine: empty meaning).
  const IntervalVector3& velocity() const noexcept { return velocity_; }

 private:
  const UncertainModel* model_;
  PositionBox start_;
  PositionBox position_;
  IntervalVector3 velocity_;
  IntervalVector3 command_integral_{};  // kConstant affine: enclosure of the integral of u
  Interval elapsed_{0.0};               // kConstant affine: enclosure of t - t_s
  // Lag model: the step coefficients of the last [dt] (reused while [dt] repeats).
  Interval lag_dt_ = Interval::empty();
  std::array<LagStepCoefficients, 3> lag_coefficients_{};
};

/// The recent past the lag model's velocity is enclosed from: a ring of the last
/// kCapacity measurements (time, measured position, known to +-r of the truth) and,
/// with each, an enclosure of the command acting from its time to the next one's.
/// Fixed storage, no allocation (the online monitor keeps one in its hot path).
class VelocityHistory {
 public:
  static constexpr std::size_t kCapacity = 65;  ///< windows up to 64 samples back
  void clear() noexcept { size_ = 0; }
  /// Appends a measurement (times strictly increasing; the oldest is forgotten when full).
  void push(double t, const std::array<double, 3>& position, const IntervalVector3& command) noexcept;
  /// Widens the newest entry's command by `command` (hull): a command that also acted
  /// after it, before the next measurement (a missing sample, an outlier rejected).
  void widen_last_command(const IntervalVector3& command) noexcept;
  /// Replaces the newest entry's command (a delayed model's acting command over the
  /// newest entry's interval, known once the next measurement's time is).
  void set_last_command(const IntervalVector3& command) noexcept {
    if (size_ > 0) u_[slot(0)] = command;
  }
  std::size_t size() const noexcept { return size_; }
  /// Entry i back from the newest (0 = newest), i < size().
  double t(std::size_t back) const noexcept { return t_[slot(back)]; }
  double position(std::size_t back, std::size_t axis) const noexcept { return p_[slot(back)][axis]; }
  const Interval& command(std::size_t back, std::size_t axis) const noexcept { return u_[slot(back)][axis]; }

 private:
  std::size_t slot(std::size_t back) const noexcept { return (head_ + kCapacity - 1 - back) % kCapacity; }
  std::array<double, kCapacity> t_{};
  std::array<std::array<double, 3>, kCapacity> p_{};
  std::array<IntervalVector3, kCapacity> u_{};
  std::size_t head_ = 0, size_ = 0;  // head_: the slot the next push writes
};

/// An enclosure of the lag model's velocity at the newest sample of `history`
/// (causal: only the past, what an online monitor knows), by a contractor on
/// finite differences. Outward-rounded; `iterations` >= 1 passes.
///
/// Windows W_m = [t_{s-m}, t_s] for m = 1, 2, 3, 4, 6, 8, 12, ..., 64 samples back
/// (as far as the history reaches), dT = t_s - t_{s-m}, positions known to +-r.
/// Each window carries a box V_m, started at [-v_max, v_max] (the model's a priori
/// bound), claimed to contain v(t) for EVERY t in W_m. One pass, for each window
/// from the longest to the shortest:
///   (a) V_m &= V_M for every longer window M (W_m is inside W_M, so V_M holds on W_m);
///   (b) a_m = mag(([k] U_m - V_m) / [tau] + [beta_v]), U_m the hull of the commands
///       acting in W_m: a bound of |v'| over W_m (the model's v' at every t in W_m is
///       a value of that interval expression, by the inclusion property);
///   (c) V_m &= FD_m +- (2 r / dT + a_m dT / 2), FD_m = (p_s - p_{s-m}) / dT.
/// Proof of (c), given that V_m holds on W_m: the mean of v over W_m is
/// (w(t_s) - w(t_{s-m})) / dT, within 2 r / dT of FD_m (each measurement within r of
/// the truth); for any t in W_m, |v(t) - mean| <= (1/dT) integral over W_m of
/// |v(t) - v(t')| dt' <= (a_m / dT) integral |t - t'| dt' <= a_m dT / 2 (the integral
/// of |t - t'| over an interval of length dT is at most dT^2 / 2, reached at its
/// ends). So the right-hand side of (c) contains v on all of W_m, and so does the
/// intersection. By induction every iterate of every V_m is an enclosure of v over
/// its window, given the first (the a priori bound); the result, the intersection
/// of all V_m (each contains v(t_s)), encloses v(t_s). Each iterate only shrinks
/// (a tighter V gives a smaller a_m), so more passes never lose tightness.
/// An empty intersection means the data contradict the model (or the sensor bound):
/// that axis then gets the a priori box and *contradicted (when given) is set.
IntervalVector3 lag_velocity_enclosure(const VelocityHistory& history, double sensor_box_m,
                                       const LagVelocityModel& model, int iterations = 4,
                                       bool* contradicted = nullptr);

/// One axis of lag_velocity_enclosure (axis i of the history, the model's parameters
/// of that axis); *contradicted is set on an empty intersection (the a priori box is
/// then returned). No allocation.
Interval lag_axis_velocity_enclosure(const VelocityHistory& history, std::size_t axis, double sensor_box_m,
                                     const Interval& k, const Interval& tau, const Interval& beta_v, double v_max,
                                     int iterations, bool* contradicted) noexcept;

/// The same enclosure at sample s of a log, from samples s-64 .. s (the log's
/// commands, exact, held over each sample): lag_velocity_enclosure on those.
/// *contradicted (when given) is set when the measurements contradict the model
/// (the contractor's intersection is empty on some axis: that axis then gets the
/// a priori box).
IntervalVector3 lag_initial_velocity(const FlightLog& log, std::size_t s, double sensor_box_m,
                                     const LagVelocityModel& model, bool* contradicted = nullptr);
/// The history lag_initial_velocity encloses from: samples s-64 .. s of the log (s
/// within it), each with its acting command (acting_commands) from its time to the
/// next sample's.
VelocityHistory lag_velocity_history(const FlightLog& log, const std::vector<IntervalVector3>& acting, std::size_t s);
/// The same with the acting commands of the log given (acting_commands(log, model)):
/// each history entry carries the command acting from its time to the next sample's.
IntervalVector3 lag_initial_velocity(const FlightLog& log, const std::vector<IntervalVector3>& acting,
                                     std::size_t s, double sensor_box_m, const LagVelocityModel& model,
                                     bool* contradicted = nullptr);

}  // namespace tubewatch
