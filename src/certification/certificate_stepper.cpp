// certify_flight one control period at a time (certificate_stepper.hpp); the tests
// and their soundness argument are flight_certificate.hpp's.
#include "tubewatch/certification/certificate_stepper.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "tubewatch/arithmetic/rounding.hpp"
#include "tubewatch/control/waypoint_tracker.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/geometry/box_distance.hpp"

namespace tubewatch {
namespace {

std::string fixed(double x, int digits = 3) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << x;
  return o.str();
}

void check_path(const std::vector<Vec3>& path) {
  if (path.size() < 2) {
    throw SettingError("certify: the path needs a start and a goal (got " + std::to_string(path.size()) +
                       " point(s))");
  }
  for (const Vec3& p : path) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      throw SettingError("certify: a way point is not finite");
    }
  }
}

// The route, after every check of the settings certify_flight makes (so a
// stepper is never built on invalid ones).
std::shared_ptr<const ClosedLoopRoute> checked_route(const UncertainModel& model, const PiSettings& pi,
                                                     std::vector<Vec3> path, const CertificateSettings& settings) {
  validate(pi);
  check_path(path);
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
  return std::make_shared<const ClosedLoopRoute>(ClosedLoopRoute{std::move(path), pi});
}

double sensor_box(const UncertainModel& model, const CertificateSettings& settings) {
  return settings.sensor_box_m.value_or(model.sensor_box_m.value_or(0.002));
}

}  // namespace

CertificateStepper::CertificateStepper(const Scene& scene, const UncertainModel& model, const PiSettings& pi,
                                       std::vector<Vec3> path, const CertificateSettings& settings)
    : settings_(settings),
      route_(checked_route(model, pi, std::move(path), settings)),
      obstacles_(std::make_shared<const ObstacleSets>(scene, scene.inflation)),
      // The zonotope's acting command keeps its correlation unless the hull is
      // twice as narrow (zonotope_closed_loop.hpp, kDefaultHullFactor; measured in
      // docs/certification.md), as in the monitor.
      stepper_(model, *route_, sensor_box(model, settings), settings.max_branches, settings.zonotope,
               ZonotopeClosedLoop::kDefaultHullFactor),
      dt_(Interval(1.0) / Interval(pi.rate_hz)), t_(settings.start_time_s) {
  const std::vector<Vec3>& p = route_->path;
  const double r = sensor_box(model, settings);
  const double half = settings.start_half_width_m.value_or(r);
  cert_.path = p;
  cert_.sensor_box_m = r;
  for (std::size_t i = 0; i < 3; ++i) {
    cert_.start_box[i] = Interval(p.front()[static_cast<int>(i)]).inflate(half);
    cert_.start_velocity[i] = Interval(-settings.start_speed_m_s, settings.start_speed_m_s);
  }
  if (settings.start_box) cert_.start_box = *settings.start_box;
  if (settings.start_velocity) cert_.start_velocity = *settings.start_velocity;
  for (std::size_t i = 0; i < 3; ++i) {
    if (cert_.start_box[i].is_empty() || !cert_.start_box[i].is_bounded() || cert_.start_velocity[i].is_empty() ||
        !cert_.start_velocity[i].is_bounded()) {
      throw SettingError("certify: the start set must be bounded and not empty");
    }
  }
  // The arena the drone's centre must stay in: shrunk by half the inflation (the
  // drone's half-size), each bound rounded inward (rounding.hpp: directed sums).
  const double h = 0.5 * scene.inflation;  // exact (a power-of-two scaling)
  for (int a = 0; a < 3; ++a) {
    arena_[static_cast<std::size_t>(a)] =
        Interval(rounding::add_up(scene.arena.min[a], h), rounding::sub_down(scene.arena.max[a], h));
  }
  const TrackerState first = initial_tracker_state(p, pi);
  // The commands sent before the start: the hovering drone's zero command, in
  // force from t = -latency (the earliest the delay line can still use).
  std::vector<SentCommand> sent;
  if (settings.sent_before) {
    sent = *settings.sent_before;
    for (std::size_t k = 0; k < sent.size(); ++k) {
      bool finite = std::isfinite(sent[k].t) && sent[k].t <= settings.start_time_s &&
                    (k == 0 || sent[k - 1].t <= sent[k].t);
      for (const Interval& u : sent[k].u) finite = finite && !u.is_empty() && u.is_bounded();
      if (!finite) throw SettingError("certify: sent_before must be bounded commands at increasing times <= start_time_s");
    }
  } else if (model.is_lag()) {
    const double l_hi = model.lag().latency.ub();
    sent.push_back({(Interval(settings.start_time_s) - Interval(l_hi)).lb(), {Interval(0.0), Interval(0.0), Interval(0.0)}});
  }
  // The tube's clock is the scene's (moving obstacles, the commands' send times).
  stepper_.reset(OpenLoopPropagator(model, cert_.start_box, cert_.start_velocity), PiState<Interval>{}, first,
                 settings.start_time_s, sent);
  if (stepper_.all_finished()) {
    status_ = Status::kCertified;
    cert_.certified = true;
    cert_.flight_time_s = 0.0;
  }
}

void CertificateStepper::fail(std::string why) {
  status_ = Status::kFailed;
  cert_.certified = false;
  cert_.reason = std::move(why);
  cert_.flight_time_s = std::numeric_limits<double>::infinity();
}

