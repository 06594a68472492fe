// Identification of the drone model (identify_drone.hpp: the method and why it is sound).
#include "tubewatch/identification/identify_drone.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "tubewatch/core/error.hpp"
#include "tubewatch/monitoring/airframe_split.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/models/model_flow.hpp"
#include "tubewatch/models/acting_commands.hpp"
#include "tubewatch/models/velocity_contractor.hpp"
#include "tubewatch/monitoring/tube_windows.hpp"
#include "tubewatch/simulation/calibration.hpp"

namespace tubewatch {

void DroneIdentifySettings::validate() const {
  if (!(horizon_s > 0.0) || !std::isfinite(horizon_s)) throw SettingError("horizon: must be a finite number of seconds > 0");
  if (!(sensor_box_m >= 0.0) || !std::isfinite(sensor_box_m)) throw SettingError("sensor-box: must be a finite half-width >= 0 m");
  if (blocks < 2) throw SettingError("blocks: the cross-validation needs at least 2 blocks");
  if (!(v_max > 0.0) || !std::isfinite(v_max)) throw SettingError("v_max: must be a finite speed > 0 m/s");
  if (!(u_max > 0.0) || !std::isfinite(u_max)) throw SettingError("u_max: must be a finite command bound > 0");
  if (!(k_margin >= 0.0) || !(tau_margin >= 0.0) || !(tau_margin < 1.0) || !(latency_margin >= 0.0) ||
      !(heading_margin >= 0.0)) {
    throw SettingError("margins: k, tau, latency and heading margins must be >= 0 (tau's < 1)");
  }
  if (!(d_max > 0.0) || !std::isfinite(d_max)) throw SettingError("d_max: must be a finite acceleration > 0");
  if (!(margin_factor >= 1.0) || !std::isfinite(margin_factor)) throw SettingError("margin-factor: must be a finite number >= 1");
  if (warm_up_s && (!(*warm_up_s >= 0.0) || !std::isfinite(*warm_up_s))) {
    throw SettingError("warm-up: must be a finite number of seconds >= 0");
  }
  if (airframe_splits < 1 || airframe_splits > 16) throw SettingError("airframe-splits: must be between 1 and 16");
}

namespace {

using BlockFit = DroneIdentification::BlockFit;

// The structural part of a model: the hull of block fits, widened by the margins.
struct Structure {
  IntervalVector3 k, tau;
  Interval latency, heading;
};

// The least-squares fits of the training logs, as the smallest and largest value
// of each parameter over them (one log: both the same).
struct FitSpan {
  BlockFit lo, hi;
};

// The intervals: the span of the fits widened by the margins (k and tau relative,
// L and psi absolute).
Structure around(const FitSpan& c, const DroneIdentifySettings& st) {
  Structure s{};
  for (std::size_t i = 0; i < 3; ++i) {
    const double km = std::min(0.9, st.k_margin), tm = std::min(0.9, st.tau_margin);
    const double a = c.lo.k[i], b = c.hi.k[i];
    s.k[i] = Interval(std::min({a * (1.0 - km), a * (1.0 + km), b * (1.0 - km), b * (1.0 + km)}),
                      std::max({a * (1.0 - km), a * (1.0 + km), b * (1.0 - km), b * (1.0 + km)}));
    s.tau[i] = Interval(c.lo.tau[i] * (1.0 - tm), c.hi.tau[i] * (1.0 + tm));
  }
  s.latency = Interval(std::max(0.0, c.lo.latency_s - st.latency_margin), c.hi.latency_s + st.latency_margin);
  s.heading = Interval(c.lo.heading_rad - st.heading_margin, c.hi.heading_rad + st.heading_margin);
  return s;
}

UncertainModel make_model(const Structure& s, const IntervalVector3& d, const DroneIdentifySettings& st) {
  LagVelocityModel l;
  l.k = s.k;
  l.tau = s.tau;
  l.beta_v = d;
  l.v_max = {st.v_max, st.v_max, st.v_max};
  l.latency = s.latency;
  l.heading = s.heading;
  l.u_max = st.u_max;
  return lag_drone_model("identified-drone", l);
}

// A tube of the monitor's open loop on one log: start s, compared samples s+1 .. last.
struct Window {
  std::size_t s = 0, last = 0;
  std::size_t block = 0;  // the block of s
};

// Everything one log's axis checks need that does not depend on [d].
struct LogData {
  const FlightLog* log = nullptr;
  std::vector<std::size_t> block_start;  // block b covers [block_start[b], block_start[b + 1])
  std::vector<Window> windows;
};

// The per-axis open loop of the monitor (monitor.cpp open_loop_tube with a lag
// model: lag_initial_velocity then OpenLoopPropagator::step, which call the same
// lag_axis_velocity_enclosure and lag_axis_advance on each axis), for one axis,
// with the acting commands and the step coefficients precomputed.
class AxisProblem {
 public:
  /// acting[i]: the acting commands of log i under the structure's latency and heading.
  /// tau_parts: the axis' [tau] cut into this many parts (split_interval, the
  /// cuts of split_airframe), the tube the union of theirs (monitoring/airframe_split.hpp). In open
  /// loop an axis' tube depends only on that axis' tau (the acting commands are
  /// the log's), so the monitor's union over the parts^3 sub-models is, axis by
  /// axis, the union over this axis' parts: a measurement lies in the union of
  /// the product boxes exactly when each coordinate lies in its axis' union, and
  /// a sub-model is refuted exactly when one of its axes' parts is.
  AxisProblem(const std::vector<LogData>& data, const std::vector<std::vector<IntervalVector3>>& acting_of,
              const Structure& s, std::size_t axis, double r, double v_max, std::size_t tau_parts)
      : data_(&data), axis_(axis), r_(r), v_max_(v_max), k_(s.k[axis]), taus_(split_interval(s.tau[axis], tau_parts)) {
    coeff_.resize(taus_.size());
    for (std::size_t li = 0; li < data.size(); ++li) {
      const LogData& d = data[li];
      const FlightLog& log = *d.log;
      const std::vector<IntervalVector3>& acting = acting_of[li];
      std::vector<Interval> ku(log.samples.size());
      std::vector<Interval> dt(log.samples.size());
      for (std::size_t j = 0; j + 1 < log.samples.size(); ++j) {
        ku[j] = k_ * acting[j][axis];
        dt[j] = Interval(log.samples[j + 1].t) - Interval(log.samples[j].t);
      }
      for (std::size_t q = 0; q < taus_.size(); ++q) {
        std::vector<LagStepCoefficients> c(log.samples.size());
        for (std::size_t j = 0; j + 1 < log.samples.size(); ++j) c[j] = lag_step_coefficients(dt[j], taus_[q]);
        coeff_[q].push_back(std::move(c));
      }
      ku_.push_back(std::move(ku));
      dt_.push_back(std::move(dt));
      // The velocity histories of the window starts (lag_initial_velocity's).
      std::vector<VelocityHistory> h;
      h.reserve(d.windows.size());
      for (const Window& w : d.windows) h.push_back(lag_velocity_history(log, acting, w.s));
      history_.push_back(std::move(h));
    }
  }

