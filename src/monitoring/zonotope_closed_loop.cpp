// The drone model's closed-loop zonotope (zonotope_closed_loop.hpp: the method and
// why each step is an enclosure).
#include "tubewatch/monitoring/zonotope_closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "tubewatch/arithmetic/interval_elementary.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/open_loop_tube.hpp"

namespace tubewatch {
namespace {

// A bound of the rounding error of one double operation relative to the magnitudes
// involved, with slack: 2^-53 per operation, a few operations per coefficient.
constexpr double kErr = 8.0 * 0x1p-53;
constexpr double kTiny = 1e-300;  // per term: underflow

// An upper bound of a sum of n non-negative doubles summed in round-to-nearest
// (each partial sum's error is at most 2^-53 of it: (1 + 2^-53)^n < 1 + 1e-12 for
// the sizes here), and of a product bound's own rounding.
inline double up(double s, std::size_t n) noexcept {
  return s * (1.0 + 2e-16 * static_cast<double>(n + 2)) + kTiny * static_cast<double>(n + 1);
}

inline Interval around(double c, double r) noexcept { return Interval(c) + Interval(-r, r); }

// Centre and radius of [lb, ub]: mid +- rad holds it (rad rounded up).
inline void centre_radius(const Interval& x, double* c, double* r) noexcept {
  *c = 0.5 * (x.lb() + x.ub());
  *r = std::max((Interval(x.ub()) - Interval(*c)).ub(), (Interval(*c) - Interval(x.lb())).ub());
  if (!(*r >= 0.0)) *r = 0.0;
}

}  // namespace

bool ZonotopeClosedLoop::applies(const UncertainModel& model, const ClosedLoopRoute& route) noexcept {
  if (!model.is_lag() || !model.lag().delayed()) return false;
  const PiSettings& pi = route.pi;
  return pi.ki == 0.0 && std::isfinite(pi.kp) && pi.kp >= 0.0 && std::isfinite(pi.saturation) && pi.saturation > 0.0;
}

ZonotopeClosedLoop::ZonotopeClosedLoop(const UncertainModel& model, const ClosedLoopRoute& route, double sensor_box_m,
                                       std::size_t max_branches, std::size_t max_generators)
    : model_(&model), route_(&route), r_(sensor_box_m), max_branches_(max_branches),
      max_generators_(std::max<std::size_t>(max_generators, 64)) {
  const LagVelocityModel& l = model.lag();
  for (std::size_t i = 0; i < 3; ++i) {
    k0_[i] = 0.5 * (l.k[i].lb() + l.k[i].ub());
    tau0_[i] = 0.5 * (l.tau[i].lb() + l.tau[i].ub());
    centre_radius(l.beta_v[i], &dmid_[i], &drad_[i]);
  }
  psi0_ = 0.5 * (l.heading.lb() + l.heading.ub());
  // The nominal matrix is [[c0, -s0], [s0, c0]] with these doubles: whatever their
  // rounding, eta below is computed against exactly this matrix.
  c0_ = std::cos(psi0_);
  s0_ = std::sin(psi0_);
  branches_.reserve(2 * max_branches + 2);
}

void ZonotopeClosedLoop::set_tracker(Branch& b, const TrackerState& t) const {
  b.tracker = t;
  const Interval m2 = sqr(Interval(target_margin(route_->path, route_->pi, t)));
  b.possibly_below = m2.ub() * (1.0 + 1e-12);
  b.certainly_below = m2.lb() * (1.0 - 1e-12);
}

void ZonotopeClosedLoop::add_generator(const std::array<double, 3>& w, const std::array<double, 3>& v) {
  for (std::size_t i = 0; i < 3; ++i) {
    gw_[i].push_back(w[i]);
    gv_[i].push_back(v[i]);
  }
  gu_.resize(gu_.size() + kRing * 3, 0.0);
}

std::size_t ZonotopeClosedLoop::add_command_generator(std::size_t slot, std::size_t axis, double coef) {
  add_generator({0, 0, 0}, {0, 0, 0});
  const std::size_t g = gw_[0].size() - 1;
  gu_[(g * kRing + slot) * 3 + axis] = coef;
  return g;
}

std::array<double, 3> ZonotopeClosedLoop::radius_w() const {
  std::array<double, 3> r{};
  for (std::size_t i = 0; i < 3; ++i) {
    double s = 0.0;
    for (double c : gw_[i]) s += std::fabs(c);
    r[i] = up(s, gw_[i].size());
  }
  return r;
}

std::array<double, 3> ZonotopeClosedLoop::radius_v() const {
  std::array<double, 3> r{};
  for (std::size_t i = 0; i < 3; ++i) {
    double s = 0.0;
    for (double c : gv_[i]) s += std::fabs(c);
    r[i] = up(s, gv_[i].size());
  }
  return r;
}

void ZonotopeClosedLoop::reset(const PositionBox& w0, const IntervalVector3& v0, const TrackerState& tracker,
                               double t0, std::span<const SentCommand> sent) {
  for (std::size_t i = 0; i < 3; ++i) {
    gw_[i].clear();
    gv_[i].clear();
  }
  gu_.clear();
  branches_.clear();
  branches_.emplace_back();
  Branch& b = branches_.back();
  set_tracker(b, tracker);
  b.hi = tracker;
  b.hi_possibly_below = b.possibly_below;
  targets_.assign(1, tracker.target);
  any_finished_ = tracker.finished;
  if (tracker.finished) targets_.clear();
  for (std::size_t i = 0; i < 3; ++i) {
    double c = 0.0, r = 0.0;
    centre_radius(w0[i], &c, &r);
    b.w[i] = c;
    std::array<double, 3> gw{0, 0, 0};
    gw[i] = r;
    if (r > 0.0) add_generator(gw, {0, 0, 0});
    centre_radius(v0[i], &c, &r);
    b.v[i] = c;
    std::array<double, 3> gv{0, 0, 0};
    gv[i] = r;
    if (r > 0.0) add_generator({0, 0, 0}, gv);
  }
  now_lo_ = now_hi_ = t0;
  e_first_ = e_next_ = 0;
  const std::size_t skip = sent.size() > kRing ? sent.size() - kRing : 0;
  for (std::size_t k = skip; k < sent.size(); ++k) {
    const std::size_t slot = e_next_ % kRing;
    t_lo_[slot] = t_hi_[slot] = sent[k].t;
    for (std::size_t i = 0; i < 3; ++i) {
      double c = 0.0, r = 0.0;
      centre_radius(sent[k].u[i], &c, &r);
      b.u[slot][i] = c;
      if (r > 0.0) add_command_generator(slot, i, r);
    }
    ++e_next_;
  }
}

void ZonotopeClosedLoop::switch_and_merge() {
  // One set for every possible tracker state: the true state lies between
  // b.tracker (the earliest possible) and b.hi (the latest); the latest moves on
  // when its target may be reached, the earliest when its target is certainly
  // reached (at most one switch per loop for the true tracker, as the stepper).
  const std::array<double, 3> rw = radius_w();
  Branch& b = branches_.front();
  auto distance2 = [&](const Vec3& target, Interval* lo, Interval* hi) {
    *lo = Interval(0.0);
    *hi = Interval(0.0);
    for (std::size_t i = 0; i < 3; ++i) {
      const Interval d = around(b.w[i], rw[i] + r_) - Interval(target[static_cast<int>(i)]);
      *lo += sqr(Interval(d.mig()));
      *hi += sqr(Interval(d.mag()));
    }
  };
  const TrackerState lo_before = b.tracker, hi_before = b.hi;
  if (!hi_before.finished) {
    Interval lo, hi;
    distance2(hi_before.target, &lo, &hi);
    if (lo.lb() < b.hi_possibly_below) {
      b.hi = tubewatch::advance(route_->path, route_->pi, hi_before);
      const Interval m2 = sqr(Interval(target_margin(route_->path, route_->pi, b.hi)));
      b.hi_possibly_below = m2.ub() * (1.0 + 1e-12);
    }
  }
  if (!lo_before.finished) {
    Interval lo, hi;
    distance2(lo_before.target, &lo, &hi);
    if (hi.ub() < b.certainly_below) set_tracker(b, tubewatch::advance(route_->path, route_->pi, lo_before));
  }
  // The possible states, for the command's target hull.
  targets_.clear();
  TrackerState t = b.tracker;
  any_finished_ = false;
  for (std::size_t n = 0;; ++n) {
    if (t.finished) {
      any_finished_ = true;
    } else {
      targets_.push_back(t.target);
    }
    if (t == b.hi || t.finished) break;
    if (n > max_branches_) {
      throw ValidationError("closed loop: more than " + std::to_string(max_branches_) +
                            " possible way points in one tube; raise max_branches or shorten the horizon");
    }
    t = tubewatch::advance(route_->path, route_->pi, t);
  }
}

void ZonotopeClosedLoop::reduce() {
  const std::size_t G = gw_[0].size();
  if (G <= max_generators_) return;
  std::vector<double> norm(G, 0.0);
  for (std::size_t g = 0; g < G; ++g) {
    double s = 0.0;
    for (std::size_t i = 0; i < 3; ++i) s += std::fabs(gw_[i][g]) + std::fabs(gv_[i][g]);
    for (std::size_t k = 0; k < kRing * 3; ++k) s += std::fabs(gu_[g * kRing * 3 + k]);
    norm[g] = s;
  }
  std::vector<std::size_t> order(G);
  std::iota(order.begin(), order.end(), 0);
  const std::size_t drop = G / 2;
  std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(drop), order.end(),
                   [&](std::size_t a, std::size_t b) { return norm[a] < norm[b]; });
  std::vector<char> reduced(G, 0);
  for (std::size_t k = 0; k < drop; ++k) reduced[order[k]] = 1;
  // Their box: one generator per coordinate, radius the sum of |coefficients|.
  std::array<double, 3> bw{}, bv{};
  std::vector<double> bu(kRing * 3, 0.0);
  std::size_t count = 0;
  for (std::size_t g = 0; g < G; ++g) {
    if (!reduced[g]) continue;
    ++count;
    for (std::size_t i = 0; i < 3; ++i) {
      bw[i] += std::fabs(gw_[i][g]);
      bv[i] += std::fabs(gv_[i][g]);
    }
    for (std::size_t k = 0; k < kRing * 3; ++k) bu[k] += std::fabs(gu_[g * kRing * 3 + k]);
  }
  std::size_t out = 0;
  for (std::size_t g = 0; g < G; ++g) {
    if (reduced[g]) continue;
    for (std::size_t i = 0; i < 3; ++i) {
      gw_[i][out] = gw_[i][g];
      gv_[i][out] = gv_[i][g];
    }
    if (out != g) std::copy_n(gu_.begin() + static_cast<std::ptrdiff_t>(g * kRing * 3), kRing * 3,
                              gu_.begin() + static_cast<std::ptrdiff_t>(out * kRing * 3));
    ++out;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    gw_[i].resize(out);
    gv_[i].resize(out);
  }
  gu_.resize(out * kRing * 3);
  for (std::size_t i = 0; i < 3; ++i) {
    std::array<double, 3> z{0, 0, 0};
    z[i] = up(bw[i], count);
    if (z[i] > 0.0) add_generator(z, {0, 0, 0});
    z[i] = up(bv[i], count);
    if (z[i] > 0.0) add_generator({0, 0, 0}, z);
  }
  for (std::size_t e = e_first_; e < e_next_; ++e) {
    const std::size_t slot = e % kRing;
    for (std::size_t i = 0; i < 3; ++i) {
      const double c = up(bu[slot * 3 + i], count);
      if (bu[slot * 3 + i] > 0.0) add_command_generator(slot, i, c);
    }
  }
}

