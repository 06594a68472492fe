// The commands a drone feels under the model's latency and heading (acting_commands.hpp).
#include "tubewatch/models/acting_commands.hpp"

#include <cmath>
#include <limits>

#include "tubewatch/arithmetic/fma_clones.hpp"
#include "tubewatch/arithmetic/interval_elementary.hpp"

namespace tubewatch {

// FMA clones (arithmetic/fma_clones.hpp), on the definitions only (see model_flow.cpp).
TUBEWATCH_FMA_CLONES IntervalVector3 rotate_command(const Interval& heading, const IntervalVector3& u) noexcept {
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

TUBEWATCH_FMA_CLONES IntervalVector3 acting_command(const DelayLine& line, const LagVelocityModel& model, double t0,
                                                    double t1) noexcept {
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
}  // namespace tubewatch
