// Model identification (identify.hpp gives the method and its proof).
#include "tubewatch/identification/identify.hpp"
#include "tubewatch/identification/identify_drone.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "tubewatch/core/error.hpp"
#include "tubewatch/models/model_flow.hpp"
#include "tubewatch/models/velocity_contractor.hpp"
#include "tubewatch/models/position_box.hpp"

namespace tubewatch {

void IdentifySettings::validate() const {
  if (!(horizon_s > 0.0) || !std::isfinite(horizon_s)) {
    throw SettingError("horizon: must be a finite number of seconds > 0");
  }
  if (!(sensor_box_m >= 0.0) || !std::isfinite(sensor_box_m)) {
    throw SettingError("sensor-box: must be a finite half-width >= 0 m");
  }
  if (!(alpha_min < alpha_max) || !std::isfinite(alpha_min) || !std::isfinite(alpha_max)) {
    throw SettingError("alpha search range: need finite alpha_min < alpha_max");
  }
  if (!(alpha_tolerance > 0.0)) throw SettingError("alpha_tolerance: must be > 0");
  if (kind == IdentifiedKind::kLag) {
    if (!(k_min < k_max) || !std::isfinite(k_min) || !std::isfinite(k_max)) {
      throw SettingError("k search range: need finite k_min < k_max");
    }
    if (!(tau_min > 0.0) || !(tau_min < tau_max) || !std::isfinite(tau_max)) {
      throw SettingError("tau search range: need 0 < tau_min < tau_max, finite");
    }
    if (!(v_max > 0.0) || !std::isfinite(v_max)) throw SettingError("v_max: must be > 0 m/s");
    if (lag_refinements < 1 || lag_refinements > 30) {
      throw SettingError("lag_refinements: must be in 1..30");
    }
  }
}

std::vector<std::pair<std::size_t, std::size_t>> open_loop_windows(const FlightLog& log,
                                                                   double h, std::size_t stride) {
  // The monitor's rule (monitor.cpp): a tube from s covers the samples after s up
  // to the first one at or after t_s + h, or the log's end.
  const std::size_t n = log.samples.size();
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (n < 2) return out;
  auto end_of = [&](std::size_t s, bool* truncated) {
    const double ts = log.samples[s].t;
    for (std::size_t j = s + 1; j < n; ++j) {
      if (log.samples[j].t - ts >= h) {
        *truncated = false;
        return j;
      }
    }
    *truncated = true;
    return n - 1;
  };
  std::vector<char> start(n, 0);
  for (std::size_t s = 0; s < n - 1;) {
    start[s] = 1;
    bool truncated = false;
    const std::size_t e = end_of(s, &truncated);
    if (truncated) break;
    s = e;
  }
  if (stride > 0) {
    for (std::size_t s = 0; s < n - 1; s += stride) start[s] = 1;
  }
  for (std::size_t s = 0; s + 1 < n; ++s) {
    if (start[s]) {
      bool truncated = false;
      out.emplace_back(s, end_of(s, &truncated));
    }
  }
  return out;
}

FlightLog drop_first_seconds(const FlightLog& log, double seconds) {
  if (!(seconds > 0.0) || log.samples.empty()) return log;
  const double t0 = log.samples.front().t;
  std::size_t first = 0;
  while (first < log.samples.size() && log.samples[first].t - t0 < seconds) ++first;
  if (first + 2 > log.samples.size()) {
    throw InputError({log.source, 0, "samples"}, "fewer than two rows after dropping the first " +
                                                     std::to_string(seconds) + " s");
  }
  return slice_log(log, first, log.samples.size());
}

FlightLog slice_log(const FlightLog& log, std::size_t first, std::size_t last) {
  if (!(first < last) || last > log.samples.size()) {
    throw SettingError("slice_log: the range [" + std::to_string(first) + ", " +
                       std::to_string(last) + ") is empty or beyond the log's " +
                       std::to_string(log.samples.size()) + " samples");
  }
  FlightLog out;
  out.format = log.format;
  out.source = log.source + " [samples " + std::to_string(first) + ".." + std::to_string(last) + ")";
  out.samples.assign(log.samples.begin() + static_cast<std::ptrdiff_t>(first),
                     log.samples.begin() + static_cast<std::ptrdiff_t>(last));
  return out;
}

namespace {

void check_logs(const std::vector<FlightLog>& logs) {
  if (logs.empty()) throw SettingError("identify: at least one flight log is needed");
  for (const FlightLog& l : logs) {
    if (l.samples.size() < 2) {
      throw InputError({l.source, 0, "samples"}, "a flight log needs at least two samples to identify a model");
    }
  }
}

// ---------------------------------------------------------------------------
// Affine model: the per-comparison features of identify.hpp, normalised by T.
// ---------------------------------------------------------------------------
struct AxisFeatures {
  std::vector<double> p, n, e;  // P/T, N/T, d/T per comparison
  double mean_pn = 0.0;         // mean of P + N
  double mean_t = 0.0;          // mean of T
};

std::array<AxisFeatures, 3> affine_features(const std::vector<FlightLog>& logs,
                                            const IdentifySettings& st, std::size_t* tubes) {
  std::array<AxisFeatures, 3> f;
  std::array<double, 3> sum_pn{}, sum_t{};
  *tubes = 0;
  for (const FlightLog& log : logs) {
    for (const auto& [s, e] : open_loop_windows(log, st.horizon_s, st.stride)) {
      ++*tubes;
      std::array<double, 3> P{}, N{}, S{};
      double T = 0.0;
      for (std::size_t j = s; j < e; ++j) {
        const double dt = log.samples[j + 1].t - log.samples[j].t;
        T += dt;
        for (std::size_t i = 0; i < 3; ++i) {
          const double u = log.samples[j].command[static_cast<int>(i)];
          P[i] += dt * std::max(u, 0.0);
          N[i] += dt * std::max(-u, 0.0);
          S[i] += dt * u;
        }
        for (std::size_t i = 0; i < 3; ++i) {
          const double pp = st.variation == ParameterVariation::kPerSample ? P[i] : std::max(S[i], 0.0);
          const double nn = st.variation == ParameterVariation::kPerSample ? N[i] : std::max(-S[i], 0.0);
          const double d = log.samples[j + 1].position[static_cast<int>(i)] -
                           log.samples[s].position[static_cast<int>(i)];
          f[i].p.push_back(pp / T);
          f[i].n.push_back(nn / T);
          f[i].e.push_back(d / T);
          sum_pn[i] += pp + nn;
          sum_t[i] += T;
        }
      }
    }
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const double k = static_cast<double>(f[i].p.size());
    f[i].mean_pn = k > 0 ? sum_pn[i] / k : 0.0;
    f[i].mean_t = k > 0 ? sum_t[i] / k : 0.0;
  }
  return f;
}

// L(A, B), H(A, B) and the objective J without its constant 2r (plain doubles:
// the search only; the result is proved afterwards).
double affine_objective(const AxisFeatures& f, double A, double B, double* L, double* H) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const std::size_t K = f.p.size();
  for (std::size_t k = 0; k < K; ++k) {
    lo = std::min(lo, f.e[k] - A * f.p[k] + B * f.n[k]);
    hi = std::max(hi, f.e[k] - B * f.p[k] + A * f.n[k]);
  }
  // When lo > hi every point beta in [hi, lo] satisfies both sides: the tightest
  // [beta] is then a point (width 0), so J uses max(hi - lo, 0) (still convex).
  if (lo > hi) lo = hi = 0.5 * (lo + hi);
  *L = lo;
  *H = hi;
  return (B - A) * f.mean_pn + (hi - lo) * f.mean_t;
}

// Golden-section search of a unimodal function on [a, b]: returns the best point seen.
double golden_min(double a, double b, double tol, const std::function<double(double)>& fn,
                  double* best_value) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = fn(c), fd = fn(d);
  double best_x = fc <= fd ? c : d, best_f = std::min(fc, fd);
  for (const double x : {a, b}) {  // the optimum of a convex piecewise-linear J may be an end
    const double fx = fn(x);
    if (fx < best_f) best_f = fx, best_x = x;
  }
  while (b - a > tol) {
    if (fc <= fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = fn(c);
      if (fc < best_f) best_f = fc, best_x = c;
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = fn(d);
      if (fd < best_f) best_f = fd, best_x = d;
    }
  }
  *best_value = best_f;
  return best_x;
}

