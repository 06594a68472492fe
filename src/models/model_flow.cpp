// The model's flow over one step (the enclosures are derived in model_flow.hpp).
#include "tubewatch/models/model_flow.hpp"

#include "tubewatch/arithmetic/fma_clones.hpp"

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

void OpenLoopPropagator::restrict_position(const PositionBox& box) noexcept {
  for (std::size_t i = 0; i < 3; ++i) position_[i] &= box[i];
}

void OpenLoopPropagator::restrict_velocity(const IntervalVector3& box) noexcept {
  if (!std::holds_alternative<LagVelocityModel>(model_->dynamics)) return;
  for (std::size_t i = 0; i < 3; ++i) velocity_[i] &= box[i];
}

PositionBox OpenLoopPropagator::step(const Interval& dt, const std::array<double, 3>& u) {
  return step(dt, IntervalVector3{Interval(u[0]), Interval(u[1]), Interval(u[2])});
}

// FMA clones (arithmetic/fma_clones.hpp) on the definition only: GCC gives the
// clones internal linkage, so other files call the exported dispatcher.
TUBEWATCH_FMA_CLONES PositionBox OpenLoopPropagator::step(const Interval& dt, const IntervalVector3& u) {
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


TUBEWATCH_FMA_CLONES Interval lag_axis_advance(const Interval& dt, const LagStepCoefficients& c, const Interval& ku,
                                               const Interval& tau,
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


}  // namespace tubewatch
