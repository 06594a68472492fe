#pragma once
// Domain randomisation: one flight's simulator settings drawn at random, around a base
// (by default the simulator's defaults, fitted on the authors' real flight,
// docs/simulator.md), so that a batch of simulated flights covers the drones the
// monitor may meet rather than the one fitted Tello.
//
// Each drawn parameter is uniform in its range, with its own stream: the value of
// stream i is derived from the seed by SplitMix64 (as the simulator derives its noise
// sources' seeds, flight_simulator.cpp), so the same seed gives the same draw, on any
// platform (no std:: distribution is used), and adding a parameter later does not
// change the others' draws.
//
//   gain of axis a     = base gain_a * U(gain_scale)          (independently per axis)
//   tau of axis a      = base tau_a  * U(tau_scale)           (independently per axis)
//   latency_s          = U(latency_s)                         (common: one radio link)
//   yaw_offset_rad     = base yaw + U(yaw_offset_delta_deg) * pi / 180
//   wind.steady_max    = base steady_max * U(wind_steady_scale)
//   wind.gust_max      = base gust_max   * U(wind_gust_scale)
//   mocap.noise        = U(mocap_noise_m)
// Everything else (the lag order and damping, drag, the gust rate and duration, the
// frame rate and drop probability, the integration step, the duration, the seed) is the
// base's.
//
// Default ranges and why (the fitted values are in docs/simulator.md). One real flight
// fixes the centre; the widths are judgement, not measurement: they are meant to cover
// what that single fit cannot pin down (another battery level, another Tello, another
// take-off), comfortably beyond the fit's own resolution:
//   - gain_scale [0.8, 1.2]: +-20 %. The fit recovers known gains within 6 %
//     (Calibration.RecoversKnownDynamicsFromASimulatedFlight); x and y already differ
//     by a factor of two on the same drone.
//   - tau_scale [0.75, 1.25]: +-25 %. The fit's tau grid step, 0.05 s, is 8-17 % of
//     the fitted taus (0.30-0.65 s) and the fit recovers tau within 0.05 s.
//   - latency_s [0.20, 0.40] s: the fitted 0.29 s plus or minus about 0.1 s of Wi-Fi
//     link jitter (assumed; the fit alone is good to 0.02 s). Absolute, not a factor:
//     it is the link's, not the airframe's.
//   - yaw_offset_delta_deg [-10, 10] degrees around the fitted 16.9 degrees: the fit
//     is good to 0.03 rad (1.7 degrees), the heading at take-off need not repeat.
//   - wind_steady_scale, wind_gust_scale [0.5, 1.5], each: calibrate_wind on the real
//     flight gives 0.77-1.25 (steady) and 0.81-1.31 (gusts) times the default across
//     seeds 1-3; half to one and a half times covers that with room to spare.
//   - mocap_noise_m [0.001, 0.003] m: the paper's "around 2 mm", plus or minus 1 mm.
//     Absolute: the default 2 mm is the paper's figure, not a fit.
#include <array>
#include <cstdint>
#include <string>

#include "tubewatch/simulation/flight_simulator.hpp"

namespace tubewatch {

/// A closed range [min, max] of a drawn parameter.
struct RandomRange {
  double min = 0.0;
  double max = 0.0;
};

/// The ranges of domain randomisation (see the file comment for their meaning and
/// for why the defaults are what they are).
struct DomainRandomization {
  RandomRange gain_scale{0.8, 1.2};               ///< factor on each axis's gain (>= 0)
  RandomRange tau_scale{0.75, 1.25};              ///< factor on each axis's tau (> 0)
  RandomRange latency_s{0.20, 0.40};              ///< the common latency, seconds (>= 0)
  RandomRange yaw_offset_delta_deg{-10.0, 10.0};  ///< added to the base yaw offset, degrees (|.| <= 180)
  RandomRange wind_steady_scale{0.5, 1.5};        ///< factor on wind.steady_max (>= 0)
  RandomRange wind_gust_scale{0.5, 1.5};          ///< factor on wind.gust_max (>= 0)
  RandomRange mocap_noise_m{0.001, 0.003};        ///< motion capture noise half-width, metres (>= 0)
};

/// Throws SettingError naming the field (e.g. "tau_scale.min") when a bound is not
/// finite, is negative where a negative value makes no sense (every range but
/// yaw_offset_delta_deg, which is signed and must lie in [-180, 180]; tau_scale.min
/// must be > 0), or when min > max.
void validate(const DomainRandomization& ranges);

/// One flight's settings: `base` with the parameters of the file comment drawn from
/// `ranges` with `seed`. Deterministic: the same (base, seed, ranges) give the same
/// settings. The result's own `seed` (the flight's noise) is base.seed, unchanged.
/// Throws SettingError on bad ranges or base settings, or when the drawn settings are
/// out of the simulator's ranges (e.g. a yaw offset beyond pi), naming the field.
SimulatorSettings randomize_settings(const SimulatorSettings& base, std::uint64_t seed,
                                     const DomainRandomization& ranges = {});

/// The parameters domain randomisation draws, as flown: plain numbers, to print or to
/// put in a JSON summary.
struct DrawnParameters {
  std::array<double, 3> gain{};   ///< k per axis x, y, z (m/s per command unit)
  std::array<double, 3> tau{};    ///< lag time constant per axis, s
  double latency_s = 0.0;         ///< common command latency, s
  double yaw_offset_deg = 0.0;    ///< yaw of the body frame relative to the arena, degrees
  double wind_steady_max_mps = 0.0;  ///< bound of the steady wind per axis, m/s
  double wind_gust_max_mps = 0.0;    ///< bound of the gusts per axis, m/s
  double mocap_noise_m = 0.0;     ///< motion capture noise half-width, m
};

/// The randomised parameters of `settings` (drawn or not: it reads them).
DrawnParameters drawn_parameters(const SimulatorSettings& settings);

/// One line; for the defaults: "gain 0.650/0.340/0.190 tau 0.650/0.600/0.300 s latency
/// 0.290 s yaw 16.9 deg wind 0.100+0.160 m/s noise 2.00 mm".
std::string to_string(const DrawnParameters& p);

}  // namespace tubewatch
