// `tubewatch monitor`: tubes along a flight log, verdicts and the paper's scores.
// Thin: parses options, loads inputs, calls monitor_flight (monitoring/monitor.hpp),
// or with --online replay_online (monitoring/online_replay.hpp): the log fed to the
// OnlineMonitor sample by sample, its events, counts and latency per update.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "command.hpp"
#include "tubewatch/certification/certificate_file.hpp"
#include "tubewatch/report/score_table.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/io/path_csv.hpp"
#include "tubewatch/identification/identify.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/monitoring/online_replay.hpp"
#include "tubewatch/monitoring/paper_reference.hpp"
#include "tubewatch/monitoring/sampled_tube.hpp"
#include "tubewatch/report/html_report.hpp"
#include "tubewatch/report/monitor_report.hpp"
#include "tubewatch/scene/default_scene.hpp"
#include "tubewatch/scene/scene_file.hpp"

namespace tubewatch::cli {
namespace {

struct MonitorOptions {
  std::string certificate;
  std::string log, scene, path, report, model = "paper", mode = "open-loop", horizons = "1,3,12,15";
  std::size_t stride = 0;
  double sensor_box = 0.002;
  double kp = 1.8, ki = 0.0, saturation = 0.8, control_rate = 0.0, reach_margin = 0.2;
  double inflation = -1.0;
  int command_offset = 0, comparison_offset = 0;
  double restart_rate = 0.0;
  bool compare_start = false;
  bool authors_loop = false;
  bool json = false;
  bool online = false;
  double skip = 0.0;
  std::optional<double> warm_up;
  std::string integrator = "exact";
  std::string closed_loop_set = "box";
  std::size_t sampled_flights = 0;
  double sampled_redraw = 0.0;
  std::size_t airframe_splits = 1;
  std::uint64_t seed = 1;
  std::vector<std::string> given;  ///< the options given on the command line (for --online's checks)