// Outward-rounded enclosures of min_k (d - A P + B N)/T and max_k (d - B P + A N)/T,
// recomputed from the log with interval arithmetic (each feature enclosed).
Interval proved_beta(const std::vector<FlightLog>& logs, const IdentifySettings& st, std::size_t i,
                     double A, double B) {
  double lo = rounding::kInf, hi = -rounding::kInf;
  const Interval IA(A), IB(B);
  const int ax = static_cast<int>(i);
  for (const FlightLog& log : logs) {
    for (const auto& [s, e] : open_loop_windows(log, st.horizon_s, st.stride)) {
      Interval P(0.0), N(0.0), S(0.0), T(0.0);
      for (std::size_t j = s; j < e; ++j) {
        const Interval dt = Interval(log.samples[j + 1].t) - Interval(log.samples[j].t);
        const double u = log.samples[j].command[ax];
        T += dt;
        P += dt * Interval(std::max(u, 0.0));
        N += dt * Interval(std::max(-u, 0.0));
        S += dt * Interval(u);
        Interval pp = P, nn = N;
        if (st.variation == ParameterVariation::kConstant) {
          pp = max(S, Interval(0.0));
          nn = max(-S, Interval(0.0));
        }
        const Interval d = Interval(log.samples[j + 1].position[ax]) - Interval(log.samples[s].position[ax]);
        lo = std::min(lo, ((d - IA * pp + IB * nn) / T).lb());
        hi = std::max(hi, ((d - IB * pp + IA * nn) / T).ub());
      }
    }
  }
  if (lo > hi) {
    // Both constraints leave room: any point in [hi, lo] works; take the enclosure
    // of their midpoint's neighbourhood that the proof below checks.
    const double m = 0.5 * lo + 0.5 * hi;
    return Interval(m);
  }
  return Interval(lo, hi);
}

