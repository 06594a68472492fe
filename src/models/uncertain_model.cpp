// The uncertain models and their presets (see uncertain_model.hpp).
#include "tubewatch/models/uncertain_model.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "tubewatch/core/error.hpp"

namespace tubewatch {

AffineVelocityModel AffineVelocityModel::per_axis(const IntervalVector3& a, const IntervalVector3& b) {
  AffineVelocityModel m;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) m.alpha[i][j] = (i == j) ? a[i] : Interval(0.0);
  }
  m.diagonal = true;
  m.beta = b;
  return m;
}

IntervalVector3 AffineVelocityModel::velocity(const IntervalVector3& u) const noexcept {
  IntervalVector3 v;
  for (std::size_t i = 0; i < 3; ++i) {
    Interval s = beta[i];
    if (diagonal) {
      s += alpha[i][i] * u[i];
    } else {
      for (std::size_t j = 0; j < 3; ++j) s += alpha[i][j] * u[j];
    }
    v[i] = s;
  }
  return v;
}

namespace {

void check_bounded(const Interval& x, const std::string& what) {
  if (x.is_empty() || !std::isfinite(x.lb()) || !std::isfinite(x.ub())) {
    throw SettingError("model parameter " + what + " must be a non-empty bounded interval");
  }
}

// Physical ranges (issue 13, item 4): a bounded but absurd parameter (k = 1e300)
// would be monitored and print a 300-digit width. The limits are far beyond any
// drone and any identification, so they only reject what is not a model.
constexpr double kMaxGain = 100.0;       // alpha, k: (m/s) per command unit
constexpr double kMaxDrift = 100.0;      // beta: m/s
constexpr double kMaxAccel = 1000.0;     // beta_v: m/s^2
constexpr double kMaxTau = 100.0;        // s
constexpr double kMaxSpeed = 100.0;      // v_max: m/s
constexpr double kMaxCommand = 100.0;    // u_max: command units (the logs' rule too)

void check_within(const Interval& x, const std::string& what, double limit, const char* unit) {
  if (!(x.lb() >= -limit && x.ub() <= limit)) {
    throw SettingError("model parameter " + what + " must lie within +-" + std::to_string(static_cast<int>(limit)) +
                       " " + unit);
  }
}

const char* kAxis[3] = {"x", "y", "z"};

}  // namespace

void UncertainModel::validate() const {
  if (const auto* a = std::get_if<AffineVelocityModel>(&dynamics)) {
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        const std::string name = std::string("alpha[") + kAxis[i] + "][" + kAxis[j] + "]";
        check_bounded(a->alpha[i][j], name);
        check_within(a->alpha[i][j], name, kMaxGain, "(m/s) per command unit");
      }
      check_bounded(a->beta[i], std::string("beta.") + kAxis[i]);
      check_within(a->beta[i], std::string("beta.") + kAxis[i], kMaxDrift, "m/s");
    }
    if (a->diagonal) {
      for (std::size_t i = 0; i < 3; ++i) {
        for (std::size_t j = 0; j < 3; ++j) {
          if (i != j && !(a->alpha[i][j] == Interval(0.0))) {
            throw SettingError("model: a per-axis alpha must have zero off-diagonal entries");
          }
        }
      }
    }
    return;
  }
  const LagVelocityModel& l = lag();
  for (std::size_t i = 0; i < 3; ++i) {
    check_bounded(l.k[i], std::string("k.") + kAxis[i]);
    check_bounded(l.tau[i], std::string("tau.") + kAxis[i]);
    check_bounded(l.beta_v[i], std::string("beta_v.") + kAxis[i]);
    if (!(l.tau[i].lb() > 0.0)) {
      throw SettingError(std::string("model parameter tau.") + kAxis[i] + " must be > 0 s");
    }
    check_within(l.k[i], std::string("k.") + kAxis[i], kMaxGain, "(m/s) per command unit");
    check_within(l.tau[i], std::string("tau.") + kAxis[i], kMaxTau, "s");
    check_within(l.beta_v[i], std::string("beta_v.") + kAxis[i], kMaxAccel, "m/s^2");
    if (!(l.v_max[i] > 0.0) || !(l.v_max[i] <= kMaxSpeed)) {
      throw SettingError(std::string("model parameter v_max.") + kAxis[i] + " must be > 0 and at most 100 m/s");
    }
  }
  check_bounded(l.latency, "latency");
  check_bounded(l.heading, "heading");
  if (!(l.latency.lb() >= 0.0) || !(l.latency.ub() <= 5.0)) {
    throw SettingError("model parameter latency must lie in [0, 5] s");
  }
  if (!(l.heading.lb() >= -3.2) || !(l.heading.ub() <= 3.2)) {
    throw SettingError("model parameter heading must lie in [-pi, pi] rad");
  }
  if (!(l.u_max > 0.0) || !(l.u_max <= kMaxCommand)) {
    throw SettingError("model parameter u_max must be a command bound > 0 and at most 100");
  }
}

const char* to_string(Observation o) noexcept { return o == Observation::kNoisy ? "noisy" : "paper"; }

UncertainModel paper_model() {
  UncertainModel m;
  m.name = "paper";
  m.dynamics = AffineVelocityModel::per_axis(
      {Interval(0.0, 1.0), Interval(-0.4, 0.4), Interval(-0.4, 0.4)},
      {Interval(-0.1, 0.1), Interval(-0.1, 0.1), Interval(0.0, 0.1)});
  m.variation = ParameterVariation::kPerSample;
  return m;
}

UncertainModel paper_eq8_model() {
  UncertainModel m = paper_model();
  m.name = "paper-eq8";
  std::get<AffineVelocityModel>(m.dynamics).beta[2] = Interval(-0.1, 0.1);
  return m;
}

UncertainModel sim_drone_model() {
  // The numbers of examples/models/sim-drone.yaml, digit for digit (the YAML writer's
  // round-trip form); ModelPresets.SimDroneIsItsFile checks them against the file.
  UncertainModel m;
  m.name = "sim-drone";
  LagVelocityModel l;
  l.k = {Interval(0.5845187613307248, 0.670145663835782), Interval(0.17702278941398447, 0.2995826476995931),
         Interval(0.06257009623729642, 0.19886522903205306)};
  l.tau = {Interval(0.5400000000000001, 0.6600000000000001), Interval(0.5400000000000001, 0.7700000000000001),
           Interval(0.13500000000000004, 0.22000000000000003)};
  l.beta_v = {Interval(-0.016234018334286688, 0.016234018334286688),
              Interval(-0.015712623886765992, 0.015712623886765992),
              Interval(-0.034607820127270025, 0.034607820127270025)};
  l.v_max = {2.0, 2.0, 2.0};
  l.latency = Interval(0.29, 0.33);
  l.heading = Interval(0.026273409522334146, 0.2107959355432078);
  l.u_max = 1.0;
  m.dynamics = l;
  m.variation = ParameterVariation::kConstant;
  m.observation = Observation::kNoisy;
  m.sensor_box_m = 0.005;
  return m;
}

UncertainModel lag_drone_model(std::string name, const LagVelocityModel& lag) {
  UncertainModel m;
  m.name = std::move(name);
  m.dynamics = lag;
  m.variation = ParameterVariation::kConstant;
  m.observation = Observation::kNoisy;
  return m;
}

std::optional<UncertainModel> model_preset(const std::string& name) {
  if (name == "paper") return paper_model();
  if (name == "paper-eq8") return paper_eq8_model();
  if (name == "sim-drone") return sim_drone_model();
  return std::nullopt;
}

}  // namespace tubewatch
