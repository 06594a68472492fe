#pragma once
// Model identification: the tightest uncertain model under which the logged
// flights are explained, i.e. c_sub = 1 in open loop over a given horizon
// (issue 5, part 4; docs/identification.md).
//
// The tubes, windows and comparisons are exactly the open-loop monitor's
// (monitor.hpp): a tube starts at a measurement s from the box p_s +- r (r the
// sensor box half-width), the command u_j is held over [t_j, t_{j+1}], and every
// later measurement k up to the first one at or after t_s + h is compared: the
// box p_k +- r must lie inside the tube's box at t_k. Tubes start on the restart
// chain and, with a stride K > 0, at every K-th measurement.
//
// Affine model w' = [alpha] u + [beta], per axis, [alpha] = [A, B], [beta] = [L, H].
// On one axis, with T = t_k - t_s, d = p_k - p_s and, for kPerSample,
//   P = sum_j dt_j max(u_j, 0),  N = sum_j dt_j max(-u_j, 0)   (j = s .. k-1),
// or, for kConstant, with S = sum_j dt_j u_j,  P = max(S, 0), N = max(-S, 0),
// the tube's box at t_k is exactly (real arithmetic)
//   [p_s - r + A P - B N + L T,  p_s + r + B P - A N + H T]
// (min over alpha in [A, B] of alpha x is A x for x >= 0 and B x for x < 0), so
// the inclusion of p_k +- r reads, the r cancelling,
//   L <= (d - A P + B N) / T   and   H >= (d - B P + A N) / T   for every comparison.
// For fixed [A, B] the tightest [L, H] is therefore the min and the max of these
// right-hand sides: exact, in closed form.
//
// "Tightest" means: on each axis, the parameters minimise the mean over all
// comparisons of the tube box's width on that axis,
//   J(A, B) = 2 r + (B - A) mean(P + N) + (H(A, B) - L(A, B)) mean(T),
// among all [A, B] inside the search range and all [L, H] with c_sub = 1. J is
// convex in (A, B): H is a max of affine functions of (A, B) (convex), L a min of
// affine functions (concave), so J is affine + convex - concave. Minimising over
// B for each A keeps convexity (partial minimisation of a jointly convex function
// over a convex set, Boyd & Vandenberghe 3.2.5), so nested golden-section
// searches (exact for unimodal functions) find the global minimum to within the
// search tolerance on A and B; [L, H] is then exact for that [A, B].
//
// Soundness: the search uses plain doubles. Its result is accepted only after a
// guaranteed check (check_affine_inclusion): every exact tube bound above is
// enclosed with outward-rounded interval arithmetic, and each inclusion is
// proved when the enclosure of the tube's lower bound lies below the enclosure
// of the measurement box's lower bound (and likewise above). [L, H] are first
// computed as outward-rounded enclosures of the min and max; if a proof still
// fails (the enclosures of an active constraint overlap by a few ulps) [L, H]
// are widened by 2^k * 1e-12 m/s and the check repeated; ValidationError if 60
// attempts fail. A proved inclusion of the exact box implies the inclusion in
// the monitor's outward-rounded box, so the monitor then reports c_sub = 1.
//
// Lag model v' = ([k] u - v)/[tau] + [beta_v], w' = v (identify_lag), per axis
// (the axes are independent: diagonal [k], and the velocity contractor works per
// axis). The tube is the monitor's own arithmetic on one axis (lag_axis_advance,
// lag_axis_velocity_enclosure, the same functions as OpenLoopPropagator and
// lag_initial_velocity), with the step coefficients exp(-dt/tau) cached per [tau].
//  * For fixed [k], [tau], the tightest [beta_v] by bisections (to 0.3 %):
//    feasibility (c_sub = 1 on the axis) is monotone under widening [beta_v],
//    because every enclosure used is inclusion monotone, the contractor's
//    acceleration bound included. Symmetric [-w, w] first, then each bound.
//  * ([k], [tau]) by a coarse scan of point models (6 x 6: k over the lower half
//    of its range, tau log-spaced), then a compass search over (k centre, k radius,
//    tau centre, tau radius) that may widen them. Objective: the mean width of the
//    compared boxes on the axis. A local search: "tightest" is "no better
//    neighbour at the final step size", not a global optimum.
//  * v_max: the model's invariant speed bound. Under the model, with |u| <= U,
//    v' = (k u + tau beta - v) / tau points inwards wherever |v| > M =
//    mag(k) U + ub(tau) mag(beta_v), so [-M, M] is invariant and attracts every
//    velocity exponentially (time constant <= ub(tau)): a drone that has flown
//    under the model with such commands for a few tau has |v| <= M. With
//    v_max_invariant the model is written with v_max_i = min(v_max, M_i) (U the
//    logs' largest command), which removes the cold-start width of a tube whose
//    velocity is not yet known from measurements (the online monitor's first anchors).
//    It is an assumption of the model like the others; the search uses it for
//    every candidate (it is monotone in [beta_v], so the bisections stay valid).
//    Off by default: on the real flight it makes the open-loop fit wider (a tighter
//    initial velocity must be paid for by a wider [beta_v]: mean width 0.29/0.20/0.09 m
//    against 0.27/0.16/0.08 m) and the closed-loop tubes with it (docs/identification.md).
//  * The guaranteed check: the monitor's own open loop (open_loop_scores, i.e.
//    monitor_horizon with its outward-rounded OpenLoopPropagator, all axes at once)
//    must give c_sub = 1 on every training log; ValidationError otherwise.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch {

enum class IdentifiedKind { kAffine, kLag };

