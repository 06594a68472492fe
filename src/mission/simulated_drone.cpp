// The stepped simulated drone of the mission loop (simulated_drone.hpp).
#include "tubewatch/mission/simulated_drone.hpp"

#include <utility>

namespace tubewatch {

namespace {
DroneState hovering_at(const Vec3& p) {
  DroneState s;
  s.position = p;
  return s;
}
}  // namespace

// The seeds (2s + 1 for the wind, 2s + 2 for the motion capture) are the mission's own
// streams, kept so that a mission's outcome for a seed does not change.
SimulatedDrone::SimulatedDrone(const SimulatorSettings& settings, const Vec3& start, std::vector<ScriptedGust> gusts)
    : plant_((validate(settings), settings), settings.seed * 2 + 1, hovering_at(start), Vec3{}, std::move(gusts)),
      mocap_(settings.mocap, settings.seed * 2 + 2) {}

Vec3 SimulatedDrone::measure() { return mocap_.read(plant_.time(), plant_.state().position); }

AlignedBox true_obstacle_box(const Obstacle& o, double t) {
  if (!o.velocity) return o.box;
  Vec3 shift;
  for (int i = 0; i < 3; ++i) {
    const auto& v = (*o.velocity)[static_cast<std::size_t>(i)];
    shift[i] = t * 0.5 * (v[0] + v[1]);
  }
  return {o.box.min + shift, o.box.max + shift};
}

}  // namespace tubewatch