UncertainModel affine_model(const std::array<Interval, 3>& alpha, const std::array<Interval, 3>& beta,
                            ParameterVariation v) {
  UncertainModel m;
  m.name = "identified";
  m.dynamics = AffineVelocityModel::per_axis(alpha, beta);
  m.variation = v;
  return m;
}

Identification identify_affine(const std::vector<FlightLog>& logs, const IdentifySettings& st) {
  Identification out;
  out.logs = logs.size();
  const auto feats = affine_features(logs, st, &out.tubes);
  out.comparisons = feats[0].p.size();
  if (out.comparisons == 0) throw InputError({logs[0].source, 0, "samples"}, "no comparison to identify from");
  std::array<Interval, 3> alpha{}, beta{};
  for (std::size_t i = 0; i < 3; ++i) {
    const AxisFeatures& f = feats[i];
    double L = 0, H = 0, best = 0;
    auto inner = [&](double A) {
      double v = 0;
      golden_min(A, st.alpha_max, st.alpha_tolerance,
                 [&](double B) { return affine_objective(f, A, B, &L, &H); }, &v);
      return v;
    };
    const double A = golden_min(st.alpha_min, st.alpha_max, st.alpha_tolerance, inner, &best);
    double jb = 0;
    const double B = golden_min(A, st.alpha_max, st.alpha_tolerance,
                                [&](double b) { return affine_objective(f, A, b, &L, &H); }, &jb);
    alpha[i] = Interval(A, B);
    beta[i] = proved_beta(logs, st, i, A, B);
    const double tol = 10 * st.alpha_tolerance;
    out.axes[i].alpha = alpha[i];
    out.axes[i].at_search_bound = A <= st.alpha_min + tol || B >= st.alpha_max - tol;
  }
  // The guaranteed check, widening [beta] until every inclusion is proved.
  for (int attempt = 0;; ++attempt) {
    std::array<Interval, 3> b = beta;
    if (attempt > 0) {
      const double w = std::ldexp(1e-12, attempt - 1);
      for (auto& x : b) x = x.inflate(w);
    }
    const UncertainModel m = affine_model(alpha, b, st.variation);
    const InclusionCheck c = check_affine_inclusion(logs, m, st.horizon_s, st.stride, st.sensor_box_m);
    if (c.all_proved()) {
      out.model = m;
      out.widenings = static_cast<std::size_t>(attempt);
      beta = b;
      break;
    }
    if (attempt >= 60) {
      throw ValidationError("identify: c_sub = 1 could not be proved for the identified affine model");
    }
  }
  for (std::size_t i = 0; i < 3; ++i) {
    out.axes[i].beta = beta[i];
    const AxisFeatures& f = feats[i];
    out.axes[i].mean_width_m = 2 * st.sensor_box_m + alpha[i].diam() * f.mean_pn + beta[i].diam() * f.mean_t;
  }
  out.verified = true;
  return out;
}

