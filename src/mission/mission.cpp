// The replanning mission loop (mission.hpp).
#include "tubewatch/mission/mission.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include "tubewatch/certification/flight_certificate.hpp"
#include "tubewatch/control/path_follower.hpp"
#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/core/yaml_reader.hpp"
#include "tubewatch/geometry/box_distance.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/monitoring/online_monitor.hpp"
#include "tubewatch/planning/path_postprocess.hpp"
#include "tubewatch/scene/scene_checker.hpp"

namespace tubewatch {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << v;
  return s.str();
}

std::string fmt(const Vec3& p) { return "(" + fmt(p.x) + ", " + fmt(p.y) + ", " + fmt(p.z) + ")"; }

}  // namespace

Scene mission_planning_scene(const Scene& scene, const std::vector<double>& margin, double t, double lookahead) {
  if (margin.size() != scene.obstacles.size()) throw SettingError("mission_planning_scene: one margin per obstacle");
  if (!(std::isfinite(t) && t >= 0) || !(std::isfinite(lookahead) && lookahead >= 0)) {
    throw SettingError("mission_planning_scene: t and lookahead must be finite and >= 0");
  }
  // [t, t + lookahead], its upper bound rounded up (interval addition).
  const Interval window = Interval(t) + Interval(0.0, lookahead);
  Scene ps = scene;
  for (std::size_t i = 0; i < ps.obstacles.size(); ++i) {
    Obstacle& o = ps.obstacles[i];
    if (o.velocity) {
      // The obstacle at time tau lies in box + tau * v with v in [velocity]:
      // over the window, in box + window * [velocity] (interval product and sum,
      // outward-rounded: an enclosure).
      AlignedBox b = o.box;
      for (int a = 0; a < 3; ++a) {
        const auto& v = (*o.velocity)[static_cast<std::size_t>(a)];
        const Interval sweep = window * Interval(v[0], v[1]);
        b.min[a] = (Interval(o.box.min[a]) + sweep).lb();
        b.max[a] = (Interval(o.box.max[a]) + sweep).ub();
      }
      o.box = b;
      o.velocity.reset();
    }
    o.box = o.box.inflated(margin[i]);
  }
  return ps;
}

namespace {

double true_clearance(const Scene& scene, const Vec3& p, double t) {
  double c = std::numeric_limits<double>::infinity();
  for (const Obstacle& o : scene.obstacles) c = std::min(c, distance_to_box(p, true_obstacle_box(o, t)));
  return c;
}

}  // namespace

void MissionSettings::validate() const {
  auto positive = [](double v, const char* n) {
    if (!(std::isfinite(v) && v > 0.0)) throw SettingError(std::string("mission setting ") + n + ": must be finite and > 0");
  };
  auto non_negative = [](double v, const char* n) {
    if (!(std::isfinite(v) && v >= 0.0)) throw SettingError(std::string("mission setting ") + n + ": must be finite and >= 0");
  };
  positive(horizon_s, "horizon");
  positive(inflation_step_m, "replan.inflation_step");
  non_negative(inflation_limit_m, "replan.inflation_limit");
  positive(max_duration_s, "max_duration");
  non_negative(hold_s, "hold");
  non_negative(plan_lookahead_s, "plan_lookahead");
  non_negative(replan_cooldown_s, "replan.cooldown");
  if (sensor_box_m) non_negative(*sensor_box_m, "sensor_box");
  for (const ScriptedGust& g : gusts) {
    if (!(std::isfinite(g.t0) && std::isfinite(g.t1) && g.t0 <= g.t1)) throw SettingError("mission setting gusts: t0 <= t1, finite");
  }
  tubewatch::validate(pi);
  tubewatch::validate(sim);  // the drone, wind and mocap keys of a mission file
}