  // True when every selected comparison of the axis holds with disturbance [d]
  // (the measured point inside the tube). `use(log, window)` selects windows,
  // `last(log, window)` the last compared sample.
  template <class Use, class Last>
  bool passes(const Interval& d, Use&& use, Last&& last) const {
    for (std::size_t li = 0; li < data_->size(); ++li) {
      const LogData& ld = (*data_)[li];
      for (std::size_t wi = 0; wi < ld.windows.size(); ++wi) {
        const Window& w = ld.windows[wi];
        if (!use(li, w)) continue;
        const std::size_t e = last(li, w);
        // Data that contradict the model's velocity bounds falsify it: the
        // monitor would fall back to the a priori box, which must not make a
        // too small [d] pass (it would break the monotone bisection). With
        // parts, a refuted part is left out (the monitor's union drops it) and
        // the window fails when every part is refuted.
        if (taus_.size() == 1) {
          if (!window_holds(li, wi, w, e, 0, d, nullptr)) return false;
          continue;
        }
        held_.assign(e - w.s, 0);
        bool live = false;
        for (std::size_t q = 0; q < taus_.size(); ++q) live = window_holds(li, wi, w, e, q, d, &held_) || live;
        if (!live) return false;
        if (std::find(held_.begin(), held_.end(), char{0}) != held_.end()) return false;
      }
    }
    return true;
  }