struct IdentifySettings {
  IdentifiedKind kind = IdentifiedKind::kAffine;
  double horizon_s = 1.0;        ///< tube length, s (> 0)
  std::size_t stride = 0;        ///< as MonitorSettings::stride: 0 = the restart chain only
  double sensor_box_m = 0.002;   ///< measurement half-width r, m (>= 0)
  /// kPerSample: the parameters may change at every sample (the paper's
  /// semantics); kConstant: one value per tube (tighter tubes, more assumptions).
  ParameterVariation variation = ParameterVariation::kPerSample;
  /// Affine: [alpha] is searched inside [alpha_min, alpha_max] on every axis,
  /// (m/s) per command unit.
  double alpha_min = -3.0, alpha_max = 3.0;
  double alpha_tolerance = 1e-7;  ///< golden-section stopping width on A and B
  /// Lag: search ranges for [k] ((m/s) per command unit) and [tau] (s), the
  /// a priori speed bound v_max (m/s) of the model, and the number of compass
  /// search refinements.
  double k_min = 0.0, k_max = 3.0;
  double tau_min = 0.02, tau_max = 5.0;
  double v_max = 2.0;
  int lag_refinements = 3;
  /// Lag: search and write v_max_i = min(v_max, mag(k_i) max|u_i| + ub(tau_i) mag(beta_v_i))
  /// (u over the logs), the model's own invariant speed bound (file comment); false: v_max.
  bool v_max_invariant = false;

  /// Throws SettingError naming the bad field.
  void validate() const;
};

/// The result on one axis.
struct AxisIdentification {
  Interval alpha;   ///< affine: [A, B]; lag: [k]
  Interval beta;    ///< affine: [L, H] (m/s); lag: [beta_v] (m/s^2)
  Interval tau;     ///< lag only, s
  double mean_width_m = 0.0;   ///< the objective J: mean tube width on this axis over the comparisons
  bool at_search_bound = false;  ///< a parameter bound ended on the search range's edge
};

struct Identification {
  UncertainModel model;                 ///< the identified model (name "identified")
  std::array<AxisIdentification, 3> axes;
  std::size_t logs = 0, tubes = 0, comparisons = 0;
  std::size_t widenings = 0;            ///< affine: times [beta] was widened for the proof
  bool verified = false;                ///< the guaranteed check proved c_sub = 1 (always true
                                        ///< when returned; kept for reports)
};

/// Identifies the model of settings.kind from the logs (each with at least two
/// samples). Throws SettingError on bad settings, InputError on an unusable log
/// (names it), ValidationError if the guaranteed check cannot be completed.
Identification identify_model(const std::vector<FlightLog>& logs, const IdentifySettings& settings);

/// For a GIVEN [alpha] = [A, B] on one axis (0, 1, 2) of an affine model: the
/// tightest [beta] (the closed form of the file comment, as an outward-rounded
/// enclosure of the exact min and max) and the objective J, mean_width_m. No
/// search, no check: a building block of identify_model, exposed so that its
/// optimality can be tested against any other [alpha].
AxisIdentification fit_affine_axis(const std::vector<FlightLog>& logs, const IdentifySettings& settings,
                                   std::size_t axis, Interval alpha);

/// The guaranteed c_sub check of an affine model with a per-axis (diagonal)
/// [alpha], in the monitor's open-loop windows: counts of comparisons and of
/// inclusions PROVED for the exact (real-arithmetic) tube, per axis and for the
/// whole box. A comparison not proved may still hold (an enclosure could not
/// decide it); inclusions_all == comparisons proves c_sub = 1.
struct InclusionCheck {
  std::size_t comparisons = 0;
  std::array<std::size_t, 3> inclusions_axis{};
  std::size_t inclusions_all = 0;
  bool all_proved() const noexcept { return inclusions_all == comparisons; }
};
InclusionCheck check_affine_inclusion(const std::vector<FlightLog>& logs,
                                      const UncertainModel& model, double horizon_s,
                                      std::size_t stride, double sensor_box_m);

/// The tube starts of the monitor's open-loop mode for one log: the restart
/// chain for horizon h plus every `stride`-th sample, each with its last
/// compared sample: pairs (s, e), s < e, increasing in s.
std::vector<std::pair<std::size_t, std::size_t>> open_loop_windows(const FlightLog& log,
                                                                   double horizon_s,
                                                                   std::size_t stride);

/// The monitor's open-loop scores (monitor_horizon, monitor.hpp) of `model` on each
/// log for one horizon, pooled over the logs: an independent check of an
/// identified model (it is the monitor's own code, with its outward-rounded
/// boxes) and its score on flights not used to identify it. Verdicts are not
/// computed (an obstacle-free scene is used). Counts are exact; the fractions
/// and the mean width are plain double quotients.
struct PooledScores {
  std::size_t comparisons = 0, intersections = 0, inclusions = 0, tubes = 0;
  double c_cap = 0.0, c_sub = 0.0, mean_width_m = 0.0, max_width_m = 0.0;
};
PooledScores open_loop_scores(const std::vector<FlightLog>& logs, const UncertainModel& model,
                              double horizon_s, std::size_t stride, double sensor_box_m);

/// The samples [first, last) of a log as a new log (times kept), for splitting a
/// flight into a training and a validation part. Throws SettingError when the
/// range is empty or out of bounds.
FlightLog slice_log(const FlightLog& log, std::size_t first, std::size_t last);

/// The log without its rows with t - t_first < seconds (an automatic take-off the
/// model does not cover; ../shared/data/tello-u2is/README.md asks it of data1.txt).
/// seconds <= 0: the log itself. Throws InputError (naming the log) when fewer
/// than two rows remain.
FlightLog drop_first_seconds(const FlightLog& log, double seconds);

}  // namespace tubewatch
