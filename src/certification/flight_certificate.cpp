#include "tubewatch/certification/flight_certificate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "tubewatch/arithmetic/rounding.hpp"
#include "tubewatch/control/waypoint_tracker.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/geometry/box_distance.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/obstacle_sets.hpp"

namespace tubewatch {
namespace {

std::string fixed(double x, int digits = 3) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << x;
  return o.str();
}

}  // namespace

FlightCertificate certify_flight(const Scene& scene, const UncertainModel& model, const PiSettings& pi,
                                 const std::vector<Vec3>& path, const CertificateSettings& settings) {
  const auto wall0 = std::chrono::steady_clock::now();
  validate(pi);
  if (path.size() < 2) throw SettingError("certify: the path needs a start and a goal (got " +
                                          std::to_string(path.size()) + " point(s))");
  for (const Vec3& p : path) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      throw SettingError("certify: a way point is not finite");
    }
  }
  const double r = settings.sensor_box_m.value_or(model.sensor_box_m.value_or(0.002));
  const double half = settings.start_half_width_m.value_or(r);
  if (!(r >= 0.0) || !std::isfinite(r)) throw SettingError("certify: sensor_box_m must be finite and >= 0");
  if (!(half >= 0.0) || !std::isfinite(half)) throw SettingError("certify: start_half_width_m must be finite and >= 0");
  if (!(settings.start_speed_m_s >= 0.0) || !std::isfinite(settings.start_speed_m_s)) {
    throw SettingError("certify: start_speed_m_s must be finite and >= 0");
  }
  if (!std::isfinite(settings.start_time_s)) throw SettingError("certify: start_time_s must be finite");
  if (!(settings.max_flight_s > 0.0) || !std::isfinite(settings.max_flight_s)) {
    throw SettingError("certify: max_flight_s must be finite and > 0");
  }

  FlightCertificate cert;
  cert.path = path;
  cert.sensor_box_m = r;
  for (std::size_t i = 0; i < 3; ++i) {
    cert.start_box[i] = Interval(path.front()[static_cast<int>(i)]).inflate(half);
    cert.start_velocity[i] = Interval(-settings.start_speed_m_s, settings.start_speed_m_s);
  }
  if (settings.start_box) cert.start_box = *settings.start_box;
  if (settings.start_velocity) cert.start_velocity = *settings.start_velocity;
  for (std::size_t i = 0; i < 3; ++i) {
    if (cert.start_box[i].is_empty() || !cert.start_box[i].is_bounded() || cert.start_velocity[i].is_empty() ||
        !cert.start_velocity[i].is_bounded()) {
      throw SettingError("certify: the start set must be bounded and not empty");
    }
  }

  // The arena the drone's centre must stay in: shrunk by half the inflation (the
  // drone's half-size), each bound rounded inward (rounding.hpp: directed sums).
  const double h = 0.5 * scene.inflation;  // exact (a power-of-two scaling)
  PositionBox arena{};
  for (int a = 0; a < 3; ++a) {
    arena[static_cast<std::size_t>(a)] =
        Interval(rounding::add_up(scene.arena.min[a], h), rounding::sub_down(scene.arena.max[a], h));
  }
  const ObstacleSets obstacles(scene, scene.inflation);

  ClosedLoopRoute route{path, pi};
  // The zonotope's acting command keeps its correlation unless the hull is twice
  // as narrow (zonotope_closed_loop.cpp): measured in docs/certification.md.
  ClosedLoopStepper stepper(model, route, r, settings.max_branches, settings.zonotope, 2.0);
  const TrackerState first = initial_tracker_state(path, pi);
  // The commands sent before the start: the hovering drone's zero command, in
  // force from t = -latency (the earliest the delay line can still use).
  std::vector<SentCommand> sent;
  if (model.is_lag()) {
    const double l_hi = model.lag().latency.ub();
    sent.push_back({(Interval(0.0) - Interval(l_hi)).lb(), {Interval(0.0), Interval(0.0), Interval(0.0)}});
  }
  stepper.reset(OpenLoopPropagator(model, cert.start_box, cert.start_velocity), PiState<Interval>{}, first, 0.0,
                sent);

  const Interval dt = Interval(1.0) / Interval(pi.rate_hz);
  Interval t(settings.start_time_s);
  bool first_tick = true;
  auto fail = [&](std::string why) {
    cert.certified = false;
    cert.reason = std::move(why);
    cert.flight_time_s = std::numeric_limits<double>::infinity();
  };
  for (;;) {
    if (stepper.all_finished()) {
      cert.certified = true;
      cert.flight_time_s = t.ub() - settings.start_time_s;
      break;
    }
    if (t.lb() - settings.start_time_s > settings.max_flight_s) {
      fail("not every way point branch reached the goal within " + fixed(settings.max_flight_s, 1) + " s");
      break;
    }
    std::size_t flying_to = path.size();
    for (std::size_t b = 0; b < stepper.branches(); ++b) {
      flying_to = std::min(flying_to, stepper.branch_tracker(b).planned_index);
    }
    PositionBox over;
    try {
      // The first tick's way point is the initial state's: the controller
      // chose it at the start (one switch per loop).
      over = stepper.advance(dt, !first_tick);
    } catch (const ValidationError& e) {
      fail(std::string("closed loop: ") + e.what());
      break;
    }
    first_tick = false;
    // A trajectory that has reached the goal has finished the certified flight.
    stepper.drop_finished_branches();
    const Interval t1 = t + dt;
    cert.max_branches_seen = std::max(cert.max_branches_seen, stepper.branches());
    if (settings.keep_boxes) cert.steps.push_back({t.lb(), t1.ub(), over, stepper.branches()});

    bool finite = true;
    for (const Interval& c : over) finite = finite && c.is_bounded() && !c.is_empty();
    if (!finite) {
      fail("the tube is unbounded at t = " + fixed(t.lb() - settings.start_time_s) + " s");
      cert.failed_waypoint = flying_to;
      cert.failed_t = t.lb();
      break;
    }
    CollisionVerdict verdict;
    obstacles.check(over, t.lb(), t1.ub(), &verdict);
    if (verdict.possible) {
      cert.failed_obstacle = verdict.obstacle_index;
      cert.failed_t = verdict.first_t;
      cert.failed_waypoint = flying_to;
      cert.clearance_m = 0.0;
      fail("the tube meets obstacle '" + verdict.obstacle + "' at t = " +
           fixed(verdict.first_t - settings.start_time_s) + " s (flying to way point " +
           std::to_string(flying_to) + ")");
      break;
    }
    if (!box_inside(over, arena)) {
      cert.failed_t = t.lb();
      cert.failed_waypoint = flying_to;
      cert.clearance_m = 0.0;
      fail("the tube leaves the arena (shrunk by the drone's half-size) at t = " +
           fixed(t.lb() - settings.start_time_s) + " s (flying to way point " + std::to_string(flying_to) + ")");
      break;
    }
    // The clearance: to each obstacle where it may be over the period, and to
    // the shrunk arena's faces.
    const AlignedBox ob = to_aligned_box(over);
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      cert.clearance_m = std::min(cert.clearance_m, box_gap(ob, to_aligned_box(obstacles.swept(i, t.lb(), t1.ub()))));
    }
    for (std::size_t a = 0; a < 3; ++a) {
      cert.clearance_m = std::min({cert.clearance_m, over[a].lb() - arena[a].lb(), arena[a].ub() - over[a].ub()});
    }
    t = t1;
  }
  cert.compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return cert;
}

}  // namespace tubewatch
