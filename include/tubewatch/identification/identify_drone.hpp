#pragma once
// Identification of the drone model (issue 12): a velocity lag with a command
// latency and a heading offset, a bounded disturbance, and a noisy measurement,
//     v' = ([k] o R([psi]) u(t - [L]) - v) / [tau] + [d],   w' = v,
//     measurement = w + n,  |n_i| <= r,
// (uncertain_model.hpp: a LagVelocityModel with latency and heading, observation
// kNoisy), chosen so that it generalises to flights it has not seen.
//
// The method, in three steps (docs/identification.md, "The drone model"):
//  1. The airframe's parameters k, tau (per axis), L and psi (common) by least
//     squares on the position response (simulation/calibration.hpp: the 1 s
//     prediction error of the logged flight, closed form in k over a grid of L
//     and tau, golden section in psi), on all the data and (fold_span) on the
//     data without each block; the intervals are the span of those fits (and of
//     every log's) widened by the settings' margins (k and tau relative, L and psi
//     absolute), so they stay physical (no 0.03 s lags with +-8 m/s^2
//     disturbances) and say how well the data pin the airframe: a fit that moves
//     when a fifth of the flight is missing is not known better than that move.
//     (The margins around the one fit on all the data were too narrow for a
//     flight they had not seen: data1.txt missed 2.5 % at 3 s, 7.4 % at 15 s.)
//     Fits on single blocks of a 25 s flight are not used: an axis the drone
//     hardly moves along in a block makes them ill-conditioned (k_y from 0.06 to
//     0.77 over five blocks of command.txt).
//  2. The disturbance [d] per axis, for those intervals: the smallest that
//     explains every training comparison (the measured point inside the open-loop
//     tube of the true position, started from p_s +- r) over the horizon, by
//     bisection. Feasibility is monotone in [d]: every enclosure used (the lag's
//     closed form, the velocity contractor's acceleration bound) is inclusion
//     monotone, so a wider [d] gives a wider tube from the same start. Symmetric
//     [-w, w] (or, with symmetric_disturbance false, then each bound on its own).
//     Data that contradict the velocity contractor count as a failure.
//  3. Blocked cross-validation for the margin. For each block b, steps 1-2 are
//     repeated on the other blocks only (the least-squares fits skip every window
//     that reads block b, and with fold_span the fits without b and one more block
//     give the fold's span, the same rule as the final model's inside the fold's
//     data; the disturbance uses tubes that start outside block b
//     and stop at their own block's end: no comparison crosses into it) and the model is scored on block b
//     (c_cap, c_sub, the counts): that is the ESTIMATE of out-of-sample behaviour.
//     The block's own tightest [d] (same structure) says how much more it needed
//     than the fold's model, bound by bound: e_b = max(0, ub d_b - ub d_-b) above
//     and likewise below. The final model (steps 1-2 on all blocks) gets its [d]
//     widened by margin_factor * max_b e_b on each side: the margin every
//     left-out block needed beyond the model fitted without it, with a safety
//     factor. (Additive, not a factor: a fitted [d] may be [0, 0].) Last, [d] is
//     at least +-d_r, the resolution floor: the constant acceleration that moves
//     the lag by r over the horizon, d_r = r / (tau (H - tau (1 - exp(-H/tau)))).
//     A model error smaller than that cannot be told from the sensor's error by
//     any comparison, so no fit or fold can measure it; the floor assumes it is
//     there. (On command.txt the x axis is explained by its k and tau intervals
//     with [d] = [0, 0] in every fold, yet data1.txt misses it by up to 0.8 mm.)
// The k and tau intervals are the settings' margins around the least-squares
// fits' span, the margins fixed a priori. (Picking narrower ones by the training width, among
// 1/4, 1/2, 1 and 2 times them, took 1/4 on every axis: intervals fitted to the
// training flight; that search is gone.)
// What is PROVED: c_sub = 1 of the final model on the training logs, by the
// monitor's own outward-rounded open loop (open_loop_scores); ValidationError if
// not. What is ESTIMATED: the cross-validated scores, with the number of tubes
// and comparisons they rest on.
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/identification/identify.hpp"
#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch {

