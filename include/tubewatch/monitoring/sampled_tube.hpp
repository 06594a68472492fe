#pragma once
// Sampled closed-loop flights of the drone model from a tube's own start set: how
// much of a closed-loop tube's width is the model, and how much the enclosure adds;
// and an oracle for the tube on real logs.
//
// A closed-loop tube (closed_loop_tube.hpp) encloses every trajectory the model
// allows from its start set: the measured position +- the sensor box, the velocity
// contractor's box (velocity_contractor.hpp), the commands sent before, the tracker
// state. Its width has two sources: that set of trajectories itself (the model's
// intervals, the start set, the way point switches it allows) and what the
// enclosure adds to it (hulls of branches and of delayed commands, the wrapping of
// the lag loop in boxes). This file separates the two. It flies `flights`
// trajectories of the model from the same start set, each with one admissible
// choice of everything the model leaves open, and takes, at every compared sample,
// the hull of their positions.
//
// What the figure means: each sampled position is reachable under the model (see
// "one flight" below), so the hull of the samples is inside the hull of the
// reachable set, and its largest side estimates the exact tube's width from below.
// It is an estimate, not a validated bound: the flights are computed in double
// (closed form per piece, error ~1e-12 m, far below the widths compared) and a
// finite sample can only miss extremes, never add any. The tube's width over the
// sampled width is the engine's overestimation; the sampled width is what no
// engine can remove without a narrower model or start set.
//
// And the oracle: every sampled position must lie in the tube's box at its sample
// (escapes below), a check on real logs with the model a user monitors with.
//
// One flight (only the lag model, the drone's; ki = 0, the monitor's default):
//  - per axis k, tau and a disturbance d in beta_v; the latency L and the
//    heading psi: each at its lower bound, at its upper bound or uniform inside,
//    with probability 1/3 each (the extremes are where the hull's faces come from).
//    k, tau and psi are one per flight (the airframe's constants). L and d are
//    constant over the tube by default; with redraw_s > 0 they are drawn again
//    every redraw_s seconds from the tube's start, by the same rule: the model
//    lets both change at any time (d is per sample; the acting command is any
//    command in force at some time of t - [L], so a latency that changes, even
//    one that brings an earlier command back, is one of its flights). A constant
//    disturbance is one of the per-sample disturbances the model allows.
//  - the start position in the measured position +- sensor box, the start
//    velocity in the contractor's box (the tube's start set), the same draw rule;
//  - commands: the log's, up to the one sent at the tube's start (the stepper uses
//    those too), then at every control tick the P law (pi_controller.hpp) on the
//    position plus a measurement error drawn in +-sensor box, after the tracker's
//    switch test on the same measurement (waypoint_tracker.hpp), none at the first
//    tick (the logged loop already switched). After the goal, a command drawn at
//    +-saturation per axis (the stepper allows any saturated command: landing).
//  - the command acting at time t is the last one sent at or before t - L(t),
//    turned by R(psi); before the log's first command, that first command (any
//    command within u_max is allowed there).
//  - v' = (k a - v) / tau + d, w' = v is solved in closed form between events (a
//    tick, a command taking effect): v* = k a + tau d, v(h) = v* + (v0 - v*) e,
//    w(h) = w0 + v* h + (v0 - v*) tau (1 - e), e = exp(-h / tau).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch {

struct SampledTubeSettings {
  std::size_t flights = 64;   ///< sampled flights per tube (>= 1)
  std::uint64_t seed = 1;     ///< the draws' seed: the same seed gives the same figures
  /// 0: each flight's latency and disturbance constant over the tube; > 0: drawn
  /// again every redraw_s seconds (a latency and a disturbance that change, as the
  /// model allows). The same seed and redraw_s give the same figures.
  double redraw_s = 0.0;
};

/// The sampled flights of one tube: for each sample compared by the tube (in the
/// tube's order), the hull of the sampled positions there.
struct SampledTube {
  std::size_t start_sample = 0;
  std::vector<std::size_t> samples;
  std::vector<PositionBox> hull;
};

/// What the sampled flights say of a horizon's closed-loop tubes.
struct TubeTightness {
  std::size_t tubes = 0;           ///< tubes sampled (those whose start contradicts the model are left out)
  std::size_t comparisons = 0;     ///< compared samples over them
  double tube_mean_width_m = 0.0;     ///< mean largest side of the tubes' boxes there
  double sampled_mean_width_m = 0.0;  ///< mean largest side of the sampled hulls there
  /// Compared samples where some sampled position is outside the tube's box
  /// (needs the tubes' steps, MonitorSettings::keep_steps); 0 when the tubes are sound.
  std::size_t escapes = 0;
  std::size_t checked = 0;          ///< compared samples checked against the tube boxes
};

/// The sampled flights of the tube from sample s to `end_sample` (closed loop, as
/// closed_loop_tubes would compute it with `settings`). Throws SettingError for a
/// model other than the lag model, ki != 0, or a negative or non-finite redraw_s
/// (SampledTubeSettings::redraw_s). Deterministic given `seed` and `redraw_s`.
SampledTube sample_closed_loop_tube(const FlightLog& log, const UncertainModel& model, const MonitorSettings& settings,
                                    std::size_t s, std::size_t end_sample, std::size_t flights, std::uint64_t seed,
                                    double redraw_s = 0.0);

/// Samples every tube of `tubes` (closed_loop_tubes of the same log, model and
/// settings; with their steps kept, the positions are also checked against the
/// boxes) and compares the widths on the same samples.
TubeTightness measure_tightness(const FlightLog& log, const UncertainModel& model, const MonitorSettings& settings,
                                const std::vector<MonitoredTube>& tubes, const SampledTubeSettings& sampling);

}  // namespace tubewatch