  // Part q's tube of window w. held == nullptr: true when every comparison up to
  // e holds (early exit). Otherwise: marks in held (indexed from w.s) the
  // comparisons that hold and returns false only when the part is refuted.
  bool window_holds(std::size_t li, std::size_t wi, const Window& w, std::size_t e, std::size_t q, const Interval& d,
                    std::vector<char>* held) const {
    const FlightLog& log = *(*data_)[li].log;
    const Interval& tau = taus_[q];
    bool contradicted = false;
    Interval v = lag_axis_velocity_enclosure(history_[li][wi], axis_, r_, k_, tau, d, v_max_, 4, &contradicted);
    if (contradicted) return false;
    Interval p = Interval(log.samples[w.s].position[static_cast<int>(axis_)]).inflate(r_);
    for (std::size_t j = w.s; j < e; ++j) {
      lag_axis_advance(dt_[li][j], coeff_[q][li][j], ku_[li][j], tau, d, p, v);
      const double m = log.samples[j + 1].position[static_cast<int>(axis_)];
      const bool in = p.lb() <= m && m <= p.ub();
      if (held == nullptr) {
        if (!in) return false;
      } else if (in) {
        (*held)[j - w.s] = 1;
      }
    }
    return true;
  }

  // The tightest [d] (symmetric by bisection, then each bound), or nullopt when
  // even [-d_max, d_max] fails.
  template <class Use, class Last>
  std::optional<Interval> tightest(double d_max, bool symmetric, Use&& use, Last&& last) const {
    auto ok = [&](double lo, double hi) { return passes(Interval(lo, hi), use, last); };
    if (!ok(-d_max, d_max)) return std::nullopt;
    double a = 0.0, b = d_max;
    if (ok(0.0, 0.0)) return Interval(0.0);
    for (int it = 0; it < 40 && b - a > 1e-4 * b; ++it) {
      const double m = 0.5 * (a + b);
      (ok(-m, m) ? b : a) = m;
    }
    if (symmetric) return Interval(-b, b);
    // Each bound on its own, from the symmetric one towards 0.
    double lo = -b, hi = b;
    double x = 0.0, y = b;  // raise lo: find the largest lo in [-b, 0] that passes
    for (int it = 0; it < 30 && y - x > 1e-3 * b; ++it) {
      const double m = 0.5 * (x + y);
      (ok(-m, hi) ? y : x) = m;
    }
    lo = -y;
    x = 0.0;
    y = b;
    for (int it = 0; it < 30 && y - x > 1e-3 * b; ++it) {
      const double m = 0.5 * (x + y);
      (ok(lo, m) ? y : x) = m;
    }
    hi = y;
    return Interval(lo, hi);
  }