// ---------------------------------------------------------------------------
// Lag model: a per-axis search with the monitor's own per-axis arithmetic
// (lag_axis_step, lag_axis_velocity_enclosure), ended by the monitor's check.
// ---------------------------------------------------------------------------

// What the lag search needs of one log, independent of the model: its windows and,
// for each window start, the recent past the initial velocity is enclosed from.
struct LagLogData {
  const FlightLog* log = nullptr;
  std::vector<std::pair<std::size_t, std::size_t>> windows;
  std::vector<VelocityHistory> history;  // one per window, ending at its start sample
  std::vector<Interval> dt;               // step j: t_{j+1} - t_j, outward-rounded
  // Step j's lag coefficients for the [tau] being tried (lag_step_coefficients):
  // set by LagAxisProblem::set_tau, reused by every feasibility test at that [tau].
  mutable std::vector<LagStepCoefficients> coefficients;
};

std::vector<LagLogData> lag_log_data(const std::vector<FlightLog>& logs, const IdentifySettings& st) {
  std::vector<LagLogData> out;
  for (const FlightLog& log : logs) {
    LagLogData d;
    d.log = &log;
    d.windows = open_loop_windows(log, st.horizon_s, st.stride);
    d.history.resize(d.windows.size());
    for (std::size_t j = 0; j + 1 < log.samples.size(); ++j) {
      d.dt.push_back(Interval(log.samples[j + 1].t) - Interval(log.samples[j].t));
    }
    d.coefficients.resize(d.dt.size());
    for (std::size_t w = 0; w < d.windows.size(); ++w) {
      const std::size_t s = d.windows[w].first;
      const std::size_t first = s >= VelocityHistory::kCapacity - 1 ? s - (VelocityHistory::kCapacity - 1) : 0;
      for (std::size_t j = first; j <= s; ++j) {
        const FlightSample& f = log.samples[j];
        d.history[w].push(f.t, {f.position.x, f.position.y, f.position.z},
                          {Interval(f.command.x), Interval(f.command.y), Interval(f.command.z)});
      }
    }
    out.push_back(std::move(d));
  }
  return out;
}

struct LagAxisModel {
  Interval k, tau, beta;
};

class LagAxisProblem {
 public:
  LagAxisProblem(const std::vector<LagLogData>& data, const IdentifySettings& st, std::size_t axis)
      : data_(data), st_(st), axis_(axis) {
    for (const LagLogData& d : data_) {
      for (const FlightSample& f : d.log->samples) u_max_ = std::max(u_max_, std::fabs(f.command[static_cast<int>(axis)]));
    }
  }

  // Every comparison's measurement box inside the tube on this axis, computed as
  // the monitor computes it (same functions, same outward-rounded operations).
  // *mean_width receives the mean width of the compared boxes on this axis.
  // Needs set_tau(c.tau) first. The window that failed last is tried first: most
  // infeasible candidates of a bisection fail there, so they cost one window.
  bool feasible(const LagAxisModel& c, double* mean_width = nullptr) const {
    ++evaluations;
    if (mean_width == nullptr && last_failed_log_ < data_.size() &&
        !window_inside(c, data_[last_failed_log_], last_failed_window_, nullptr, nullptr)) {
      return false;
    }
    double width = 0.0;
    std::size_t count = 0;
    for (std::size_t li = 0; li < data_.size(); ++li) {
      for (std::size_t wi = 0; wi < data_[li].windows.size(); ++wi) {
        if (!window_inside(c, data_[li], wi, &width, &count)) {
          last_failed_log_ = li;
          last_failed_window_ = wi;
          return false;
        }
      }
    }
    if (mean_width != nullptr) *mean_width = count > 0 ? width / static_cast<double>(count) : 0.0;
    return true;
  }

