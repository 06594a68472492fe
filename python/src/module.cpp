// tubewatch's Python bindings (issue 16): `import tubewatch`, over the library
// (not the CLI). pybind11 (Debian's pybind11-dev); NumPy arrays in and out.
// Errors keep their messages (file, line, field) and arrive as Python
// exceptions: tubewatch.InputError and tubewatch.SettingError (both ValueError),
// tubewatch.ValidationError (RuntimeError), all under tubewatch.Error.
// The Python-level helpers with the CLI's option names live in
// python/tubewatch/__init__.py.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/identification/identify.hpp"
#include "tubewatch/identification/identify_drone.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/models/uncertain_model.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/monitoring/online_monitor.hpp"
#include "tubewatch/monitoring/online_replay.hpp"
#include "tubewatch/planning/planner.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_file.hpp"
#include "tubewatch/simulation/flight_simulator.hpp"
#include "tubewatch/version.hpp"

namespace py = pybind11;
using namespace tubewatch;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::tuple vec(const Vec3& p) { return py::make_tuple(p.x, p.y, p.z); }

Vec3 to_vec(py::handle h) {
  const Array a = py::cast<Array>(h);
  if (a.size() != 3) throw SettingError("a point needs 3 coordinates, got " + std::to_string(a.size()));
  return {a.at(0), a.at(1), a.at(2)};
}

// An (n, 3) array of points.
Array points_array(const std::vector<Vec3>& pts) {
  Array out({static_cast<py::ssize_t>(pts.size()), py::ssize_t{3}});
  auto m = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    m(k, 0) = pts[k].x;
    m(k, 1) = pts[k].y;
    m(k, 2) = pts[k].z;
  }
  return out;
}

std::vector<Vec3> to_points(const Array& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 3) throw SettingError(std::string(what) + ": expected an (n, 3) array");
  std::vector<Vec3> out;
  auto r = a.unchecked<2>();
  for (py::ssize_t k = 0; k < a.shape(0); ++k) out.push_back({r(k, 0), r(k, 1), r(k, 2)});
  return out;
}

// A log's column of Vec3 as (n, 3); NaN where a sample has no value (truth).
template <class F>
Array log_points(const FlightLog& log, F get) {
  Array out({static_cast<py::ssize_t>(log.samples.size()), py::ssize_t{3}});
  auto m = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < log.samples.size(); ++k) {
    const std::optional<Vec3> p = get(log.samples[k]);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    m(k, 0) = p ? p->x : nan;
    m(k, 1) = p ? p->y : nan;
    m(k, 2) = p ? p->z : nan;
  }
  return out;
}

// A log from arrays; validated as a file would be (time order, finite values).
FlightLog log_from_arrays(const Array& t, const Array& position, const Array& command, const Array& waypoint,
                          const std::string& source) {
  if (t.ndim() != 1) throw SettingError("t: expected a 1-D array");
  const auto n = t.shape(0);
  for (const auto* a : {&position, &command, &waypoint}) {
    if (a->ndim() != 2 || a->shape(0) != n || a->shape(1) != 3) {
      throw SettingError("position, command, waypoint: expected (n, 3) arrays with n = len(t)");
    }
  }
  FlightLog log;
  log.source = source;
  auto tt = t.unchecked<1>();
  auto p = position.unchecked<2>(), u = command.unchecked<2>(), w = waypoint.unchecked<2>();
  for (py::ssize_t k = 0; k < n; ++k) {
    FlightSample s;
    s.t = tt(k);
    s.position = {p(k, 0), p(k, 1), p(k, 2)};
    s.command = {u(k, 0), u(k, 1), u(k, 2)};
    s.waypoint = {w(k, 0), w(k, 1), w(k, 2)};
    for (const double v : {s.t, s.position.x, s.position.y, s.position.z, s.command.x, s.command.y, s.command.z}) {
      if (!std::isfinite(v)) throw InputError({source, static_cast<std::size_t>(k) + 1, "sample"}, "not a finite number");
    }
    if (k > 0 && !(s.t > log.samples.back().t)) {
      throw InputError({source, static_cast<std::size_t>(k) + 1, "t"}, "time stamps must increase");
    }
    log.samples.push_back(s);
  }
  return log;
}

