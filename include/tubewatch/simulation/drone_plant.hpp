#pragma once
// DronePlant: the simulated drone, its wind and its delayed command channel, advanced
// in time. The one place where the simulator's true motion is integrated: the
// closed-loop simulator (flight_simulator.hpp), the open-loop replay, and the
// mission's step-by-step drone (mission/simulated_drone.hpp) all drive it.
//
// Model (drone_dynamics.hpp, docs/simulator.md): a command sent at t acts from
// t + latency; between commands the dynamics are integrated by step_dynamics (RK4)
// in equal sub-steps of at most integration_step_s; the wind is the bounded random
// WindModel plus any scripted gusts active at the sub-step's start time.
// Deterministic for a wind seed.
#include <cstdint>
#include <deque>
#include <vector>

#include "tubewatch/geometry/vec3.hpp"
#include "tubewatch/simulation/drone_dynamics.hpp"
#include "tubewatch/simulation/flight_simulator.hpp"
#include "tubewatch/simulation/wind.hpp"

namespace tubewatch {

/// A deterministic gust: `velocity` (m/s) added to the wind for t in [t0, t1).
struct ScriptedGust {
  double t0 = 0.0, t1 = 0.0;
  Vec3 velocity;
};

class DronePlant {
 public:
  /// The drone in state `initial` at t = 0, `initial_command` acting. The settings are
  /// copied; they are expected to be valid (validate(SimulatorSettings)).
  DronePlant(const SimulatorSettings& settings, std::uint64_t wind_seed, const DroneState& initial,
             const Vec3& initial_command, std::vector<ScriptedGust> gusts = {});

  /// The command sent at time t acts from t + latency.
  void send(double t, const Vec3& command);
  /// Integrates from the current time to t_end; an earlier or equal t_end does nothing.
  void advance_to(double t_end);
  /// Sets the clock without moving the drone (a replay starting mid-flight).
  void set_time(double t) noexcept { t_ = t; }

  const DroneState& state() const noexcept { return state_; }
  double time() const noexcept { return t_; }

 private:
  struct Pending {
    double t_effective;
    Vec3 command;
  };
  SimulatorSettings s_;
  WindModel wind_;
  std::vector<ScriptedGust> gusts_;
  DroneState state_;
  Vec3 effective_;
  std::deque<Pending> pending_;
  double t_ = 0.0;
};

}  // namespace tubewatch
