// The simulated drone advanced in time (drone_plant.hpp).
#include "tubewatch/simulation/drone_plant.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace tubewatch {

DronePlant::DronePlant(const SimulatorSettings& settings, std::uint64_t wind_seed, const DroneState& initial,
                       const Vec3& initial_command, std::vector<ScriptedGust> gusts)
    : s_(settings), wind_(settings.wind, wind_seed), gusts_(std::move(gusts)), state_(initial),
      effective_(initial_command) {}

void DronePlant::send(double t, const Vec3& command) { pending_.push_back({t + s_.dynamics.latency_s, command}); }

void DronePlant::advance_to(double t_end) {
  const double span = t_end - t_;
  if (!(span > 0.0)) return;
  const int steps = std::max(1, static_cast<int>(std::ceil(span / s_.integration_step_s - 1e-9)));
  const double h = span / steps;
  for (int k = 0; k < steps; ++k) {
    const double t = t_ + k * h;
    // A tolerance of a micro-second: a command due "now" in floating point acts now.
    while (!pending_.empty() && pending_.front().t_effective <= t + 1e-6) {
      effective_ = pending_.front().command;
      pending_.pop_front();
    }
    Vec3 wind = wind_.at(t);
    for (const ScriptedGust& g : gusts_) {
      if (t >= g.t0 && t < g.t1) wind = wind + g.velocity;
    }
    state_ = step_dynamics(s_.dynamics, state_, effective_, wind, h);
  }
  t_ = t_end;
}

}  // namespace tubewatch