  // One window's tube on this axis, computed as the monitor computes it (same
  // functions, same outward-rounded operations): every compared measurement box
  // inside? Adds the compared boxes' widths and count when given.
  bool window_inside(const LagAxisModel& c, const LagLogData& d, std::size_t wi, double* width,
                     std::size_t* count) const {
    const double r = st_.sensor_box_m;
    const int ax = static_cast<int>(axis_);
    const FlightLog& log = *d.log;
    const auto [s, e] = d.windows[wi];
    Interval v = lag_axis_velocity_enclosure(d.history[wi], axis_, r, c.k, c.tau, c.beta, v_max(c),
                                             kVelocityIterations, nullptr);
    Interval w = Interval(log.samples[s].position[ax]).inflate(r);
    for (std::size_t j = s; j < e; ++j) {
      lag_axis_advance(d.dt[j], d.coefficients[j], c.k * Interval(log.samples[j].command[ax]), c.tau, c.beta, w, v);
      const Interval meas = Interval(log.samples[j + 1].position[ax]).inflate(r);
      if (!meas.is_subset(w)) return false;
      if (width != nullptr) *width += w.diam();
      if (count != nullptr) ++*count;
    }
    return true;
  }

  // The tightest [beta_v] for fixed [k], [tau] (to 0.3 % of its magnitude), by
  // bisections: feasibility is monotone under widening [beta_v] (every enclosure
  // used, including the velocity contractor's acceleration bound, is inclusion
  // monotone). First the symmetric [-w, w] (w found by doubling, then bisected),
  // then the lower bound with the upper one at w, then the upper bound with that
  // lower one; the result is feasible (the last bisection tests both bounds).
  // Returns the mean width, +inf when even [-kBig, kBig] fails.
  double cost(const Interval& k, const Interval& tau, Interval* beta) const {
    set_tau(tau);
    constexpr double kBig = 64.0;
    LagAxisModel c{k, tau, Interval(0.0)};
    double w_bad = 0.0, w_ok = 0.0;
    if (!feasible(c)) {
      double w = 0.01;
      for (;; w *= 2) {
        c.beta = Interval(-w, w);
        if (feasible(c)) break;
        w_bad = w;
        if (w > kBig) return rounding::kInf;
      }
      w_ok = w;
    }
    const double tol = 3e-3 * w_ok + 1e-6;
    while (w_ok - w_bad > tol) {
      const double mid = 0.5 * (w_ok + w_bad);
      c.beta = Interval(-mid, mid);
      (feasible(c) ? w_ok : w_bad) = mid;
    }
    double lo_ok = -w_ok, lo_bad = w_ok;  // the largest feasible lower bound
    while (lo_bad - lo_ok > tol) {
      const double mid = 0.5 * (lo_ok + lo_bad);
      c.beta = Interval(mid, w_ok);
      (feasible(c) ? lo_ok : lo_bad) = mid;
    }
    double hi_ok = w_ok, hi_bad = lo_ok;  // the smallest feasible upper bound
    while (hi_ok - hi_bad > tol) {
      const double mid = 0.5 * (hi_ok + hi_bad);
      c.beta = Interval(lo_ok, mid);
      (feasible(c) ? hi_ok : hi_bad) = mid;
    }
    c.beta = Interval(lo_ok, hi_ok);
    double width = 0.0;
    if (!feasible(c, &width)) return rounding::kInf;  // cannot happen (tested above); kept for safety
    *beta = c.beta;
    return width;
  }

  // The a priori speed bound the candidate is written with: the model's invariant
  // bound (identify.hpp) when v_max_invariant, else st.v_max. Monotone in [beta_v].
  double v_max(const LagAxisModel& c) const {
    if (!st_.v_max_invariant) return st_.v_max;
    const double m = (Interval(c.k.mag()) * u_max_ + Interval(c.tau.ub()) * c.beta.mag()).ub();
    return m > 0.0 ? std::min(st_.v_max, m) : st_.v_max;
  }

  // The step coefficients of every log for this [tau] (the only exp evaluations).
  void set_tau(const Interval& tau) const {
    for (const LagLogData& d : data_) {
      for (std::size_t j = 0; j < d.dt.size(); ++j) d.coefficients[j] = lag_step_coefficients(d.dt[j], tau);
    }
  }

  static constexpr int kVelocityIterations = 4;  // lag_initial_velocity's default
  mutable std::size_t evaluations = 0;
  mutable std::size_t last_failed_log_ = static_cast<std::size_t>(-1), last_failed_window_ = 0;

 private:
  const std::vector<LagLogData>& data_;
  const IdentifySettings& st_;
  std::size_t axis_;
  double u_max_ = 0.0;  // the logs' largest |command| on this axis
};

