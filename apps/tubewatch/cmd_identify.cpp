// `tubewatch identify`: the tightest model for which the logged flights give
// c_sub = 1 in open loop over a horizon (monitoring/identify.hpp), written as a
// model file, with its scores on flights not used to identify it.
// Thin: parses options, loads logs, calls identify_model and open_loop_scores.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/identification/identify.hpp"
#include "tubewatch/identification/identify_drone.hpp"

namespace tubewatch::cli {
namespace {

struct IdentifyOptions {
  std::vector<std::string> logs, validate;
  std::string kind = "drone", parameters = "per-sample", out;
  double horizon = 1.0;
  std::optional<double> sensor_box, skip;
  std::optional<std::size_t> stride;
  std::size_t blocks = 5;
  double margin_factor = 2.0;
  std::size_t airframe_splits = 1;
  std::string airframe = "folds";
  bool split = false, json = false;
};

FlightLog skip_start(const FlightLog& log, const std::optional<double>& skip) {
  return drop_first_seconds(log, skip.value_or(0.0));
}

// The training logs (each log, or its first half with --split) and the held-out
// ones (--validate, and the second halves), each without its first --skip seconds.
void load_logs(const IdentifyOptions& o, std::vector<FlightLog>* train, std::vector<FlightLog>* held_out) {
  for (const std::string& f : o.logs) {
    FlightLog log = skip_start(read_flight_log(f), o.skip);
    if (o.split) {
      const std::size_t half = log.samples.size() / 2;
      if (half < 2) throw InputError({f, 0, "samples"}, "too short to split in two halves");
      train->push_back(slice_log(log, 0, half));
      held_out->push_back(slice_log(log, half, log.samples.size()));
    } else {
      train->push_back(std::move(log));
    }
  }
  for (const std::string& f : o.validate) held_out->push_back(skip_start(read_flight_log(f), o.skip));
}

nlohmann::json range_json(const Interval& x) { return nlohmann::json::array({x.lb(), x.ub()}); }

nlohmann::json scores_json(const PooledScores& s) {
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  return {{"c_cap", num(s.c_cap)},       {"c_sub", num(s.c_sub)},
          {"comparisons", s.comparisons}, {"tubes", s.tubes},
          {"mean_width_m", num(s.mean_width_m)}, {"max_width_m", num(s.max_width_m)}};
}

std::string interval_text(const Interval& x) {
  std::ostringstream os;
  os << std::setprecision(6) << '[' << x.lb() << ", " << x.ub() << ']';
  return os.str();
}

void run_identify_drone(const IdentifyOptions& o);

void run_identify(const IdentifyOptions& o) {
  if (o.kind == "drone") {
    run_identify_drone(o);
    return;
  }
  if (o.airframe_splits != 1) {
    throw SettingError("--airframe-splits: only the drone model (--model-kind drone) has an airframe to split");
  }
  IdentifySettings st;
  if (o.kind == "affine") {
    st.kind = IdentifiedKind::kAffine;
  } else if (o.kind == "lag") {
    st.kind = IdentifiedKind::kLag;
  } else {
    throw SettingError("--model-kind: expected drone, affine or lag, got '" + o.kind + "'");
  }
  if (o.parameters == "per-sample") {
    st.variation = ParameterVariation::kPerSample;
  } else if (o.parameters == "constant") {
    st.variation = ParameterVariation::kConstant;
  } else {
    throw SettingError("--parameters: expected per-sample or constant, got '" + o.parameters + "'");
  }
  st.horizon_s = o.horizon;
  st.stride = o.stride.value_or(0);
  st.sensor_box_m = o.sensor_box.value_or(0.002);
  st.validate();

  std::vector<FlightLog> train, held_out;
  load_logs(o, &train, &held_out);

  const auto started = std::chrono::steady_clock::now();
  const Identification id = identify_model(train, st);
  // Wall time of the identification itself (search and guaranteed check), s.
  const double runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  UncertainModel model = id.model;
  model.name = "identified";
  model.sensor_box_m = st.sensor_box_m;
  save_model(model, o.out);

  const PooledScores on_train = open_loop_scores(train, model, st.horizon_s, st.stride, st.sensor_box_m);
  const PooledScores on_held =
      held_out.empty() ? PooledScores{} : open_loop_scores(held_out, model, st.horizon_s, st.stride, st.sensor_box_m);
  const UncertainModel paper = paper_model();
  const PooledScores paper_train = open_loop_scores(train, paper, st.horizon_s, st.stride, st.sensor_box_m);
  const PooledScores paper_held =
      held_out.empty() ? PooledScores{} : open_loop_scores(held_out, paper, st.horizon_s, st.stride, st.sensor_box_m);

  if (o.json) {
    nlohmann::json j;
    j["model_kind"] = o.kind;
    j["parameters"] = o.parameters;
    j["horizon_s"] = st.horizon_s;
    j["stride"] = st.stride;
    j["sensor_box_m"] = st.sensor_box_m;
    j["out"] = o.out;
    j["training_logs"] = id.logs;
    j["tubes"] = id.tubes;
    j["comparisons"] = id.comparisons;
    j["verified_c_sub_1"] = id.verified;
    j["runtime_s"] = runtime_s;
    j["axes"] = nlohmann::json::array();
    for (std::size_t i = 0; i < 3; ++i) {
      const AxisIdentification& a = id.axes[i];
      nlohmann::json e;
      e["axis"] = std::string(1, "xyz"[i]);
      if (st.kind == IdentifiedKind::kAffine) {
        e["alpha"] = {a.alpha.lb(), a.alpha.ub()};
        e["beta"] = {a.beta.lb(), a.beta.ub()};
      } else {
        e["k"] = {a.alpha.lb(), a.alpha.ub()};
        e["tau"] = {a.tau.lb(), a.tau.ub()};
        e["beta_v"] = {a.beta.lb(), a.beta.ub()};
      }
      e["mean_width_m"] = a.mean_width_m;
      e["at_search_bound"] = a.at_search_bound;
      j["axes"].push_back(e);
    }
    j["training"] = scores_json(on_train);
    j["paper_on_training"] = scores_json(paper_train);
    if (!held_out.empty()) {
      j["held_out"] = scores_json(on_held);
      j["paper_on_held_out"] = scores_json(paper_held);
    }
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::cout << "identified " << o.kind << " model (" << o.parameters << " parameters), horizon "
            << st.horizon_s << " s, sensor box " << st.sensor_box_m << " m, from " << id.logs
            << " log(s): " << id.tubes << " tubes, " << id.comparisons << " comparisons\n";
  for (std::size_t i = 0; i < 3; ++i) {
    const AxisIdentification& a = id.axes[i];
    std::cout << "  " << "xyz"[i] << ": ";
    if (st.kind == IdentifiedKind::kAffine) {
      std::cout << "alpha " << interval_text(a.alpha) << "  beta " << interval_text(a.beta) << " m/s";
    } else {
      std::cout << "k " << interval_text(a.alpha) << "  tau " << interval_text(a.tau) << " s  beta_v "
                << interval_text(a.beta) << " m/s^2";
    }
    std::cout << "  mean width " << std::setprecision(4) << a.mean_width_m << " m"
              << (a.at_search_bound ? "  (at the search range's edge)" : "") << '\n';
  }
  std::cout << "c_sub = 1 proved on the training data (" << std::setprecision(3) << runtime_s
            << " s); model written to " << o.out << '\n';
  auto row = [](const char* what, const PooledScores& s) {
    std::cout << "  " << std::left << std::setw(28) << what << std::right << std::fixed
              << std::setprecision(3) << " c_cap " << s.c_cap << "  c_sub " << s.c_sub
              << "  mean width " << std::setprecision(4) << s.mean_width_m << " m  max width "
              << s.max_width_m << " m  (" << s.comparisons << " comparisons)\n"
              << std::defaultfloat;
  };
  std::cout << "scores (the monitor's open loop, same horizon, stride and sensor box):\n";
  row("identified, training", on_train);
  row("paper preset, training", paper_train);
  if (!held_out.empty()) {
    row("identified, held out", on_held);
    row("paper preset, held out", paper_held);
  }
}

// The drone model (monitoring/identify_drone.hpp): least squares for the
// airframe, the tightest disturbance, a cross-validated margin.
void run_identify_drone(const IdentifyOptions& o) {
  DroneIdentifySettings st;
  st.horizon_s = o.horizon;
  if (o.stride) st.stride = *o.stride;
  if (o.sensor_box) st.sensor_box_m = *o.sensor_box;
  st.blocks = o.blocks;
  st.margin_factor = o.margin_factor;
  if (o.airframe != "folds" && o.airframe != "fit") {
    throw SettingError("--airframe: expected folds or fit, got '" + o.airframe + "'");
  }
  st.fold_span = o.airframe == "folds";
  st.airframe_splits = o.airframe_splits;
  st.validate();
  if (o.parameters != "per-sample" && o.parameters != "constant") {
    throw SettingError("--parameters: expected per-sample or constant, got '" + o.parameters + "'");
  }
  std::vector<FlightLog> train, held_out;
  load_logs(o, &train, &held_out);

  const auto started = std::chrono::steady_clock::now();
  const DroneIdentification id = identify_drone(train, st);
  const double runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  UncertainModel model = id.model;
  model.name = "identified";
  model.sensor_box_m = st.sensor_box_m;
  save_model(model, o.out);
  const double warm_up = warm_up_for(model);
  auto held_scores = [&](const UncertainModel& m) {
    std::vector<std::size_t> first(held_out.size(), 0), last;
    for (const FlightLog& l : held_out) last.push_back(l.samples.size());
    return open_loop_scores_in(held_out, first, last, m, st.horizon_s, st.stride, st.sensor_box_m, warm_up,
                               st.airframe_splits);
  };
  const PooledScores on_held = held_out.empty() ? PooledScores{} : held_scores(model);
  const LagVelocityModel& l = model.lag();
  if (o.json) {
    nlohmann::json j;
    j["model_kind"] = "drone";
    j["horizon_s"] = st.horizon_s;
    j["stride"] = st.stride;
    j["sensor_box_m"] = st.sensor_box_m;
    j["blocks"] = st.blocks;
    j["airframe"] = o.airframe;
    j["airframe_splits"] = st.airframe_splits;
    j["warm_up_s"] = warm_up;
    j["out"] = o.out;
    j["training_logs"] = id.logs;
    j["tubes"] = id.tubes;
    j["comparisons"] = id.comparisons;
    j["verified_c_sub_1"] = id.training.inclusions == id.training.comparisons;
    j["runtime_s"] = runtime_s;
    j["latency_s"] = range_json(l.latency);
    j["heading_rad"] = range_json(l.heading);
    j["margin_lo"] = id.margin_lo;
    j["margin_hi"] = id.margin_hi;
    j["axes"] = nlohmann::json::array();
    for (std::size_t i = 0; i < 3; ++i) {
      j["axes"].push_back({{"axis", std::string(1, "xyz"[i])},
                           {"k", range_json(l.k[i])},
                           {"tau", range_json(l.tau[i])},
                           {"d", range_json(l.beta_v[i])},
                           {"d_unscaled", range_json(id.model_unscaled.lag().beta_v[i])}});
    }
    j["proved"] = scores_json(id.training);
    j["estimated_cross_validated"] = scores_json(id.cross_validated);
    j["folds"] = nlohmann::json::array();
    for (const DroneFold& f : id.folds) {
      j["folds"].push_back({{"block", f.block}, {"held_out", scores_json(f.held_out)},
                            {"extra_lo", f.extra_lo}, {"extra_hi", f.extra_hi}});
    }
    j["block_fits"] = nlohmann::json::array();
    for (const auto& f : id.block_fits) {
      j["block_fits"].push_back({{"k", f.k}, {"tau", f.tau}, {"latency_s", f.latency_s}, {"heading_rad", f.heading_rad}});
    }
    if (!held_out.empty()) j["held_out"] = scores_json(on_held);
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::cout << "identified drone model (velocity lag, latency, heading, disturbance; noisy measurements), horizon "
            << st.horizon_s << " s, sensor box " << st.sensor_box_m << " m, from " << id.logs << " log(s) in "
            << st.blocks << " blocks each\n";
  std::cout << "  latency " << interval_text(l.latency) << " s, heading " << interval_text(l.heading) << " rad\n";
  for (std::size_t i = 0; i < 3; ++i) {
    std::cout << "  " << "xyz"[i] << ": k " << interval_text(l.k[i]) << "  tau " << interval_text(l.tau[i])
              << " s  d " << interval_text(l.beta_v[i]) << " m/s^2\n";
  }
  auto row = [](const char* what, const PooledScores& s) {
    std::cout << "  " << std::left << std::setw(34) << what << std::right << std::fixed << std::setprecision(3)
              << " c_cap " << s.c_cap << "  c_sub " << s.c_sub << "  mean width " << std::setprecision(4)
              << s.mean_width_m << " m  (" << s.tubes << " tubes, " << s.comparisons << " comparisons)\n"
              << std::defaultfloat;
  };
  std::cout << "proved (outward-rounded, the monitor's open loop, warm-up " << warm_up << " s):\n";
  row("training, c_sub = 1", id.training);
  std::cout << "estimated (blocked cross-validation, each block scored by the model fitted on the others):\n";
  row("held-out blocks, before the margin", id.cross_validated);
  for (const DroneFold& f : id.folds) {
    std::cout << "    block " << f.block << ": c_sub " << std::setprecision(4) << f.held_out.c_sub << " over "
              << f.held_out.comparisons << " comparisons; needed [d] wider by " << f.extra_lo[0] << "/"
              << f.extra_hi[0] << ", " << f.extra_lo[1] << "/" << f.extra_hi[1] << ", " << f.extra_lo[2] << "/"
              << f.extra_hi[2] << " m/s^2 (x, y, z below/above)\n";
  }
  std::cout << "  margin added to [d] (" << st.margin_factor << " x the most a left-out block needed): "
            << id.margin_lo[0] << "/" << id.margin_hi[0] << ", " << id.margin_lo[1] << "/" << id.margin_hi[1] << ", "
            << id.margin_lo[2] << "/" << id.margin_hi[2] << " m/s^2\n";
  if (!held_out.empty()) row("held-out logs (--validate/--split)", on_held);
  std::cout << "model written to " << o.out << " (" << std::setprecision(3) << runtime_s << " s)\n";
}

const Registration register_identify{{45, "identify",
                        "Find the tightest model with c_sub = 1 on flight logs (open loop) and write it",
                        [](CLI::App& sub) {
                          auto o = std::make_shared<IdentifyOptions>();
                          sub.add_option("--log", o->logs, "Flight log(s) to identify from")->required()->expected(1, -1);
                          sub.add_option("--model-kind", o->kind,
                                         "drone (velocity lag, latency, heading, disturbance, noisy measurements), "
                                         "affine (w' = [alpha]u + [beta]) or lag")
                              ->capture_default_str();
                          sub.add_option("--blocks", o->blocks, "drone: contiguous blocks per log for the cross-validation")
                              ->capture_default_str();
                          sub.add_option("--margin-factor", o->margin_factor,
                                         "drone: the margin on [d] is this many times the most a left-out block needed")
                              ->capture_default_str();
                          sub.add_option("--airframe", o->airframe,
                                         "drone: the k, tau, latency and heading intervals around folds (the fit and "
                                         "the fits without one block each) or fit (the fit alone)")
                              ->capture_default_str();
                          sub.add_option("--airframe-splits", o->airframe_splits,
                                         "drone: fit and prove [d] under the monitor's --airframe-splits N (each "
                                         "axis' tau cut into N parts, monitoring/airframe_split.hpp); monitor "
                                         "the model with the same N")
                              ->capture_default_str();
                          sub.add_option("--skip", o->skip, "Drop each log's first S seconds (e.g. an automatic take-off)");
                          sub.add_option("--horizon", o->horizon, "Tube horizon, s")->capture_default_str();
                          sub.add_option("--out", o->out, "Model file to write (YAML)")->required();
                          sub.add_option("--stride", o->stride,
                                         "Also start a tube at every K-th sample (0: restart chain only; default 10 for "
                                         "drone, else 0)");
                          sub.add_option("--sensor-box", o->sensor_box,
                                         "Measurement half-width, m (default 0.005 for drone, else 0.002)");
                          sub.add_option("--parameters", o->parameters, "per-sample or constant")->capture_default_str();
                          sub.add_option("--validate", o->validate, "Held-out log(s) to score the model on")->expected(1, -1);
                          sub.add_flag("--split", o->split,
                                       "Identify on the first half of each log, score on the second half");
                          sub.add_flag("--json", o->json, "Print one JSON object on stdout");
                          sub.callback([o] { run_identify(*o); });
                        }}};

}  // namespace
}  // namespace tubewatch::cli