// The tubes of a horizon as arrays: one row per step (or per tube without steps).
py::dict tube_arrays(const HorizonResult& h) {
  std::size_t rows = 0;
  for (const MonitoredTube& t : h.tubes) rows += std::max<std::size_t>(t.steps.size(), 1);
  Array lo({static_cast<py::ssize_t>(rows), py::ssize_t{3}}), hi({static_cast<py::ssize_t>(rows), py::ssize_t{3}});
  Array t0(static_cast<py::ssize_t>(rows)), t1(static_cast<py::ssize_t>(rows));
  py::array_t<std::int64_t> tube(static_cast<py::ssize_t>(rows));
  auto L = lo.mutable_unchecked<2>(), H = hi.mutable_unchecked<2>();
  auto T0 = t0.mutable_unchecked<1>(), T1 = t1.mutable_unchecked<1>();
  auto I = tube.mutable_unchecked<1>();
  std::size_t r = 0;
  const std::size_t n = h.tubes.size();
  Array start(static_cast<py::ssize_t>(n)), end(static_cast<py::ssize_t>(n));
  py::array_t<bool> collision(static_cast<py::ssize_t>(n)), contradicted(static_cast<py::ssize_t>(n));
  py::array_t<std::int64_t> start_sample(static_cast<py::ssize_t>(n));
  auto S = start.mutable_unchecked<1>(), E = end.mutable_unchecked<1>();
  auto C = collision.mutable_unchecked<1>(), X = contradicted.mutable_unchecked<1>();
  auto SS = start_sample.mutable_unchecked<1>();
  for (std::size_t k = 0; k < n; ++k) {
    const MonitoredTube& t = h.tubes[k];
    S(k) = t.t_start;
    E(k) = t.t_end;
    C(k) = t.collision.possible;
    X(k) = t.model_contradicted;
    SS(k) = static_cast<std::int64_t>(t.start_sample);
    auto put = [&](const PositionBox& b, double a, double z) {
      for (int i = 0; i < 3; ++i) {
        L(r, i) = b[static_cast<std::size_t>(i)].lb();
        H(r, i) = b[static_cast<std::size_t>(i)].ub();
      }
      T0(r) = a;
      T1(r) = z;
      I(r) = static_cast<std::int64_t>(k);
      ++r;
    };
    if (t.steps.empty()) put(t.start_box, t.t_start, t.t_start);
    for (const PositionStep& s : t.steps) put(s.over_step, s.t0, s.t1);
  }
  py::dict d;
  d["lo"] = lo;
  d["hi"] = hi;
  d["t0"] = t0;
  d["t1"] = t1;
  d["tube"] = tube;
  d["start"] = start;
  d["end"] = end;
  d["start_sample"] = start_sample;
  d["collision"] = collision;
  d["model_contradicted"] = contradicted;
  return d;
}