Identification identify_lag(const std::vector<FlightLog>& logs, const IdentifySettings& st) {
  Identification out;
  out.logs = logs.size();
  const std::vector<LagLogData> data = lag_log_data(logs, st);
  for (const LagLogData& d : data) out.tubes += d.windows.size();
  LagVelocityModel lag;
  for (std::size_t i = 0; i < 3; ++i) {
    const LagAxisProblem prob(data, st, i);
    // y = (k centre, k radius, tau centre, tau radius), kept inside the ranges.
    using Point = std::array<double, 4>;
    auto k_of = [](const Point& y) { return Interval(y[0] - y[1], y[0] + y[1]); };
    auto tau_of = [](const Point& y) { return Interval(y[2] - y[3], y[2] + y[3]); };
    auto valid = [&](const Point& y) {
      return y[1] >= 0.0 && y[3] >= 0.0 && st.k_min <= y[0] - y[1] && y[0] + y[1] <= st.k_max &&
             st.tau_min <= y[2] - y[3] && y[2] + y[3] <= st.tau_max;
    };
    // A coarse scan of point models (k and tau exact) over the ranges, then a
    // compass search from the best one, which may also widen [k] and [tau].
    Point x{};
    Interval beta, best_beta;
    double best = rounding::kInf;
    constexpr int kScan = 6;
    for (int a = 0; a < kScan; ++a) {
      for (int b = 0; b < kScan; ++b) {
        const double kc = st.k_min + (st.k_max - st.k_min) * (a + 0.5) / kScan * 0.5;  // the lower half of the range
        const double tc = st.tau_min * std::pow(st.tau_max / st.tau_min, (b + 0.5) / kScan);  // log spaced
        const Point y{kc, 0.0, tc, 0.0};
        if (!valid(y)) continue;
        const double v = prob.cost(k_of(y), tau_of(y), &beta);
        if (v < best) best = v, best_beta = beta, x = y;
      }
    }
    if (!std::isfinite(best)) {
      throw ValidationError("identify: no lag model in the search ranges gives c_sub = 1 on axis " +
                            std::to_string(i) + " (widen the k/tau ranges or v_max)");
    }
    Point step{(st.k_max - st.k_min) / (4 * kScan), (st.k_max - st.k_min) / (16 * kScan), x[2] / 4, x[2] / 16};
    for (int refinement = 0; refinement < st.lag_refinements;) {
      bool improved = false;
      for (std::size_t c = 0; c < 4 && !improved; ++c) {
        for (const double sign : {-1.0, 1.0}) {
          Point y = x;
          y[c] += sign * step[c];
          if (!valid(y)) continue;
          const double v = prob.cost(k_of(y), tau_of(y), &beta);
          if (v < best - 1e-9) {
            best = v;
            best_beta = beta;
            x = y;
            improved = true;
            break;
          }
        }
      }
      if (!improved) {
        for (double& sz : step) sz /= 2;
        ++refinement;
      }
    }
    lag.k[i] = k_of(x);
    lag.tau[i] = tau_of(x);
    lag.beta_v[i] = best_beta;
    lag.v_max[i] = prob.v_max({lag.k[i], lag.tau[i], best_beta});
    out.axes[i].alpha = lag.k[i];
    out.axes[i].tau = lag.tau[i];
    out.axes[i].beta = best_beta;
    out.axes[i].mean_width_m = best;
    const double tk = 1e-9 + (st.k_max - st.k_min) * 1e-6, tt = 1e-9 + (st.tau_max - st.tau_min) * 1e-6;
    out.axes[i].at_search_bound = lag.k[i].lb() <= st.k_min + tk || lag.k[i].ub() >= st.k_max - tk ||
                                  lag.tau[i].lb() <= st.tau_min + tt || lag.tau[i].ub() >= st.tau_max - tt;
  }
  out.model.name = "identified";
  out.model.variation = st.variation;
  out.model.dynamics = lag;
  // The guaranteed check: the monitor itself (monitor_horizon, its outward-rounded
  // open-loop tubes, all axes at once) must report c_sub = 1 on every log.
  const PooledScores check = open_loop_scores(logs, out.model, st.horizon_s, st.stride, st.sensor_box_m);
  out.comparisons = check.comparisons;
  if (check.inclusions != check.comparisons) {
    throw ValidationError("identify: the identified lag model does not give c_sub = 1 under the monitor (" +
                          std::to_string(check.comparisons - check.inclusions) + " of " +
                          std::to_string(check.comparisons) + " comparisons outside)");
  }
  out.verified = true;
  return out;
}

}  // namespace

