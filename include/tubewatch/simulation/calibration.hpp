#pragma once
// Calibration of the simulated drone on a real flight log, and the figure of merit
// that compares the simulator with the real drone: the error of predicting the
// position `horizon` seconds ahead from the logged state and the logged commands.
//
// The predictor (per axis, first-order lag plus latency, drone_dynamics.hpp with
// wind = 0 and drag = 0):
//   from a sample i, the state is the measured position x_i and the velocity v_i that
//   the model implies from x_i, the measurement x_b velocity_window_s earlier and the
//   commands in between (causal: only past measurements); the commands u(t - latency) over [t_i, t_j] come from the log (each
//   held until the next logged one); the predicted x_j at the first sample with
//   t_j >= t_i + horizon is the exact solution of v' = (k u(t - L) - v) / tau,
//   x' = v, with the command held piecewise constant between logged samples.
//
// The fit: for each latency L and time constant tau of the grids, the gain k of each
// axis that minimises the sum over windows of the squared prediction errors is linear
// least squares (the prediction is affine in k), solved in closed form; the (L, tau)
// pair with the least error is kept (L common to the three axes: one radio link; tau
// per axis). With fit_yaw, the commands are first turned by a yaw offset found by a
// golden-section search (drone_dynamics.hpp). This is least squares on the position response rather than on
// differentiated velocities, which the 2 mm mocap noise would swamp (the noise on a
// 10 ms finite difference is about 0.3 m/s, more than the flight's speed).
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/simulation/drone_dynamics.hpp"
#include "tubewatch/simulation/flight_simulator.hpp"

namespace tubewatch {

struct CalibrationOptions {
  double horizon_s = 1.0;           ///< prediction horizon, s (> 0)
  double velocity_window_s = 0.2;   ///< span of the velocity observer, s (> 0)
  std::vector<double> tau_grid;     ///< candidate tau (s); empty: 0.05, 0.10, ..., 1.50
  std::vector<double> latency_grid; ///< candidate latency (s); empty: 0, 0.01, ..., 0.60
  std::size_t stride = 1;           ///< use every stride-th sample as a window start (>= 1)
  bool fit_yaw = true;              ///< also fit DroneDynamics::yaw_offset_rad (else 0)
  /// Time ranges [from, to) of the log left out of the fit: a window is skipped when
  /// the data it reads (from its velocity window's start minus the largest latency
  /// of the grid to its end) meets one of them (held-out blocks of a cross-validation).
  std::vector<std::pair<double, double>> exclude_s;
};

/// Per-axis and 3-D root mean square of the horizon-ahead prediction errors (metres).
struct PredictionError {
  std::array<double, 3> rms_axis{};  ///< per axis x, y, z
  double rms_m = 0.0;                ///< sqrt(mean |error|^2) over windows (3-D)
  std::size_t windows = 0;           ///< number of predictions compared
};

struct CalibrationResult {
  DroneDynamics dynamics;       ///< fitted gains and tau (first order), latency; drag 0
  PredictionError fitted;       ///< the fitted model's prediction error on the log
  PredictionError integrator;   ///< the same for the model w' = u (k = 1, no lag): a baseline
};

/// Fits a first-order lag plus latency per axis on the log (see the file comment).
/// Throws InputError when the log is too short for one window, SettingError on bad
/// options.
CalibrationResult calibrate_dynamics(const FlightLog& log, const CalibrationOptions& options = {});

/// The prediction error of a first-order model on a log (the predictor of the file
/// comment). Throws SettingError when an axis of `model` is not first order.
PredictionError prediction_error(const FlightLog& log, const DroneDynamics& model,
                                 const CalibrationOptions& options = {});

/// The model w' = u (the position integrates the logged command): its prediction error.
PredictionError integrator_prediction_error(const FlightLog& log,
                                            const CalibrationOptions& options = {});

/// The simulator against the real flight: the same predictor with the same model, on
/// the real log and on the simulator driven open loop by the real log's commands
/// (replay_commands, initial velocity from the log). Similar numbers mean that the
/// simulator is as (un)predictable as the real drone.
struct SimulatorComparison {
  PredictionError real;       ///< on the real log
  PredictionError simulated;  ///< on the replayed log (simulated measurements)
  double replay_rms_m = 0.0;  ///< RMS distance between replayed truth and real positions
};
SimulatorComparison compare_with_simulator(const FlightLog& real, const SimulatorSettings& settings,
                                           const CalibrationOptions& options = {});

/// Calibrates the disturbance level: scales the wind bounds (steady_max and gust_max
/// together, the shape of settings.wind, or of the default wind when both are 0) so
/// that compare_with_simulator gives the simulator the real log's prediction error.
/// The wind is everything the lag model does not explain, as a bounded disturbance.
/// For a fixed seed the wind is the scale times a fixed signal, so the error grows
/// with the scale and a bisection over [0, 64] finds it (24 halvings). Returns the
/// settings with the scaled wind.
SimulatorSettings calibrate_wind(const FlightLog& real, SimulatorSettings settings,
                                 const CalibrationOptions& options = {});

}  // namespace tubewatch
