// Calibration of the simulated drone on a real log (calibration.hpp).
#include "tubewatch/simulation/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <string>

#include "tubewatch/core/error.hpp"

namespace tubewatch {
namespace {

std::vector<double> grid(double lo, double hi, double step) {
  std::vector<double> g;
  for (int k = 0;; ++k) {
    const double v = lo + k * step;
    if (v > hi + 1e-12) break;
    g.push_back(v);
  }
  return g;
}

void check(const CalibrationOptions& o) {
  if (!(std::isfinite(o.horizon_s) && o.horizon_s > 0.0)) {
    throw SettingError("calibration option horizon_s: must be finite and > 0");
  }
  if (!(std::isfinite(o.velocity_window_s) && o.velocity_window_s > 0.0)) {
    throw SettingError("calibration option velocity_window_s: must be finite and > 0");
  }
  if (o.stride == 0) throw SettingError("calibration option stride: must be >= 1");
  for (double t : o.tau_grid) {
    if (!(std::isfinite(t) && t > 0.0)) throw SettingError("calibration option tau_grid: values must be > 0");
  }
  for (double l : o.latency_grid) {
    if (!(std::isfinite(l) && l >= 0.0)) {
      throw SettingError("calibration option latency_grid: values must be >= 0");
    }
  }
}

// The windows of a log: start i, end j, and the velocity estimate at i.
struct Window {
  std::size_t b, i, j;  // velocity window start, prediction start, prediction end
};

struct Windows {
  std::vector<Window> list;
};

// Window starts are taken only once `earliest_s` has passed since the log's start, so
// that the delayed command and the velocity estimate are defined from logged data.
Windows make_windows(const FlightLog& log, const CalibrationOptions& o, double earliest_s) {
  const auto& s = log.samples;
  Windows w;
  if (s.empty()) return w;
  const double t0 = s.front().t;
  std::size_t b = 0, j = 0;
  for (std::size_t i = 0; i < s.size(); i += o.stride) {
    if (s[i].t - t0 < earliest_s) continue;
    while (b + 1 < i && s[b + 1].t <= s[i].t - o.velocity_window_s) ++b;
    if (s[b].t > s[i].t - o.velocity_window_s || b == i) continue;
    j = std::max(j, i);
    while (j < s.size() && s[j].t < s[i].t + o.horizon_s) ++j;
    if (j >= s.size()) break;
    bool excluded = false;
    if (!o.exclude_s.empty()) {
      double lookback = 0.6;  // the default latency grid's largest value
      for (double l : o.latency_grid) lookback = std::max(lookback, l);
      const double from = s[b].t - lookback, to = s[j].t;
      for (const auto& [a, c] : o.exclude_s) {
        if (from < c && to >= a) excluded = true;
      }
    }
    if (excluded) continue;
    w.list.push_back({b, i, j});
  }
  return w;
}

// Index of the command acting at each sample's interval [t_n, t_{n+1}) under a latency:
// the last logged command sent at or before t_n - latency (the first one before that).
std::vector<std::size_t> delayed_index(const FlightLog& log, double latency) {
  const auto& s = log.samples;
  std::vector<std::size_t> m(s.size(), 0);
  std::size_t k = 0;
  for (std::size_t n = 0; n < s.size(); ++n) {
    // 1e-9 s tolerance: a command sent exactly `latency` earlier acts now.
    while (k + 1 < s.size() && s[k + 1].t <= s[n].t - latency + 1e-9) ++k;
    m[n] = k;
  }
  return m;
}

// The forced response from zero state with unit gain, accumulated over the whole log:
// V (velocity) and P (position) at each sample; see calibration.hpp for why window
// differences of these give the zero-state response of any window exactly.
// The quantities that depend only on tau (and the log's times), computed once per tau
// and shared by every latency and axis: exp(-dt_n / tau) per step, and per window
// e_b = exp(-(t_i - t_b) / tau) and c_ij = tau (1 - exp(-(t_j - t_i) / tau)).
struct TauTables {
  double tau = 1.0;
  std::vector<double> step_decay;  // per sample n: exp(-(t_{n+1} - t_n) / tau)
  std::vector<double> eb, cij;     // per window
};

TauTables tau_tables(const FlightLog& log, const Windows& w, double tau) {
  const auto& s = log.samples;
  TauTables t;
  t.tau = tau;
  t.step_decay.assign(s.size(), 0.0);
  for (std::size_t n = 0; n + 1 < s.size(); ++n) t.step_decay[n] = std::exp(-(s[n + 1].t - s[n].t) / tau);
  t.eb.resize(w.list.size());
  t.cij.resize(w.list.size());
  for (std::size_t q = 0; q < w.list.size(); ++q) {
    const Window& win = w.list[q];
    t.eb[q] = std::exp(-(s[win.i].t - s[win.b].t) / tau);
    t.cij[q] = tau * (1.0 - std::exp(-(s[win.j].t - s[win.i].t) / tau));
  }
  return t;
}

void forced_response(const FlightLog& log, const std::vector<std::size_t>& m, int axis,
                     const TauTables& tt, std::vector<double>& V, std::vector<double>& P) {
  const auto& s = log.samples;
  const double tau = tt.tau;
  V.assign(s.size(), 0.0);
  P.assign(s.size(), 0.0);
  for (std::size_t n = 0; n + 1 < s.size(); ++n) {
    const double dt = s[n + 1].t - s[n].t;
    const double a = tt.step_decay[n];
    const double u = s[m[n]].command[axis];
    P[n + 1] = P[n] + u * dt + (V[n] - u) * tau * (1.0 - a);
    V[n + 1] = V[n] * a + u * (1.0 - a);
  }
}

// Per axis: regressor G and target y of each window for (tau, latency), so that the
// prediction error is y - k G. The velocity at the window start is the one the model
// itself implies from the positions at b and i (a backward "shooting" observer):
//   x_i - x_b = v_b c_b + k g_b,   v_i = v_b e_b + k h_b
// (c_b = tau (1 - e_b), e_b = exp(-(t_i - t_b) / tau), g_b and h_b the zero-state
// forced displacement and velocity over [t_b, t_i]), so v_i = A + k B with
// A = (x_i - x_b) e_b / c_b and B = h_b - g_b e_b / c_b; and the prediction
//   x_j - x_i = v_i c_ij + k g_ij = A c_ij + k (B c_ij + g_ij)
// stays affine in k. A plain finite difference would estimate the velocity at the
// middle of [t_b, t_i], a bias of about acceleration * window / 2 that the fit would
// absorb into wrong gains.
void regression(const FlightLog& log, const Windows& w, const std::vector<double>& V,
                const std::vector<double>& P, int axis, const TauTables& tt, std::vector<double>& g,
                std::vector<double>& y) {
  const auto& s = log.samples;
  g.resize(w.list.size());
  y.resize(w.list.size());
  for (std::size_t q = 0; q < w.list.size(); ++q) {
    const Window& win = w.list[q];
    const std::size_t b = win.b, i = win.i, j = win.j;
    const double eb = tt.eb[q];
    const double cb = tt.tau * (1.0 - eb);
    const double gb = P[i] - P[b] - V[b] * cb;
    const double hb = V[i] - V[b] * eb;
    const double A = (s[i].position[axis] - s[b].position[axis]) * eb / cb;
    const double B = hb - gb * eb / cb;
    const double cij = tt.cij[q];
    const double gij = P[j] - P[i] - V[i] * cij;
    g[q] = B * cij + gij;
    y[q] = s[j].position[axis] - s[i].position[axis] - A * cij;
  }
}

double max_latency(const CalibrationOptions& o, const std::vector<double>& lat) {
  double m = 0.0;
  for (double l : lat) m = std::max(m, l);
  return m + o.velocity_window_s;
}

PredictionError summarize(const std::array<std::vector<double>, 3>& err) {
  PredictionError pe;
  pe.windows = err[0].size();
  if (pe.windows == 0) return pe;
  double total = 0.0;
  for (int a = 0; a < 3; ++a) {
    double ss = 0.0;
    for (double e : err[static_cast<std::size_t>(a)]) ss += e * e;
    pe.rms_axis[static_cast<std::size_t>(a)] = std::sqrt(ss / static_cast<double>(pe.windows));
    total += ss;
  }
  pe.rms_m = std::sqrt(total / static_cast<double>(pe.windows));
  return pe;
}

// The log with its commands turned into the arena frame by the model's yaw offset.
FlightLog rotated(const FlightLog& log, const DroneDynamics& model) {
  FlightLog r = log;
  for (FlightSample& s : r.samples) s.command = body_to_arena(model, s.command);
  return r;
}

PredictionError evaluate(const FlightLog& raw, const DroneDynamics& model, const CalibrationOptions& o,
                         double earliest_s) {
  const FlightLog log = rotated(raw, model);
  const Windows w = make_windows(log, o, earliest_s);
  const std::vector<std::size_t> m = delayed_index(log, model.latency_s);
  std::array<std::vector<double>, 3> err;
  std::vector<double> V, P, g, y;
  for (int a = 0; a < 3; ++a) {
    const AxisDynamics& ax = model.axes[static_cast<std::size_t>(a)];
    if (ax.order != 1) throw SettingError("prediction_error: axis model must be first order");
    const TauTables tt = tau_tables(log, w, ax.tau);
    forced_response(log, m, a, tt, V, P);
    regression(log, w, V, P, a, tt, g, y);
    auto& e = err[static_cast<std::size_t>(a)];
    for (std::size_t q = 0; q < g.size(); ++q) e.push_back(y[q] - ax.gain * g[q]);
  }
  return summarize(err);
}

}  // namespace

PredictionError prediction_error(const FlightLog& log, const DroneDynamics& model,
                                 const CalibrationOptions& options) {
  check(options);
  validate(model);
  return evaluate(log, model, options, model.latency_s + options.velocity_window_s);
}

PredictionError integrator_prediction_error(const FlightLog& log, const CalibrationOptions& o) {
  check(o);
  const Windows w = make_windows(log, o, o.velocity_window_s);
  const auto& s = log.samples;
  // Prefix sums of u dt (each command held until the next sample).
  std::vector<Vec3> U(s.size());
  for (std::size_t n = 0; n + 1 < s.size(); ++n) U[n + 1] = U[n] + (s[n + 1].t - s[n].t) * s[n].command;
  std::array<std::vector<double>, 3> err;
  for (const Window& win : w.list) {
    const Vec3 e = s[win.j].position - s[win.i].position - (U[win.j] - U[win.i]);
    for (int a = 0; a < 3; ++a) err[static_cast<std::size_t>(a)].push_back(e[a]);
  }
  return summarize(err);
}

namespace {

// The least-squares fit of gains, taus and latency for the commands as given (yaw 0),
// over the grids; returns the model and its total squared error.
std::pair<DroneDynamics, double> fit_grids(const FlightLog& log, const CalibrationOptions& options,
                                           const std::vector<double>& taus,
                                           const std::vector<double>& lats, double earliest) {
  const Windows w = make_windows(log, options, earliest);
  if (w.list.empty()) {
    throw InputError({log.source, 0, "t"}, "flight log too short to calibrate (needs more than " +
                                               std::to_string(earliest + options.horizon_s) + " s)");
  }
  // sse[l][t][a] and gain[l][t][a] for latency l, tau t, axis a; tau outermost so that
  // its exponentials are computed once.
  const std::size_t nl = lats.size(), nt = taus.size();
  std::vector<std::vector<std::size_t>> delayed(nl);
  for (std::size_t l = 0; l < nl; ++l) delayed[l] = delayed_index(log, lats[l]);
  std::vector<double> sse(nl * nt * 3), gain(nl * nt * 3);
  std::vector<double> V, P, g, y;
  for (std::size_t t = 0; t < nt; ++t) {
    const TauTables tt = tau_tables(log, w, taus[t]);
    for (std::size_t l = 0; l < nl; ++l) {
      for (int a = 0; a < 3; ++a) {
        forced_response(log, delayed[l], a, tt, V, P);
        regression(log, w, V, P, a, tt, g, y);
        double gg = 0.0, gy = 0.0, yy = 0.0;
        for (std::size_t q = 0; q < g.size(); ++q) {
          gg += g[q] * g[q];
          gy += g[q] * y[q];
          yy += y[q] * y[q];
        }
        const double k = gg > 0.0 ? gy / gg : 0.0;
        const std::size_t idx = (l * nt + t) * 3 + static_cast<std::size_t>(a);
        sse[idx] = std::max(0.0, yy - k * gy);  // = sum (y - k g)^2 at the optimum
        gain[idx] = k;
      }
    }
  }
  double best_total = std::numeric_limits<double>::infinity();
  DroneDynamics best;
  for (std::size_t l = 0; l < nl; ++l) {
    std::array<AxisDynamics, 3> axes{};
    double total = 0.0;
    for (std::size_t a = 0; a < 3; ++a) {
      double best_axis = std::numeric_limits<double>::infinity();
      for (std::size_t t = 0; t < nt; ++t) {
        const std::size_t idx = (l * nt + t) * 3 + a;
        if (sse[idx] < best_axis) {
          best_axis = sse[idx];
          axes[a] = AxisDynamics{gain[idx], taus[t], 1, 0.8};
        }
      }
      total += best_axis;
    }
    if (total < best_total) {
      best_total = total;
      best.axes = axes;
      best.latency_s = lats[l];
      best.drag = 0.0;
    }
  }
  return {best, best_total};
}

}  // namespace

CalibrationResult calibrate_dynamics(const FlightLog& log, const CalibrationOptions& options) {
  check(options);
  const std::vector<double> taus = options.tau_grid.empty() ? grid(0.05, 1.5, 0.05) : options.tau_grid;
  const std::vector<double> lats =
      options.latency_grid.empty() ? grid(0.0, 0.6, 0.01) : options.latency_grid;
  // The same windows for every candidate, so that their errors compare.
  const double earliest = max_latency(options, lats);
  double yaw = 0.0;
  if (options.fit_yaw) {
    // Golden-section search of the yaw offset in [-45, 45] degrees on a coarser fit
    // (every 4th window, half the grid points): the error is smooth and unimodal in
    // the yaw on the real log (docs/simulator.md), and each evaluation is a full fit.
    CalibrationOptions coarse = options;
    coarse.stride = options.stride * 4;
    std::vector<double> ct, cl;
    for (std::size_t k = 0; k < taus.size(); k += 2) ct.push_back(taus[k]);
    for (std::size_t k = 0; k < lats.size(); k += 2) cl.push_back(lats[k]);
    auto cost = [&](double yaw_rad) {
      DroneDynamics turn;
      turn.yaw_offset_rad = yaw_rad;
      return fit_grids(rotated(log, turn), coarse, ct, cl, earliest).second;
    };
    const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
    double lo = -std::numbers::pi / 4, hi = std::numbers::pi / 4;
    double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
    double f1 = cost(x1), f2 = cost(x2);
    while (hi - lo > 0.5 * std::numbers::pi / 180.0) {
      if (f1 < f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - phi * (hi - lo);
        f1 = cost(x1);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + phi * (hi - lo);
        f2 = cost(x2);
      }
    }
    yaw = (lo + hi) / 2;
  }
  DroneDynamics turn;
  turn.yaw_offset_rad = yaw;
  CalibrationResult best;
  best.dynamics = fit_grids(rotated(log, turn), options, taus, lats, earliest).first;
  best.dynamics.yaw_offset_rad = yaw;
  best.fitted = evaluate(log, best.dynamics, options, earliest);
  best.integrator = integrator_prediction_error(log, options);
  return best;
}

SimulatorComparison compare_with_simulator(const FlightLog& real, const SimulatorSettings& settings,
                                           const CalibrationOptions& options) {
  check(options);
  SimulatorComparison c;
  c.real = prediction_error(real, settings.dynamics, options);
  // Initial velocity of the replay: the same backward difference as the predictor's.
  const auto& s = real.samples;
  Vec3 v0;
  for (std::size_t b = 1; b < s.size(); ++b) {
    if (s[b].t - s[0].t >= options.velocity_window_s) {
      v0 = (s[b].position - s[0].position) / (s[b].t - s[0].t);
      break;
    }
  }
  const FlightLog replay = replay_commands(real, settings, v0);
  c.simulated = prediction_error(replay, settings.dynamics, options);
  double ss = 0.0;
  for (std::size_t n = 0; n < s.size(); ++n) {
    const Vec3 d = *replay.samples[n].truth - s[n].position;
    ss += dot(d, d);
  }
  c.replay_rms_m = std::sqrt(ss / static_cast<double>(s.size()));
  return c;
}

SimulatorSettings calibrate_wind(const FlightLog& real, SimulatorSettings settings,
                                 const CalibrationOptions& options) {
  WindSettings base = settings.wind;
  if (base.steady_max == 0.0 && base.gust_max == 0.0) base = SimulatorSettings::default_wind();
  const double target = prediction_error(real, settings.dynamics, options).rms_m;
  auto with_scale = [&](double scale) {
    SimulatorSettings s = settings;
    s.wind = base;
    s.wind.steady_max = scale * base.steady_max;
    s.wind.gust_max = scale * base.gust_max;
    return s;
  };
  auto simulated = [&](double scale) {
    return compare_with_simulator(real, with_scale(scale), options).simulated.rms_m;
  };
  double lo = 0.0, hi = 64.0;
  if (simulated(lo) >= target) return with_scale(lo);
  if (simulated(hi) <= target) return with_scale(hi);
  for (int k = 0; k < 24; ++k) {
    const double mid = 0.5 * (lo + hi);
    (simulated(mid) < target ? lo : hi) = mid;
  }
  return with_scale(0.5 * (lo + hi));
}

}  // namespace tubewatch