AxisIdentification fit_affine_axis(const std::vector<FlightLog>& logs, const IdentifySettings& st,
                                   std::size_t axis, Interval alpha) {
  st.validate();
  check_logs(logs);
  if (axis > 2) throw SettingError("fit_affine_axis: axis must be 0, 1 or 2");
  if (alpha.is_empty() || !alpha.is_bounded()) throw SettingError("fit_affine_axis: alpha must be bounded");
  std::size_t tubes = 0;
  const auto feats = affine_features(logs, st, &tubes);
  AxisIdentification out;
  out.alpha = alpha;
  out.beta = proved_beta(logs, st, axis, alpha.lb(), alpha.ub());
  const AxisFeatures& f = feats[axis];
  out.mean_width_m = 2 * st.sensor_box_m + alpha.diam() * f.mean_pn + out.beta.diam() * f.mean_t;
  return out;
}

InclusionCheck check_affine_inclusion(const std::vector<FlightLog>& logs, const UncertainModel& model,
                                      double horizon_s, std::size_t stride, double sensor_box_m) {
  if (!model.is_affine() || !model.affine().diagonal) {
    throw SettingError("check_affine_inclusion: needs an affine model with a per-axis alpha");
  }
  if (!(sensor_box_m >= 0.0) || !std::isfinite(sensor_box_m)) {
    throw SettingError("sensor-box: must be a finite half-width >= 0 m");
  }
  const AffineVelocityModel& a = model.affine();
  const Interval r(sensor_box_m);
  InclusionCheck out;
  for (const FlightLog& log : logs) {
    for (const auto& [s, e] : open_loop_windows(log, horizon_s, stride)) {
      // lo[i], hi[i]: enclosures of the EXACT real bounds of the tube (not the
      // outward-rounded bounds a monitor uses): each is a single real number.
      std::array<Interval, 3> lo{}, hi{}, S{};
      Interval T(0.0);
      for (std::size_t i = 0; i < 3; ++i) {
        const Interval p(log.samples[s].position[static_cast<int>(i)]);
        lo[i] = p - r;
        hi[i] = p + r;
      }
      const std::array<Interval, 3> lo0 = lo, hi0 = hi;
      for (std::size_t j = s; j < e; ++j) {
        const Interval dt = Interval(log.samples[j + 1].t) - Interval(log.samples[j].t);
        T += dt;
        bool all = true;
        for (std::size_t i = 0; i < 3; ++i) {
          const Interval A(a.alpha[i][i].lb()), B(a.alpha[i][i].ub());
          const Interval L(a.beta[i].lb()), H(a.beta[i].ub());
          const Interval u(log.samples[j].command[static_cast<int>(i)]);
          if (model.variation == ParameterVariation::kPerSample) {
            // min / max over alpha in [A, B] of alpha u: the smaller / larger end product.
            lo[i] += dt * (min(A * u, B * u) + L);
            hi[i] += dt * (max(A * u, B * u) + H);
          } else {
            S[i] += dt * u;
            lo[i] = lo0[i] + min(A * S[i], B * S[i]) + L * T;
            hi[i] = hi0[i] + max(A * S[i], B * S[i]) + H * T;
          }
          const Interval p(log.samples[j + 1].position[static_cast<int>(i)]);
          const bool ok = (lo[i].ub() <= (p - r).lb()) && (hi[i].lb() >= (p + r).ub());
          if (ok) ++out.inclusions_axis[i];
          all = all && ok;
        }
        ++out.comparisons;
        if (all) ++out.inclusions_all;
      }
    }
  }
  return out;
}

PooledScores open_loop_scores(const std::vector<FlightLog>& logs, const UncertainModel& model,
                              double horizon_s, std::size_t stride, double sensor_box_m) {
  // Every tube of every log, with the monitor's default warm-up for the model.
  std::vector<std::size_t> first(logs.size(), 0), last;
  for (const FlightLog& log : logs) last.push_back(log.samples.size());
  return open_loop_scores_in(logs, first, last, model, horizon_s, stride, sensor_box_m, warm_up_for(model));
}

Identification identify_model(const std::vector<FlightLog>& logs, const IdentifySettings& settings) {
  settings.validate();
  check_logs(logs);
  return settings.kind == IdentifiedKind::kAffine ? identify_affine(logs, settings)
                                                  : identify_lag(logs, settings);
}

}  // namespace tubewatch
