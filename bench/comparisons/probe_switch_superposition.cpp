// A probe of an idea for issue 12 (the closed loop under way point switching), not
// the product: plain doubles, no outward rounding, a point airframe. It asks
// whether representing a way point switch by its TIME, instead of by copies of the
// set (zonotope_closed_loop.hpp's branches), keeps the closed-loop tube bounded.
//
// The loop (the drone model of examples/models/tello-u2is-drone.yaml with k, tau,
// heading and latency at their intervals' midpoints, the latency a whole number D
// of control periods; the disturbance and the sensor box as in the file and the
// flag): v' = (k R(psi) u(t - D dt) - v) / tau + d, w' = v, u = clamp(kp (T - w - n)).
// Without saturation it is linear, so a flight whose target steps by dT_i at tick
// j_i is the flight that never switches (target T0 for ever) plus the sum of the
// closed-loop step responses R(t - j_i) dT_i. The probe keeps
//   * the flight that never switches as one affine form over symbols (start box,
//     start velocity, per tick the noise, the disturbance and the saturation
//     residual clamp(x) - x over the command's range, a bounded input);
//   * per switch i the set {R(t - j) dT_i : j a possible switch tick}, either
//       independent   its hull over the tick range [lo_i, hi_i] of the box tests
//                     (some flight may switch / every flight has switched, on the
//                     flights that have not made switch i: the base plus the
//                     earlier switches' sets), uncorrelated with the rest; or
//       correlated    with j_i itself an affine form of the same symbols: the
//                     guard crossing linearised at the centre flight's crossing,
//                     j = tau_hat + n.delta / s + rho eta_i (n the sphere's normal,
//                     s the approach per tick, rho the first tick inside, the
//                     noise, the lateral curvature, the velocity spread and the
//                     remainders), R(t - j) then enclosed over the range's integer
//                     ticks by a secant through the ends and a remainder.
// Tubes start every 97 samples of the log (first second dropped), as the earlier
// probes did; each is compared, at every tick, with sampled flights of the same
// discrete model (start in the box, constant disturbance at a bound or uniform,
// 1/3 each, noise per tick). It reports the side of the tube's box at the horizon
// (mean over the axes), the sampled flights' spread there, and the sampled states
// outside the tube (a failed probe, not a failed product: it is not sound
// arithmetic, and the correlated variant's rho is an estimate).
//
//   tubewatch_probe_switching [--log FILE] [--horizon S] [--sensor-box R]
//       [--velocity-box V] [--disturbance-scale F] [--flights N] [--seed N] [--correlated] [--verbose]
// docs/identification.md, "Switch times instead of copies", has the figures.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "tubewatch/control/waypoint_tracker.hpp"
#include "tubewatch/identification/identify.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/monitor.hpp"

