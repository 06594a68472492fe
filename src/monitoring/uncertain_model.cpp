// The uncertain models and their presets (see uncertain_model.hpp).
#include "tubewatch/monitoring/uncertain_model.hpp"

#include <cmath>
#include <string>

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

const char* kAxis[3] = {"x", "y", "z"};

}  // namespace

void UncertainModel::validate() const {
  if (const auto* a = std::get_if<AffineVelocityModel>(&dynamics)) {
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) {
        check_bounded(a->alpha[i][j], std::string("alpha[") + kAxis[i] + "][" + kAxis[j] + "]");
      }
      check_bounded(a->beta[i], std::string("beta.") + kAxis[i]);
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
    if (!(l.v_max[i] > 0.0) || !std::isfinite(l.v_max[i])) {
      throw SettingError(std::string("model parameter v_max.") + kAxis[i] + " must be > 0 m/s");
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
  if (!(l.u_max > 0.0) || !std::isfinite(l.u_max)) {
    throw SettingError("model parameter u_max must be a finite command bound > 0");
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

std::optional<UncertainModel> model_preset(const std::string& name) {
  if (name == "paper") return paper_model();
  if (name == "paper-eq8") return paper_eq8_model();
  return std::nullopt;
}

}  // namespace tubewatch