std::size_t CertificateStepper::min_planned_index() const {
  std::size_t m = route_->path.size();
  for (std::size_t b = 0; b < stepper_.branches(); ++b) m = std::min(m, stepper_.branch_tracker(b).planned_index);
  return m;
}

std::size_t CertificateStepper::max_planned_index() const {
  std::size_t m = 0;
  for (std::size_t b = 0; b < stepper_.branches(); ++b) m = std::max(m, stepper_.branch_tracker(b).planned_index);
  return m;
}

bool CertificateStepper::may_pass(std::size_t index) const {
  const PiSettings& pi = route_->pi;
  const double margin = std::max(pi.reach_margin, pi.final_margin);
  // The stepper's threshold is margin^2 with a relative slack far below 1 %
  // (closed_loop_stepper.cpp, kSwitchSlack); the squared distance's lower bound
  // below is outward-rounded.
  const double threshold = (Interval(margin) * Interval(margin)).ub() * 1.01;
  const double r = cert_.sensor_box_m;
  for (std::size_t b = 0; b < stepper_.branches(); ++b) {
    const TrackerState tr = stepper_.branch_tracker(b);
    if (tr.finished || tr.planned_index > index) return true;
    if (tr.planned_index < index || !tr.on_planned) continue;
    const PositionBox box = stepper_.branch_position(b);
    Interval d2(0.0);
    for (std::size_t i = 0; i < 3; ++i) {
      const double m = ((box[i] + Interval(-r, r)) - Interval(tr.target[static_cast<int>(i)])).mig();
      d2 += Interval(m) * Interval(m);
    }
    if (d2.lb() < threshold) return true;
  }
  return false;
}

void CertificateStepper::extend(std::vector<Vec3> path) {
  check_path(path);
  auto route = std::make_shared<const ClosedLoopRoute>(ClosedLoopRoute{std::move(path), route_->pi});
  stepper_.rebind(*route);  // checks the way points flown to (the old route is still alive here)
  route_ = std::move(route);
  cert_.path = route_->path;
}

CertificateStepper::Status CertificateStepper::step() {
  if (status_ != Status::kFlying) return status_;
  const double start = settings_.start_time_s;
  const std::size_t flying_to = min_planned_index();
  PositionBox over;
  try {
    // The first tick's way point is the initial state's: the controller chose it
    // at the start (one switch per loop).
    over = stepper_.advance(dt_, !first_tick_);
  } catch (const ValidationError& e) {
    fail(std::string("closed loop: ") + e.what());
    return status_;
  }
  first_tick_ = false;
  // A trajectory that has reached the goal has finished the certified flight.
  stepper_.drop_finished_branches();
  const Interval t1 = t_ + dt_;
  cert_.max_branches_seen = std::max(cert_.max_branches_seen, stepper_.branches());
  if (settings_.keep_boxes) cert_.steps.push_back({t_.lb(), t1.ub(), over, stepper_.branches()});

  bool finite = true;
  for (const Interval& c : over) finite = finite && c.is_bounded() && !c.is_empty();
  if (!finite) {
    fail("the tube is unbounded at t = " + fixed(t_.lb() - start) + " s");
    cert_.failed_waypoint = flying_to;
    cert_.failed_t = t_.lb();
    return status_;
  }
  CollisionVerdict verdict;
  obstacles_->check(over, t_.lb(), t1.ub(), &verdict);
  if (verdict.possible) {
    cert_.failed_obstacle = verdict.obstacle_index;
    cert_.failed_t = verdict.first_t;
    cert_.failed_waypoint = flying_to;
    cert_.clearance_m = 0.0;
    fail("the tube meets obstacle '" + verdict.obstacle + "' at t = " + fixed(verdict.first_t - start) +
         " s (flying to way point " + std::to_string(flying_to) + ")");
    return status_;
  }
  if (!box_inside(over, arena_)) {
    cert_.failed_t = t_.lb();
    cert_.failed_waypoint = flying_to;
    cert_.clearance_m = 0.0;
    fail("the tube leaves the arena (shrunk by the drone's half-size) at t = " + fixed(t_.lb() - start) +
         " s (flying to way point " + std::to_string(flying_to) + ")");
    return status_;
  }
  // The clearance: to each obstacle where it may be over the period, and to the
  // shrunk arena's faces.
  const AlignedBox ob = to_aligned_box(over);
  for (std::size_t i = 0; i < obstacles_->size(); ++i) {
    cert_.clearance_m = std::min(cert_.clearance_m, box_gap(ob, to_aligned_box(obstacles_->swept(i, t_.lb(), t1.ub()))));
  }
  for (std::size_t a = 0; a < 3; ++a) {
    cert_.clearance_m = std::min({cert_.clearance_m, over[a].lb() - arena_[a].lb(), arena_[a].ub() - over[a].ub()});
  }
  t_ = t1;
  if (stepper_.all_finished()) {
    status_ = Status::kCertified;
    cert_.certified = true;
    cert_.flight_time_s = t_.ub() - start;
  } else if (t_.lb() - start > settings_.max_flight_s) {
    fail("not every way point branch reached the goal within " + fixed(settings_.max_flight_s, 1) + " s");
  }
  return status_;
}

}  // namespace tubewatch