 private:
  const std::vector<LogData>* data_;
  std::size_t axis_;
  double r_, v_max_;
  Interval k_;
  std::vector<Interval> taus_;  // the axis' tau parts (one: the whole interval)
  std::vector<std::vector<Interval>> ku_, dt_;
  std::vector<std::vector<std::vector<LagStepCoefficients>>> coeff_;  // [part][log][sample]
  mutable std::vector<char> held_;  // passes()'s per-comparison marks (reused)
  std::vector<std::vector<VelocityHistory>> history_;
};

// The least-squares fit of one log (simulation/calibration.hpp), leaving out the
// time ranges `exclude` (held-out blocks).
BlockFit fit_log(const FlightLog& log, const std::vector<std::pair<double, double>>& exclude) {
  CalibrationOptions o;
  o.exclude_s = exclude;
  const CalibrationResult c = calibrate_dynamics(log, o);
  BlockFit f;
  for (std::size_t i = 0; i < 3; ++i) {
    f.k[i] = c.dynamics.axes[i].gain;
    f.tau[i] = c.dynamics.axes[i].tau;
  }
  f.latency_s = c.dynamics.latency_s;
  f.heading_rad = c.dynamics.yaw_offset_rad;
  return f;
}

// The span of several logs' fits, parameter by parameter.
FitSpan span_of(const std::vector<BlockFit>& fits) {
  FitSpan sp{fits.front(), fits.front()};
  for (const BlockFit& f : fits) {
    for (std::size_t i = 0; i < 3; ++i) {
      sp.lo.k[i] = std::min(sp.lo.k[i], f.k[i]);
      sp.hi.k[i] = std::max(sp.hi.k[i], f.k[i]);
      sp.lo.tau[i] = std::min(sp.lo.tau[i], f.tau[i]);
      sp.hi.tau[i] = std::max(sp.hi.tau[i], f.tau[i]);
    }
    sp.lo.latency_s = std::min(sp.lo.latency_s, f.latency_s);
    sp.hi.latency_s = std::max(sp.hi.latency_s, f.latency_s);
    sp.lo.heading_rad = std::min(sp.lo.heading_rad, f.heading_rad);
    sp.hi.heading_rad = std::max(sp.hi.heading_rad, f.heading_rad);
  }
  return sp;
}

PooledScores pool(const std::vector<MonitoredTube>& tubes, std::size_t first, std::size_t last, PooledScores out,
                  double* width_sum) {
  for (const MonitoredTube& t : tubes) {
    if (t.start_sample < first || t.start_sample >= last) continue;
    ++out.tubes;
    for (const Comparison& c : t.comparisons) {
      if (c.sample >= last) continue;
      ++out.comparisons;
      if (c.meets) ++out.intersections;
      if (c.inside) ++out.inclusions;
      *width_sum += c.box_width_m;
      out.max_width_m = std::max(out.max_width_m, c.box_width_m);
    }
  }
  return out;
}

void finish(PooledScores& out, double width_sum) {
  if (out.comparisons == 0) {
    out.c_cap = out.c_sub = out.mean_width_m = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  const double n = static_cast<double>(out.comparisons);
  out.c_cap = static_cast<double>(out.intersections) / n;
  out.c_sub = static_cast<double>(out.inclusions) / n;
  out.mean_width_m = width_sum / n;
}

}  // namespace

PooledScores open_loop_scores_in(const std::vector<FlightLog>& logs, const std::vector<std::size_t>& first,
                                 const std::vector<std::size_t>& last, const UncertainModel& model,
                                 double horizon_s, std::size_t stride, double sensor_box_m, double warm_up_s,
                                 std::size_t airframe_splits) {
  if (first.size() != logs.size() || last.size() != logs.size()) {
    throw SettingError("open_loop_scores_in: one sample range per log is needed");
  }
  PooledScores out;
  double width_sum = 0.0;
  for (std::size_t i = 0; i < logs.size(); ++i) {
    if (logs[i].samples.size() < 2) continue;
    Scene scene;  // no obstacle: the scores do not depend on the scene
    scene.arena = {{-1e6, -1e6, -1e6}, {1e6, 1e6, 1e6}};
    scene.inflation = 0.0;
    MonitorSettings st;
    st.mode = MonitorMode::kOpenLoop;
    st.horizons_s = {horizon_s};
    st.stride = stride;
    st.sensor_box_m = sensor_box_m;
    st.warm_up_s = warm_up_s;
    st.keep_steps = false;
    st.airframe_splits = airframe_splits;
    const HorizonResult r = monitor_horizon(logs[i], scene, model, st, horizon_s);
    out = pool(r.tubes, first[i], last[i], out, &width_sum);
  }
  finish(out, width_sum);
  return out;
}

DroneIdentification identify_drone(const std::vector<FlightLog>& logs, const DroneIdentifySettings& st) {
  st.validate();
  if (logs.empty()) throw SettingError("identify: at least one flight log is needed");
  DroneIdentification out;
  out.logs = logs.size();

  const std::size_t B = st.blocks;

  // 1. Blocks over each whole log; the least-squares centre of every fold (each
  // log fitted without the fold's block, then the median over logs) and of all.
  std::vector<LogData> data(logs.size());
  for (std::size_t li = 0; li < logs.size(); ++li) {
    const FlightLog& log = logs[li];
    const std::size_t n = log.samples.size();
    if (n < B * 200) {
      throw InputError({log.source, 0, "samples"},
                       "too short for " + std::to_string(B) + " blocks of at least 200 samples");
    }
    LogData& d = data[li];
    d.log = &log;
    for (std::size_t b = 0; b <= B; ++b) d.block_start.push_back(n * b / B);
  }
  // The least-squares fits with the blocks in `skip` left out (their span over the logs).
  auto fit_without = [&](const std::vector<std::size_t>& skip) {
    std::vector<BlockFit> f;
    for (std::size_t li = 0; li < logs.size(); ++li) {
      const FlightLog& log = logs[li];
      std::vector<std::pair<double, double>> exclude;
      for (const std::size_t b : skip) {
        const double from = log.samples[data[li].block_start[b]].t;
        const double to = b + 1 < B ? log.samples[data[li].block_start[b + 1]].t : log.samples.back().t + 1.0;
        exclude.emplace_back(from, to);
      }
      try {
        f.push_back(fit_log(log, exclude));
      } catch (const InputError&) {
        throw InputError({log.source, 0, "samples"}, "too short for the least-squares fit without " +
                                                         std::to_string(skip.size()) + " of its blocks");
      }
    }
    return f;
  };
  // The fits a structure rests on (see the header, step 1): with the blocks in
  // `held` left out, the fit on the rest and, with fold_span, the fits that leave
  // out one more block each. fits_cache keys the sorted left-out set.
  std::map<std::vector<std::size_t>, std::vector<BlockFit>> fits_cache;
  auto cached = [&](std::vector<std::size_t> skip) {
    std::sort(skip.begin(), skip.end());
    auto it = fits_cache.find(skip);
    if (it == fits_cache.end()) it = fits_cache.emplace(skip, fit_without(skip)).first;
    return it->second;
  };
  auto centre_for = [&](const std::vector<std::size_t>& held) {
    std::vector<BlockFit> fits = cached(held);
    out.block_fits.insert(out.block_fits.end(), fits.begin(), fits.end());
    if (st.fold_span) {
      for (std::size_t c = 0; c < B; ++c) {
        if (std::find(held.begin(), held.end(), c) != held.end()) continue;
        std::vector<std::size_t> more = held;
        more.push_back(c);
        const std::vector<BlockFit> f = cached(more);
        fits.insert(fits.end(), f.begin(), f.end());
      }
    }
    return span_of(fits);
  };
  std::vector<FitSpan> centres;  // per fold, then all
  for (std::size_t b = 0; b < B; ++b) centres.push_back(centre_for({b}));
  centres.push_back(centre_for({}));
  const Structure all = around(centres[B], st);
  // The warm-up the monitor uses for the final model (warm_up_for), for every fold too.
  const double warm_up = st.warm_up_s.value_or(warm_up_for(make_model(all, {}, st)));

  // The monitor's windows after the warm-up, each in the block of its start.
  for (std::size_t li = 0; li < logs.size(); ++li) {
    const FlightLog& log = logs[li];
    LogData& d = data[li];
    MonitorSettings ms;
    ms.stride = st.stride;
    for (const std::size_t s : tube_starts(log, st.horizon_s, ms, warm_up)) {
      bool truncated = false;
      Window w;
      w.s = s;
      w.last = tube_end(log, s, st.horizon_s, ms.variant, &truncated);
      const auto it = std::upper_bound(d.block_start.begin(), d.block_start.end(), s);
      w.block = std::min(static_cast<std::size_t>(it - d.block_start.begin()) - 1, B - 1);
      d.windows.push_back(w);
    }
  }
  // The last sample a window may compare when its block's end must not be crossed.
  auto block_end = [&](std::size_t li, const Window& w) {
    return std::min(w.last, data[li].block_start[w.block + 1] - 1);
  };
  // The three axes' problems of one structure, sharing each log's acting commands.
  auto problems_for = [&](const Structure& s) {
    LagVelocityModel l;
    l.k = s.k;
    l.tau = s.tau;
    l.latency = s.latency;
    l.heading = s.heading;
    l.u_max = st.u_max;
    std::vector<std::vector<IntervalVector3>> acting;
    for (const FlightLog& log : logs) acting.push_back(acting_commands(log, l));
    std::vector<AxisProblem> p;
    for (std::size_t i = 0; i < 3; ++i) p.emplace_back(data, acting, s, i, st.sensor_box_m, st.v_max, st.airframe_splits);
    return p;
  };
  // The tightest [d] of axis i over the selected windows.
  auto tightest_d = [&](const AxisProblem& p, std::size_t i, auto&& use, auto&& last) {
    const std::optional<Interval> di = p.tightest(st.d_max, st.symmetric_disturbance, use, last);
    if (!di) {
      throw ValidationError(std::string("identify: no disturbance up to ") + std::to_string(st.d_max) +
                            " m/s^2 explains the " + "xyz"[i] + " axis with these k, tau, latency and heading");
    }
    return *di;
  };

  // 3. The folds.
  std::array<double, 3> extra_lo{}, extra_hi{};
  PooledScores cv;
  double cv_width = 0.0;
  for (std::size_t b = 0; b < B; ++b) {
    auto outside = [&](std::size_t, const Window& w) { return w.block != b; };
    auto in_block = [&](std::size_t, const Window& w) { return w.block == b; };
    const Structure s = around(centres[b], st);
    const std::vector<AxisProblem> p = problems_for(s);
    IntervalVector3 d{};
    DroneFold fold;
    fold.block = b;
    for (std::size_t i = 0; i < 3; ++i) {
      d[i] = tightest_d(p[i], i, outside, block_end);
      // What the block needs beyond the fold's [d]: its own tightest [d] with the
      // fold's structure, bound by bound (0 when inside).
      const std::optional<Interval> db = p[i].tightest(st.d_max, st.symmetric_disturbance, in_block, block_end);
      const Interval dbi = db ? *db : Interval(-st.d_max, st.d_max);
      fold.extra_lo[i] = std::max(0.0, d[i].lb() - dbi.lb());
      fold.extra_hi[i] = std::max(0.0, dbi.ub() - d[i].ub());
      extra_lo[i] = std::max(extra_lo[i], fold.extra_lo[i]);
      extra_hi[i] = std::max(extra_hi[i], fold.extra_hi[i]);
    }
    std::vector<std::size_t> first, last;
    for (const LogData& ld : data) {
      first.push_back(ld.block_start[b]);
      last.push_back(ld.block_start[b + 1]);
    }
    fold.held_out = open_loop_scores_in(logs, first, last, make_model(s, d, st), st.horizon_s, st.stride,
                                        st.sensor_box_m, warm_up, st.airframe_splits);
    cv.comparisons += fold.held_out.comparisons;
    cv.intersections += fold.held_out.intersections;
    cv.inclusions += fold.held_out.inclusions;
    cv.tubes += fold.held_out.tubes;
    if (fold.held_out.comparisons > 0) {
      cv_width += fold.held_out.mean_width_m * static_cast<double>(fold.held_out.comparisons);
      cv.max_width_m = std::max(cv.max_width_m, fold.held_out.max_width_m);
    }
    out.folds.push_back(fold);
  }
  finish(cv, cv_width);
  out.cross_validated = cv;

  // 2. The final model on every block, every window whole, [d] widened by the margin.
  const std::vector<AxisProblem> p_all = problems_for(all);
  IntervalVector3 d{}, widened{};
  for (std::size_t i = 0; i < 3; ++i) {
    d[i] = tightest_d(
        p_all[i], i, [](std::size_t, const Window&) { return true; },
        [](std::size_t, const Window& w) { return w.last; });
    out.margin_lo[i] = st.margin_factor * extra_lo[i];
    out.margin_hi[i] = st.margin_factor * extra_hi[i];
    // Outward: a wider [d] keeps every inclusion (monotone).
    widened[i] = Interval((Interval(d[i].lb()) - Interval(out.margin_lo[i])).lb(),
                          (Interval(d[i].ub()) + Interval(out.margin_hi[i])).ub());
    // The resolution floor: a disturbance that moves the drone by r over the horizon
    // (the lag's response to a constant acceleration d is tau d (H - g(H)),
    // g(H) = tau (1 - exp(-H / tau))), which no comparison can tell from noise.
    const double tau = 0.5 * (centres[B].lo.tau[i] + centres[B].hi.tau[i]), H = st.horizon_s;
    const double response = tau * (H - tau * (1.0 - std::exp(-H / tau)));
    out.resolution_floor[i] = response > 0.0 ? st.sensor_box_m / response : 0.0;
    widened[i] |= Interval(-out.resolution_floor[i], out.resolution_floor[i]);
  }
  out.model_unscaled = make_model(all, d, st);
  out.model = make_model(all, widened, st);

  // The proof: the monitor's own open loop on every training log.
  std::vector<std::size_t> first(logs.size(), 0), last;
  for (const FlightLog& log : logs) last.push_back(log.samples.size());
  out.training = open_loop_scores_in(logs, first, last, out.model, st.horizon_s, st.stride, st.sensor_box_m, warm_up,
                                     st.airframe_splits);
  if (out.training.inclusions != out.training.comparisons) {
    throw ValidationError("identify: the monitor does not confirm c_sub = 1 on the training logs (" +
                          std::to_string(out.training.inclusions) + " of " +
                          std::to_string(out.training.comparisons) + ")");
  }
  out.tubes = out.training.tubes;
  out.comparisons = out.training.comparisons;
  return out;
}

}  // namespace tubewatch
