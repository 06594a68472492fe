// Open-loop tubes by the validated integrator (the construction and its
// soundness are in validated_propagator.hpp).
#include "tubewatch/monitoring/validated_propagator.hpp"

#include <algorithm>
#include <iterator>

#include "tubewatch/core/error.hpp"
#include "tubewatch/integration/validated_integrator.hpp"

namespace tubewatch {

namespace {

// The held command schedule: commands[k] over [times[k], times[k+1]].
struct HeldCommands {
  std::span<const double> times;
  std::span<const std::array<double, 3>> commands;

  // The command of the segment that starts at t_begin. The integrator calls
  // on_segment with the start of each segment between breakpoints, and the
  // breakpoints are the times themselves, so t_begin is some times[k] exactly
  // (or times[0]); upper_bound - 1 finds that k.
  std::array<double, 3> at(double t_begin) const {
    const auto it = std::upper_bound(times.begin(), times.end(), t_begin);
    std::size_t k = it == times.begin() ? 0 : static_cast<std::size_t>(std::distance(times.begin(), it)) - 1;
    k = std::min(k, commands.size() - 1);
    return commands[k];
  }
};

// w' = [alpha] u + [beta]; y = w, p = (alpha (3 diagonal or 9 row-major), beta).
struct AffineField {
  HeldCommands held;
  bool diagonal = true;
  std::array<double, 3> u{};

  template <class T>
  void operator()(const T& /*t*/, std::span<const T> /*y*/, std::span<const T> p, std::span<T> dy) const {
    const std::size_t nb = diagonal ? 3 : 9;  // where beta starts in p
    for (std::size_t i = 0; i < 3; ++i) {
      T s = p[nb + i];
      if (diagonal) {
        s = s + p[i] * u[i];
      } else {
        for (std::size_t j = 0; j < 3; ++j) s = s + p[3 * i + j] * u[j];
      }
      dy[i] = s;
    }
  }
  void on_segment(double t_begin, double /*t_end*/) { u = held.at(t_begin); }
};

// v' = ([k] u - v) / [tau] + [beta_v], w' = v; y = (w, v), p = (k, tau, beta_v).
struct LagField {
  HeldCommands held;
  std::array<double, 3> u{};

  template <class T>
  void operator()(const T& /*t*/, std::span<const T> y, std::span<const T> p, std::span<T> dy) const {
    for (std::size_t i = 0; i < 3; ++i) {
      dy[i] = y[3 + i];
      dy[3 + i] = (p[i] * u[i] - y[3 + i]) / p[3 + i] + p[6 + i];
    }
  }
  void on_segment(double t_begin, double /*t_end*/) { u = held.at(t_begin); }
};

std::vector<Interval> affine_parameters(const AffineVelocityModel& a) {
  std::vector<Interval> p;
  if (a.diagonal) {
    for (std::size_t i = 0; i < 3; ++i) p.push_back(a.alpha[i][i]);
  } else {
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j) p.push_back(a.alpha[i][j]);
  }
  for (const Interval& b : a.beta) p.push_back(b);
  return p;
}

std::vector<Interval> lag_parameters(const LagVelocityModel& l) {
  std::vector<Interval> p;
  for (const Interval& x : l.k) p.push_back(x);
  for (const Interval& x : l.tau) p.push_back(x);
  for (const Interval& x : l.beta_v) p.push_back(x);
  return p;
}

// Integrates the field from times[first] to times[last] (commands first..last-1
// held) and appends one PropagatedSample per sample. Returns the state box at the end.
template <class Field>
IntervalBox integrate_samples(Field field, const InitialValueProblem& problem, std::span<const double> times,
                              std::size_t first, std::size_t last, const IntegratorSettings& settings,
                              std::vector<PropagatedSample>& out, ValidatedTubeStats& stats) {
  ValidatedIntegrator<Field, AffineForm> integrator(std::move(field), problem, settings);
  integrator.advance_to(times[last], times.subspan(first + 1, last - first - 1));
  const auto& steps = integrator.tube().steps();
  std::size_t k = first;
  PropagatedSample cur;
  bool open = false;
  for (const auto& s : steps) {
    if (!open) {
      for (std::size_t i = 0; i < 3; ++i) cur.over_step[i] = s.enclosure[i];
      open = true;
    } else {
      for (std::size_t i = 0; i < 3; ++i) cur.over_step[i] |= s.enclosure[i];
    }
    // Steps end exactly on the breakpoints (advance_to), so equality closes a sample.
    if (s.time.ub() >= times[k + 1]) {
      for (std::size_t i = 0; i < 3; ++i) cur.at_end[i] = s.end[i];
      out.push_back(cur);
      open = false;
      ++k;
    }
  }
  if (k != last) throw ValidationError("validated propagator: the integrator did not end on every sample time");
  ++stats.integrations;
  stats.steps += integrator.stats().steps;
  stats.rejected_steps += integrator.stats().rejected_steps;
  return integrator.tube().final_box();
}

}  // namespace

IntegratorSettings monitor_integrator_settings(IntegrationMethod method) {
  IntegratorSettings s;
  s.method = method;
  s.max_noise_symbols = 16;
  return s;
}

std::optional<IntegrationMethod> parse_propagator(const std::string& name) {
  if (name == "exact") return std::nullopt;
  try {
    return parse_integration_method(name);
  } catch (const SettingError&) {
    throw SettingError("integrator: expected exact, heun, euler, rk4 or taylor, got '" + name + "'");
  }
}

std::vector<PropagatedSample> validated_open_loop_tube(const UncertainModel& model, const PositionBox& start,
                                                       const IntervalVector3& start_velocity,
                                                       std::span<const double> times,
                                                       std::span<const std::array<double, 3>> commands,
                                                       const IntegratorSettings& settings,
                                                       ValidatedTubeStats* stats) {
  if (commands.empty() || times.size() != commands.size() + 1)
    throw SettingError("validated propagator: need n + 1 sample times for n >= 1 held commands");
  for (std::size_t k = 0; k + 1 < times.size(); ++k)
    if (!(times[k + 1] > times[k]) || !std::isfinite(times[k + 1]))
      throw SettingError("validated propagator: sample times must be finite and strictly increasing");

  std::vector<PropagatedSample> out;
  out.reserve(commands.size());
  ValidatedTubeStats st;
  const HeldCommands held{times, commands};

  InitialValueProblem problem;
  problem.t0 = times[0];
  problem.initial_state.assign(start.begin(), start.end());
  if (model.is_lag()) {
    problem.initial_state.insert(problem.initial_state.end(), start_velocity.begin(), start_velocity.end());
    problem.parameters = lag_parameters(model.lag());
  } else {
    problem.parameters = affine_parameters(model.affine());
  }

  auto run = [&](std::size_t first, std::size_t last, const InitialValueProblem& p) {
    if (model.is_lag()) return integrate_samples(LagField{held, {}}, p, times, first, last, settings, out, st);
    return integrate_samples(AffineField{held, model.affine().diagonal, {}}, p, times, first, last, settings, out,
                             st);
  };

  if (model.variation == ParameterVariation::kConstant) {
    run(0, commands.size(), problem);
  } else {
    // One integration per sample with fresh constant parameters (see the header).
    for (std::size_t k = 0; k < commands.size(); ++k) {
      problem.t0 = times[k];
      const IntervalBox end = run(k, k + 1, problem);
      problem.initial_state = end;
    }
  }
  if (stats != nullptr) *stats = st;
  return out;
}

}  // namespace tubewatch
