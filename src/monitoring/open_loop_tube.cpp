// Open-loop propagation of a tube (the enclosures are derived in open_loop_tube.hpp).
#include "tubewatch/monitoring/open_loop_tube.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "tubewatch/arithmetic/interval_elementary.hpp"

namespace tubewatch {

namespace {

double exp_down(double x) noexcept {
  const double r = std::exp(x);
  if (r == 0.0) return 0.0;
  if (std::isinf(r)) return DBL_MAX;
  return std::max(0.0, rounding::next_down(rounding::next_down(r)));
}
double exp_up(double x) noexcept {
  const double r = std::exp(x);
  if (std::isinf(r)) return r;
  // exp(x) > 0 always; a result 0 (underflow) still bounds from above after the steps.
  return rounding::next_up(rounding::next_up(r));
}

// The hull of an interval and 0 scaled by [0, dt]: {tau * x : tau in [0, dt], x in [x]}.
inline Interval sweep(const Interval& dt, const Interval& x) noexcept {
  return Interval(0.0, dt.ub()) * x;
}

}  // namespace

Interval exp_enclosure(const Interval& x) noexcept {
  if (x.is_empty()) return x;
  return Interval(exp_down(x.lb()), exp_up(x.ub()));
}

OpenLoopPropagator::OpenLoopPropagator(const UncertainModel& model, const PositionBox& start,
                                       const IntervalVector3& start_velocity)
    : model_(&model), start_(start), position_(start), velocity_(start_velocity) {}

void OpenLoopPropagator::hull_with(const OpenLoopPropagator& other) noexcept {
  for (std::size_t i = 0; i < 3; ++i) {
    position_[i] |= other.position_[i];
    velocity_[i] |= other.velocity_[i];
    command_integral_[i] |= other.command_integral_[i];
  }
  elapsed_ |= other.elapsed_;
}

PositionBox OpenLoopPropagator::step(const Interval& dt, const std::array<double, 3>& u) {
  return step(dt, IntervalVector3{Interval(u[0]), Interval(u[1]), Interval(u[2])});
}

PositionBox OpenLoopPropagator::step(const Interval& dt, const IntervalVector3& u) {
  PositionBox over{};
  if (const auto* a = std::get_if<AffineVelocityModel>(&model_->dynamics)) {
    if (model_->variation == ParameterVariation::kPerSample) {
      const IntervalVector3 v = a->velocity(u);
      for (std::size_t i = 0; i < 3; ++i) {
        const Interval next = position_[i] + dt * v[i];
        // tau * v for tau in [0, dt] lies between 0 and dt * v: the hull of both ends.
        over[i] = position_[i] | next;
        position_[i] = next;
      }
      return over;
    }
    // kConstant: w(t) = w_s + [alpha] U(t) + [beta] T(t).
    IntervalVector3 u_during{}, u_after{};
    for (std::size_t j = 0; j < 3; ++j) {
      u_during[j] = command_integral_[j] + sweep(dt, u[j]);
      u_after[j] = command_integral_[j] + dt * u[j];
    }
    const Interval t_during = elapsed_ + Interval(0.0, dt.ub());
    const Interval t_after = elapsed_ + dt;
    for (std::size_t i = 0; i < 3; ++i) {
      Interval during = a->beta[i] * t_during, after = a->beta[i] * t_after;
      for (std::size_t j = 0; j < 3; ++j) {
        if (a->diagonal && i != j) continue;
        during += a->alpha[i][j] * u_during[j];
        after += a->alpha[i][j] * u_after[j];
      }
      over[i] = start_[i] + during;
      position_[i] = start_[i] + after;
      // The end box is also a value of the sweep; keep both consistent.
      over[i] |= position_[i];
    }
    command_integral_ = u_after;
    elapsed_ = t_after;
    return over;
  }

  const LagVelocityModel& l = model_->lag();
  // The coefficients depend on dt and tau only: a closed-loop tube steps with the
  // same control period every tick, so they are computed once (the same values).
  if (!(lag_dt_.lb() == dt.lb() && lag_dt_.ub() == dt.ub())) {
    for (std::size_t i = 0; i < 3; ++i) lag_coefficients_[i] = lag_step_coefficients(dt, l.tau[i]);
    lag_dt_ = dt;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    over[i] = lag_axis_advance(dt, lag_coefficients_[i], l.k[i] * u[i], l.tau[i], l.beta_v[i], position_[i],
                               velocity_[i]);
  }
  return over;
}

namespace {

// lag_step_coefficients is a pure function of four doubles, called for every
// branch at every tick of every tube, and a log's steps take few distinct values
// (the control period with its jitter; tubes from neighbouring samples share all
// but one step): a direct-mapped memo, per thread, returns the same Intervals
// without the four exp enclosures (docs/monitor-speed.md: the drone model's
// closed loop spent a fifth of its time there).
struct CoefficientMemo {
  struct Entry {
    double key[4] = {0, 0, 0, 0};
    bool used = false;
    LagStepCoefficients value;
  };
  static constexpr std::size_t kSize = 512;
  Entry entries[kSize];
};

std::size_t memo_slot(const double (&key)[4]) noexcept {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (double d : key) {
    std::uint64_t b = 0;
    std::memcpy(&b, &d, sizeof b);
    h = (h ^ b) * 0xff51afd7ed558ccdULL;
    h ^= h >> 32;
  }
  return static_cast<std::size_t>(h % CoefficientMemo::kSize);
}

LagStepCoefficients compute_lag_step_coefficients(const Interval& dt, const Interval& tau) noexcept {
  LagStepCoefficients c;
  // e = exp(-dt/tau): decreasing in dt, increasing in tau.
  const Interval e_lo_arg = -(Interval(dt.ub()) / Interval(tau.lb()));
  const Interval e_hi_arg = -(Interval(dt.lb()) / Interval(tau.ub()));
  c.e = Interval(exp_enclosure(e_lo_arg).lb(), exp_enclosure(e_hi_arg).ub());
  // g = tau (1 - exp(-dt/tau)): increasing in tau and in dt.
  const Interval g_lo = Interval(tau.lb()) * (1.0 - exp_enclosure(-(Interval(dt.lb()) / tau.lb())));
  const Interval g_hi = Interval(tau.ub()) * (1.0 - exp_enclosure(-(Interval(dt.ub()) / tau.ub())));
  c.g = Interval(std::max(0.0, g_lo.lb()), g_hi.ub());
  // dt - g >= 0 (g <= dt since 1 - e^-x <= x); intersecting keeps the enclosure.
  c.rest = (dt - c.g) & Interval(0.0, dt.ub());
  return c;
}

}  // namespace

LagStepCoefficients lag_step_coefficients(const Interval& dt, const Interval& tau) noexcept {
  thread_local CoefficientMemo memo;
  const double key[4] = {dt.lb(), dt.ub(), tau.lb(), tau.ub()};
  CoefficientMemo::Entry& e = memo.entries[memo_slot(key)];
  // Compared bit for bit (0 and -0, or NaN, simply miss).
  if (e.used && std::memcmp(e.key, key, sizeof key) == 0) return e.value;
  e.value = compute_lag_step_coefficients(dt, tau);
  std::memcpy(e.key, key, sizeof key);
  e.used = true;
  return e.value;
}


Interval lag_axis_advance(const Interval& dt, const LagStepCoefficients& c, const Interval& ku, const Interval& tau,
                          const Interval& beta_v, Interval& w, Interval& v) noexcept {
  const Interval v_inf = ku + tau * beta_v;
  const Interval v0 = v;
  const Interval v1 = c.e * v0 + (1.0 - c.e) * v_inf;
  const Interval w1 = w + c.g * v0 + c.rest * v_inf;
  Interval over = w + sweep(dt, v0 | v1);
  over |= w1;
  w = w1;
  v = v1;
  return over;
}

Interval lag_axis_step(const Interval& dt, const Interval& ku, const Interval& tau, const Interval& beta_v,
                       Interval& w, Interval& v) noexcept {
  return lag_axis_advance(dt, lag_step_coefficients(dt, tau), ku, tau, beta_v, w, v);
}

void VelocityHistory::push(double t, const std::array<double, 3>& position, const IntervalVector3& command) noexcept {
  t_[head_] = t;
  p_[head_] = position;
  u_[head_] = command;
  head_ = (head_ + 1) % kCapacity;
  if (size_ < kCapacity) ++size_;
}

void VelocityHistory::widen_last_command(const IntervalVector3& command) noexcept {
  if (size_ == 0) return;
  IntervalVector3& u = u_[slot(0)];
  for (std::size_t i = 0; i < 3; ++i) u[i] |= command[i];
}

Interval lag_axis_velocity_enclosure(const VelocityHistory& h, std::size_t i, double sensor_box_m,
                                     const Interval& k, const Interval& tau, const Interval& beta_v, double v_max,
                                     int iterations, bool* contradicted) noexcept {
  // The window lengths (samples back): dense at the short end, where the optimum
  // dT ~ sqrt(4 r / a) lies for small sensor boxes.
  static constexpr std::array<std::size_t, 13> kBack{1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 40, 48, 64};
  const Interval a_priori(-v_max, v_max);
  const std::size_t n = h.size();
  if (n < 2) return a_priori;
  std::array<Interval, kBack.size()> V{}, U{}, fd{}, dT{};
  std::size_t windows = 0;
  for (std::size_t w = 0; w < kBack.size() && kBack[w] < n; ++w) windows = w + 1;
  const Interval r2 = 2.0 * Interval(sensor_box_m);
  // Per window: dT, the finite difference and the hull of the commands acting in
  // it (entry j back's command acts from t_j to t_{j-1}, so j = 1 .. m).
  Interval u_hull = Interval::empty();
  std::size_t filled = 1;
  for (std::size_t w = 0; w < windows; ++w) {
    const std::size_t m = kBack[w];
    for (; filled <= m; ++filled) u_hull |= h.command(filled, i);
    U[w] = u_hull;
    dT[w] = Interval(h.t(0)) - Interval(h.t(m));
    if (!(dT[w].lb() > 0.0)) return a_priori;  // times not increasing: nothing to learn
    fd[w] = (Interval(h.position(0, i)) - Interval(h.position(m, i))) / dT[w];
    V[w] = a_priori;
  }
  for (int it = 0; it < iterations; ++it) {
    for (std::size_t w = windows; w-- > 0;) {
      if (w + 1 < windows) V[w] &= V[w + 1];  // V[w + 1] already holds every longer window
      const double a = ((k * U[w] - V[w]) / tau + beta_v).mag();
      const Interval err = r2 / dT[w] + Interval(a) * dT[w] / 2.0;
      V[w] &= fd[w] + Interval(-err.ub(), err.ub());
      if (V[w].is_empty()) {
        if (contradicted != nullptr) *contradicted = true;
        return a_priori;
      }
    }
  }
  Interval out = a_priori;
  for (std::size_t w = 0; w < windows; ++w) out &= V[w];
  return out;
}

IntervalVector3 lag_velocity_enclosure(const VelocityHistory& h, double sensor_box_m, const LagVelocityModel& model,
                                       int iterations, bool* contradicted) {
  IntervalVector3 out{};
  for (std::size_t i = 0; i < 3; ++i) {
    out[i] = lag_axis_velocity_enclosure(h, i, sensor_box_m, model.k[i], model.tau[i], model.beta_v[i],
                                         model.v_max[i], iterations, contradicted);
  }
  return out;
}

IntervalVector3 rotate_command(const Interval& heading, const IntervalVector3& u) noexcept {
  if (heading.lb() == 0.0 && heading.ub() == 0.0) return u;
  // The heading is a model constant: its cos and sin enclosures, memoised per
  // thread for the last heading seen (the same Intervals, without two libm calls
  // and their outward steps at every tick).
  thread_local double last_lb = std::numeric_limits<double>::quiet_NaN(), last_ub = last_lb;
  thread_local Interval c_memo, s_memo;
  if (!(heading.lb() == last_lb && heading.ub() == last_ub) || std::signbit(heading.lb()) != std::signbit(last_lb)) {
    c_memo = cos(heading);
    s_memo = sin(heading);
    last_lb = heading.lb();
    last_ub = heading.ub();
  }
  const Interval c = c_memo, sn = s_memo;
  return {c * u[0] - sn * u[1], sn * u[0] + c * u[1], u[2]};
}

IntervalVector3 acting_command(const DelayLine& line, const LagVelocityModel& model, double t0, double t1) noexcept {
  const double a = (Interval(t0) - Interval(model.latency.ub())).lb();
  const double b = (Interval(t1) - Interval(model.latency.lb())).ub();
  return rotate_command(model.heading, line.acting(a, b, model.u_max));
}

std::vector<IntervalVector3> acting_commands(const FlightLog& log, const LagVelocityModel& model) {
  const std::size_t n = log.samples.size();
  std::vector<IntervalVector3> out(n);
  auto command = [&](std::size_t j) {
    const Vec3& u = log.samples[j].command;
    return IntervalVector3{Interval(u.x), Interval(u.y), Interval(u.z)};
  };
  if (!model.delayed()) {
    for (std::size_t k = 0; k < n; ++k) out[k] = command(k);
    return out;
  }
  const Interval unknown(-model.u_max, model.u_max);
  // j_lo: the command active at the window's start, found by a pointer that only
  // moves forward (the windows' starts increase with k).
  std::size_t j_lo = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t0 = log.samples[k].t;
    const double t1 = k + 1 < n ? log.samples[k + 1].t : t0;
    const double a = (Interval(t0) - Interval(model.latency.ub())).lb();  // rounded down
    const double b = (Interval(t1) - Interval(model.latency.lb())).ub();  // rounded up
    IntervalVector3 hull{Interval::empty(), Interval::empty(), Interval::empty()};
    if (a < log.samples.front().t) {
      hull = {unknown, unknown, unknown};
    } else {
      while (j_lo + 1 < n && log.samples[j_lo + 1].t <= a) ++j_lo;
    }
    for (std::size_t j = a < log.samples.front().t ? 0 : j_lo; j < n && log.samples[j].t <= b; ++j) {
      const IntervalVector3 u = command(j);
      for (std::size_t i = 0; i < 3; ++i) hull[i] |= u[i];
    }
    // b < t_0 (the whole window before the log): only the unknown commands.
    for (std::size_t i = 0; i < 3; ++i) {
      if (hull[i].is_empty()) hull[i] = unknown;
    }
    out[k] = rotate_command(model.heading, hull);
  }
  return out;
}

