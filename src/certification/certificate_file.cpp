#include "tubewatch/certification/certificate_file.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include "tubewatch/core/atomic_file.hpp"
#include "tubewatch/core/error.hpp"

namespace tubewatch {
namespace {

constexpr const char* kFormat = "tubewatch-certificate-1";

nlohmann::json box_json(const std::array<Interval, 3>& b) {
  nlohmann::json j = nlohmann::json::array();
  for (const Interval& c : b) j.push_back({c.lb(), c.ub()});
  return j;
}

// +inf (not certified) has no JSON number: null.
nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw InputError({file_, 0, field}, message);
  }
  const nlohmann::json& at(const nlohmann::json& j, const std::string& key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) fail(where + key, "missing");
    return j.at(key);
  }
  double number(const nlohmann::json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, "not a number");
    const double x = j.get<double>();
    if (!std::isfinite(x)) fail(field, "not finite");
    return x;
  }
  std::array<Interval, 3> box(const nlohmann::json& j, const std::string& field) const {
    if (!j.is_array() || j.size() != 3) fail(field, "not a box of three [lo, hi] pairs");
    std::array<Interval, 3> b{};
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string f = field + "[" + std::to_string(i) + "]";
      if (!j[i].is_array() || j[i].size() != 2) fail(f, "not a [lo, hi] pair");
      const double lo = number(j[i][0], f), hi = number(j[i][1], f);
      if (lo > hi) fail(f, "lower bound above upper bound");
      b[i] = Interval(lo, hi);
    }
    return b;
  }

 private:
  std::string file_;
};

}  // namespace

void write_certificate(const std::filesystem::path& file, const FlightCertificate& cert, const PiSettings& pi,
                       const CertificateSettings& settings, const std::string& model_name,
                       const std::string& scene_source) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["certified"] = cert.certified;
  if (!cert.certified) j["reason"] = cert.reason;
  j["model"] = model_name;
  j["scene"] = scene_source;
  nlohmann::json path = nlohmann::json::array();
  for (const Vec3& p : cert.path) path.push_back({p.x, p.y, p.z});
  j["path"] = path;
  j["start_box"] = box_json(cert.start_box);
  j["start_velocity"] = box_json(cert.start_velocity);
  j["sensor_box_m"] = cert.sensor_box_m;
  j["start_time_s"] = settings.start_time_s;
  j["max_flight_s"] = settings.max_flight_s;
  j["max_branches"] = settings.max_branches;
  j["closed_loop_set"] = settings.zonotope ? "zonotope" : "box";
  // A start taken over in flight (mission --certify's replans): the commands it
  // depends on, so that the re-check recomputes the same tube. Absent: the
  // hovering start (certify_flight's default).
  if (settings.sent_before) {
    nlohmann::json sent = nlohmann::json::array();
    for (const SentCommand& c : *settings.sent_before) sent.push_back({{"t", c.t}, {"u", box_json(c.u)}});
    j["sent_before"] = sent;
  }
  j["pi"] = {{"kp", pi.kp},
             {"ki", pi.ki},
             {"saturation", pi.saturation},
             {"rate_hz", pi.rate_hz},
             {"reach_margin", pi.reach_margin},
             {"final_margin", pi.final_margin},
             {"intermediate_spacing", pi.intermediate_spacing}};
  j["flight_time_s"] = number_or_null(cert.flight_time_s);
  j["clearance_m"] = number_or_null(cert.clearance_m);
  j["max_branches_seen"] = cert.max_branches_seen;
  nlohmann::json steps = nlohmann::json::array();
  for (const CertificateStep& s : cert.steps) {
    steps.push_back({{"t", {s.t0, s.t1}}, {"box", box_json(s.over)}, {"branches", s.branches}});
  }
  j["steps"] = steps;
  write_file_atomically(file, j.dump(1) + "\n");
}

CertificateInputs read_certificate(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file.string(), 0, ""}, "cannot open the certificate file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_certificate(text.str(), file.string());
}

