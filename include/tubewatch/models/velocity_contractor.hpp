#pragma once
// The velocity contractor: an enclosure of the lag model's velocity at a
// measurement, from the measurements before it (finite differences, the model's
// bound on the acceleration, the sensor box). It starts every lag-model tube
// (open loop, closed loop, online) and checks each candidate in identification.
#include <array>
#include <cstddef>
#include <vector>

#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch {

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