MissionResult run_mission(const Scene& scene, const UncertainModel& model, const MissionSettings& st) {
  st.validate();
  model.validate();
  SimulatorSettings sim = st.sim;
  sim.seed = st.seed;
  SimulatedDrone drone(sim, scene.start, st.gusts);
  const auto planner = make_planner("rrtstar");
  const double period = st.pi.period();
  const double contact = kTelloDiagonal / 2.0;

  OnlineMonitorSettings ms;
  ms.horizon_s = st.horizon_s;
  ms.control_period_s = period;
  // The settings' box, else the one the model was identified with, else the mocap's noise.
  ms.sensor_box_m = st.sensor_box_m.value_or(model.sensor_box_m.value_or(sim.mocap.noise));
  ms.reach_margin_m = st.pi.final_margin;
  ms.event_capacity = 4096;
  if (st.certify) {
    // The certificates' start set (CertificateSettings' defaults): the drone
    // hovers at the start, |v| <= 0.05 m/s, with the zero command in force from
    // -latency. The simulated drone does (it starts at rest); the monitor is
    // told the same, so that its first tubes are not the cold start's.
    const CertificateSettings hover;
    const Interval v(-hover.start_speed_m_s, hover.start_speed_m_s);
    ms.initial_velocity = IntervalVector3{v, v, v};
    if (model.is_lag()) {
      ms.initial_commands.push_back(
          {(Interval(0.0) - Interval(model.lag().latency.ub())).lb(), {Interval(0.0), Interval(0.0), Interval(0.0)}});
    }
  }

  MissionResult r;
  std::vector<double> margin(scene.obstacles.size(), 0.0);
  auto event = [&](double t, std::string kind, std::string detail) {
    r.events.push_back({t, std::move(kind), std::move(detail)});
  };

  // Plans from p at time t with the current margins; empty when no safe plan.
  auto plan_from = [&](const Vec3& p, double t, std::size_t attempt) -> std::vector<Vec3> {
    const Scene ps = mission_planning_scene(scene, margin, t, st.plan_lookahead_s);
    const CollisionChecker checker = make_collision_checker(ps);
    // Inside an enlarged obstacle, or closer to an arena face than the arena
    // margin: back off first, straight out through the nearest face of the
    // enlarged boxes that contain p and/or straight back into the planning arena,
    // then plan from there. The back-off segment must be free of the scene's own
    // inflated (swept) obstacles; it may start outside the planning arena, so it
    // is checked in the raw arena.
    std::vector<Vec3> prefix{p};
    Vec3 from = p;
    if (!checker.is_free(p)) {
      const CollisionChecker own = make_collision_checker(
          mission_planning_scene(scene, std::vector<double>(margin.size(), 0.0), t, st.plan_lookahead_s));
      const CollisionChecker escape(scene.arena, own.forbidden());
      std::optional<Vec3> best;
      double best_d = std::numeric_limits<double>::infinity();
      const auto consider = [&](const Vec3& q) {
        const double d = distance(p, q);
        if (d < best_d && checker.is_free(q) && escape.is_free(p, q)) {
          best = q;
          best_d = d;
        }
      };
      const AlignedBox& inside = checker.arena();
      Vec3 back_in = p;  // p moved 0.02 m past the margin on every axis where it is too close to a face
      for (int a = 0; a < 3; ++a) {
        if (p[a] < inside.min[a]) back_in[a] = std::min(inside.min[a] + 0.02, inside.max[a]);
        if (p[a] > inside.max[a]) back_in[a] = std::max(inside.max[a] - 0.02, inside.min[a]);
      }
      for (const Vec3& base : {p, back_in}) {
        consider(base);
        for (const AlignedBox& b : checker.forbidden()) {
          if (!b.contains(base)) continue;
          for (int a = 0; a < 3; ++a) {
            for (const double face : {b.min[a] - 0.02, b.max[a] + 0.02}) {
              Vec3 q = base;
              q[a] = face;
              consider(q);
            }
          }
        }
      }
      if (!best) {
        event(t, "no-safe-plan", "the current position " + fmt(p) + " is inside an enlarged obstacle or too close to the arena's faces, no way out");
        return {};
      }
      from = *best;
      prefix.push_back(from);
      event(t, "back-off", "to " + fmt(from) + " (out of the enlarged obstacles, inside the planning arena)");
    }
    if (!checker.is_free(scene.goal)) {
      event(t, "no-safe-plan", "the goal is inside an enlarged obstacle");
      return {};
    }
    PlannerSettings pl = st.planner;
    pl.seed = st.seed + attempt;
    const PlanResult res = planner->plan(checker, from, scene.goal, pl);
    if (!res.success) {
      event(t, "no-safe-plan", "RRT* found no path in " + std::to_string(res.iterations) + " iterations");
      return {};
    }
    std::vector<Vec3> path = shortcut_path(res.path, checker);
    prefix.insert(prefix.end(), path.begin() + 1, path.end());
    return prefix;
  };

  // Certified mode: a plan from the certifying tree from the start set `cs` at
  // time t (or `given` certified as it is), empty when none is certified.
  auto certified_plan = [&](const Vec3& p, double t, std::size_t attempt, CertificateSettings cs,
                            const std::vector<Vec3>& given) -> std::vector<Vec3> {
    cs.zonotope = st.certify_zonotope;
    cs.sensor_box_m = ms.sensor_box_m;
    cs.start_time_s = t;
    cs.keep_boxes = false;
    cs.max_flight_s = std::max(1.0, st.max_duration_s - t);
    Scene from = scene;
    from.start = p;
    try {
      if (!given.empty()) {
        const FlightCertificate c = certify_flight(from, model, st.pi, given, cs);
        if (!c.certified) {
          event(t, "no-safe-plan", "the given path is not certified: " + c.reason);
          return {};
        }
        event(t, "plan", "given path certified, " + std::to_string(given.size()) + " way points, clearance " +
                             fmt(c.clearance_m) + " m");
        return given;
      }
      CertifyingTreeSettings tree = st.tree;
      tree.seed = st.seed + attempt;
      const CertifyingTreeResult res = CertifyingTree().plan(from, model, st.pi, cs, tree);
      if (!res.certified) {
        event(t, "no-safe-plan", res.reason);
        return {};
      }
      event(t, "plan", "certified, " + std::to_string(res.path.size()) + " way points, " + fmt(res.cost_m) +
                           " m, clearance " + fmt(res.certificate.clearance_m) + " m, flight " +
                           fmt(res.certificate.flight_time_s) + " s, planned in " + fmt(res.time_s) + " s");
      return res.path;
    } catch (const InputError& e) {  // the current position is not free
      event(t, "no-safe-plan", e.what());
      return {};
    }
  };

  std::vector<Vec3> path;
  if (st.certify) {
    std::vector<Vec3> given = st.first_path;
    if (!given.empty()) given.front() = scene.start;
    path = certified_plan(scene.start, 0.0, 0, CertificateSettings{}, given);
  } else if (!st.first_path.empty()) {
    path = st.first_path;
    path.front() = scene.start;
    event(0.0, "plan", "given first path, " + std::to_string(path.size()) + " way points");
  } else {
    path = plan_from(scene.start, 0.0, 0);
    if (!path.empty()) event(0.0, "plan", "RRT*, " + std::to_string(path.size()) + " way points, " + fmt(path_length(path)) + " m");
  }

  std::unique_ptr<PathFollower> follower;
  std::unique_ptr<OnlineMonitor> monitor;
  std::unique_ptr<ClosedLoopRoute> route;
  auto start_flying = [&](const std::vector<Vec3>& p) {
    r.plans.push_back(p);
    follower = std::make_unique<PathFollower>(p, st.pi);
    route = std::make_unique<ClosedLoopRoute>(ClosedLoopRoute{p, st.pi});
    monitor = std::make_unique<OnlineMonitor>(scene, model, *route, ms);
  };
  bool holding = path.empty();
  double hold_until = 0.0;
  if (holding) {
    r.no_safe_plan = true;
    hold_until = st.hold_s;
    event(0.0, "hold", "no safe plan: holding position at " + fmt(scene.start) + " for " + fmt(st.hold_s) + " s, then landing");
    follower = std::make_unique<PathFollower>(std::vector<Vec3>{scene.start}, st.pi);
  } else {
    start_flying(path);
  }

  bool in_contact = false, alarm_on = false;
  double cooldown_until = 0.0;
  const auto max_loops = static_cast<long long>(std::ceil(st.max_duration_s / period));
  long long n = 0;
  double t = 0.0;
  for (; n <= max_loops; ++n) {
    t = static_cast<double>(n) * period;
    drone.advance_to(t);
    const Vec3 truth = drone.truth().position;
    r.truth.push_back(truth);
    const double c = true_clearance(scene, truth, t);
    r.min_clearance_m = std::min(r.min_clearance_m, c);
    if (c <= contact && !in_contact) {
      ++r.collisions;
      event(t, "contact", "the drone touches an obstacle at " + fmt(truth));
    }
    in_contact = c <= contact;
    const Vec3 measured = drone.measure();

    if (holding) {
      const FollowerOutput o = follower->step(measured);
      drone.send(t, o.command);
      if (t >= hold_until) {
        event(t, "land", "landed at " + fmt(measured) + " without reaching the goal");
        break;
      }
      continue;
    }

    const FollowerOutput o = follower->step(measured);
    if (o.finished) {
      r.reached_goal = true;
      event(t, "goal", "goal reached at " + fmt(measured));
      break;
    }
    drone.send(t, o.command);
    OnlineMeasurement m;
    m.t = t;
    m.position = measured;
    m.command = o.command;
    m.tracker = follower->tracker().state();
    m.pi = follower->pi_state();
    const OnlineUpdate u = monitor->update(m);
    if (u.status == OnlineStatus::kOutlier) ++r.monitor_outliers;
    if (u.status == OnlineStatus::kModelFailure) event(t, "model-failure", "the measurements left the model's tube");
    const bool alarm = u.verdict.kind == OnlineVerdictKind::kCollisionPossible;
    const bool rising = alarm && !alarm_on;
    alarm_on = alarm;
    if (!alarm) continue;

    // Step 3: a collision is possible within the horizon.
    const std::size_t i = u.verdict.obstacle;
    if (rising) {
      ++r.alarms;
      event(t, "alarm", "collision with " + scene.obstacles[i].name + " possible from t = " + fmt(u.verdict.collision_t) +
                            " s (horizon " + fmt(st.horizon_s) + " s)");
    }
    // Right after a replan the drone still carries the old plan's motion (command
    // latency, velocity lag): the new plan is judged once that has passed.
    if (t < cooldown_until) continue;
    std::vector<Vec3> next;
    if (st.certify) {
      // Certified replanning from the monitor's state at this measurement (the
      // start set of the new certificate): its boxes, and the commands sent, at
      // their own times (the certificate runs on the mission's clock from t).
      if (monitor->last_measurement_time() != t) continue;  // no fresh state: wait for one
      if (r.replans >= st.max_replans) {
        event(t, "no-safe-plan", "replan budget (" + std::to_string(st.max_replans) + ") spent");
      } else {
        ++r.replans;
        event(t, "replan", "certified, from the monitor's state at " + fmt(measured));
        CertificateSettings cs;
        cs.start_box = monitor->anchor().position();
        cs.start_velocity = monitor->anchor().velocity();
        std::vector<SentCommand> sent = monitor->commands_sent();
        std::erase_if(sent, [t](const SentCommand& c) { return c.t > t; });
        cs.sent_before = std::move(sent);
        next = certified_plan(measured, t, r.replans, cs, {});
      }
    } else if (margin[i] + st.inflation_step_m > st.inflation_limit_m + 1e-12) {
      event(t, "no-safe-plan", "the planning margin of " + scene.obstacles[i].name + " is at its limit " +
                                   fmt(st.inflation_limit_m) + " m");
    } else if (r.replans >= st.max_replans) {
      event(t, "no-safe-plan", "replan budget (" + std::to_string(st.max_replans) + ") spent");
    } else {
      margin[i] += st.inflation_step_m;
      ++r.replans;
      event(t, "replan", scene.obstacles[i].name + " planning margin " + fmt(margin[i]) + " m, from " + fmt(measured));
      next = plan_from(measured, t, r.replans);
    }
    if (next.empty()) {
      r.no_safe_plan = true;
      holding = true;
      hold_until = t + st.hold_s;
      event(t, "hold", "no safe plan: holding position at " + fmt(measured) + " for " + fmt(st.hold_s) + " s, then landing");
      follower = std::make_unique<PathFollower>(std::vector<Vec3>{measured}, st.pi);
      continue;
    }
    if (!st.certify) event(t, "plan", "RRT*, " + std::to_string(next.size()) + " way points, " + fmt(path_length(next)) + " m");
    start_flying(next);
    cooldown_until = t + st.replan_cooldown_s;
    alarm_on = false;
  }
  if (n > max_loops) event(t, "timeout", "mission time limit " + fmt(st.max_duration_s) + " s reached");
  r.duration_s = t;
  return r;
}

