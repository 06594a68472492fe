// The lag model's velocity contractor (the proof is in velocity_contractor.hpp).
#include "tubewatch/models/velocity_contractor.hpp"

#include <algorithm>
#include <cmath>

#include "tubewatch/arithmetic/fma_clones.hpp"
#include "tubewatch/models/acting_commands.hpp"

namespace tubewatch {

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

// FMA clones (arithmetic/fma_clones.hpp), on the definition only (see model_flow.cpp).
TUBEWATCH_FMA_CLONES Interval lag_axis_velocity_enclosure(const VelocityHistory& h, std::size_t i, double sensor_box_m,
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