namespace {

// lag_initial_velocity's body: the history of samples s-64 .. s, each with the
// command command_of(j) acting from its time to the next sample's.
template <class CommandOf>
VelocityHistory history_at(const FlightLog& log, std::size_t s, CommandOf&& command_of) {
  VelocityHistory h;
  const std::size_t first = s >= VelocityHistory::kCapacity - 1 ? s - (VelocityHistory::kCapacity - 1) : 0;
  for (std::size_t j = first; j <= s; ++j) {
    const FlightSample& f = log.samples[j];
    h.push(f.t, {f.position.x, f.position.y, f.position.z}, command_of(j));
  }
  return h;
}

template <class CommandOf>
IntervalVector3 initial_velocity(const FlightLog& log, std::size_t s, double sensor_box_m,
                                 const LagVelocityModel& model, bool* contradicted, CommandOf&& command_of) {
  if (s >= log.samples.size()) {
    return {Interval(-model.v_max[0], model.v_max[0]), Interval(-model.v_max[1], model.v_max[1]),
            Interval(-model.v_max[2], model.v_max[2])};
  }
  return lag_velocity_enclosure(history_at(log, s, command_of), sensor_box_m, model, 4, contradicted);
}

}  // namespace

IntervalVector3 lag_initial_velocity(const FlightLog& log, const std::vector<IntervalVector3>& acting,
                                     std::size_t s, double sensor_box_m, const LagVelocityModel& model,
                                     bool* contradicted) {
  return initial_velocity(log, s, sensor_box_m, model, contradicted, [&](std::size_t j) { return acting[j]; });
}

VelocityHistory lag_velocity_history(const FlightLog& log, const std::vector<IntervalVector3>& acting, std::size_t s) {
  return history_at(log, s, [&](std::size_t j) { return acting[j]; });
}

IntervalVector3 lag_initial_velocity(const FlightLog& log, std::size_t s, double sensor_box_m,
                                     const LagVelocityModel& model, bool* contradicted) {
  if (model.delayed()) {
    return lag_initial_velocity(log, acting_commands(log, model), s, sensor_box_m, model, contradicted);
  }
  return initial_velocity(log, s, sensor_box_m, model, contradicted, [&](std::size_t j) {
    const Vec3& u = log.samples[j].command;
    return IntervalVector3{Interval(u.x), Interval(u.y), Interval(u.z)};
  });
}

}  // namespace tubewatch
