#pragma once
// The model's flow over one step: the enclosure of every position (and, for the
// lag model, velocity) an UncertainModel allows when a known command, or a box of
// commands, is held over the step. Open-loop tubes are these steps in a row
// (monitoring/monitor.hpp), closed-loop tubes the same steps under the PI law
// (monitoring/closed_loop_stepper.hpp).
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

#include "tubewatch/models/position_box.hpp"
#include "tubewatch/models/uncertain_model.hpp"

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
  PositionBox step(const Interval& dt, const IntervalVector3& u);  // FMA clones (model_flow.cpp)

  const PositionBox& position() const noexcept { return position_; }
  /// Replace the state by the hull of this state and `other`'s (same model and
  /// start): an enclosure of both (used to merge closed-loop branches).
  void hull_with(const OpenLoopPropagator& other) noexcept;
  /// Intersect the current position enclosure with `box`, a set known to contain
  /// the true position (a closed-loop branch that switched way point: its
  /// controller saw the measurement near the target). Exact (an intersection of
  /// boxes). The affine model with constant parameters recomputes its position
  /// from the start at every step, so there only position() is narrowed.
  void restrict_position(const PositionBox& box) noexcept;
  /// Lag model: intersect the velocity enclosure with `box`, a set known to hold
  /// the true velocity (another sound enclosure of the same state). Exact.
  void restrict_velocity(const IntervalVector3& box) noexcept;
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

}  // namespace tubewatch