namespace {

using namespace tubewatch;

// c + sum_g coef[g] eps_g over the probe's symbols (plain doubles).
struct Form {
  double c = 0.0;
  std::vector<double> coef;
  double radius() const {
    double s = 0.0;
    for (double x : coef) s += std::fabs(x);
    return s;
  }
  void add(double a, const Form& x) {  // this += a x
    c += a * x.c;
    if (coef.size() < x.coef.size()) coef.resize(x.coef.size(), 0.0);
    for (std::size_t g = 0; g < x.coef.size(); ++g) coef[g] += a * x.coef[g];
  }
  void set(std::size_t g, double value) {
    if (coef.size() <= g) coef.resize(g + 1, 0.0);
    coef[g] = value;
  }
};
Form times(double a, const Form& x) {
  Form y;
  y.add(a, x);
  return y;
}

struct Settings {
  std::string log = std::string(TUBEWATCH_SOURCE_DIR) + "/../shared/data/tello-u2is/command.txt";
  double horizon = 3.0, r = 0.005, vr = 0.05;
  double disturbance_scale = 1.0;  // the model's [d] radius times this (0: none)
  int flights = 30;
  unsigned long long seed = 1;
  bool correlated = false, verbose = false;
};

// The point airframe and the discrete loop.
struct Loop {
  double k[3], tau[3], dmid[3], drad[3], e[3], g[3];
  double cps = 1.0, sps = 0.0, dt = 0.01, kp = 1.8, sat = 0.8;
  int D = 0;
  void rotate(const double* a, double* out) const {
    out[0] = cps * a[0] - sps * a[1];
    out[1] = sps * a[0] + cps * a[1];
    out[2] = a[2];
  }
  // One tick of the exact solution with a constant acting command (rotated) act.
  void step(int ax, double act, double d, double& w, double& v) const {
    const double F = k[ax] * act + tau[ax] * d;
    const double v1 = e[ax] * v + (1 - e[ax]) * F;
    w = w + g[ax] * v + (dt - g[ax]) * F;
    v = v1;
  }
};

// Step responses to a unit target step on axis q at age 0 from rest: position,
// velocity and command, [age][q][axis].
struct Responses {
  std::vector<std::array<std::array<double, 3>, 3>> w, v, u;
  // R(a) dT on one axis, 0 before age 0, piecewise linear between ticks.
  double at(const std::vector<std::array<std::array<double, 3>, 3>>& R, double a, const Vec3& dT, int ax) const {
    auto one = [&](long ia) {
      if (ia < 0) return 0.0;
      ia = std::min<long>(ia, static_cast<long>(R.size()) - 1);
      double s = 0.0;
      for (int q = 0; q < 3; ++q) s += R[static_cast<std::size_t>(ia)][static_cast<std::size_t>(q)][static_cast<std::size_t>(ax)] * dT[q];
      return s;
    };
    const long i0 = static_cast<long>(std::floor(a));
    const double f = a - static_cast<double>(i0);
    return one(i0) + f * (one(i0 + 1) - one(i0));
  }
};

Responses step_responses(const Loop& L, int ages) {
  Responses R;
  R.w.resize(static_cast<std::size_t>(ages));
  R.v = R.w;
  R.u = R.w;
  for (int q = 0; q < 3; ++q) {
    double w[3] = {0, 0, 0}, v[3] = {0, 0, 0};
    std::vector<std::array<double, 3>> sent;
    for (int a = 0; a < ages; ++a) {
      std::array<double, 3> u{};
      for (int i = 0; i < 3; ++i) u[static_cast<std::size_t>(i)] = L.kp * ((i == q ? 1.0 : 0.0) - w[i]);
      for (int i = 0; i < 3; ++i) {
        const auto A = static_cast<std::size_t>(a), Q = static_cast<std::size_t>(q), I = static_cast<std::size_t>(i);
        R.w[A][Q][I] = w[i];
        R.v[A][Q][I] = v[i];
        R.u[A][Q][I] = u[I];
      }
      sent.push_back(u);
      double act[3] = {0, 0, 0};
      if (a - L.D >= 0) L.rotate(sent[static_cast<std::size_t>(a - L.D)].data(), act);
      for (int i = 0; i < 3; ++i) L.step(i, act[i], 0.0, w[i], v[i]);
    }
  }
  return R;
}

struct Switch {
  Vec3 dT;
  double margin = 0.0;   // of the target left at this switch
  bool finished = false;  // the switch ends the flight (the goal)
  // independent: the box tests' ticks (-1: not yet)
  int lo = -1, hi = -1;
  // correlated: set at the centre's crossing
  bool set = false;
  double tau_hat = 0.0, jlo = 0.0, jhi = 0.0;
  Form J;  // j - tau_hat
};

struct TubeResult {
  double end_side = 0.0, sampled_side = 0.0, mean_side = 0.0;
  long outside = 0, checks = 0;
  bool usable = false;  // the horizon reached without the goal
  bool lost = false;
  bool goal = false;       // stopped where the goal may be reached
  int last_tick = 0;
  double last_side = 0.0;  // the side at the last tick computed
};

TubeResult run_tube(const Settings& cfg, const Loop& L, const Responses& R, const FlightLog& log,
                    const ClosedLoopRoute& route, std::size_t s, std::mt19937_64& rng) {
  const auto& S = log.samples;
  const int n = static_cast<int>(cfg.horizon / L.dt);
  const TrackerState tr0 = closed_loop_tracker_at(route, log, s);
  std::vector<TrackerState> stage{tr0};
  for (int i = 0; i < 80 && !stage.back().finished; ++i) stage.push_back(advance(route.path, route.pi, stage.back()));
  std::vector<Switch> sw(stage.size() - 1);
  for (std::size_t i = 0; i < sw.size(); ++i) {
    sw[i].dT = stage[i + 1].target - stage[i].target;
    sw[i].margin = target_margin(route.path, route.pi, stage[i]);
    sw[i].finished = stage[i + 1].finished;
  }
  std::size_t symbols = 0;
  Form w[3], v[3];
  double v_fd[3];
  for (int ax = 0; ax < 3; ++ax) {
    w[ax].c = S[s].position[ax];
    w[ax].set(symbols++, cfg.r);
    v_fd[ax] = (S[s].position[ax] - S[s - 3].position[ax]) / (S[s].t - S[s - 3].t);
    v[ax].c = v_fd[ax];
    v[ax].set(symbols++, cfg.vr);
  }
  std::vector<std::array<Form, 3>> sent;
  std::vector<std::array<double, 6>> box(static_cast<std::size_t>(n));
  TubeResult out;
  double prev_d = -1.0;
  int ticks = 0;
  bool goal = false;
  for (int t = 0; t < n && !goal; ++t) {
    // The switch sets at tick t, added in order; stage_box[i]: the flights that
    // have not made switch i (base + the switches before i).
    Form W[3], V[3];
    double remW[3] = {0, 0, 0}, remV[3] = {0, 0, 0};
    for (int ax = 0; ax < 3; ++ax) {
      W[ax] = w[ax];
      V[ax] = v[ax];
    }
    std::vector<std::array<double, 6>> stage_box(sw.size() + 1);
    auto record = [&](std::size_t i) {
      for (int ax = 0; ax < 3; ++ax) {
        const double rr = W[ax].radius() + remW[ax];
        stage_box[i][static_cast<std::size_t>(2 * ax)] = W[ax].c - rr;
        stage_box[i][static_cast<std::size_t>(2 * ax + 1)] = W[ax].c + rr;
      }
    };
    std::size_t first_unset = sw.size();
    for (std::size_t i = 0; i < sw.size(); ++i) {
      record(i);
      Switch& p = sw[i];
      if (cfg.correlated) {
        if (!p.set) {
          first_unset = i;
          break;
        }
        const int jl = static_cast<int>(std::floor(p.jlo)), jh = static_cast<int>(std::ceil(p.jhi));
        for (int ax = 0; ax < 3; ++ax) {
          for (int which = 0; which < 2; ++which) {
            const auto& Rx = which == 0 ? R.w : R.v;
            const double yl = R.at(Rx, t - jl, p.dT, ax), yh = R.at(Rx, t - jh, p.dT, ax);
            const double slope = jh > jl ? (yh - yl) / (jh - jl) : 0.0;
            double zmin = 1e300, zmax = -1e300;
            for (int j = jl; j <= jh; ++j) {
              const double z = R.at(Rx, t - j, p.dT, ax) - slope * (j - p.tau_hat);
              zmin = std::min(zmin, z);
              zmax = std::max(zmax, z);
            }
            Form& X = which == 0 ? W[ax] : V[ax];
            X.c += 0.5 * (zmin + zmax);
            X.add(slope, p.J);
            (which == 0 ? remW : remV)[ax] += 0.5 * (zmax - zmin);
          }
        }
      } else {
        if (p.lo < 0 || p.lo > t) continue;
        const bool all = p.hi >= 0 && p.hi <= t;
        const int jmax = all ? p.hi : t;
        for (int ax = 0; ax < 3; ++ax) {
          for (int which = 0; which < 2; ++which) {
            const auto& Rx = which == 0 ? R.w : R.v;
            double lo = all ? 1e300 : 0.0, hi = all ? -1e300 : 0.0;
            for (int j = p.lo; j <= jmax; ++j) {
              const double y = R.at(Rx, t - j, p.dT, ax);
              lo = std::min(lo, y);
              hi = std::max(hi, y);
            }
            (which == 0 ? W : V)[ax].c += 0.5 * (lo + hi);
            (which == 0 ? remW : remV)[ax] += 0.5 * (hi - lo);
          }
        }
      }
    }
    record(sw.size());
    const std::size_t last = cfg.correlated ? first_unset : sw.size();
    for (int ax = 0; ax < 3; ++ax) {
      box[static_cast<std::size_t>(t)][static_cast<std::size_t>(2 * ax)] = stage_box[last][static_cast<std::size_t>(2 * ax)];
      box[static_cast<std::size_t>(t)][static_cast<std::size_t>(2 * ax + 1)] = stage_box[last][static_cast<std::size_t>(2 * ax + 1)];
    }
    const auto& B = box[static_cast<std::size_t>(t)];
    const double side = ((B[1] - B[0]) + (B[3] - B[2]) + (B[5] - B[4])) / 3.0;
    out.mean_side += side;
    ++ticks;
    out.last_tick = t;
    out.last_side = side;
    // Switch decisions.
    auto distance_bounds = [&](const std::array<double, 6>& b, const Vec3& T, double* mig, double* mag) {
      double g2 = 0.0, m2 = 0.0;
      for (int ax = 0; ax < 3; ++ax) {
        const double a = b[static_cast<std::size_t>(2 * ax)] - cfg.r - T[ax], c = b[static_cast<std::size_t>(2 * ax + 1)] + cfg.r - T[ax];
        const double gm = (a <= 0 && c >= 0) ? 0.0 : std::min(std::fabs(a), std::fabs(c));
        const double mm = std::max(std::fabs(a), std::fabs(c));
        g2 += gm * gm;
        m2 += mm * mm;
      }
      *mig = std::sqrt(g2);
      *mag = std::sqrt(m2);
    };
    if (!cfg.correlated) {
      for (std::size_t i = 0; i < sw.size(); ++i) {
        Switch& p = sw[i];
        double mig = 0.0, mag = 0.0;
        distance_bounds(stage_box[i], stage[i].target, &mig, &mag);
        const bool before_possible = i == 0 || (sw[i - 1].lo >= 0 && sw[i - 1].lo < t);
        const bool before_certain = i == 0 || (sw[i - 1].hi >= 0 && sw[i - 1].hi < t);
        if (p.lo < 0 && before_possible && mig < p.margin) {
          p.lo = t;
          if (p.finished) goal = true;
        }
        if (p.lo >= 0 && p.hi < 0 && before_certain && mag < p.margin) p.hi = t;
      }
    } else if (first_unset < sw.size()) {
      Switch& p = sw[first_unset];
      const Vec3 T = stage[first_unset].target;
      if (p.lo < 0) {
        double mig = 0.0, mag = 0.0;
        distance_bounds(stage_box[first_unset], T, &mig, &mag);
        if (mig < p.margin) p.lo = t;  // the earliest switch, for the commands
      }
      double d2 = 0.0;
      for (int ax = 0; ax < 3; ++ax) d2 += (W[ax].c - T[ax]) * (W[ax].c - T[ax]);
      const double d = std::sqrt(d2);
      if (d < p.margin && prev_d >= p.margin) {
        const double sp = prev_d - d;
        double nh[3];
        for (int ax = 0; ax < 3; ++ax) nh[ax] = (W[ax].c - T[ax]) / d;
        Form along, vel_along;
        double rem_along = 0.0, remv_along = 0.0;
        p.J = Form{};
        for (int ax = 0; ax < 3; ++ax) {
          Form dl = W[ax], dv = V[ax];
          dl.c = 0.0;
          dv.c = 0.0;
          p.J.add(nh[ax] / sp, dl);
          along.add(nh[ax], dl);
          vel_along.add(nh[ax], dv);
          rem_along += std::fabs(nh[ax]) * remW[ax];
          remv_along += std::fabs(nh[ax]) * remV[ax];
        }
        double lat2 = 0.0;
        for (int ax = 0; ax < 3; ++ax) {
          Form dl = W[ax];
          dl.c = 0.0;
          dl.add(-nh[ax], along);
          const double rr = dl.radius() + remW[ax];
          lat2 += rr * rr;
        }
        const double A = along.radius() + rem_along;
        const double q = (vel_along.radius() + remv_along) * L.dt / sp;
        const double qq = std::min(q, 0.95);
        // j - tau_hat = (n.delta + n.dv (j - t)) / (s - ...): the linear part
        // n.delta / s; the rest |A / s| q / (1 - q) + q / (1 - q); the lateral
        // second order |delta_perp|^2 / (2 (m - A)) / s; the first tick inside;
        // the noise |n . noise| <= sqrt(3) r; the remainders along n.
        const double rho = 1.0 + std::sqrt(3.0) * cfg.r / sp + lat2 / (2.0 * std::max(1e-3, p.margin - A)) / sp +
                           (A / sp + 1.0) * qq / (1.0 - qq) + rem_along / sp;
        p.tau_hat = (t - 1) + (prev_d - p.margin) / sp;
        p.J.set(symbols++, rho);
        p.jlo = p.tau_hat - p.J.radius();
        p.jhi = p.tau_hat + p.J.radius();
        p.set = true;
        if (p.finished) goal = true;
        if (cfg.verbose)
          std::printf("    tick %d: switch %zu at %.1f +- %.1f ticks (rho %.1f%s)\n", t, first_unset, p.tau_hat,
                      p.J.radius(), rho, q >= 0.95 ? ", velocity spread too large" : "");
        prev_d = -1.0;
      } else {
        prev_d = d;
      }
    }
    if (goal) break;
    // The command of the flight that never switches, and the whole command's range
    // (the switches' commands as hulls): the saturation residual.
    std::array<Form, 3> u;
    for (int ax = 0; ax < 3; ++ax) {
      u[static_cast<std::size_t>(ax)] = times(-L.kp, w[ax]);
      Form& c = u[static_cast<std::size_t>(ax)];
      c.c += L.kp * tr0.target[ax];
      c.set(symbols++, L.kp * cfg.r);
      double lo = c.c - c.radius(), hi = c.c + c.radius();
      for (const Switch& p : sw) {
        int jl = 0, jh = 0;
        if (cfg.correlated && p.set) {
          jl = static_cast<int>(std::floor(p.jlo));
          jh = static_cast<int>(std::ceil(p.jhi));
        } else if (p.lo >= 0) {
          jl = p.lo;
          jh = (!cfg.correlated && p.hi >= 0) ? p.hi : t + 1;
        } else {
          continue;
        }
        double a_lo = 1e300, a_hi = -1e300;
        for (int j = jl; j <= jh; ++j) {
          double y = 0.0;
          if (t - j >= 0) {
            const auto A = static_cast<std::size_t>(std::min<long>(t - j, static_cast<long>(R.u.size()) - 1));
            for (int q = 0; q < 3; ++q) y += R.u[A][static_cast<std::size_t>(q)][static_cast<std::size_t>(ax)] * p.dT[q];
          }
          a_lo = std::min(a_lo, y);
          a_hi = std::max(a_hi, y);
        }
        lo += a_lo;
        hi += a_hi;
      }
      const double rlo = hi > L.sat ? -(hi - L.sat) : 0.0, rhi = lo < -L.sat ? (-L.sat - lo) : 0.0;
      if (rlo < 0.0 || rhi > 0.0) {
        c.c += 0.5 * (rlo + rhi);
        c.set(symbols++, 0.5 * (rhi - rlo));
      }
    }
    sent.push_back(u);
    Form act[3];
    if (t - L.D >= 0) {
      const auto& a = sent[static_cast<std::size_t>(t - L.D)];
      act[0] = times(L.cps, a[0]);
      act[0].add(-L.sps, a[1]);
      act[1] = times(L.sps, a[0]);
      act[1].add(L.cps, a[1]);
      act[2] = a[2];
    } else {
      const auto& c = S[s + static_cast<std::size_t>(t) - static_cast<std::size_t>(L.D)].command;
      const double raw[3] = {c[0], c[1], c[2]};
      double o[3];
      L.rotate(raw, o);
      for (int ax = 0; ax < 3; ++ax) act[ax].c = o[ax];
    }
    for (int ax = 0; ax < 3; ++ax) {
      Form F = times(L.k[ax], act[ax]);
      F.c += L.tau[ax] * L.dmid[ax];
      F.set(symbols++, L.tau[ax] * L.drad[ax]);
      Form v1 = times(L.e[ax], v[ax]);
      v1.add(1 - L.e[ax], F);
      Form w1 = w[ax];
      w1.add(L.g[ax], v[ax]);
      w1.add(L.dt - L.g[ax], F);
      w[ax] = w1;
      v[ax] = v1;
    }
    if (!std::isfinite(side) || side > 50.0) {
      out.lost = true;
      break;
    }
  }
  out.goal = goal;
  out.usable = !goal && !out.lost;
  if (!out.usable) return out;
  out.mean_side /= ticks;
  const auto& E = box[static_cast<std::size_t>(n - 1)];
  out.end_side = ((E[1] - E[0]) + (E[3] - E[2]) + (E[5] - E[4])) / 3.0;
  // Sampled flights of the same discrete loop, checked at every tick.
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  auto pick = [&](double rad) {
    const double x = U(rng);
    return (std::fabs(x) > 0.5 ? (x > 0 ? 1.0 : -1.0) : 2.0 * x) * rad;
  };
  double smin[3] = {1e9, 1e9, 1e9}, smax[3] = {-1e9, -1e9, -1e9};
  for (int f = 0; f < cfg.flights; ++f) {
    double ws[3], vs[3], d[3];
    for (int ax = 0; ax < 3; ++ax) {
      ws[ax] = S[s].position[ax] + pick(cfg.r);
      vs[ax] = v_fd[ax] + pick(cfg.vr);
      const double x = U(rng);  // a constant disturbance: a bound or uniform, 1/3 each
      d[ax] = L.dmid[ax] + (x < -1.0 / 3 ? -L.drad[ax] : x > 1.0 / 3 ? L.drad[ax] : 3.0 * x * L.drad[ax]);
    }
    TrackerState tr = tr0;
    std::vector<std::array<double, 3>> us;
    for (int t = 0; t < n; ++t) {
      const auto& B = box[static_cast<std::size_t>(t)];
      bool in = true;
      for (int ax = 0; ax < 3; ++ax)
        in = in && ws[ax] >= B[static_cast<std::size_t>(2 * ax)] - 1e-9 && ws[ax] <= B[static_cast<std::size_t>(2 * ax + 1)] + 1e-9;
      ++out.checks;
      if (!in) ++out.outside;
      double m[3];
      for (int ax = 0; ax < 3; ++ax) m[ax] = ws[ax] + pick(cfg.r);
      if (!tr.finished) {
        const double mg = target_margin(route.path, route.pi, tr);
        double d2 = 0.0;
        for (int ax = 0; ax < 3; ++ax) d2 += (m[ax] - tr.target[ax]) * (m[ax] - tr.target[ax]);
        if (d2 < mg * mg) tr = advance(route.path, route.pi, tr);
      }
      std::array<double, 3> u{};
      for (int ax = 0; ax < 3; ++ax)
        u[static_cast<std::size_t>(ax)] = tr.finished ? 0.0 : std::clamp(L.kp * (tr.target[ax] - m[ax]), -L.sat, L.sat);
      us.push_back(u);
      double act[3];
      if (t - L.D >= 0) {
        L.rotate(us[static_cast<std::size_t>(t - L.D)].data(), act);
      } else {
        const auto& c = S[s + static_cast<std::size_t>(t) - static_cast<std::size_t>(L.D)].command;
        const double raw[3] = {c[0], c[1], c[2]};
        L.rotate(raw, act);
      }
      for (int ax = 0; ax < 3; ++ax) L.step(ax, act[ax], d[ax], ws[ax], vs[ax]);
      if (t == n - 2)
        for (int ax = 0; ax < 3; ++ax) {
          smin[ax] = std::min(smin[ax], ws[ax]);
          smax[ax] = std::max(smax[ax], ws[ax]);
        }
    }
  }
  out.sampled_side = ((smax[0] - smin[0]) + (smax[1] - smin[1]) + (smax[2] - smin[2])) / 3.0;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Settings cfg;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--log") {
      cfg.log = next();
    } else if (a == "--horizon") {
      cfg.horizon = std::atof(next());
    } else if (a == "--sensor-box") {
      cfg.r = std::atof(next());
    } else if (a == "--velocity-box") {
      cfg.vr = std::atof(next());
    } else if (a == "--disturbance-scale") {
      cfg.disturbance_scale = std::atof(next());
    } else if (a == "--flights") {
      cfg.flights = std::atoi(next());
    } else if (a == "--seed") {
      cfg.seed = std::strtoull(next(), nullptr, 10);
    } else if (a == "--correlated") {
      cfg.correlated = true;
    } else if (a == "--verbose") {
      cfg.verbose = true;
    } else {
      std::fprintf(stderr,
                   "usage: %s [--log FILE] [--horizon S] [--sensor-box R] [--velocity-box V] [--disturbance-scale F] "
                   "[--flights N] [--seed N] [--correlated] [--verbose]\n",
                   argv[0]);
      return 2;
    }
  }
  if (!(cfg.horizon > 0.0) || !(cfg.r >= 0.0) || !(cfg.vr >= 0.0) || !(cfg.disturbance_scale >= 0.0) ||
      cfg.flights < 1) {
    std::fprintf(stderr,
                 "probe_switch_superposition: --horizon > 0, --sensor-box >= 0, --velocity-box >= 0, "
                 "--disturbance-scale >= 0, --flights >= 1\n");
    return 2;
  }
  try {
    const UncertainModel model = load_model(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml");
    const LagVelocityModel& lag = model.lag();
    const FlightLog log = drop_first_seconds(read_flight_log(cfg.log), 1.0);
    if (log.samples.size() < 200) throw std::runtime_error(cfg.log + ": fewer than 200 samples after the first second");
    MonitorSettings ms;
    ms.mode = MonitorMode::kClosedLoop;
    ms.sensor_box_m = cfg.r;
    const ClosedLoopRoute route = closed_loop_route(log, ms);
    Loop L;
    const auto& S = log.samples;
    L.dt = (S.back().t - S.front().t) / static_cast<double>(S.size() - 1);
    L.D = static_cast<int>(std::lround(lag.latency.mid() / L.dt));
    L.kp = route.pi.kp;
    L.sat = route.pi.saturation;
    L.cps = std::cos(lag.heading.mid());
    L.sps = std::sin(lag.heading.mid());
    for (int i = 0; i < 3; ++i) {
      L.k[i] = lag.k[i].mid();
      L.tau[i] = lag.tau[i].mid();
      L.dmid[i] = lag.beta_v[i].mid();
      L.drad[i] = cfg.disturbance_scale * lag.beta_v[i].rad();
      L.e[i] = std::exp(-L.dt / L.tau[i]);
      L.g[i] = L.tau[i] * (1 - L.e[i]);
    }
    const Responses R = step_responses(L, static_cast<int>(cfg.horizon / L.dt) + 8);
    std::mt19937_64 rng(cfg.seed);
    std::printf("probe_switch_superposition: %s, %s, horizon %g s, sensor box %g m, start velocity +-%g m/s, "
                "disturbance x%g, %d flights a tube, seed %llu\n",
                cfg.log.c_str(), cfg.correlated ? "correlated switch times" : "independent switch ranges", cfg.horizon,
                cfg.r, cfg.vr, cfg.disturbance_scale, cfg.flights, cfg.seed);
    double end = 0.0, sampled = 0.0, mean = 0.0, stop_side = 0.0, stop_time = 0.0;
    long outside = 0, checks = 0;
    int used = 0, lost = 0, goal = 0;
    for (std::size_t s = 40; s + 10 < S.size(); s += 97) {
      const TubeResult t = run_tube(cfg, L, R, log, route, s, rng);
      if (cfg.verbose)
        std::printf("  tube from t = %.2f s: %s at %.2f s, side %.3f m; side at the horizon %.3f m (sampled %.3f m), outside %ld\n",
                    S[s].t, t.lost ? "lost" : t.goal ? "goal possible" : "horizon", t.last_tick * L.dt, t.last_side,
                    t.end_side, t.sampled_side, t.outside);
      if (t.lost) ++lost;
      if (t.goal) {
        ++goal;
        stop_side += t.last_side;
        stop_time += t.last_tick * L.dt;
      }
      if (!t.usable) continue;
      ++used;
      end += t.end_side;
      sampled += t.sampled_side;
      mean += t.mean_side;
      outside += t.outside;
      checks += t.checks;
    }
    std::printf("%d tubes: %d reached the horizon, %d stopped where the goal may be reached (after %.2f s on average, side "
                "%.3f m there), %d lost (wider than 50 m)\n",
                used + lost + goal, used, goal, goal ? stop_time / goal : 0.0, goal ? stop_side / goal : 0.0, lost);
    if (used > 0)
      std::printf("reached the horizon: side there %.3f m, sampled flights %.3f m, mean side %.3f m; sampled states outside "
                  "the tube %ld of %ld\n",
                  end / used, sampled / used, mean / used, outside, checks);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "probe_switch_superposition: %s\n", e.what());
    return 1;
  }
  return 0;
}
