// Model files (YAML) <-> UncertainModel, errors naming file, line and field.
#include "tubewatch/models/model_file.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <numbers>
#include <set>
#include <sstream>

#include "tubewatch/core/error.hpp"
#include "tubewatch/core/yaml_reader.hpp"
#include "tubewatch/core/atomic_file.hpp"

namespace tubewatch {
namespace {

const char* const kAxes[3] = {"x", "y", "z"};

class ModelReader : public YamlReader {
 public:
  using YamlReader::YamlReader;
  using YamlReader::get;
  using YamlReader::check_keys;

  Interval interval(const YAML::Node& n, const std::string& field) const {
    if (n.IsScalar()) return Interval(number(n, field));
    if (!n.IsSequence() || n.size() != 2) fail(n, field, "expected an interval [lo, hi] or a number");
    const double lo = number(n[0], field + "[0]"), hi = number(n[1], field + "[1]");
    if (lo > hi) fail(n, field, std::string("lo > hi in [") + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return Interval(lo, hi);
  }

  IntervalVector3 vector(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, field, "expected 3 intervals (x, y, z)");
    IntervalVector3 v;
    for (std::size_t i = 0; i < 3; ++i) v[i] = interval(n[i], field + "." + kAxes[i]);
    return v;
  }

  // Model files report a missing or unknown key under the key's own name.
  YAML::Node get(const YAML::Node& map, const std::string& key) const { return get(map, key, key); }
  void check_keys(const YAML::Node& map, const std::set<std::string>& allowed) const {
    check_keys(map, "", allowed);
  }

  UncertainModel read(const YAML::Node& root, const std::string& default_name) const {
    if (!root.IsMap()) fail(root, "", "a model file is a YAML mapping");
    const YAML::Node kind_node = get(root, "kind");
    const std::string kind = kind_node.IsScalar() ? kind_node.Scalar() : "";
    UncertainModel m;
    m.name = default_name;
    if (root["name"]) {
      if (!root["name"].IsScalar()) fail(root["name"], "name", "expected a string");
      m.name = root["name"].Scalar();
    }
    m.variation = ParameterVariation::kPerSample;
    if (root["parameters"]) {
      const std::string p = root["parameters"].IsScalar() ? root["parameters"].Scalar() : "";
      if (p == "per-sample") {
        m.variation = ParameterVariation::kPerSample;
      } else if (p == "constant") {
        m.variation = ParameterVariation::kConstant;
      } else {
        fail(root["parameters"], "parameters", "expected 'per-sample' or 'constant'");
      }
    }
    if (root["observation"]) {
      const std::string o = root["observation"].IsScalar() ? root["observation"].Scalar() : "";
      if (o == "paper") {
        m.observation = Observation::kPaper;
      } else if (o == "noisy") {
        m.observation = Observation::kNoisy;
      } else {
        fail(root["observation"], "observation", "expected 'paper' or 'noisy'");
      }
    }
    if (root["sensor_box"]) {
      const double r = number(root["sensor_box"], "sensor_box");
      if (!(r >= 0.0 && r <= 1.0)) fail(root["sensor_box"], "sensor_box", "must be in [0, 1] m");
      m.sensor_box_m = r;
    }
    if (kind == "affine") {
      check_keys(root, {"kind", "name", "parameters", "observation", "sensor_box", "alpha", "alpha_matrix", "beta"});
      const bool has_vec = static_cast<bool>(root["alpha"]), has_mat = static_cast<bool>(root["alpha_matrix"]);
      if (has_vec == has_mat) fail(root, "alpha", "give exactly one of 'alpha' (per axis) and 'alpha_matrix'");
      const IntervalVector3 beta = vector(get(root, "beta"), "beta");
      if (has_vec) {
        m.dynamics = AffineVelocityModel::per_axis(vector(root["alpha"], "alpha"), beta);
      } else {
        const YAML::Node a = root["alpha_matrix"];
        if (!a.IsSequence() || a.size() != 3) fail(a, "alpha_matrix", "expected 3 rows of 3 intervals");
        AffineVelocityModel am;
        am.diagonal = false;
        for (std::size_t i = 0; i < 3; ++i) {
          const IntervalVector3 row = vector(a[i], std::string("alpha_matrix.") + kAxes[i]);
          for (std::size_t j = 0; j < 3; ++j) am.alpha[i][j] = row[j];
        }
        am.beta = beta;
        m.dynamics = am;
      }
    } else if (kind == "lag") {
      check_keys(root, {"kind", "name", "parameters", "observation", "sensor_box", "k", "tau", "beta_v", "v_max", "latency",
                        "heading", "u_max"});
      LagVelocityModel l;
      l.k = vector(get(root, "k"), "k");
      l.tau = vector(get(root, "tau"), "tau");
      l.beta_v = vector(get(root, "beta_v"), "beta_v");
      for (std::size_t i = 0; i < 3; ++i) {
        if (!(l.tau[i].lb() > 0.0)) fail(root["tau"], std::string("tau.") + kAxes[i], "must be > 0 s");
      }
      if (root["v_max"]) {
        const YAML::Node v = root["v_max"];
        if (!v.IsSequence() || v.size() != 3) fail(v, "v_max", "expected 3 numbers (m/s)");
        for (std::size_t i = 0; i < 3; ++i) {
          l.v_max[i] = number(v[i], std::string("v_max.") + kAxes[i]);
          if (!(l.v_max[i] > 0.0)) fail(v[i], std::string("v_max.") + kAxes[i], "must be > 0 m/s");
        }
      }
      if (root["latency"]) {
        l.latency = interval(root["latency"], "latency");
        if (!(l.latency.lb() >= 0.0) || !(l.latency.ub() <= 5.0)) fail(root["latency"], "latency", "must lie in [0, 5] s");
      }
      if (root["heading"]) {
        l.heading = interval(root["heading"], "heading");
        if (!(l.heading.lb() >= -3.2) || !(l.heading.ub() <= 3.2)) {
          fail(root["heading"], "heading", "must lie in [-pi, pi] rad");
        }
      }
      if (root["u_max"]) {
        l.u_max = number(root["u_max"], "u_max");
        if (!(l.u_max > 0.0)) fail(root["u_max"], "u_max", "must be > 0 (command units)");
      }
      m.dynamics = l;
    } else {
      fail(kind_node, "kind", "expected 'affine' or 'lag'");
    }
    try {
      m.validate();
    } catch (const SettingError& e) {
      fail(root, "", e.what());
    }
    return m;
  }