  bool was_given(const std::string& name) const { return std::find(given.begin(), given.end(), name) != given.end(); }
};

// The options --online refuses, with the reason.
constexpr std::pair<const char*, const char*> kNotOnline[] = {
    {"--stride", "the online monitor starts a tube at every sample"},
    {"--report", "the HTML report draws the log monitor's tubes; --json gives the online events"},
    {"--authors-loop", "a replay hypothesis of the open-loop log monitor, docs/paper-table.md"},
    {"--command-offset", "a replay hypothesis of the open-loop log monitor, docs/paper-table.md"},
    {"--comparison-offset", "a replay hypothesis of the open-loop log monitor, docs/paper-table.md"},
    {"--restart-rate", "a replay hypothesis of the open-loop log monitor, docs/paper-table.md"},
    {"--compare-start", "a replay hypothesis of the open-loop log monitor, docs/paper-table.md"},
    {"--airframe-splits", "the online monitor keeps the model's whole parameter box"},
};

// --sensor-box when given, else the box the model was identified with (its file's
// sensor_box), else --sensor-box's default.
double sensor_box_for(const MonitorOptions& o, const UncertainModel& model) {
  return !o.was_given("--sensor-box") && model.sensor_box_m ? *model.sensor_box_m : o.sensor_box;
}

bool closed_loop_set_is_zonotope(const std::string& name) {
  if (name == "box") return false;
  if (name == "zonotope") return true;
  throw SettingError("--closed-loop-set: '" + name + "' is not box or zonotope");
}

std::vector<double> parse_horizons(const std::string& text) {
  std::vector<double> hs;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double h = 0.0;
    try {
      h = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !(h > 0.0) || !std::isfinite(h)) {
      throw SettingError("--horizons: '" + item + "' is not a number of seconds > 0");
    }
    hs.push_back(h);
  }
  if (hs.empty()) throw SettingError("--horizons: give at least one horizon, e.g. 1,3,12,15");
  return hs;
}



// A number for JSON: null when it is undefined (a score without comparisons) or
// unbounded (a tube without finite bounds), never a value standing in for it.
nlohmann::json json_number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

nlohmann::json interval_json(const Interval& x) { return nlohmann::json::array({x.lb(), x.ub()}); }

nlohmann::json model_json(const UncertainModel& m) {
  nlohmann::json j;
  j["name"] = m.name;
  j["parameters"] = m.variation == ParameterVariation::kConstant ? "constant" : "per-sample";
  j["observation"] = to_string(m.observation);
  if (m.is_affine()) {
    const auto& a = m.affine();
    j["kind"] = "affine";
    nlohmann::json alpha = nlohmann::json::array(), beta = nlohmann::json::array();
    for (std::size_t i = 0; i < 3; ++i) {
      if (a.diagonal) {
        alpha.push_back(interval_json(a.alpha[i][i]));
      } else {
        nlohmann::json row = nlohmann::json::array();
        for (std::size_t k = 0; k < 3; ++k) row.push_back(interval_json(a.alpha[i][k]));
        alpha.push_back(row);
      }
      beta.push_back(interval_json(a.beta[i]));
    }
    j[a.diagonal ? "alpha" : "alpha_matrix"] = alpha;
    j["beta"] = beta;
  } else {
    const auto& l = m.lag();
    j["kind"] = "lag";
    for (const auto& [key, v] : {std::pair{"k", &l.k}, std::pair{"tau", &l.tau}, std::pair{"beta_v", &l.beta_v}}) {
      nlohmann::json a = nlohmann::json::array();
      for (const Interval& x : *v) a.push_back(interval_json(x));
      j[key] = a;
    }
    j["v_max"] = l.v_max;
    if (l.delayed()) {
      j["latency_s"] = interval_json(l.latency);
      j["heading_rad"] = interval_json(l.heading);
      j["u_max"] = l.u_max;
    }
  }
  return j;
}

void check_online_options(const MonitorOptions& o) {
  if (o.was_given("--mode") && o.mode != "closed-loop") {
    throw SettingError("--mode: --online monitors in closed loop (the PI law inside the tube); --mode " + o.mode +
                       " cannot be used with it");
  }
  if (o.was_given("--integrator") && o.integrator != "exact") {
    throw SettingError("--integrator: --online propagates with the exact closed forms; --integrator " + o.integrator +
                       " cannot be used with it");
  }
  for (const auto& [name, why] : kNotOnline) {
    if (o.was_given(name)) throw SettingError(std::string(name) + ": not with --online (" + why + ")");
  }
}

nlohmann::json online_event_json(const OnlineReplayEvent& e) {
  nlohmann::json j;
  j["type"] = to_string(e.kind);
  j["t"] = e.t;
  if (!e.obstacle.empty()) j["obstacle"] = e.obstacle;
  j["value"] = json_number(e.value);
  j["details"] = e.details;
  return j;
}

void run_online(const MonitorOptions& o) {
  check_online_options(o);
  OnlineReplaySettings st;
  st.horizons_s = parse_horizons(o.horizons);
  st.monitor.sensor_box_m = o.sensor_box;
  st.warm_up_s = o.warm_up;
  if (o.inflation >= 0.0) st.monitor.inflation_m = o.inflation;
  st.monitor.reach_margin_m = o.reach_margin;
  st.closed_loop.kp = o.kp;
  st.closed_loop.ki = o.ki;
  st.closed_loop.saturation = o.saturation;
  st.closed_loop.control_rate_hz = o.control_rate;
  st.closed_loop.reach_margin = o.reach_margin;
  st.validate();  // before reading the inputs: a bad option fails at once

  const FlightLog log = drop_first_seconds(read_flight_log(o.log), o.skip);
  const Scene scene = o.scene.empty() ? u2is_scene() : load_scene(o.scene);
  const UncertainModel model = model_by_name(o.model);
  st.monitor.sensor_box_m = sensor_box_for(o, model);
  if (!o.path.empty()) st.closed_loop.path = read_path_csv(o.path);
  const OnlineReplayResult r = replay_online(log, scene, model, st);

  if (o.json) {
    nlohmann::json j;
    j["mode"] = "online";
    j["horizons"] = nlohmann::json::array();
    for (const OnlineHorizonReplay& h : r.horizons) {
      nlohmann::json e;
      e["horizon_s"] = h.horizon_s;
      e["updates"] = h.updates;
      e["accepted"] = h.accepted;
      e["alarms"] = h.alarms;
      e["alarm_updates"] = h.alarm_updates;
      e["warm_up_s"] = h.warm_up_s;
      e["warm_up_alarm_updates"] = h.warm_up_alarm_updates;
      e["model_failures"] = h.model_failures;
      e["outliers"] = h.outliers;
      e["dropouts"] = h.dropouts;
      e["reacquired"] = h.reacquired;
      e["rejected"] = h.rejected;
      e["velocity_contradictions"] = h.velocity_contradictions;
      e["events_dropped"] = h.events_dropped;
      e["latency_clock"] = r.latency_clock;
      e["p50_us"] = h.p50_us;
      e["p99_us"] = h.p99_us;
      e["max_us"] = h.max_us;
      e["wall_p50_us"] = h.wall_p50_us;
      e["wall_p99_us"] = h.wall_p99_us;
      e["wall_max_us"] = h.wall_max_us;
      e["mean_anchor_age_s"] = json_number(h.mean_anchor_age_s);
      e["last_verdict"] = to_string(h.last_verdict.kind);
      e["events"] = nlohmann::json::array();
      for (const OnlineReplayEvent& ev : h.events) e["events"].push_back(online_event_json(ev));
      j["horizons"].push_back(e);
    }
    j["model"] = model_json(model);
    j["log"] = log.source;
    j["samples"] = r.samples;
    j["scene"] = scene.source;
    j["inflation_m"] = r.inflation_m;
    j["sensor_box_m"] = st.monitor.sensor_box_m;
    j["control_period_s"] = r.control_period_s;
    j["latency_clock"] = r.latency_clock;
    j["runtime_s"] = r.runtime_s;
    std::cout << j.dump(2) << '\n';
    return;
  }

  std::cout << "tubewatch monitor --online: " << log.source << " (" << log.samples.size() << " samples), scene "
            << scene.source << " (inflation " << r.inflation_m << " m), model " << model.name << ", sensor box +-"
            << st.monitor.sensor_box_m << " m, control period " << std::setprecision(4) << r.control_period_s
            << " s\n";
  for (const OnlineHorizonReplay& h : r.horizons) {
    std::cout << "\nhorizon " << h.horizon_s << " s, events: " << h.events.size() << '\n';
    for (const OnlineReplayEvent& e : h.events) {
      std::cout << "  t = " << std::fixed << std::setprecision(3) << e.t << std::defaultfloat << " s  "
                << to_string(e.kind) << ": " << e.details << '\n';
    }
  }
  std::cout << '\n';
  for (const OnlineHorizonReplay& h : r.horizons) {
    std::cout << std::setprecision(4) << h.horizon_s << " s: " << h.updates << " updates, " << h.alarms
              << " alarms (" << h.alarm_updates << " updates collision-possible), " << h.model_failures
              << " model failures, " << h.outliers << " outliers, " << h.dropouts << " dropouts; per update ("
              << r.latency_clock << ") p50 " << std::fixed << std::setprecision(1) << h.p50_us << " us, p99 "
              << h.p99_us << " us, max " << h.max_us << " us; warm-up " << std::setprecision(3) << h.warm_up_s
              << " s (" << h.warm_up_alarm_updates << " updates collision-possible in it, not counted)\n"
              << std::defaultfloat;
  }
  std::cout << std::setprecision(4) << "runtime " << r.runtime_s << " s\n";
}

// `monitor --certificate FILE`: the independent re-check of a certified plan
// (certification/certificate_file.hpp): the tube recomputed from the file's
// start set, path and controller under --model and --scene.
void run_certificate_check(const MonitorOptions& o) {
  const CertificateInputs in = read_certificate(o.certificate);
  const Scene scene = o.scene.empty() ? u2is_scene() : load_scene(o.scene);
  const UncertainModel model = model_by_name(o.model);
  const CertificateCheck c = recheck_certificate(in, scene, model);
  if (o.json) {
    nlohmann::json j;
    j["certificate"] = o.certificate;
    j["confirmed"] = c.confirmed;
    if (!c.confirmed) j["reason"] = c.reason;
    j["certified"] = c.recomputed.certified;
    if (c.recomputed.certified) j["flight_time_s"] = c.recomputed.flight_time_s;
    if (std::isfinite(c.recomputed.clearance_m)) j["clearance_m"] = c.recomputed.clearance_m;
    j["periods"] = c.recomputed.steps.size();
    j["time_s"] = c.recomputed.compute_s;
    std::cout << j.dump(2) << '\n';
  } else if (c.confirmed) {
    std::cout << "certificate confirmed: " << c.recomputed.steps.size() << " periods, flight over by "
              << c.recomputed.flight_time_s << " s, clearance " << c.recomputed.clearance_m << " m\n";
  }
  if (!c.confirmed) throw std::runtime_error("certificate not confirmed: " + c.reason);
}

void run_monitor(const MonitorOptions& o) {
  if (!o.certificate.empty()) {
    run_certificate_check(o);
    return;
  }
  if (o.log.empty()) throw SettingError("monitor: --log is required (or --certificate)");
  if (o.online) {
    run_online(o);
    return;
  }
  const FlightLog log = drop_first_seconds(read_flight_log(o.log), o.skip);
  const Scene scene = o.scene.empty() ? u2is_scene() : load_scene(o.scene);
  const UncertainModel model = model_by_name(o.model);

  MonitorSettings st;
  if (o.mode == "open-loop") {
    st.mode = MonitorMode::kOpenLoop;
  } else if (o.mode == "closed-loop") {
    st.mode = MonitorMode::kClosedLoop;
  } else {
    throw SettingError("--mode: expected open-loop or closed-loop, got '" + o.mode + "'");
  }
  st.horizons_s = parse_horizons(o.horizons);
  st.stride = o.stride;
  st.sensor_box_m = sensor_box_for(o, model);
  st.warm_up_s = o.warm_up;
  if (o.inflation >= 0.0) st.inflation_m = o.inflation;
  st.reach_margin_m = o.reach_margin;
  st.variant.command_offset = o.command_offset;
  st.variant.comparison_offset = o.comparison_offset;
  st.variant.nominal_rate_hz = o.restart_rate;
  st.variant.compare_start = o.compare_start;
  st.variant.authors_loop = o.authors_loop;
  st.closed_loop.kp = o.kp;
  st.closed_loop.ki = o.ki;
  st.closed_loop.saturation = o.saturation;
  st.closed_loop.control_rate_hz = o.control_rate;
  st.closed_loop.reach_margin = o.reach_margin;
  st.closed_loop.zonotope = closed_loop_set_is_zonotope(o.closed_loop_set);
  if (!o.path.empty()) st.closed_loop.path = read_path_csv(o.path);
  st.integrator = o.integrator;
  st.airframe_splits = o.airframe_splits;
  if (o.sampled_flights > 0 && st.mode != MonitorMode::kClosedLoop) {
    throw SettingError("--sampled-flights: closed loop only (--mode closed-loop)");
  }
  if (o.was_given("--sampled-redraw") && o.sampled_flights == 0) {
    throw SettingError("--sampled-redraw: needs --sampled-flights N (N > 0)");
  }
  if (o.sampled_flights > 0 && o.airframe_splits > 1) {
    // The flights are drawn from the whole model's start set; a united tube holds
    // each sub-model's flights from its own (monitoring/airframe_split.hpp), so
    // the check would count flights no measurement allows as escapes.
    throw SettingError("--sampled-flights: not with --airframe-splits (the flights would start from the whole "
                       "model's velocity box, the united tube from each part's)");
  }
  // The figures need every step's boxes; so does the sampled flights' check.
  st.keep_steps = !o.report.empty() || o.sampled_flights > 0;

  const MonitorResult r = monitor_flight(log, scene, model, st);
  // --sampled-flights: the model's own flights from each tube's start set
  // (monitoring/sampled_tube.hpp): the width no engine can remove, and a check.
  std::vector<TubeTightness> sampled;
  if (o.sampled_flights > 0) {
    for (const HorizonResult& h : r.horizons) {
      sampled.push_back(measure_tightness(log, model, st, h.tubes, {o.sampled_flights, o.seed, o.sampled_redraw}));
    }
  }
  std::size_t escapes = 0;
  for (const TubeTightness& t : sampled) escapes += t.escapes;
  auto fail_on_escapes = [&] {
    if (escapes > 0) {
      throw std::runtime_error("sampled flights of the model left the tube at " + std::to_string(escapes) +
                               " compared samples: the tube is not an enclosure (a bug; please report it)");
    }
  };
  std::string report_path;
  if (!o.report.empty()) {
    const bool paper = log.format == LogFormat::kAuthorsCommandTxt && st.mode == MonitorMode::kOpenLoop;
    const ReportFiles files =
        write_report(o.report, report_from_monitor(r, log, scene, st.closed_loop.path, paper, model_to_yaml(model)));
    report_path = files.html.string();
  }

  if (o.json) {
    nlohmann::json j;
    j["horizons"] = nlohmann::json::array();
    for (std::size_t hi = 0; hi < r.horizons.size(); ++hi) {
      const HorizonResult& h = r.horizons[hi];
      nlohmann::json e;
      e["horizon_s"] = h.horizon_s;
      e["mode"] = to_string(h.mode);
      e["c_cap"] = json_number(h.scores.c_cap);
      e["c_sub"] = json_number(h.scores.c_sub);
      e["comparisons"] = h.scores.comparisons;
      e["collision"] = h.collision;
      e["first_collision_t"] = h.collision ? json_number(h.first_collision_t) : nlohmann::json(nullptr);
      e["first_collision_obstacle"] = h.first_collision_obstacle;
      e["max_depth_m"] = json_number(h.max_depth_m);
      e["may_leave_arena"] = h.may_leave_arena;
      e["mean_width_m"] = json_number(h.scores.mean_width_m);
      e["max_width_m"] = json_number(h.scores.max_width_m);
      e["tubes"] = h.tubes.size();
      if (!sampled.empty()) {
        const TubeTightness& t = sampled[hi];
        nlohmann::json sj;
        sj["flights_per_tube"] = o.sampled_flights;
        sj["seed"] = o.seed;
        sj["redraw_s"] = o.sampled_redraw;
        sj["tubes"] = t.tubes;
        sj["comparisons"] = t.comparisons;
        sj["mean_width_m"] = json_number(t.comparisons ? t.sampled_mean_width_m : NAN);
        sj["tube_mean_width_m"] = json_number(t.comparisons ? t.tube_mean_width_m : NAN);
        sj["escapes"] = t.escapes;
        e["sampled"] = sj;
      }
      j["horizons"].push_back(e);
    }
    j["model"] = model_json(model);
    j["log"] = log.source;
    j["scene"] = scene.source;
    j["inflation_m"] = st.inflation_m.value_or(scene.inflation);
    j["sensor_box_m"] = st.sensor_box_m;
    j["integrator"] = st.integrator;
    j["airframe_splits"] = st.airframe_splits;
    j["runtime_s"] = r.runtime_s;
    if (!report_path.empty()) j["report"] = report_path;
    std::cout << j.dump(2) << '\n';
    fail_on_escapes();
    return;
  }

  std::cout << "tubewatch monitor: " << log.source << " (" << log.samples.size() << " samples), scene "
            << scene.source << " (inflation " << st.inflation_m.value_or(scene.inflation) << " m), model "
            << model.name << ", " << o.mode << ", sensor box +-" << st.sensor_box_m << " m, integrator "
            << st.integrator << "\n";
  const bool show_paper = log.format == LogFormat::kAuthorsCommandTxt && st.mode == MonitorMode::kOpenLoop;
  std::cout << format_score_table(r.horizons, show_paper);
  for (std::size_t i = 0; i < sampled.size(); ++i) {
    const TubeTightness& t = sampled[i];
    std::cout << std::setprecision(4) << "sampled flights, " << r.horizons[i].horizon_s << " s: " << o.sampled_flights
              << " per tube (seed " << o.seed;
    if (o.sampled_redraw > 0.0) std::cout << ", latency and disturbance redrawn every " << o.sampled_redraw << " s";
    std::cout << "), " << t.tubes << " tubes, " << t.comparisons
              << " samples: mean width " << t.sampled_mean_width_m << " m sampled, " << t.tube_mean_width_m
              << " m tube (x" << (t.sampled_mean_width_m > 0 ? t.tube_mean_width_m / t.sampled_mean_width_m : NAN)
              << "); outside the tube: " << t.escapes << '\n';
  }
  std::cout << std::setprecision(4) << "runtime " << r.runtime_s << " s\n";
  if (!report_path.empty()) std::cout << "report: " << report_path << '\n';
  fail_on_escapes();
}

const Registration register_monitor{{40, "monitor", "Monitor a flight log with guaranteed tubes (the paper's scores)",
                        [](CLI::App& sub) {
                          auto o = std::make_shared<MonitorOptions>();
                          sub.add_option("--log", o->log, "Flight log (tubewatch CSV or the authors' command.txt)")
                              ->check(CLI::ExistingFile);
                          sub.add_option("--certificate", o->certificate,
                                         "Re-check a certificate of `plan --certify` under --model and --scene "
                                         "(no log)")
                              ->check(CLI::ExistingFile);
                          sub.add_option("--scene", o->scene, "Scene YAML (default: the built-in U2IS arena)")
                              ->check(CLI::ExistingFile);
                          sub.add_option("--path", o->path, "Way points CSV x,y,z (closed loop; default: the log's)")
                              ->check(CLI::ExistingFile);
                          sub.add_option("--model", o->model, "paper, paper-eq8, sim-drone or a model YAML file")
                              ->capture_default_str();
                          sub.add_option("--mode", o->mode, "open-loop or closed-loop")->capture_default_str();
                          sub.add_option("--horizons", o->horizons, "Comma-separated horizons, seconds")
                              ->capture_default_str();
                          sub.add_option("--stride", o->stride, "Also start a tube at every K-th measurement (0: off)")
                              ->capture_default_str();
                          sub.add_option("--sensor-box", o->sensor_box, "Measurement half-width, m (authors: 0.1; default: the model file's sensor_box, else 0.002)")
                              ->capture_default_str();
                          sub.add_option("--kp", o->kp, "Closed loop: proportional gain, 1/s")->capture_default_str();
                          sub.add_option("--ki", o->ki, "Closed loop: integral gain")->capture_default_str();
                          sub.add_option("--saturation", o->saturation, "Closed loop: |u| bound per axis")
                              ->capture_default_str();
                          sub.add_option("--control-rate", o->control_rate,
                                         "Closed loop: control rate, Hz (0: at every logged sample, ~95 Hz for the authors' log)")
                              ->capture_default_str();
                          sub.add_option("--reach-margin", o->reach_margin, "Way point reach margin, m")
                              ->capture_default_str();
                          sub.add_option("--inflation", o->inflation, "Obstacle inflation, m (default: the scene's)");
                          sub.add_option("--command-offset", o->command_offset,
                                         "Replay hypothesis: hold the command of sample k+N over [t_k, t_k+1]");
                          sub.add_option("--comparison-offset", o->comparison_offset,
                                         "Replay hypothesis: compare measurement j+N with the box at t_j");
                          sub.add_option("--restart-rate", o->restart_rate,
                                         "Replay hypothesis: a tube covers round(h*RATE) samples (authors: 100)");
                          sub.add_flag("--compare-start", o->compare_start,
                                       "Replay hypothesis: also compare the start measurement with its own box");
                          sub.add_option("--report", o->report, "Write the HTML report and SVG figures into DIR");
                          sub.add_flag("--authors-loop", o->authors_loop,
                                       "Replay hypothesis: the authors' DynIbex loop exactly (docs/paper-table.md)");
                          sub.add_flag("--json", o->json, "Print one JSON object on stdout");
                          sub.add_option("--skip", o->skip,
                                         "Drop the log's first S seconds (e.g. an automatic take-off)")
                              ->capture_default_str();
                          sub.add_option("--warm-up", o->warm_up,
                                         "Seconds at the log's start used only as history, no tube starts there "
                                         "(default: 0, or the latency + 0.25 s for a model with latency)");
                          sub.add_flag("--online", o->online,
                                       "Replay the log through the online monitor sample by sample, one per "
                                       "horizon, closed loop: events, counts, latency per update (docs/online.md)");
                          sub.add_option("--integrator", o->integrator,
                                         "Open-loop propagation: exact (closed forms) or a validated method: "
                                         "heun, euler, rk4, taylor")
                              ->capture_default_str();
                          sub.add_option("--sampled-flights", o->sampled_flights,
                                         "Closed loop, drone model: fly N of the model's own flights from each "
                                         "tube's start set and report their width beside the tube's "
                                         "(monitoring/sampled_tube.hpp); 0: off")
                              ->capture_default_str();
                          sub.add_option("--sampled-redraw", o->sampled_redraw,
                                         "With --sampled-flights: draw each flight's latency and disturbance again "
                                         "every S seconds (the model lets both change); 0: constant over the tube")
                              ->check(CLI::Range(0.0, 60.0))
                              ->capture_default_str();
                          sub.add_option("--seed", o->seed, "Seed of the sampled flights")->capture_default_str();
                          sub.add_option("--airframe-splits", o->airframe_splits,
                                         "Drone model: cut each axis' [tau] into N parts and monitor with the "
                                         "union of the N^3 sub-models' tubes (monitoring/airframe_split.hpp; "
                                         "tighter, N^3 times the work); 1: off")
                              ->capture_default_str();
                          sub.add_option("--closed-loop-set", o->closed_loop_set,
                                         "Closed loop: the set propagated, box or zonotope (the drone model's "
                                         "zonotope, zonotope_closed_loop.hpp)")
                              ->capture_default_str();
                          sub.callback([o, &sub] {
                            o->given.clear();
                            for (const CLI::Option* opt : sub.get_options()) {
                              if (opt->count() > 0) o->given.push_back(opt->get_name());
                            }
                            run_monitor(*o);
                          });
                        }}};

}  // namespace
}  // namespace tubewatch::cli
