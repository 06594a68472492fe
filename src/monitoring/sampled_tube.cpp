// Sampled closed-loop flights of the drone model (the method is in sampled_tube.hpp).
#include "tubewatch/monitoring/sampled_tube.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "tubewatch/control/pi_controller.hpp"
#include "tubewatch/control/waypoint_tracker.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/models/acting_commands.hpp"
#include "tubewatch/models/velocity_contractor.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"

namespace tubewatch {
namespace {

// A value of x: a bound or uniform inside, 1/3 each.
double draw(const Interval& x, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> which(0, 2);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  switch (which(rng)) {
    case 0: return x.lb();
    case 1: return x.ub();
    default: return x.lb() + (x.ub() - x.lb()) * u01(rng);
  }
}

struct Sent {
  double t;
  Vec3 u;
};

// One flight's choices and state. The latency and the disturbance are drawn per
// segment: one segment for the whole tube (redraw_s = 0), else a new draw every
// redraw_s seconds from the tube's start (segment j covers [t0 + j redraw_s,
// t0 + (j + 1) redraw_s)); k, tau and psi are the airframe's, one per flight.
struct Flight {
  std::array<double, 3> k{}, tau{};
  double c = 1.0, s = 0.0;
  double t0 = 0.0, redraw_s = 0.0;
  std::vector<double> latency;
  std::vector<std::array<double, 3>> d;
  std::array<double, 3> w{}, v{};