// The scores of a horizon (Scores) or of pooled logs (PooledScores, with a tube count).
template <class S>
py::dict scores_dict(const S& s) {
  py::dict d;
  d["comparisons"] = s.comparisons;
  d["intersections"] = s.intersections;
  d["inclusions"] = s.inclusions;
  d["c_cap"] = s.c_cap;
  d["c_sub"] = s.c_sub;
  d["mean_width_m"] = s.mean_width_m;
  d["max_width_m"] = s.max_width_m;
  if constexpr (requires { s.tubes; }) d["tubes"] = s.tubes;
  return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "tubewatch: guaranteed monitoring of a drone's flight with interval analysis (the C++ core)";
  m.attr("__version__") = kVersion;

  // Exceptions: the C++ types, their messages kept.
  // (PyErr_NewException takes a tuple of bases: InputError is a tubewatch.Error and
  // a ValueError.)
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  static py::object value_bases = py::make_tuple(error, py::handle(PyExc_ValueError));
  static py::exception<InputError> input_error(m, "InputError", value_bases);
  static py::exception<SettingError> setting_error(m, "SettingError", value_bases);
  static py::exception<ValidationError> validation_error(m, "ValidationError", error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const SettingError& e) {
      PyErr_SetString(setting_error.ptr(), e.what());
    } catch (const ValidationError& e) {
      PyErr_SetString(validation_error.ptr(), e.what());
    } catch (const Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });

  // Intervals: a plain value; every operation outward-rounded (interval.hpp).
  py::class_<Interval>(m, "Interval", "A closed interval [lb, ub]; arithmetic outward-rounded, & intersection, | hull")
      .def(py::init<double>())
      .def(py::init<double, double>())
      .def_property_readonly("lb", &Interval::lb)
      .def_property_readonly("ub", &Interval::ub)
      .def("mid", &Interval::mid)
      .def("rad", &Interval::rad)
      .def("diam", &Interval::diam)
      .def("is_empty", &Interval::is_empty)
      .def("contains", [](const Interval& x, double v) { return x.contains(v); })
      .def("is_subset", &Interval::is_subset)
      .def("__and__", [](const Interval& a, const Interval& b) { return a & b; })
      .def("__or__", [](const Interval& a, const Interval& b) { return a | b; })
      .def("__add__", [](const Interval& a, const Interval& b) { return a + b; })
      .def("__sub__", [](const Interval& a, const Interval& b) { return a - b; })
      .def("__mul__", [](const Interval& a, const Interval& b) { return a * b; })
      .def("__truediv__", [](const Interval& a, const Interval& b) { return a / b; })
      .def("__neg__", [](const Interval& a) { return -a; })
      .def("__eq__", [](const Interval& a, const Interval& b) { return a.lb() == b.lb() && a.ub() == b.ub(); })
      .def("__repr__", [](const Interval& x) {
        return "Interval(" + py::repr(py::float_(x.lb())).cast<std::string>() + ", " +
               py::repr(py::float_(x.ub())).cast<std::string>() + ")";
      });

  // Scenes.
  py::class_<Obstacle>(m, "Obstacle")
      .def_readonly("name", &Obstacle::name)
      .def_property_readonly("lo", [](const Obstacle& o) { return vec(o.box.min); })
      .def_property_readonly("hi", [](const Obstacle& o) { return vec(o.box.max); });
  py::class_<Scene>(m, "Scene", "Arena, box obstacles (raw), their inflation, start and goal")
      .def_readonly("source", &Scene::source)
      .def_readonly("obstacles", &Scene::obstacles)
      .def_readwrite("inflation", &Scene::inflation)
      .def_property_readonly("arena", [](const Scene& s) { return py::make_tuple(vec(s.arena.min), vec(s.arena.max)); })
      .def_property("start", [](const Scene& s) { return vec(s.start); },
                    [](Scene& s, py::handle p) { s.start = to_vec(p); })
      .def_property("goal", [](const Scene& s) { return vec(s.goal); }, [](Scene& s, py::handle p) { s.goal = to_vec(p); })
      .def("inflated", [](const Scene& s, std::size_t i) {
        if (i >= s.obstacles.size()) throw py::index_error("obstacle index out of range");
        const AlignedBox b = s.inflated(i);
        return py::make_tuple(vec(b.min), vec(b.max));
      })
      .def("to_yaml", [](const Scene& s) { return to_yaml(s); });
  m.def("load_scene", &load_scene, py::arg("path"), "Reads a scene YAML file (errors name the file, line and field)");
  m.def("parse_scene", [](const std::string& yaml, const std::string& name) { return parse_scene(yaml, name); },
        py::arg("yaml"), py::arg("source_name") = "<string>");
  m.def("save_scene", &save_scene, py::arg("scene"), py::arg("path"));
  m.def("u2is_scene", &u2is_scene, "The built-in U2IS arena (the paper's, inflated by the Tello's diagonal)");
  m.def("u2is_paper_scene", &u2is_paper_scene, "The authors' raw U2IS boxes");

  // Flight logs.
  py::class_<FlightLog>(m, "FlightLog", "A flight: time stamps, measured positions, commands, way points")
      .def_readonly("source", &FlightLog::source)
      .def("__len__", [](const FlightLog& l) { return l.samples.size(); })
      .def_property_readonly("t", [](const FlightLog& l) {
        Array out(static_cast<py::ssize_t>(l.samples.size()));
        auto m = out.mutable_unchecked<1>();
        for (std::size_t k = 0; k < l.samples.size(); ++k) m(k) = l.samples[k].t;
        return out;
      })
      .def_property_readonly("position", [](const FlightLog& l) {
        return log_points(l, [](const FlightSample& s) { return std::optional<Vec3>(s.position); });
      })
      .def_property_readonly("command", [](const FlightLog& l) {
        return log_points(l, [](const FlightSample& s) { return std::optional<Vec3>(s.command); });
      })
      .def_property_readonly("waypoint", [](const FlightLog& l) {
        return log_points(l, [](const FlightSample& s) { return std::optional<Vec3>(s.waypoint); });
      })
      .def_property_readonly("truth", [](const FlightLog& l) {
        return log_points(l, [](const FlightSample& s) { return s.truth; });
      });
  m.def("read_flight_log", [](const std::filesystem::path& p) { return read_flight_log(p); }, py::arg("path"),
        "Reads tubewatch CSV, the authors' command.txt format or a PX4 ULog");
  m.def("write_flight_log", [](const std::filesystem::path& p, const FlightLog& l) { write_flight_log(p, l); },
        py::arg("path"), py::arg("log"));
  m.def("flight_log", &log_from_arrays, py::arg("t"), py::arg("position"), py::arg("command"), py::arg("waypoint"),
        py::arg("source") = "<arrays>", "A log from NumPy arrays (t: (n,), the others (n, 3))");
  m.def("drop_first_seconds", &drop_first_seconds, py::arg("log"), py::arg("seconds"));

  // Models.
  py::class_<UncertainModel>(m, "Model", "An uncertain model (affine or lag; the drone model is a lag with latency)")
      .def_readwrite("name", &UncertainModel::name)
      .def_property_readonly("kind", [](const UncertainModel& u) { return u.is_affine() ? "affine" : "lag"; })
      .def_property_readonly("sensor_box", [](const UncertainModel& u) { return u.sensor_box_m; })
      .def("to_yaml", [](const UncertainModel& u) { return model_to_yaml(u); });
  m.def("load_model", &load_model, py::arg("path"));
  m.def("parse_model", &parse_model, py::arg("yaml"), py::arg("source_name") = "<string>");
  m.def("save_model", &save_model, py::arg("model"), py::arg("path"));
  m.def("model_preset", [](const std::string& name) {
    const std::optional<UncertainModel> p = model_preset(name);
    if (!p) throw SettingError("model: no preset '" + name + "' (paper, paper-eq8, sim-drone)");
    return *p;
  }, py::arg("name"));

  // Planning.
  py::class_<PlannerSettings>(m, "PlannerSettings")
      .def(py::init<>())
      .def_readwrite("step", &PlannerSettings::step)
      .def_readwrite("gamma", &PlannerSettings::gamma)
      .def_readwrite("goal_bias", &PlannerSettings::goal_bias)
      .def_readwrite("max_iterations", &PlannerSettings::max_iterations)
      .def_readwrite("seed", &PlannerSettings::seed);
  m.def("plan", [](const Scene& scene, const std::string& planner, const PlannerSettings& st) {
    const PlanResult r = make_planner(planner)->plan(scene, st);
    py::dict d;
    d["success"] = r.success;
    d["path"] = points_array(r.path);
    d["cost"] = r.cost;
    d["iterations"] = r.iterations;
    d["vertices"] = r.vertices;
    d["tree_nodes"] = points_array(r.tree_nodes);
    d["tree_parents"] = r.tree_parents;
    return d;
  }, py::arg("scene"), py::arg("planner") = "rrtstar", py::arg("settings") = PlannerSettings{});

  // The flight simulator.
  py::class_<PiSettings>(m, "PiSettings", "The paper's PI law and way point tracking (control/pi_settings.hpp)")
      .def(py::init<>())
      .def_readwrite("kp", &PiSettings::kp)
      .def_readwrite("ki", &PiSettings::ki)
      .def_readwrite("saturation", &PiSettings::saturation)
      .def_readwrite("rate_hz", &PiSettings::rate_hz)
      .def_readwrite("reach_margin", &PiSettings::reach_margin)
      .def_readwrite("final_margin", &PiSettings::final_margin)
      .def_readwrite("intermediate_spacing", &PiSettings::intermediate_spacing);
  m.def("fly", [](const Array& path, std::uint64_t seed, const PiSettings& pi, double max_duration_s) {
    SimulatorSettings sim;
    sim.seed = seed;
    sim.max_duration_s = max_duration_s;
    const SimulatedFlight f = simulate_flight(to_points(path, "path"), pi, sim);
    py::dict d;
    d["log"] = f.log;
    d["reached_goal"] = f.reached_goal;
    d["duration_s"] = f.duration_s;
    return d;
  }, py::arg("path"), py::arg("seed") = 1, py::arg("pi") = PiSettings{}, py::arg("max_duration_s") = 120.0,
     "Flies a path ((n, 3) way points) with the PI law in the simulator (not the monitor's model)");

  // The monitor.
  py::enum_<MonitorMode>(m, "MonitorMode").value("OPEN_LOOP", MonitorMode::kOpenLoop).value("CLOSED_LOOP", MonitorMode::kClosedLoop);
  py::class_<ClosedLoopSettings>(m, "ClosedLoopSettings")
      .def(py::init<>())
      .def_readwrite("kp", &ClosedLoopSettings::kp)
      .def_readwrite("ki", &ClosedLoopSettings::ki)
      .def_readwrite("saturation", &ClosedLoopSettings::saturation)
      .def_readwrite("control_rate_hz", &ClosedLoopSettings::control_rate_hz)
      .def_readwrite("reach_margin", &ClosedLoopSettings::reach_margin)
      .def_readwrite("final_margin", &ClosedLoopSettings::final_margin)
      .def_readwrite("zonotope", &ClosedLoopSettings::zonotope)
      .def_property("path", [](const ClosedLoopSettings& c) { return points_array(c.path); },
                    [](ClosedLoopSettings& c, const Array& a) { c.path = to_points(a, "path"); });
  py::class_<MonitorSettings>(m, "MonitorSettings", "The monitor's settings (monitoring/monitor.hpp); the CLI's options")
      .def(py::init<>())
      .def_readwrite("mode", &MonitorSettings::mode)
      .def_readwrite("horizons_s", &MonitorSettings::horizons_s)
      .def_readwrite("stride", &MonitorSettings::stride)
      .def_readwrite("warm_up_s", &MonitorSettings::warm_up_s)
      .def_readwrite("sensor_box_m", &MonitorSettings::sensor_box_m)
      .def_readwrite("inflation_m", &MonitorSettings::inflation_m)
      .def_readwrite("reach_margin_m", &MonitorSettings::reach_margin_m)
      .def_readwrite("closed_loop", &MonitorSettings::closed_loop)
      .def_readwrite("keep_steps", &MonitorSettings::keep_steps)
      .def_readwrite("integrator", &MonitorSettings::integrator);
  py::class_<HorizonResult>(m, "HorizonResult")
      .def_readonly("horizon_s", &HorizonResult::horizon_s)
      .def_property_readonly("mode", [](const HorizonResult& h) { return std::string(to_string(h.mode)); })
      .def_property_readonly("scores", [](const HorizonResult& h) { return scores_dict(h.scores); })
      .def_readonly("collision", &HorizonResult::collision)
      .def_readonly("first_collision_t", &HorizonResult::first_collision_t)
      .def_readonly("first_collision_obstacle", &HorizonResult::first_collision_obstacle)
      .def_readonly("max_depth_m", &HorizonResult::max_depth_m)
      .def_readonly("may_leave_arena", &HorizonResult::may_leave_arena)
      .def_property_readonly("tubes", [](const HorizonResult& h) { return h.tubes.size(); })
      .def("tube_arrays", &tube_arrays,
           "Every tube's boxes as arrays: lo, hi (rows, 3), t0, t1, tube (row's tube index); per tube start, end, "
           "start_sample, collision, model_contradicted");
  m.def("monitor_flight", [](const FlightLog& log, const Scene& scene, const UncertainModel& model,
                             const MonitorSettings& st) {
    std::vector<HorizonResult> out;
    {
      py::gil_scoped_release free;  // plain C++ from here: other Python threads may run
      out = monitor_flight(log, scene, model, st).horizons;
    }
    return out;
  }, py::arg("log"), py::arg("scene"), py::arg("model"), py::arg("settings"),
     "Guaranteed tubes along a log, one HorizonResult per horizon (the CLI's `monitor`)");

  // The online monitor, replayed over a log sample by sample (`monitor --online`).
  m.def("replay_online", [](const FlightLog& log, const Scene& scene, const UncertainModel& model,
                            const std::vector<double>& horizons, double sensor_box_m, const ClosedLoopSettings& cl,
                            std::optional<double> warm_up_s) {
    OnlineReplaySettings st;
    st.horizons_s = horizons;
    st.monitor.sensor_box_m = sensor_box_m;
    st.closed_loop = cl;
    st.warm_up_s = warm_up_s;
    const OnlineReplayResult r = replay_online(log, scene, model, st);
    py::list out;
    for (const OnlineHorizonReplay& h : r.horizons) {
      py::dict d;
      d["horizon_s"] = h.horizon_s;
      d["updates"] = h.updates;
      d["alarms"] = h.alarms;
      d["alarm_updates"] = h.alarm_updates;
      d["model_failures"] = h.model_failures;
      d["outliers"] = h.outliers;
      d["dropouts"] = h.dropouts;
      d["p50_us"] = h.p50_us;
      d["p99_us"] = h.p99_us;
      d["max_us"] = h.max_us;
      py::list events;
      for (const OnlineReplayEvent& e : h.events) {
        events.append(py::make_tuple(std::string(to_string(e.kind)), e.t, e.obstacle, e.value));
      }
      d["events"] = events;
      out.append(d);
    }
    return out;
  }, py::arg("log"), py::arg("scene"), py::arg("model"), py::arg("horizons") = std::vector<double>{1.0},
     py::arg("sensor_box_m") = 0.002, py::arg("closed_loop") = ClosedLoopSettings{}, py::arg("warm_up_s") = py::none());

  // The online monitor, fed one measurement at a time (as the ROS node does).
  // Keeps the route it was built with; each update is plain C++ behind one call.
  py::class_<TrackerState>(m, "TrackerState", "The controller's target: a planned way point or an intermediate one")
      .def(py::init<>())
      .def_readwrite("planned_index", &TrackerState::planned_index)
      .def_property("target", [](const TrackerState& t) { return vec(t.target); },
                    [](TrackerState& t, py::handle p) { t.target = to_vec(p); })
      .def_readwrite("on_planned", &TrackerState::on_planned)
      .def_readwrite("finished", &TrackerState::finished);
  py::class_<OnlineMonitor>(m, "OnlineMonitor",
                            "The online monitor (monitoring/online_monitor.hpp): update() with each measurement, "
                            "a verdict back")
      .def(py::init([](const Scene& scene, const UncertainModel& model, const Array& path, const PiSettings& pi,
                       double horizon_s, double control_period_s, double sensor_box_m, std::optional<double> inflation_m) {
             ClosedLoopRoute route;
             route.path = to_points(path, "path");
             route.pi = pi;
             OnlineMonitorSettings st;
             st.horizon_s = horizon_s;
             st.control_period_s = control_period_s;
             st.sensor_box_m = sensor_box_m;
             st.inflation_m = inflation_m;
             return std::make_unique<OnlineMonitor>(scene, model, route, st);
           }),
           py::arg("scene"), py::arg("model"), py::arg("path"), py::arg("pi") = PiSettings{}, py::arg("horizon_s") = 1.0,
           py::arg("control_period_s") = 1.0 / 95, py::arg("sensor_box_m") = 0.002, py::arg("inflation_m") = py::none())
      .def("update",
           [](OnlineMonitor& mon, double t, double x, double y, double z, double ux, double uy, double uz,
              const TrackerState& tracker) {
             OnlineMeasurement meas;
             meas.t = t;
             meas.position = {x, y, z};
             meas.command = {ux, uy, uz};
             meas.tracker = tracker;
             const OnlineUpdate u = mon.update(meas);
             const OnlineVerdict& v = u.verdict;
             const bool collision = v.kind == OnlineVerdictKind::kCollisionPossible;
             return py::make_tuple(to_string(u.status), to_string(v.kind),
                                   collision ? py::object(py::str(mon.obstacle_name(v.obstacle))) : py::object(py::none()),
                                   v.collision_t);
           },
           py::arg("t"), py::arg("x"), py::arg("y"), py::arg("z"), py::arg("ux"), py::arg("uy"), py::arg("uz"),
           py::arg("tracker"),
           "One measurement: (status, verdict, obstacle or None, first possible contact time)")
      .def_property_readonly("outliers", &OnlineMonitor::outliers)
      .def("verdict_box", [](const OnlineMonitor& mon) {
        const PositionBox& b = mon.verdict().end;
        return py::make_tuple(py::make_tuple(b[0].lb(), b[1].lb(), b[2].lb()), py::make_tuple(b[0].ub(), b[1].ub(), b[2].ub()));
      }, "The last verdict's enclosure at the tube's end: (lo, hi)");
  m.def("online_measurements", [](const FlightLog& log, const Array& path, const PiSettings& pi) {
    ClosedLoopRoute route;
    route.path = to_points(path, "path");
    route.pi = pi;
    const std::vector<OnlineMeasurement> in = online_inputs(log, route);
    py::list out;
    for (const OnlineMeasurement& mm : in) {
      out.append(py::make_tuple(mm.t, mm.position.x, mm.position.y, mm.position.z, mm.command.x, mm.command.y,
                                mm.command.z, mm.tracker));
    }
    return out;
  }, py::arg("log"), py::arg("path"), py::arg("pi") = PiSettings{},
     "A log's samples as OnlineMonitor.update arguments (the way point located on the route, as the replay does)");
  m.def("route_of", [](const FlightLog& log) {
    MonitorSettings st;
    return points_array(closed_loop_route(log, st).path);
  }, py::arg("log"), "The route of a logged flight: its first position, then its way points in flight order");

  // Identification of the drone model.
  py::class_<DroneIdentifySettings>(m, "DroneIdentifySettings")
      .def(py::init<>())
      .def_readwrite("horizon_s", &DroneIdentifySettings::horizon_s)
      .def_readwrite("stride", &DroneIdentifySettings::stride)
      .def_readwrite("sensor_box_m", &DroneIdentifySettings::sensor_box_m)
      .def_readwrite("blocks", &DroneIdentifySettings::blocks)
      .def_readwrite("margin_factor", &DroneIdentifySettings::margin_factor)
      .def_readwrite("fold_span", &DroneIdentifySettings::fold_span);
  m.def("identify_drone", [](const std::vector<FlightLog>& logs, const DroneIdentifySettings& st) {
    std::optional<DroneIdentification> found;
    {
      py::gil_scoped_release free;
      found = identify_drone(logs, st);
    }
    const DroneIdentification& id = *found;
    py::dict d;
    UncertainModel model = id.model;
    model.name = "identified";
    model.sensor_box_m = st.sensor_box_m;
    d["model"] = model;
    d["proved"] = scores_dict(id.training);
    d["cross_validated"] = scores_dict(id.cross_validated);
    const LagVelocityModel& l = id.model.lag();
    d["latency_s"] = py::make_tuple(l.latency.lb(), l.latency.ub());
    d["heading_rad"] = py::make_tuple(l.heading.lb(), l.heading.ub());
    py::list axes;
    for (std::size_t i = 0; i < 3; ++i) {
      py::dict a;
      a["k"] = py::make_tuple(l.k[i].lb(), l.k[i].ub());
      a["tau"] = py::make_tuple(l.tau[i].lb(), l.tau[i].ub());
      a["d"] = py::make_tuple(l.beta_v[i].lb(), l.beta_v[i].ub());
      axes.append(a);
    }
    d["axes"] = axes;
    return d;
  }, py::arg("logs"), py::arg("settings") = DroneIdentifySettings{},
     "The drone model by least squares and blocked cross-validation; c_sub = 1 proved on the logs (the CLI's `identify`)");
}
