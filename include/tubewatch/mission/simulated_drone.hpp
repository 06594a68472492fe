#pragma once
// SimulatedDrone: the flight simulator's drone, one control loop at a time, for a
// loop that decides what to send next from what it sees (the replanning mission).
//
// The same parts as simulate_flight (simulation/flight_simulator.hpp): the drone
// plant (simulation/drone_plant.hpp: calibrated dynamics, bounded random wind,
// command latency, here with scripted gusts that push the drone towards a wall in a
// scenario) and the motion capture (noise, dropped frames). The true motion
// of a moving obstacle is its box moved at the midpoint of its velocity bounds.
// Deterministic for a seed.
#include <vector>

#include "tubewatch/scene/scene.hpp"
#include "tubewatch/simulation/drone_plant.hpp"
#include "tubewatch/simulation/flight_simulator.hpp"
#include "tubewatch/simulation/motion_capture.hpp"

namespace tubewatch {

class SimulatedDrone {
 public:
  /// Validates the settings (SettingError). The drone hovers at `start` at t = 0.
  SimulatedDrone(const SimulatorSettings& settings, const Vec3& start, std::vector<ScriptedGust> gusts);

  /// Integrates the true state up to t (>= the current time; an earlier t does nothing).
  void advance_to(double t) { plant_.advance_to(t); }
  /// The command sent at t acts from t + latency.
  void send(double t, const Vec3& command) { plant_.send(t, command); }
  /// The motion capture's reading at the current time (a repeated frame when dropped).
  Vec3 measure();
  const DroneState& truth() const noexcept { return plant_.state(); }
  double time() const noexcept { return plant_.time(); }

 private:
  DronePlant plant_;
  MotionCapture mocap_;
};

/// Where obstacle o truly is at time t (its box moved at the midpoint of its velocity
/// bounds; a static obstacle's box).
AlignedBox true_obstacle_box(const Obstacle& o, double t);

}  // namespace tubewatch
