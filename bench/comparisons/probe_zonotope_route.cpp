// A probe for issue 12, not the product's monitor: the drone model's closed-loop
// zonotope (monitoring/zonotope_closed_loop.hpp) alone, without the box engine it
// is met with in `monitor --closed-loop-set zonotope`, on a synthetic route
// (0, 0, 1) -> (3, 0.5, 1) -> (3, 2.5, 1.2) at a regular 10.5 ms loop, from a
// start box and a velocity box at rest, commands zero before the start. It prints
// the tube's box sides over time, the branches and how many hold a pending
// switch. What it shows (docs/identification.md, "Pending switches"): with a
// point airframe and no noise or disturbance at all the set contracts towards one
// fixed target (--spacing 0) and grows with intermediate targets (--spacing
// 0.25), because the loop is then neutral along the path and each switch adds a
// term as long as the set is wide along it.
//
//   tubewatch_probe_zonotope_route [--model FILE] [--point-airframe] [--start-box R]
//       [--velocity-box V] [--sensor-box R] [--disturbance-scale F] [--spacing S]
//       [--saturation U] [--horizon S] [--every N]
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tubewatch/core/error.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/zonotope_closed_loop.hpp"
#include "tubewatch/models/model_file.hpp"

namespace {

struct Settings {
  std::string model = std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml";
  bool point_airframe = false;
  double start_box = 0.001, velocity_box = 0.001, sensor_box = 0.0, disturbance_scale = 0.0;
  double spacing = 0.25, saturation = 0.8, horizon = 8.0;
  int every = 48;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace tubewatch;
  Settings cfg;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--model") {
      cfg.model = next();
    } else if (a == "--point-airframe") {
      cfg.point_airframe = true;
    } else if (a == "--start-box") {
      cfg.start_box = std::atof(next());
    } else if (a == "--velocity-box") {
      cfg.velocity_box = std::atof(next());
    } else if (a == "--sensor-box") {
      cfg.sensor_box = std::atof(next());
    } else if (a == "--disturbance-scale") {
      cfg.disturbance_scale = std::atof(next());
    } else if (a == "--spacing") {
      cfg.spacing = std::atof(next());
    } else if (a == "--saturation") {
      cfg.saturation = std::atof(next());
    } else if (a == "--horizon") {
      cfg.horizon = std::atof(next());
    } else if (a == "--every") {
      cfg.every = std::atoi(next());
    } else {
      std::fprintf(stderr,
                   "usage: %s [--model FILE] [--point-airframe] [--start-box R] [--velocity-box V] [--sensor-box R] "
                   "[--disturbance-scale F] [--spacing S] [--saturation U] [--horizon S] [--every N]\n",
                   argv[0]);
      return 2;
    }
  }
  if (!(cfg.start_box >= 0.0) || !(cfg.velocity_box >= 0.0) || !(cfg.sensor_box >= 0.0) ||
      !(cfg.disturbance_scale >= 0.0) || !(cfg.spacing >= 0.0) || !(cfg.saturation > 0.0) || !(cfg.horizon > 0.0) ||
      cfg.every < 1) {
    std::fprintf(stderr,
                 "probe_zonotope_route: the boxes, --disturbance-scale and --spacing >= 0, --saturation and --horizon "
                 "> 0, --every >= 1\n");
    return 2;
  }
  try {
    UncertainModel model = load_model(cfg.model);
    if (!model.is_lag()) throw SettingError(cfg.model + ": not the drone model (kind lag)");
    LagVelocityModel& l = std::get<LagVelocityModel>(model.dynamics);
    if (cfg.point_airframe) {
      for (std::size_t i = 0; i < 3; ++i) {
        l.k[i] = Interval(0.5 * (l.k[i].lb() + l.k[i].ub()));
        l.tau[i] = Interval(0.5 * (l.tau[i].lb() + l.tau[i].ub()));
      }
      l.heading = Interval(0.5 * (l.heading.lb() + l.heading.ub()));
      l.latency = Interval(0.5 * (l.latency.lb() + l.latency.ub()));
    }
    for (Interval& d : l.beta_v) {
      const double c = 0.5 * (d.lb() + d.ub()), r = 0.5 * (d.ub() - d.lb()) * cfg.disturbance_scale;
      d = Interval(c - r, c + r);
    }
    ClosedLoopRoute route;
    route.path = {Vec3{0, 0, 1}, Vec3{3, 0.5, 1}, Vec3{3, 2.5, 1.2}};
    route.pi.saturation = cfg.saturation;
    route.pi.intermediate_spacing = cfg.spacing;
    const double dt = 0.0105;
    ZonotopeClosedLoop z(model, route, cfg.sensor_box, 4096);
    PositionBox b;
    for (int a = 0; a < 3; ++a) b[a] = Interval(route.path[0][a] - cfg.start_box, route.path[0][a] + cfg.start_box);
    const double vr = cfg.velocity_box;
    const IntervalVector3 v0{Interval(-vr, vr), Interval(-vr, vr), Interval(-vr, vr)};
    std::vector<SentCommand> sent;
    for (int j = 40; j >= 1; --j) sent.push_back({-j * dt, {Interval(0.0), Interval(0.0), Interval(0.0)}});
    z.reset(b, v0, initial_tracker_state(route.path, route.pi), 0.0, sent);
    std::printf("t_s,side_x_m,side_y_m,side_z_m,centre_x_m,centre_y_m,branches,pending\n");
    const int ticks = static_cast<int>(cfg.horizon / dt);
    for (int k = 1; k <= ticks; ++k) {
      z.advance(Interval(dt), k > 1);
      if (k % cfg.every != 0 && k != ticks) continue;
      const PositionBox h = z.hull();
      std::size_t pending = 0;
      for (std::size_t q = 0; q < z.branches(); ++q) pending += z.pure(q) ? 0 : 1;
      std::printf("%.3f,%.4f,%.4f,%.4f,%.3f,%.3f,%zu,%zu\n", k * dt, h[0].diam(), h[1].diam(), h[2].diam(), h[0].mid(),
                  h[1].mid(), z.branches(), pending);
      if (z.all_finished()) break;
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "probe_zonotope_route: %s\n", e.what());
    return 1;
  }
  return 0;
}