 private:
};

std::string num(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string interval_text(const Interval& x) {
  std::string s("[");
  s += num(x.lb());
  s += ", ";
  s += num(x.ub());
  s += "]";
  return s;
}

std::string vector_text(const IntervalVector3& v) {
  std::string s("[");
  for (std::size_t i = 0; i < 3; ++i) {
    if (i > 0) s += ", ";
    s += interval_text(v[i]);
  }
  s += "]";
  return s;
}

// The name as a YAML double-quoted scalar (left out when empty: the reader then
// names the model after its file).
void write_name(std::ostream& o, const std::string& name) {
  if (name.empty()) return;
  o << "name: \"";
  for (char c : name) {
    if (c == '"' || c == '\\') o << '\\';
    o << c;
  }
  o << "\"\n";
}

}  // namespace

UncertainModel parse_model(std::string_view yaml, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    throw InputError({source_name, static_cast<std::size_t>(e.mark.line + 1), ""}, e.msg);
  }
  std::string stem = std::filesystem::path(source_name).stem().string();
  // Any yaml-cpp exception left while reading the tree (a conversion of a node of
  // an unexpected type) is bad input too, as in parse_scene: an InputError, never
  // YAML::Exception escaping to the caller (fuzz/fuzz_model.cpp).
  try {
    return ModelReader(source_name).read(root, stem.empty() ? "model" : stem);
  } catch (const YAML::Exception& e) {
    throw InputError({source_name, e.mark.line >= 0 ? static_cast<std::size_t>(e.mark.line) + 1 : 0, "(structure)"},
                     e.msg);
  }
}

UncertainModel model_by_name(const std::string& name) {
  if (std::optional<UncertainModel> preset = model_preset(name)) return *std::move(preset);
  return load_model(name);
}

UncertainModel load_model(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError({path.string(), 0, ""}, "cannot open the model file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_model(ss.str(), path.string());
}

std::string model_to_yaml(const UncertainModel& model) {
  std::ostringstream o;
  o << "# tubewatch uncertain model (include/tubewatch/models/model_file.hpp)\n";
  if (model.is_affine()) {
    const AffineVelocityModel& a = model.affine();
    o << "kind: affine            # w' = [alpha] u + [beta]\n";
    write_name(o, model.name);
    o << "parameters: " << (model.variation == ParameterVariation::kConstant ? "constant" : "per-sample") << '\n';
    if (a.diagonal) {
      o << "alpha: " << vector_text({a.alpha[0][0], a.alpha[1][1], a.alpha[2][2]})
        << "   # (m/s) per command unit\n";
    } else {
      o << "alpha_matrix:           # rows x', y', z'; columns u_x, u_y, u_z; (m/s) per command unit\n";
      for (std::size_t i = 0; i < 3; ++i) o << "  - " << vector_text(a.alpha[i]) << '\n';
    }
    o << "beta: " << vector_text(a.beta) << "   # m/s\n";
  } else {
    const LagVelocityModel& l = model.lag();
    if (l.delayed()) {
      o << "kind: lag               # v' = ([k] o R(heading) u(t - latency) - v) / [tau] + [beta_v],  w' = v\n";
    } else {
      o << "kind: lag               # v' = ([k] u - v) / [tau] + [beta_v],  w' = v\n";
    }
    write_name(o, model.name);
    o << "parameters: " << (model.variation == ParameterVariation::kConstant ? "constant" : "per-sample") << '\n';
    o << "k: " << vector_text(l.k) << "   # (m/s) per command unit\n";
    o << "tau: " << vector_text(l.tau) << "   # s\n";
    o << "beta_v: " << vector_text(l.beta_v) << "   # m/s^2\n";
    o << "v_max: [" << num(l.v_max[0]) << ", " << num(l.v_max[1]) << ", " << num(l.v_max[2]) << "]   # m/s\n";
    if (l.delayed()) {
      o << "latency: " << interval_text(l.latency) << "   # s, the command acts this long after it is sent\n";
      o << "heading: " << interval_text(l.heading) << "   # rad, the drone applies R(heading) u ("
        << num(std::round(l.heading.lb() * 180.0 / std::numbers::pi * 100.0) / 100.0) << " to "
        << num(std::round(l.heading.ub() * 180.0 / std::numbers::pi * 100.0) / 100.0) << " deg)\n";
      o << "u_max: " << num(l.u_max) << "   # a priori |u| bound before the known commands\n";
    }
  }
  if (model.observation != Observation::kPaper) {
    o << "observation: " << to_string(model.observation)
      << "   # measurement = position + error within the sensor box; the tube encloses the position\n";
  }
  if (model.sensor_box_m) {
    o << "sensor_box: " << num(*model.sensor_box_m)
      << "   # m, the measurement half-width it was identified with (monitor's and mission's default)\n";
  }
  return o.str();
}

void save_model(const UncertainModel& model, const std::filesystem::path& path) {
  write_file_atomically(path, model_to_yaml(model));
}

}  // namespace tubewatch
