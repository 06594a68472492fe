// `tubewatch identify`: the tightest model for which the logged flights give
// c_sub = 1 in open loop over a horizon (monitoring/identify.hpp), written as a
// model file, with its scores on flights not used to identify it.
// Thin: parses options, loads logs, calls identify_model and open_loop_scores.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/io/model_file.hpp"
#include "tubewatch/monitoring/identify.hpp"

namespace tubewatch::cli {
namespace {

struct IdentifyOptions {
  std::vector<std::string> logs, validate;
  std::string kind = "affine", parameters = "per-sample", out;
  double horizon = 1.0, sensor_box = 0.002;
  std::size_t stride = 0;
  bool split = false, json = false;
};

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

void run_identify(const IdentifyOptions& o) {
  IdentifySettings st;
  if (o.kind == "affine") {
    st.kind = IdentifiedKind::kAffine;
  } else if (o.kind == "lag") {
    st.kind = IdentifiedKind::kLag;
  } else {
    throw SettingError("--model-kind: expected affine or lag, got '" + o.kind + "'");
  }
  if (o.parameters == "per-sample") {
    st.variation = ParameterVariation::kPerSample;
  } else if (o.parameters == "constant") {
    st.variation = ParameterVariation::kConstant;
  } else {
    throw SettingError("--parameters: expected per-sample or constant, got '" + o.parameters + "'");
  }
  st.horizon_s = o.horizon;
  st.stride = o.stride;
  st.sensor_box_m = o.sensor_box;
  st.validate();

  std::vector<FlightLog> train, held_out;
  for (const std::string& f : o.logs) {
    FlightLog log = read_flight_log(f);
    if (o.split) {
      const std::size_t half = log.samples.size() / 2;
      if (half < 2) throw InputError({f, 0, "samples"}, "too short to split in two halves");
      train.push_back(slice_log(log, 0, half));
      held_out.push_back(slice_log(log, half, log.samples.size()));
    } else {
      train.push_back(std::move(log));
    }
  }
  for (const std::string& f : o.validate) held_out.push_back(read_flight_log(f));

  const auto started = std::chrono::steady_clock::now();
  const Identification id = identify_model(train, st);
  // Wall time of the identification itself (search and guaranteed check), s.
  const double runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  UncertainModel model = id.model;
  model.name = "identified";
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

const Registration register_identify{{45, "identify",
                        "Find the tightest model with c_sub = 1 on flight logs (open loop) and write it",
                        [](CLI::App& sub) {
                          auto o = std::make_shared<IdentifyOptions>();
                          sub.add_option("--log", o->logs, "Flight log(s) to identify from")->required()->expected(1, -1);
                          sub.add_option("--model-kind", o->kind, "affine (w' = [alpha]u + [beta]) or lag")
                              ->capture_default_str();
                          sub.add_option("--horizon", o->horizon, "Tube horizon, s")->capture_default_str();
                          sub.add_option("--out", o->out, "Model file to write (YAML)")->required();
                          sub.add_option("--stride", o->stride, "Also start a tube at every K-th sample (0: restart chain only)")
                              ->capture_default_str();
                          sub.add_option("--sensor-box", o->sensor_box, "Measurement half-width, m")->capture_default_str();
                          sub.add_option("--parameters", o->parameters, "per-sample or constant")->capture_default_str();
                          sub.add_option("--validate", o->validate, "Held-out log(s) to score the model on")->expected(1, -1);
                          sub.add_flag("--split", o->split,
                                       "Identify on the first half of each log, score on the second half");
                          sub.add_flag("--json", o->json, "Print one JSON object on stdout");
                          sub.callback([o] { run_identify(*o); });
                        }}};

}  // namespace
}  // namespace tubewatch::cli
