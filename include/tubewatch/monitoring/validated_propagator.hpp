#pragma once
// The open-loop tube of an UncertainModel computed by the validated integrator
// (integration/validated_integrator.hpp) instead of the closed forms of
// models/model_flow.hpp: the product's "tubes integrated by a validated
// Runge-Kutta method (Heun, as in the paper; others too)".
//
// The same tube as OpenLoopPropagator: the logged command u_k held over each
// sample [t_k, t_{k+1}] (each t_k is a breakpoint of the integrator, so a step
// ends exactly there and the field switches its command; vector_field.hpp,
// on_segment), the start box of positions (and, for the lag model, of
// velocities), and per sample the box at t_{k+1} and the box over the sample.
//
// The model's vector field is written once as a template over the number type:
//  * affine, w' = [alpha] u + [beta]: state w (3), parameters alpha (3 for a
//    per-axis model, 9 row-major for a full matrix) then beta (3);
//  * lag, v' = ([k] u - v) / [tau] + [beta_v], w' = v: state (w, v) (6),
//    parameters k, tau, beta_v (3 each).
// The parameters are constant extra states of zero derivative (the integrator's
// InitialValueProblem::parameters), so their correlation with the state is kept.
//
// Parameter variation (uncertain_model.hpp):
//  * kConstant: one integration over the whole tube, the parameters one unknown
//    constant: encloses every solution of the uncertain ODE (the integrator's
//    guarantee, proved in validated_integrator.hpp).
//  * kPerSample: the parameters may take a new value at every sample. This is a
//    differential inclusion with piecewise-constant parameters; the integrator's
//    inclusion form (problem.disturbance) is a single additive box for the whole
//    run, so it cannot express "[alpha] u_k with the command of each sample" nor
//    a varying [tau], and is not used. Instead one validated integration is run
//    per sample, from the previous end box, with the parameters as fresh
//    constant states: exactly the authors' semantics (their code starts one
//    DynIbex integration per sample). Soundness: every trajectory of the
//    per-sample model is, over sample k, a solution with some constant
//    parameter value in the intervals from a state in the end box of sample
//    k - 1 (by induction), which the k-th integration encloses.
// Every box returned is an enclosure (outward-rounded interval/affine
// arithmetic plus the integrator's rigorous truncation-error bound); a step the
// integrator cannot validate throws ValidationError, never a partial tube.
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tubewatch/integration/integrator_settings.hpp"
#include "tubewatch/models/position_box.hpp"
#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch {

/// One held sample of a validated open-loop tube.
struct PropagatedSample {
  PositionBox at_end{};     ///< encloses the position at t_{k+1}
  PositionBox over_step{};  ///< encloses the position over [t_k, t_{k+1}]
};

/// Counters summed over the integrations of one tube.
struct ValidatedTubeStats {
  std::size_t integrations = 0;  ///< 1 for kConstant, one per sample for kPerSample
  std::size_t steps = 0;         ///< accepted integrator steps
  std::size_t rejected_steps = 0;
};

/// The integrator settings the monitor uses for a method: the integrator's
/// defaults (adaptive, absolute tolerance 1e-6) with 16 noise symbols per
/// component (a full-matrix affine model needs about 5 per component plus the
/// truncation-error symbols; 16 avoids condensing them away on a 15 s tube).
IntegratorSettings monitor_integrator_settings(IntegrationMethod method);

/// "exact" -> nullopt (the closed forms of models/model_flow.hpp); "heun", "euler",
/// "rk4", "taylor" -> the method. Throws SettingError otherwise.
std::optional<IntegrationMethod> parse_propagator(const std::string& name);

/// The open-loop tube from times[0]: commands[k] is held over [times[k], times[k+1]]
/// (times strictly increasing, commands.size() + 1 == times.size()). `start` is the
/// position box at times[0]; `start_velocity` the velocity box for the lag model
/// (ignored for the affine one). Returns one PropagatedSample per command.
/// Throws SettingError on mismatched sizes or non-increasing times, ValidationError
/// when a step cannot be validated. `stats`, when given, receives the counters.
std::vector<PropagatedSample> validated_open_loop_tube(const UncertainModel& model, const PositionBox& start,
                                                       const IntervalVector3& start_velocity,
                                                       std::span<const double> times,
                                                       std::span<const std::array<double, 3>> commands,
                                                       const IntegratorSettings& settings,
                                                       ValidatedTubeStats* stats = nullptr);

}  // namespace tubewatch
