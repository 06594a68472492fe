// The closed-loop flight simulator and the open-loop replay (flight_simulator.hpp).
#include "tubewatch/simulation/flight_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "tubewatch/control/path_follower.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/simulation/seed_streams.hpp"
#include "tubewatch/simulation/drone_plant.hpp"

namespace tubewatch {

WindSettings SimulatorSettings::default_wind() {
  WindSettings w;
  // calibrate_wind on command.txt gives steady 0.092 / gust 0.153 (seed 1), 0.077 /
  // 0.129 (seed 2), 0.125 / 0.209 (seed 3): rounded mean (docs/simulator.md).
  w.steady_max = 0.10;
  w.gust_max = 0.16;
  w.gust_rate_hz = 0.5;
  w.gust_duration_s = 1.0;
  w.vertical_scale = 0.3;
  return w;
}

void validate(const SimulatorSettings& s) {
  validate(s.dynamics);
  validate(s.wind);
  validate(s.mocap);
  if (!(std::isfinite(s.integration_step_s) && s.integration_step_s > 0.0)) {
    throw SettingError("simulator setting integration_step_s: must be finite and > 0");
  }
  if (!(std::isfinite(s.max_duration_s) && s.max_duration_s > 0.0)) {
    throw SettingError("simulator setting max_duration_s: must be finite and > 0");
  }
}

SimulatedFlight simulate_flight(const std::vector<Vec3>& path, const PiSettings& controller,
                                const SimulatorSettings& settings) {
  validate(settings);
  PathFollower follower(path, controller);  // validates the controller and the path
  DroneState initial;
  initial.position = path.front();
  DronePlant plant(settings, derive_seed(settings.seed, 1), initial, Vec3{});
  MotionCapture mocap(settings.mocap, derive_seed(settings.seed, 2));

  SimulatedFlight out;
  out.log.format = LogFormat::kTubewatchCsv;
  out.log.source = "simulation (seed " + std::to_string(settings.seed) + ")";
  const double period = controller.period();
  const auto max_loops = static_cast<long long>(std::ceil(settings.max_duration_s / period));
  for (long long n = 0; n <= max_loops; ++n) {
    const double t = static_cast<double>(n) * period;  // no accumulated drift
    plant.advance_to(t);
    const Vec3 truth = plant.state().position;
    const Vec3 measured = mocap.read(t, truth);
    const FollowerOutput o = follower.step(measured);
    if (o.finished) {
      out.reached_goal = true;
      break;
    }
    FlightSample sample;
    sample.t = t;
    sample.position = measured;
    sample.command = o.command;
    sample.waypoint = o.waypoint;
    sample.waypoint_index = o.waypoint_index;
    sample.truth = truth;
    out.log.samples.push_back(sample);
    plant.send(t, o.command);
  }
  out.final_state = plant.state();
  if (!out.log.samples.empty()) {
    out.duration_s = out.log.samples.back().t - out.log.samples.front().t;
  }
  return out;
}

FlightLog replay_commands(const FlightLog& log, const SimulatorSettings& settings,
                          const Vec3& initial_velocity, const std::optional<Vec3>& acting_command) {
  validate(settings);
  if (log.samples.empty()) throw InputError({log.source, 0, ""}, "cannot replay an empty flight log");
  DroneState initial;
  initial.position = log.samples.front().position;
  initial.velocity = initial_velocity;
  DronePlant plant(settings, derive_seed(settings.seed, 1), initial,
                   acting_command.value_or(log.samples.front().command));
  plant.set_time(log.samples.front().t);
  // One fresh frame per logged sample (the log's own rate), whatever mocap.rate_hz says.
  MocapSettings per_sample = settings.mocap;
  per_sample.rate_hz = 1e9;
  MotionCapture mocap(per_sample, derive_seed(settings.seed, 2));
  FlightLog out;
  out.format = LogFormat::kTubewatchCsv;
  out.source = "replay of " + log.source + " (seed " + std::to_string(settings.seed) + ")";
  out.samples.reserve(log.samples.size());
  for (const FlightSample& r : log.samples) {
    plant.advance_to(r.t);
    FlightSample s = r;
    s.truth = plant.state().position;
    s.position = mocap.read(r.t - log.samples.front().t, *s.truth);
    out.samples.push_back(s);
    plant.send(r.t, r.command);
  }
  return out;
}

}  // namespace tubewatch