namespace {

// Strict YAML reading (core/yaml_reader.hpp, as the scene and model files):
// unknown keys are errors (typos must not pass silently), numbers finite.
struct Reader : YamlReader {
  using YamlReader::YamlReader;
  void keys(const YAML::Node& map, const std::string& prefix, const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(map, prefix, "expected a map");
    check_keys(map, prefix, allowed);
  }
  // A whole number or a name: yaml-cpp's as<T>() throws its own BadConversion on
  // `seed: abc`, `iterations: [1]` or `scene: {a: 1}`; an InputError naming the
  // field instead (found by fuzz/fuzz_mission.cpp).
  template <class T>
  T whole(const YAML::Node& n, const std::string& field) const {
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, field, "expected a whole number >= 0");
    }
  }
  std::string name(const YAML::Node& n, const std::string& field) const {
    if (n.IsSequence() || n.IsMap()) fail(n, field, "expected a file name");
    return n.as<std::string>();
  }
  Vec3 vec(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, field, "expected [x, y, z]");
    return {number(n[0], field), number(n[1], field), number(n[2], field)};
  }
};

}  // namespace

MissionFile load_mission_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError({path.string(), 0, ""}, "cannot open the mission file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_mission_file(text.str(), path);
}

MissionFile parse_mission_file(std::string_view yaml, const std::filesystem::path& path) {
  Reader rd{path.string()};
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    throw InputError({path.string(), static_cast<std::size_t>(e.mark.line + 1), ""}, e.msg);
  }
  MissionFile mf;
  MissionSettings& s = mf.settings;
  if (!root || root.IsNull()) return mf;
  rd.keys(root, "", {"scene", "model", "horizon", "seed", "max_duration", "hold", "plan_lookahead", "sensor_box",
                     "replan", "planner", "wind", "mocap", "gusts", "first_path", "expect", "description", "certify",
                     "tree", "drone", "controller"});
  const std::filesystem::path dir = path.parent_path();
  if (root["scene"]) mf.scene = dir / rd.name(root["scene"], "scene");
  if (root["model"]) {
    const std::string m = rd.name(root["model"], "model");
    mf.model = model_preset(m) ? m : (dir / m).string();
  }
  if (root["horizon"]) s.horizon_s = rd.number(root["horizon"], "horizon");
  if (root["seed"]) s.seed = rd.whole<std::uint64_t>(root["seed"], "seed");
  if (root["max_duration"]) s.max_duration_s = rd.number(root["max_duration"], "max_duration");
  if (root["hold"]) s.hold_s = rd.number(root["hold"], "hold");
  if (root["plan_lookahead"]) s.plan_lookahead_s = rd.number(root["plan_lookahead"], "plan_lookahead");
  if (root["sensor_box"]) s.sensor_box_m = rd.number(root["sensor_box"], "sensor_box");
  if (const YAML::Node n = root["replan"]) {
    rd.keys(n, "replan.", {"inflation_step", "inflation_limit", "max_replans", "cooldown"});
    if (n["cooldown"]) s.replan_cooldown_s = rd.number(n["cooldown"], "replan.cooldown");
    if (n["inflation_step"]) s.inflation_step_m = rd.number(n["inflation_step"], "replan.inflation_step");
    if (n["inflation_limit"]) s.inflation_limit_m = rd.number(n["inflation_limit"], "replan.inflation_limit");
    if (n["max_replans"]) s.max_replans = rd.whole<std::size_t>(n["max_replans"], "replan.max_replans");
  }
  if (const YAML::Node n = root["planner"]) {
    rd.keys(n, "planner.", {"iterations", "step"});
    if (n["iterations"]) s.planner.max_iterations = rd.whole<std::size_t>(n["iterations"], "planner.iterations");
    if (n["step"]) s.planner.step = rd.number(n["step"], "planner.step");
  }
  if (root["certify"]) {
    const YAML::Node n = root["certify"];
    if (!n.IsScalar() || (n.Scalar() != "true" && n.Scalar() != "false")) rd.fail(n, "certify", "expected true or false");
    s.certify = n.Scalar() == "true";
  }
  if (const YAML::Node n = root["tree"]) {
    rd.keys(n, "tree.", {"iterations", "step", "first_solution"});
    if (n["iterations"]) s.tree.max_iterations = rd.whole<std::size_t>(n["iterations"], "tree.iterations");
    if (n["step"]) s.tree.step = rd.number(n["step"], "tree.step");
    if (n["first_solution"]) {
      const YAML::Node f = n["first_solution"];
      if (!f.IsScalar() || (f.Scalar() != "true" && f.Scalar() != "false")) {
        rd.fail(f, "tree.first_solution", "expected true or false");
      }
      s.tree.stop_at_first_solution = f.Scalar() == "true";
    }
  }
  if (const YAML::Node n = root["controller"]) {
    rd.keys(n, "controller.", {"spacing"});
    if (n["spacing"]) s.pi.intermediate_spacing = rd.number(n["spacing"], "controller.spacing");
  }
  if (const YAML::Node n = root["drone"]) {
    // The simulated drone's airframe (simulation/drone_dynamics.hpp).
    rd.keys(n, "drone.", {"gain", "tau", "order", "latency", "yaw", "drag"});
    for (const char* key : {"gain", "tau", "order"}) {
      if (!n[key]) continue;
      const Vec3 v = rd.vec(n[key], std::string("drone.") + key);
      for (int a = 0; a < 3; ++a) {
        AxisDynamics& ax = s.sim.dynamics.axes[static_cast<std::size_t>(a)];
        if (std::string(key) == "gain") ax.gain = v[a];
        if (std::string(key) == "tau") ax.tau = v[a];
        if (std::string(key) == "order") {
          if (v[a] != 1.0 && v[a] != 2.0) rd.fail(n[key], "drone.order", "expected 1 or 2 per axis");
          ax.order = static_cast<int>(v[a]);
        }
      }
    }
    if (n["latency"]) s.sim.dynamics.latency_s = rd.number(n["latency"], "drone.latency");
    if (n["yaw"]) s.sim.dynamics.yaw_offset_rad = rd.number(n["yaw"], "drone.yaw");
    if (n["drag"]) s.sim.dynamics.drag = rd.number(n["drag"], "drone.drag");
  }
  if (const YAML::Node n = root["wind"]) {
    rd.keys(n, "wind.", {"steady_max", "gust_max", "gust_rate_hz", "gust_duration_s"});
    if (n["steady_max"]) s.sim.wind.steady_max = rd.number(n["steady_max"], "wind.steady_max");
    if (n["gust_max"]) s.sim.wind.gust_max = rd.number(n["gust_max"], "wind.gust_max");
    if (n["gust_rate_hz"]) s.sim.wind.gust_rate_hz = rd.number(n["gust_rate_hz"], "wind.gust_rate_hz");
    if (n["gust_duration_s"]) s.sim.wind.gust_duration_s = rd.number(n["gust_duration_s"], "wind.gust_duration_s");
  }
  if (const YAML::Node n = root["mocap"]) {
    rd.keys(n, "mocap.", {"noise", "drop_probability"});
    if (n["noise"]) s.sim.mocap.noise = rd.number(n["noise"], "mocap.noise");
    if (n["drop_probability"]) s.sim.mocap.drop_probability = rd.number(n["drop_probability"], "mocap.drop_probability");
  }
  if (const YAML::Node n = root["gusts"]) {
    if (!n.IsSequence()) rd.fail(n, "gusts", "expected a list");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string f = "gusts[" + std::to_string(i) + "].";
      rd.keys(n[i], f, {"t0", "t1", "velocity"});
      if (!n[i]["t0"] || !n[i]["t1"] || !n[i]["velocity"]) rd.fail(n[i], f, "t0, t1 and velocity are required");
      s.gusts.push_back({rd.number(n[i]["t0"], f + "t0"), rd.number(n[i]["t1"], f + "t1"), rd.vec(n[i]["velocity"], f + "velocity")});
    }
  }
  if (const YAML::Node n = root["first_path"]) {
    if (!n.IsSequence() || n.size() < 2) rd.fail(n, "first_path", "expected a list of at least two [x, y, z]");
    for (std::size_t i = 0; i < n.size(); ++i) s.first_path.push_back(rd.vec(n[i], "first_path[" + std::to_string(i) + "]"));
  }
  try {
    s.validate();
  } catch (const SettingError& e) {
    throw InputError({path.string(), 0, ""}, e.what());
  }
  return mf;
}

}  // namespace tubewatch