  std::size_t segment(double t) const {
    if (!(redraw_s > 0.0) || latency.size() == 1) return 0;
    const double j = std::floor((t - t0) / redraw_s);
    if (!(j > 0.0)) return 0;
    return std::min(latency.size() - 1, static_cast<std::size_t>(j));
  }
};

// The command acting at time t: the last one sent at or before t - L(t) (the first
// one before it), turned by R(psi). With L(t) changing, t - L(t) may move back: the
// acting command is then an earlier one again, which the model allows (any command
// in force at some time of t - [L]).
std::array<double, 3> acting_at(const std::vector<Sent>& sent, const Flight& f, double t) {
  const double q = t - f.latency[f.segment(t)];
  Vec3 a = sent.front().u;
  for (std::size_t j = sent.size(); j-- > 0;) {
    if (sent[j].t <= q) {
      a = sent[j].u;
      break;
    }
  }
  return {f.c * a.x - f.s * a.y, f.s * a.x + f.c * a.y, a.z};
}

// Advances the flight from t0 to t1 (> t0) under the sent commands: closed form
// between the times the forcing may change (a command taking effect, sent t + L
// for each latency drawn, and a segment's start). Extra cuts only split a piece
// whose forcing is constant.
void fly(Flight& f, const std::vector<Sent>& sent, double t0, double t1) {
  std::vector<double> cuts{t0};
  const std::size_t seg0 = f.segment(t0), seg1 = f.segment(t1);
  for (std::size_t j = seg0; j <= seg1; ++j) {
    const double b = f.t0 + static_cast<double>(j) * f.redraw_s;
    if (j > 0 && b > t0 && b < t1) cuts.push_back(b);
    for (const Sent& c : sent) {
      const double e = c.t + f.latency[j];
      if (e > t0 && e < t1) cuts.push_back(e);
    }
  }
  cuts.push_back(t1);
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
    const double h = cuts[p + 1] - cuts[p];
    if (!(h > 0.0)) continue;
    const double mid = 0.5 * (cuts[p] + cuts[p + 1]);
    const auto a = acting_at(sent, f, mid);
    const std::array<double, 3>& d = f.d[f.segment(mid)];
    for (std::size_t i = 0; i < 3; ++i) {
      const double vs = f.k[i] * a[i] + f.tau[i] * d[i];
      const double one_minus_e = -std::expm1(-h / f.tau[i]);
      const double dv = f.v[i] - vs;
      f.w[i] += vs * h + dv * f.tau[i] * one_minus_e;
      f.v[i] = vs + dv * (1.0 - one_minus_e);
    }
  }
}

// What every tube of a log shares: the route and the log's acting commands.
struct LogContext {
  ClosedLoopRoute route;
  std::vector<IntervalVector3> acting;
};

LogContext log_context(const FlightLog& log, const UncertainModel& model, const MonitorSettings& settings) {
  if (!model.is_lag()) throw SettingError("sampled tubes: only the lag (drone) model is sampled");
  if (settings.closed_loop.ki != 0.0) throw SettingError("sampled tubes: ki must be 0 (the monitor's default)");
  const LagVelocityModel& l = model.lag();
  return {closed_loop_route(log, settings), l.delayed() ? acting_commands(log, l) : std::vector<IntervalVector3>{}};
}

SampledTube sample_tube(const FlightLog& log, const UncertainModel& model, const MonitorSettings& settings,
                        const LogContext& ctx, std::size_t s, std::size_t end_sample,
                        const SampledTubeSettings& sampling) {
  const std::size_t flights = sampling.flights;
  const double redraw_s = sampling.redraw_s;
  if (flights == 0) throw SettingError("sampled tubes: flights must be at least 1");
  if (!(redraw_s >= 0.0) || !std::isfinite(redraw_s)) {
    throw SettingError("sampled tubes: the redraw period must be finite and >= 0 s");
  }
  if (!(s < end_sample && end_sample < log.samples.size())) throw SettingError("sampled tubes: bad tube range");
  const LagVelocityModel& l = model.lag();
  const ClosedLoopRoute& route = ctx.route;
  const std::vector<IntervalVector3>& acting = ctx.acting;
  const double r = settings.sensor_box_m;
  const IntervalVector3 v0 = acting.empty() ? lag_initial_velocity(log, s, r, l)
                                            : lag_initial_velocity(log, acting, s, r, l);
  const TrackerState tracker0 = closed_loop_tracker_at(route, log, s);
  const double period = settings.closed_loop.control_rate_hz > 0.0 ? 1.0 / settings.closed_loop.control_rate_hz : 0.0;
  const double t_start = log.samples[s].t, t_end = log.samples[end_sample].t;
  const std::size_t segments =
      redraw_s > 0.0 ? static_cast<std::size_t>(std::ceil((t_end - t_start) / redraw_s)) + 1 : 1;

  // The log's commands up to the tube's start, from the last one sent at or before
  // t_s - L_hi (less 1 ms for rounding): for every t >= t_s and L <= L_hi the
  // command in force at t - L is that one or a later one, and none before it
  // takes effect inside the tube.
  std::size_t first = 0;
  for (std::size_t j = s + 1; j-- > 0;) {
    if (log.samples[j].t <= t_start - l.latency.ub() - 1e-3) {
      first = j;
      break;
    }
  }
  std::vector<Sent> history;
  for (std::size_t j = first; j <= s; ++j) history.push_back({log.samples[j].t, log.samples[j].command});

  SampledTube out;
  out.start_sample = s;
  for (std::size_t j = s + 1; j <= end_sample; ++j) out.samples.push_back(j);
  out.hull.assign(out.samples.size(), PositionBox{Interval::empty(), Interval::empty(), Interval::empty()});

  std::mt19937_64 rng(sampling.seed ^ (0x9e3779b97f4a7c15ULL * (s + 1)));
  std::uniform_real_distribution<double> noise(-r, r);
  std::uniform_int_distribution<int> coin(0, 1);
  std::vector<Sent> sent;
  for (std::size_t n = 0; n < flights; ++n) {
    Flight f;
    f.t0 = t_start;
    f.redraw_s = redraw_s;
    f.latency.assign(segments, 0.0);
    f.d.assign(segments, std::array<double, 3>{});
    for (std::size_t i = 0; i < 3; ++i) {
      f.k[i] = draw(l.k[i], rng);
      f.tau[i] = draw(l.tau[i], rng);
      f.d[0][i] = draw(l.beta_v[i], rng);
    }
    f.latency[0] = draw(l.latency, rng);
    const double psi = draw(l.heading, rng);
    f.c = std::cos(psi);
    f.s = std::sin(psi);
    // The later segments' draws come after the first's, so redraw_s = 0 draws
    // exactly what the constant flights always drew.
    for (std::size_t j = 1; j < segments; ++j) {
      for (std::size_t i = 0; i < 3; ++i) f.d[j][i] = draw(l.beta_v[i], rng);
      f.latency[j] = draw(l.latency, rng);
    }
    const Vec3 p = log.samples[s].position;
    for (std::size_t i = 0; i < 3; ++i) {
      f.w[i] = draw(Interval(p[static_cast<int>(i)]).inflate(r), rng);
      f.v[i] = draw(v0[i], rng);
    }
    sent = history;
    TrackerState tracker = tracker0;
    double t = t_start;
    std::size_t next = 0, tick = 0;
    bool first = true;
    while (next < out.samples.size()) {
      // The control period, as closed_loop_tubes cuts it.
      double t_next = log.samples[out.samples[next]].t;
      if (period > 0.0) {
        ++tick;
        t_next = std::min(t_end, t_start + static_cast<double>(tick) * period);
        if (!(t_next > t)) t_next = log.samples[out.samples[next]].t;
      }
      if (!first) {
        const Vec3 measured{f.w[0] + noise(rng), f.w[1] + noise(rng), f.w[2] + noise(rng)};
        if (!tracker.finished && reaches(route.path, route.pi, tracker, measured)) {
          tracker = advance(route.path, route.pi, tracker);
        }
        Vec3 u{};
        if (tracker.finished) {
          const double sat = route.pi.saturation;
          u = {coin(rng) ? sat : -sat, coin(rng) ? sat : -sat, coin(rng) ? sat : -sat};
        } else {
          const auto step = pi_step<double>(route.pi, PiState<double>{}, {measured.x, measured.y, measured.z},
                                            tracker.target);
          u = {step.command[0], step.command[1], step.command[2]};
        }
        sent.push_back({t, u});
      }
      first = false;
      // The compared samples inside this period, then its end.
      while (next < out.samples.size() && log.samples[out.samples[next]].t <= t_next) {
        const double ts = log.samples[out.samples[next]].t;
        if (ts > t) fly(f, sent, t, ts), t = ts;
        PositionBox& h = out.hull[next];
        for (std::size_t i = 0; i < 3; ++i) h[i] = h[i] | Interval(f.w[i]);
        ++next;
      }
      if (t_next > t) fly(f, sent, t, t_next), t = t_next;
    }
  }
  return out;
}

}  // namespace