PositionBox ZonotopeClosedLoop::advance(const Interval& dt, bool allow_switch) {
  if (allow_switch) switch_and_merge();
  const LagVelocityModel& l = model_->lag();
  const PiSettings& pi = route_->pi;
  const double kp = pi.kp, s = pi.saturation;

  // 1. The commands sent now (unless the caller gave this tick's).
  const bool given = e_next_ > e_first_ && t_lo_[(e_next_ - 1) % kRing] >= now_lo_;
  if (!given) {
    const std::size_t slot = e_next_ % kRing;
    if (e_next_ - e_first_ == kRing) ++e_first_;
    // The slot is reused: every generator's old coefficient there is forgotten.
    const std::size_t G0 = gw_[0].size();
    for (std::size_t g = 0; g < G0; ++g) {
      for (std::size_t i = 0; i < 3; ++i) gu_[(g * kRing + slot) * 3 + i] = 0.0;
    }
    t_lo_[slot] = now_lo_;
    t_hi_[slot] = now_hi_;
    ++e_next_;
    const std::array<double, 3> rw = radius_w();
    std::array<double, 3> err{}, sigma{};
    for (std::size_t g = 0; g < G0; ++g) {
      for (std::size_t i = 0; i < 3; ++i) {
        const double c = -kp * gw_[i][g];
        gu_[(g * kRing + slot) * 3 + i] = c;
        err[i] += std::fabs(c);
      }
    }
    for (Branch& b : branches_) {
      for (std::size_t i = 0; i < 3; ++i) {
        // The target: one of the possible states' (their hull: centre and half-width).
        double tmin = std::numeric_limits<double>::infinity(), tmax = -tmin;
        for (const Vec3& tg : targets_) {
          tmin = std::min(tmin, tg[static_cast<int>(i)]);
          tmax = std::max(tmax, tg[static_cast<int>(i)]);
        }
        if (targets_.empty()) tmin = tmax = 0.0;
        const Interval T(tmin, tmax);
        const double target = 0.5 * (tmin + tmax);
        const double t_half = std::max((Interval(tmax) - Interval(target)).ub(), (Interval(target) - Interval(tmin)).ub());
        const double xc = kp * (target - b.w[i]);
        // The command's range over the set (targets, noise and rounding included), outward.
        const double rx = (Interval(kp) * Interval(rw[i] + r_ + t_half)).ub() * (1.0 + 1e-12) +
                          kErr * (std::fabs(xc) + kp * std::fabs(target) + kp * std::fabs(b.w[i])) + kTiny;
        const Interval x = around(xc, rx);
        double centre = xc, rad = (Interval(kp) * Interval(t_half)).ub() * (1.0 + 1e-12);
        if (any_finished_) {
          // After the goal the drone lands: any command within +-s (and, for the
          // states not finished yet, the law): all inside the hull below.
          const Interval any = Interval(-s, s) | x;
          double ac = 0.0, ar = 0.0;
          centre_radius(any, &ac, &ar);
          centre = ac;
          rad = (Interval(ar) + Interval(kp) * Interval(rw[i] + r_)).ub() + kErr * std::fabs(xc) + kTiny;
        } else if (!(x.lb() >= -s && x.ub() <= s)) {
          const Interval sig(std::min(0.0, (x.lb() + Interval(s)).lb()), std::max(0.0, (x.ub() - Interval(s)).ub()));
          double sc = 0.0, sr = 0.0;
          centre_radius(sig, &sc, &sr);
          centre = xc - sc;
          rad += sr + kErr * (std::fabs(xc) + std::fabs(sc)) + kTiny;
        } else {
          rad += kErr * (std::fabs(xc) + kp * std::fabs(target) + kp * std::fabs(b.w[i])) + kTiny;
        }
        b.u[slot][i] = centre;
        sigma[i] = std::max(sigma[i], rad);
      }
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (r_ > 0.0) add_command_generator(slot, i, (Interval(kp) * Interval(r_)).ub());
      add_command_generator(slot, i, sigma[i] + up(err[i], G0) * kErr);
    }
  }

  const std::size_t G = gw_[0].size();
  const std::array<double, 3> rw = radius_w(), rv = radius_v();

  // 2. The commands in force over [t - L_hi, t + dt - L_lo].
  const double a = (Interval(now_lo_) - Interval(l.latency.ub())).lb();
  const double bnd = ((Interval(now_hi_) + Interval(dt.ub())) - Interval(l.latency.lb())).ub();
  std::vector<std::size_t> window;
  for (std::size_t e = e_first_; e < e_next_; ++e) {
    const std::size_t slot = e % kRing;
    if (t_lo_[slot] > bnd) break;
    if (e + 1 < e_next_ && t_hi_[(e + 1) % kRing] <= a) continue;
    window.push_back(slot);
  }
  const bool unknown = e_next_ == e_first_ || a < t_hi_[e_first_ % kRing];
  // The generator part of the first command and the ranges of the differences.
  std::array<std::vector<double>, 3> ag;
  std::array<double, 3> ra{};
  for (std::size_t i = 0; i < 3; ++i) ag[i].assign(G, 0.0);
  const std::size_t first = window.empty() ? kRing : window.front();
  if (first != kRing) {
    for (std::size_t g = 0; g < G; ++g) {
      for (std::size_t i = 0; i < 3; ++i) {
        ag[i][g] = gu_[(g * kRing + first) * 3 + i];
        ra[i] += std::fabs(ag[i][g]);
      }
    }
    for (std::size_t i = 0; i < 3; ++i) ra[i] = up(ra[i], G);
  }
  std::vector<std::array<double, 3>> diff_radius;  // per later window entry
  for (std::size_t m = 1; m < window.size(); ++m) {
    std::array<double, 3> d{};
    for (std::size_t g = 0; g < G; ++g) {
      for (std::size_t i = 0; i < 3; ++i) {
        d[i] += std::fabs(gu_[(g * kRing + window[m]) * 3 + i] - ag[i][g]);
      }
    }
    for (std::size_t i = 0; i < 3; ++i) d[i] = up(d[i], G) * (1.0 + kErr);
    diff_radius.push_back(d);
  }

  // 3. Per branch: the bounded term beta, the centre's forcing, the over-tick box.
  const Interval dt_pos(std::max(0.0, dt.lb()), dt.ub());
  const double dtm = 0.5 * (dt_pos.lb() + dt_pos.ub());
  std::array<double, 3> e0{}, g0{}, rest0{};
  std::array<Interval, 3> E{}, GG{}, REST{};
  for (std::size_t i = 0; i < 3; ++i) {
    e0[i] = std::exp(-dtm / tau0_[i]);
    g0[i] = tau0_[i] * (1.0 - e0[i]);
    rest0[i] = dtm - g0[i];
    E[i] = exp_enclosure(-(dt_pos / Interval(tau0_[i])));
    GG[i] = Interval(tau0_[i]) * (1.0 - E[i]);
    REST[i] = dt_pos - GG[i];
  }
  const Interval c0(c0_), s0(s0_);
  const Interval cp = cos(l.heading), sp = sin(l.heading);
  std::array<double, 3> beta{}, center_err_v{}, center_err_w{};
  PositionBox over{};
  bool first_branch = true;
  for (Branch& b : branches_) {
    // The acting command: first + delta.
    std::array<double, 3> ac{};
    std::array<Interval, 3> delta{Interval(0.0), Interval(0.0), Interval(0.0)}, A{};
    for (std::size_t i = 0; i < 3; ++i) {
      ac[i] = first != kRing ? b.u[first][i] : 0.0;
      for (std::size_t m = 1; m < window.size(); ++m) {
        // u_m - u_first: the centres' difference (outward) and the generators' part.
        delta[i] |= (Interval(b.u[window[m]][i]) - Interval(ac[i])) +
                    Interval(-diff_radius[m - 1][i], diff_radius[m - 1][i]);
      }
      const Interval first_range = around(ac[i], ra[i]);
      if (unknown) delta[i] |= Interval(-l.u_max, l.u_max) - first_range;
      A[i] = first_range + delta[i];
    }
    // The velocity over the tick and eta, by interval arithmetic over the parameter box.
    std::array<Interval, 3> Vj{}, RA{}, Vinf{}, eta{};
    RA[0] = cp * A[0] - sp * A[1];
    RA[1] = sp * A[0] + cp * A[1];
    RA[2] = A[2];
    for (std::size_t i = 0; i < 3; ++i) {
      Vj[i] = around(b.v[i], rv[i]);
      Vinf[i] = l.k[i] * RA[i] + l.tau[i] * l.beta_v[i];
    }
    for (std::size_t i = 0; i < 3; ++i) {
      const Interval vdot = (Vinf[i] - Vj[i]) / l.tau[i];
      const Interval Vt = Vj[i] | (Vj[i] + Interval(0.0, dt_pos.ub()) * vdot);
      const Interval kt = l.k[i] / l.tau[i], k0t = Interval(k0_[i]) / Interval(tau0_[i]);
      Interval e_i(0.0);
      if (i == 0) {
        e_i = (kt * cp - k0t * c0) * A[0] - (kt * sp - k0t * s0) * A[1];
      } else if (i == 1) {
        e_i = (kt * sp - k0t * s0) * A[0] + (kt * cp - k0t * c0) * A[1];
      } else {
        e_i = (kt - k0t) * A[2];
      }
      eta[i] = e_i - (Interval(1.0) / l.tau[i] - Interval(1.0) / Interval(tau0_[i])) * Vt;
      // The over-tick box: w + [0, dt] hull(v range, v_inf range).
      const Interval wbox = around(b.w[i], rw[i]);
      const Interval o = wbox + Interval(0.0, dt_pos.ub()) * (Vt | Vinf[i]);
      over[i] = first_branch ? o : (over[i] | o);
    }
    first_branch = false;
    // beta = k0 R0 delta + tau0 (d + eta): centre into the branch's forcing, radius shared.
    std::array<Interval, 3> R0d{};
    R0d[0] = c0 * delta[0] - s0 * delta[1];
    R0d[1] = s0 * delta[0] + c0 * delta[1];
    R0d[2] = delta[2];
    std::array<double, 3> Fc{};
    for (std::size_t i = 0; i < 3; ++i) {
      const Interval B = Interval(k0_[i]) * R0d[i] + Interval(tau0_[i]) * (l.beta_v[i] + eta[i]);
      double bc = 0.0, br = 0.0;
      centre_radius(B, &bc, &br);
      beta[i] = std::max(beta[i], br);
      const double rot = i == 0 ? c0_ * ac[0] - s0_ * ac[1] : (i == 1 ? s0_ * ac[0] + c0_ * ac[1] : ac[2]);
      Fc[i] = k0_[i] * rot + bc;
      const double ferr = kErr * (k0_[i] * (std::fabs(c0_ * ac[0]) + std::fabs(s0_ * ac[1]) + std::fabs(ac[2])) +
                                  std::fabs(bc) + std::fabs(Fc[i])) + kTiny;
      // The centre's update and its errors (rounding and the coefficients' enclosures).
      const double v1 = e0[i] * b.v[i] + (1.0 - e0[i]) * Fc[i];
      const double w1 = b.w[i] + g0[i] * b.v[i] + rest0[i] * Fc[i];
      const double ev = kErr * (std::fabs(e0[i] * b.v[i]) + std::fabs((1.0 - e0[i]) * Fc[i]) + std::fabs(v1)) +
                        (E[i] - e0[i]).mag() * (std::fabs(b.v[i]) + std::fabs(Fc[i])) + ferr + kTiny;
      const double ew = kErr * (std::fabs(b.w[i]) + std::fabs(g0[i] * b.v[i]) + std::fabs(rest0[i] * Fc[i]) +
                                std::fabs(w1)) +
                        (GG[i] - g0[i]).mag() * std::fabs(b.v[i]) + (REST[i] - rest0[i]).mag() * std::fabs(Fc[i]) +
                        rest0[i] * ferr + kTiny;
      center_err_v[i] = std::max(center_err_v[i], ev);
      center_err_w[i] = std::max(center_err_w[i], ew);
      b.v[i] = v1;
      b.w[i] = w1;
    }
  }

  // 4. The generators: v+ = e v + (1 - e) F, w+ = w + g v + (dt - g) F, F = k0 R0 a_first.
  std::array<double, 3> err_v{}, err_w{};
  for (std::size_t g = 0; g < G; ++g) {
    const double ax = ag[0][g], ay = ag[1][g], az = ag[2][g];
    const std::array<double, 3> rot{c0_ * ax - s0_ * ay, s0_ * ax + c0_ * ay, az};
    const std::array<double, 3> rot_mag{std::fabs(c0_ * ax) + std::fabs(s0_ * ay),
                                        std::fabs(s0_ * ax) + std::fabs(c0_ * ay), std::fabs(az)};
    for (std::size_t i = 0; i < 3; ++i) {
      const double F = k0_[i] * rot[i];
      const double v = gv_[i][g], w = gw_[i][g];
      const double v1 = e0[i] * v + (1.0 - e0[i]) * F;
      const double w1 = w + g0[i] * v + rest0[i] * F;
      const double ferr = kErr * (k0_[i] * rot_mag[i] + std::fabs(F));
      err_v[i] += kErr * (std::fabs(e0[i] * v) + std::fabs((1.0 - e0[i]) * F) + std::fabs(v1)) + ferr;
      err_w[i] += kErr * (std::fabs(w) + std::fabs(g0[i] * v) + std::fabs(rest0[i] * F) + std::fabs(w1)) +
                  rest0[i] * ferr;
      // The nominal coefficients' own errors against the exact exp, per generator.
      err_v[i] += (E[i] - e0[i]).mag() * (std::fabs(v) + std::fabs(F));
      err_w[i] += (GG[i] - g0[i]).mag() * std::fabs(v) + (REST[i] - rest0[i]).mag() * std::fabs(F);
      gv_[i][g] = v1;
      gw_[i][g] = w1;
    }
  }
  // The fresh generators: beta through its two kernels, plus every error bound
  // (same coordinate: one radius, the sum).
  for (std::size_t i = 0; i < 3; ++i) {
    std::array<double, 3> z{0, 0, 0};
    z[i] = ((1.0 - E[i]) * Interval(beta[i])).ub() + up(err_v[i], G) + center_err_v[i];
    if (z[i] > 0.0) add_generator({0, 0, 0}, z);
    z[i] = (REST[i] * Interval(beta[i])).ub() + up(err_w[i], G) + center_err_w[i];
    if (z[i] > 0.0) add_generator(z, {0, 0, 0});
  }
  now_lo_ = (Interval(now_lo_) + Interval(dt.lb())).lb();
  now_hi_ = (Interval(now_hi_) + Interval(dt.ub())).ub();
  reduce();
  // The end boxes are inside the over-tick box too.
  const PositionBox end = hull();
  for (std::size_t i = 0; i < 3; ++i) over[i] |= end[i];
  return over;
}

PositionBox ZonotopeClosedLoop::hull() const {
  const std::array<double, 3> rw = radius_w();
  PositionBox h{};
  bool first = true;
  for (const Branch& b : branches_) {
    for (std::size_t i = 0; i < 3; ++i) {
      const Interval x = around(b.w[i], rw[i]);
      h[i] = first ? x : (h[i] | x);
    }
    first = false;
  }
  return h;
}

}  // namespace tubewatch