CertificateInputs parse_certificate(std::string_view text, const std::string& source) {
  const Reader r(source);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    std::ostringstream o;
    o << "not JSON (byte " << e.byte << ")";
    r.fail("", o.str());
  } catch (const nlohmann::json::out_of_range&) {
    // A number beyond double's range ("1e999"): nlohmann-json's parser throws
    // out_of_range (406), not parse_error, for it (found by fuzz_certificate; the
    // input is kept in tests/certification/fuzz_regressions/).
    r.fail("", "a number out of the range of a double");
  }
  if (!j.is_object()) r.fail("", "not a JSON object");
  const nlohmann::json& format = r.at(j, "format", "");
  if (!format.is_string() || format.get<std::string>() != kFormat) {
    r.fail("format", std::string("not a tubewatch certificate (expected \"") + kFormat + "\")");
  }
  CertificateInputs c;
  const nlohmann::json& certified = r.at(j, "certified", "");
  if (!certified.is_boolean()) r.fail("certified", "not true or false");
  c.certified = certified.get<bool>();
  if (j.contains("model") && j["model"].is_string()) c.model_name = j["model"].get<std::string>();
  if (j.contains("scene") && j["scene"].is_string()) c.scene_source = j["scene"].get<std::string>();
  const nlohmann::json& path = r.at(j, "path", "");
  if (!path.is_array() || path.size() < 2) r.fail("path", "needs at least two way points");
  for (std::size_t i = 0; i < path.size(); ++i) {
    const std::string f = "path[" + std::to_string(i) + "]";
    if (!path[i].is_array() || path[i].size() != 3) r.fail(f, "not [x, y, z]");
    c.path.push_back({r.number(path[i][0], f), r.number(path[i][1], f), r.number(path[i][2], f)});
  }
  c.settings.start_box = r.box(r.at(j, "start_box", ""), "start_box");
  c.settings.start_velocity = r.box(r.at(j, "start_velocity", ""), "start_velocity");
  c.settings.sensor_box_m = r.number(r.at(j, "sensor_box_m", ""), "sensor_box_m");
  c.settings.start_time_s = r.number(r.at(j, "start_time_s", ""), "start_time_s");
  c.settings.max_flight_s = r.number(r.at(j, "max_flight_s", ""), "max_flight_s");
  const double branches = r.number(r.at(j, "max_branches", ""), "max_branches");
  if (!(branches >= 1.0 && branches <= 1e6 && branches == std::floor(branches))) {
    r.fail("max_branches", "not a whole number from 1 to 10^6");
  }
  c.settings.max_branches = static_cast<std::size_t>(branches);
  const nlohmann::json& set = r.at(j, "closed_loop_set", "");
  if (!set.is_string() || (set.get<std::string>() != "box" && set.get<std::string>() != "zonotope")) {
    r.fail("closed_loop_set", "not \"box\" or \"zonotope\"");
  }
  c.settings.zonotope = set.get<std::string>() == "zonotope";
  if (j.contains("sent_before")) {
    const nlohmann::json& sent = j["sent_before"];
    if (!sent.is_array()) r.fail("sent_before", "not an array of {t, u}");
    std::vector<SentCommand> commands;
    for (std::size_t k = 0; k < sent.size(); ++k) {
      const std::string f = "sent_before[" + std::to_string(k) + "]";
      SentCommand cmd;
      cmd.t = r.number(r.at(sent[k], "t", f + "."), f + ".t");
      if (cmd.t > c.settings.start_time_s) r.fail(f + ".t", "after the flight's start_time_s");
      if (!commands.empty() && cmd.t < commands.back().t) r.fail(f + ".t", "before the previous command's time");
      cmd.u = r.box(r.at(sent[k], "u", f + "."), f + ".u");
      commands.push_back(cmd);
    }
    c.settings.sent_before = std::move(commands);
  }
  const nlohmann::json& pi = r.at(j, "pi", "");
  c.pi.kp = r.number(r.at(pi, "kp", "pi."), "pi.kp");
  c.pi.ki = r.number(r.at(pi, "ki", "pi."), "pi.ki");
  c.pi.saturation = r.number(r.at(pi, "saturation", "pi."), "pi.saturation");
  c.pi.rate_hz = r.number(r.at(pi, "rate_hz", "pi."), "pi.rate_hz");
  c.pi.reach_margin = r.number(r.at(pi, "reach_margin", "pi."), "pi.reach_margin");
  c.pi.final_margin = r.number(r.at(pi, "final_margin", "pi."), "pi.final_margin");
  c.pi.intermediate_spacing = r.number(r.at(pi, "intermediate_spacing", "pi."), "pi.intermediate_spacing");
  try {
    validate(c.pi);
  } catch (const SettingError& e) {
    r.fail("pi", e.what());
  }
  const nlohmann::json& steps = r.at(j, "steps", "");
  if (!steps.is_array()) r.fail("steps", "not an array");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const std::string f = "steps[" + std::to_string(k) + "]";
    const nlohmann::json& t = r.at(steps[k], "t", f + ".");
    if (!t.is_array() || t.size() != 2) r.fail(f + ".t", "not [t0, t1]");
    CertificateStep s;
    s.t0 = r.number(t[0], f + ".t");
    s.t1 = r.number(t[1], f + ".t");
    s.over = r.box(r.at(steps[k], "box", f + "."), f + ".box");
    c.steps.push_back(s);
  }
  return c;
}

CertificateCheck recheck_certificate(const CertificateInputs& in, const Scene& scene, const UncertainModel& model) {
  CertificateCheck check;
  CertificateSettings s = in.settings;
  s.keep_boxes = true;
  check.recomputed = certify_flight(scene, model, in.pi, in.path, s);
  const FlightCertificate& re = check.recomputed;
  if (!in.certified) {
    check.reason = "the file does not claim a certificate";
    return check;
  }
  if (!re.certified) {
    check.reason = "not certified when recomputed: " + re.reason;
    return check;
  }
  if (re.steps.size() != in.steps.size()) {
    check.reason = "the recomputed tube has " + std::to_string(re.steps.size()) + " periods, the file " +
                   std::to_string(in.steps.size());
    return check;
  }
  for (std::size_t k = 0; k < re.steps.size(); ++k) {
    for (std::size_t a = 0; a < 3; ++a) {
      if (!re.steps[k].over[a].is_subset(in.steps[k].over[a])) {
        check.reason = "the recomputed box of period " + std::to_string(k) + " is not inside the file's";
        return check;
      }
    }
  }
  check.confirmed = true;
  return check;
}

}  // namespace tubewatch