SampledTube sample_closed_loop_tube(const FlightLog& log, const UncertainModel& model, const MonitorSettings& settings,
                                    std::size_t s, std::size_t end_sample, std::size_t flights, std::uint64_t seed,
                                    double redraw_s) {
  return sample_tube(log, model, settings, log_context(log, model, settings), s, end_sample, {flights, seed, redraw_s});
}

TubeTightness measure_tightness(const FlightLog& log, const UncertainModel& model, const MonitorSettings& settings,
                                const std::vector<MonitoredTube>& tubes, const SampledTubeSettings& sampling) {
  TubeTightness out;
  const LogContext ctx = log_context(log, model, settings);
  double tube_sum = 0.0, sampled_sum = 0.0;
  for (const MonitoredTube& tube : tubes) {
    if (tube.model_contradicted || tube.comparisons.empty()) continue;
    const SampledTube st =
        sample_tube(log, model, settings, ctx, tube.start_sample, tube.end_sample, sampling);
    ++out.tubes;
    std::size_t step = 0;
    for (const Comparison& c : tube.comparisons) {
      const std::size_t k = c.sample - st.start_sample - 1;
      if (k >= st.hull.size()) continue;
      ++out.comparisons;
      tube_sum += c.box_width_m;
      sampled_sum += largest_side(st.hull[k]);
      if (tube.steps.empty()) continue;
      // The tube's box at this sample: the step's end box when the sample ends
      // it, else the box over the step (as the comparison used).
      while (step < tube.steps.size() && tube.steps[step].t1 < c.t) ++step;
      if (step == tube.steps.size()) continue;
      const PositionStep& ps = tube.steps[step];
      const PositionBox& box = ps.t1 == c.t ? ps.at_end : ps.over_step;
      ++out.checked;
      if (!box_inside(st.hull[k], box)) ++out.escapes;
    }
  }
  if (out.comparisons > 0) {
    out.tube_mean_width_m = tube_sum / static_cast<double>(out.comparisons);
    out.sampled_mean_width_m = sampled_sum / static_cast<double>(out.comparisons);
  }
  return out;
}

}  // namespace tubewatch