struct DroneIdentifySettings {
  double horizon_s = 1.0;       ///< tube length, s (> 0)
  std::size_t stride = 10;      ///< a tube at every stride-th sample besides the restart chain (0: chain only)
  double sensor_box_m = 0.005;  ///< measurement error bound r, m (>= 0)
  std::size_t blocks = 5;       ///< contiguous blocks per log for the spread and the cross-validation (>= 2)
  double v_max = 2.0;           ///< a priori |v| bound of the model, m/s
  double u_max = 1.0;           ///< a priori |u| bound before the known commands
  /// The intervals around the least-squares centre: k and tau relative (+-5 %,
  /// +-10 %: about the fit's resolution, docs/simulator.md), L (s) and psi (rad)
  /// absolute (+-0.02 s, two grid steps; +-0.05 rad, 3 degrees).
  double k_margin = 0.05, tau_margin = 0.10, latency_margin = 0.02, heading_margin = 0.05;
  /// The centre the margins widen (step 1): true (default), the span of the fit on
  /// the data and the fits that leave out one block each (a jackknife of the
  /// airframe: how far the least-squares values move when a block is missing);
  /// false, the fit on the data alone. The folds apply the same rule inside their
  /// own data (the fits without their block and one more), so the cross-validated
  /// scores estimate the procedure that made the final model.
  bool fold_span = true;
  double d_max = 50.0;          ///< the disturbance search bound, m/s^2
  /// [d] = [-w, w] (default): wind and unmodelled forces push both ways, and one
  /// flight may show only one side of them (command.txt climbs little: an
  /// asymmetric [d_z] fitted on it is narrow on the side data1.txt needs).
  /// false: each bound fitted on its own.
  bool symmetric_disturbance = true;
  /// The margin on [d] is this many times the most a left-out block needed (>= 1).
  /// Blocks of one flight share its air, battery and way points, so they are more
  /// alike than two flights are. 2 is a round a priori choice, not fitted to a
  /// validation flight.
  double margin_factor = 2.0;
  /// Seconds at each log's start used only as history (nullopt: warm_up_for(model)).
  std::optional<double> warm_up_s;
  /// The monitor's airframe split (MonitorSettings::airframe_splits,
  /// monitoring/airframe_split.hpp) the model is fitted and proved under: [d] is
  /// the tightest with which every comparison lies in the union of the tubes of
  /// tau cut into this many parts per axis, and the proof and the folds' scores
  /// use the monitor with the same split. A tighter enclosure needs the
  /// disturbance the flight really shows (the unsplit tube's slack, a tau that
  /// may change every step, explains part of it), so a model meant for
  /// `monitor --airframe-splits N` is identified with N. 1 (default): none.
  std::size_t airframe_splits = 1;

  /// Throws SettingError naming the bad field.
  void validate() const;
};

/// One fold of the cross-validation: the model fitted without block `block`, scored on it.
struct DroneFold {
  std::size_t block = 0;
  PooledScores held_out;     ///< c_cap, c_sub, widths, counts on the left-out block
  /// e_b per axis: how much lower / higher the block's own tightest [d] reaches than
  /// the fold's (0 when inside it), m/s^2.
  std::array<double, 3> extra_lo{}, extra_hi{};
};

struct DroneIdentification {
  UncertainModel model;                 ///< the final model (kind lag, latency, heading, observation kNoisy)
  UncertainModel model_unscaled;        ///< the same before the cross-validated margin
  /// The margin added to [d] below and above, per axis: margin_factor * max_b e_b (m/s^2).
  std::array<double, 3> margin_lo{}, margin_hi{};
  /// Per axis, the resolution floor d_r of [d] (m/s^2).
  std::array<double, 3> resolution_floor{};
  std::vector<DroneFold> folds;
  PooledScores training;                ///< the final model's scores on the training logs (c_sub = 1, proved)
  PooledScores cross_validated;         ///< the folds' held-out scores pooled (unscaled fold models)
  std::size_t logs = 0, tubes = 0, comparisons = 0;
  /// The least-squares fits (k and tau per axis, L, psi): for each fold in block
  /// order, then for all blocks, one per training log.
  struct BlockFit {
    std::array<double, 3> k{}, tau{};
    double latency_s = 0.0, heading_rad = 0.0;
  };
  std::vector<BlockFit> block_fits;
};

/// Identifies the drone model on the logs. Throws SettingError on bad settings,
/// InputError on a log too short for the blocks, ValidationError if the final
/// check cannot prove c_sub = 1.
DroneIdentification identify_drone(const std::vector<FlightLog>& logs, const DroneIdentifySettings& settings);

/// The open-loop scores of a model on the tubes of `logs` that start and end
/// inside samples [first[i], last[i]) of log i (the monitor's windows after the
/// warm-up), pooled: the held-out score of a fold. `first`/`last` per log;
/// airframe_splits as MonitorSettings'.
PooledScores open_loop_scores_in(const std::vector<FlightLog>& logs, const std::vector<std::size_t>& first,
                                 const std::vector<std::size_t>& last, const UncertainModel& model,
                                 double horizon_s, std::size_t stride, double sensor_box_m, double warm_up_s,
                                 std::size_t airframe_splits = 1);

}  // namespace tubewatch
