#pragma once
// ValidatedIntegrator: guaranteed integration of y' = f(t, y, p) (+ [w]) from an
// interval initial state, step by step, the two phases of the paper (sec. 3.2)
// and of DynIbex (Alexandre dit Sandretto and Chapoutot, "Validated explicit
// and implicit Runge-Kutta methods", Reliable Computing 22, 2016).
//
// Notation: z = (y, p) the extended state (p constant), F(t, z) = (f + w_c, 0)
// the extended field (vector_field.hpp), w_c the center of the disturbance [w]
// (0 without one), [z_j] the enclosure at t_j (in Num), h = t_{j+1} - t_j.
//
// Phase 1, a priori enclosure (Picard-Lindelof with inflation). Find a box [Z~]
// with  P([Z~]) := [z_j] + [0, h] * (f([t_j, t_{j+1}], [Z~]) + [w])  inside the
// interior of [Z~] (componentwise; a component whose derivative enclosure is
// exactly {0}, a constant parameter, may touch). Then every solution of the
// inclusion stays in [Z~] over the step. Proof: let s* be the first time a
// solution leaves [Z~]; for s <= s*, z(t_j + s) = z_j + int_0^s (f + w) lies in
// [z_j] + [0, h] * (f([t], [Z~]) + [w]) (mean value of an integral, componentwise,
// intervals being convex), which is inside the interior of [Z~]; by continuity
// the solution stays inside a little beyond s*, a contradiction unless s* = h.
// The same bound shows the solution exists over the whole step (it stays in a
// compact set; Lipschitz f). Candidates are inflated hulls of P; if none is
// found after `picard_iterations` the step is shrunk. Once proved, [Z~] is
// refined by [Z~] := [Z~] & P([Z~]) (still an enclosure by the same argument).
//
// Phase 2, tight enclosure at t_{j+1}. For a method of order p, with Phi the
// numerical flow (runge_kutta.hpp, or the Taylor polynomial of degree p):
//   z(t_{j+1}) = Phi(t_j, z_j, h) + LTE,
//   LTE in h^{p+1} * ( Y_{p+1}([t_j, t_{j+1}], [Z~]) - Phi_{p+1}([z_j], [0, h]) )
// where Y_{p+1}(t, z) is the (p+1)-th Taylor coefficient of the solution
// through (t, z) (Taylor-mode AD, taylor_series.hpp) and Phi_{p+1}(z, tau) the
// (p+1)-th Taylor coefficient of tau -> Phi(t_j, z, tau). Proof: by Taylor's
// theorem with the Lagrange remainder, componentwise,
//   z(t_j + h) = sum_{k<=p} h^k Y_k(t_j, z_j) + h^{p+1} Y_{p+1}(xi, z(xi)),
//   xi in [t_j, t_{j+1}], and z(xi) in [Z~] by phase 1;
//   Phi(z_j, h) = sum_{k<=p} h^k Phi_k(z_j, 0) + h^{p+1} Phi_{p+1}(z_j, theta h),
//   theta in [0, 1];
// a method of order p satisfies Phi_k(z, 0) = Y_k(t_j, z) for k <= p and every
// smooth F (the order conditions, Hairer-Norsett-Wanner I, sec. II.2, thm 2.13),
// so the difference is h^{p+1} (Y_{p+1}(xi, z(xi)) - Phi_{p+1}(z_j, theta h)),
// enclosed by the interval evaluation above ([z_j] contains z_j). This is the
// "simple and sound" form of the brief; DynIbex's Butcher-tree sum is tighter
// for high orders but equivalent in its guarantee. For the Taylor method,
// Phi_{p+1} = 0. Phi itself is evaluated in Num from [z_j], so the correlation
// carried by affine forms is kept, and the LTE enters as a fresh symbol.
//
// Non-smooth fields (min, max, abs, sign that change branch over [Z~]): the
// Lagrange remainder needs F in C^{p+1}; when Taylor-mode AD reports a branch
// change, the step uses a first-order bound instead. With F~ = f([t], [Z~]) + [w]
// and D the coefficient 1 of s -> f([t] + s, [Z~] + s F~) (Clarke hulls for
// abs/min/max, taylor_series.hpp):
//   z(t_{j+1}) in z_j + h f(t_j, z_j) + h^2/2 D + h ([w] - w_c).
// Proof: phi(s) = f_i(t_j + s, z(t_j + s)) is Lipschitz (f Lipschitz, z
// Lipschitz), hence absolutely continuous, phi(s) - phi(0) = int_0^s phi', and
// phi'(sigma), where it exists, lies in the Clarke generalized derivative of f
// in the direction (1, z'(sigma)) with z'(sigma) in F~, enclosed by D (chain rule
// for generalized gradients, Clarke 1983, thm 2.3.9); so
// int_0^h (phi(s) - phi(0)) ds is in int_0^h s D ds = h^2/2 D. f(t_j, z_j) is
// evaluated in Num (affine min/max are enclosures). If the field is not even
// Lipschitz there (sign changing sign, a division by a set containing 0), the
// zeroth-order bound z(t_{j+1}) in [z_j] + h F~ (mean value of an integral) is
// used, which also covers the Filippov solutions of a discontinuous field since
// sign yields its convex hull [-1, 1].
//
// Differential inclusion y' in f + [w]: the nominal solution y_c (w = w_c) is
// enclosed as above; the deviation d = y - y_c of any solution satisfies
// d' = f(y) - f(y_c) + (w - w_c) in J(Z~) d + ([w] - w_c), J the Jacobian of f
// over [Z~] (mean value theorem, componentwise; the segment between y and y_c
// lies in the box [Z~]). A box [D~] with [0, h] (J([Z~]) [D~] + [w] - w_c) in the
// interior of [D~] encloses d over the step (the phase-1 argument again, d(0) = 0);
// then g = J([Z~]) [D~] + [w] - w_c encloses d', so d(s) in s g, and
// d(t_{j+1}) = int_0^h (J d + w - w_c) in (h^2/2) J([Z~]) g + h ([w] - w_c). The
// products J v are computed as the first Taylor coefficient of
// s -> f(t, [Z~] + s v) (directional derivative enclosure by Taylor-mode AD). The
// width of the h^2 term counts in the step control like a local error.
//
// Step control: the step is accepted when width(LTE_i) <= abs_tol + rel_tol |z_i|
// for every state component; the next step is h * min(4, 0.9 err^{-1/(p+1)}).
// A step that cannot be validated at min_step throws ValidationError: no
// infinite or unproved box is ever passed on.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/integration/affine_state.hpp"
#include "tubewatch/integration/integrator_settings.hpp"
#include "tubewatch/integration/quadratic_state.hpp"
#include "tubewatch/integration/runge_kutta.hpp"
#include "tubewatch/integration/state_arithmetic.hpp"
#include "tubewatch/integration/taylor_series.hpp"
#include "tubewatch/integration/tube.hpp"
#include "tubewatch/integration/vector_field.hpp"

namespace tubewatch {

/// Counters of an integration.
struct IntegrationStats {
  std::size_t steps = 0;             ///< accepted steps
  std::size_t rejected_steps = 0;    ///< steps retried with a smaller h (error too large)
  std::size_t picard_failures = 0;   ///< steps retried because phase 1 did not contract
  std::size_t non_smooth_steps = 0;  ///< steps that used the first-order bound (non-smooth field)
};

template <class Field, class Num = AffineForm>
class ValidatedIntegrator {
  using Arith = StateArithmetic<Num>;

 public:
  /// Checks the problem (InputError) and the settings (SettingError), and
  /// encloses the initial state and the parameters in Num.
  ValidatedIntegrator(Field field, InitialValueProblem problem, IntegratorSettings settings)
      : field_(std::move(field)),
        problem_(std::move(problem)),
        settings_(settings),
        ctx_(settings.max_noise_symbols, settings.condensation) {
    check_problem(problem_);
    check_settings(settings_);
    n_ = problem_.state_dimension();
    for (const auto& x : problem_.initial_state) z_.push_back(Arith::make(x, ctx_));
    for (const auto& x : problem_.parameters) z_.push_back(Arith::make(x, ctx_));
    t_ = problem_.t0;
    if (!problem_.disturbance.empty()) {
      bool any = false;
      for (const auto& w : problem_.disturbance) {
        w_center_.push_back(w.mid());
        w_dev_.push_back(w - w.mid());  // [w] - w_c, an enclosure
        any = any || !w.is_degenerate();
      }
      has_disturbance_ = any;
    }
    switch (settings_.method) {
      case IntegrationMethod::kEuler: tableau_ = euler_tableau(); break;
      case IntegrationMethod::kHeun: tableau_ = heun_tableau(); break;
      case IntegrationMethod::kRk4: tableau_ = rk4_tableau(); break;
      case IntegrationMethod::kTaylor: break;
    }
    order_ = method_order(settings_);
    tube_ = Tube(t_, state_box());
  }

  /// Adds a function called after every accepted step.
  void add_observer(StepObserver observer) { observers_.push_back(std::move(observer)); }
  /// Whether accepted steps are stored in tube() (default true). An online user
  /// with an observer can switch it off.
  void set_record_tube(bool on) { record_ = on; }

  /// Integrates from time() to t_end (> time()), ending a step exactly at every
  /// breakpoint strictly between them (unsorted input is fine). Before each
  /// segment between consecutive breakpoints, calls field.on_segment(a, b) when
  /// the field has it. Throws ValidationError when a step cannot be validated.
  void advance_to(double t_end, std::span<const double> breakpoints = {}) {
    if (!(t_end > t_) || !std::isfinite(t_end))
      throw SettingError("integrator: t_end must be finite and after the current time " + std::to_string(t_));
    std::vector<double> cuts;
    for (double b : breakpoints)
      if (b > t_ && b < t_end) cuts.push_back(b);
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    cuts.push_back(t_end);
    if (h_ <= 0.0) h_ = initial_step(t_end);
    for (double b : cuts) {
      if constexpr (requires(Field& f, double a, double c) { f.on_segment(a, c); }) field_.on_segment(t_, b);
      while (t_ < b) step_towards(b);
    }
  }

  double time() const noexcept { return t_; }
  /// The enclosure of y(time()) (the state components only).
  IntervalBox state_box() const {
    IntervalBox b(n_);
    for (std::size_t i = 0; i < n_; ++i) b[i] = Arith::range(z_[i]);
    return b;
  }
  /// The enclosure of the whole extended state z = (y, p) in Num.
  const std::vector<Num>& state() const noexcept { return z_; }
  const Tube& tube() const noexcept { return tube_; }
  const IntegrationStats& stats() const noexcept { return stats_; }
  Field& field() noexcept { return field_; }
  const IntegratorSettings& settings() const noexcept { return settings_; }

 private:
  using S = TaylorSeries<Interval>;

  double initial_step(double t_end) const {
    if (!settings_.adaptive) return settings_.fixed_step;
    double h = settings_.initial_step;
    if (h <= 0.0) {
      double tol = settings_.abs_tolerance;
      for (std::size_t i = 0; i < n_; ++i)
        tol = std::max(tol, settings_.abs_tolerance + settings_.rel_tolerance * Arith::range(z_[i]).mag());
      h = 0.5 * std::pow(tol, 1.0 / (order_ + 1));
    }
    return std::clamp(std::min(h, t_end - t_), settings_.min_step, settings_.max_step);
  }

  // Interval evaluation of the extended field (+ the disturbance, when `with_w`).
  std::vector<Interval> eval_interval(const Interval& t, const std::vector<Interval>& z, bool with_w) const {
    std::vector<Interval> dz(z.size());
    evaluate_extended<Interval>(field_, t, std::span<const Interval>(z), n_, std::span<const double>(w_center_),
                                std::span<Interval>(dz));
    if (with_w && !w_dev_.empty())
      for (std::size_t i = 0; i < n_; ++i) dz[i] = dz[i] + w_dev_[i];
    return dz;
  }

  // x inside the interior of y, or equal to it where the derivative is exactly 0.
  static bool contracts(const std::vector<Interval>& image, const std::vector<Interval>& box,
                        const std::vector<Interval>& derivative) {
    for (std::size_t i = 0; i < box.size(); ++i) {
      const bool zero = derivative[i].lb() == 0.0 && derivative[i].ub() == 0.0;
      if (zero ? !image[i].is_subset(box[i]) : !image[i].is_interior_subset(box[i])) return false;
    }
    return true;
  }

  static std::vector<Interval> inflate_hull(const std::vector<Interval>& a, const std::vector<Interval>& b, double rel) {
    std::vector<Interval> r(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      const Interval h = a[i] | b[i];
      const double d = h.diam();
      r[i] = h.inflate(rel * d + 1e-15 * (1.0 + h.mag()) + 1e-300);
    }
    return r;
  }

  // Phase 1: returns false when no a priori enclosure was found.
  bool a_priori(const Interval& tt, const Interval& h0, const std::vector<Interval>& z0, std::vector<Interval>& zt) const {
    std::vector<Interval> f = eval_interval(tt, z0, true);
    std::vector<Interval> img(z0.size());
    for (std::size_t i = 0; i < z0.size(); ++i) img[i] = z0[i] + h0 * f[i];
    zt = inflate_hull(img, z0, settings_.picard_inflation);
    for (int it = 0; it < settings_.picard_iterations; ++it) {
      f = eval_interval(tt, zt, true);
      for (std::size_t i = 0; i < z0.size(); ++i) img[i] = z0[i] + h0 * f[i];
      if (contracts(img, zt, f)) {
        zt = img;  // P(Z~) encloses the solutions too (see the file comment)
        for (int r = 0; r < 1; ++r) {  // refinement, each an enclosure
          f = eval_interval(tt, zt, true);
          for (std::size_t i = 0; i < z0.size(); ++i) zt[i] &= z0[i] + h0 * f[i];
        }
        return true;
      }
      zt = inflate_hull(img, zt, settings_.picard_inflation);
    }
    return false;
  }

  // Deviation box of the inclusion at the step end (see the file comment); false if not proved.
  bool deviation(const Interval& tt, const Interval& h0, const Interval& hI, const std::vector<Interval>& zt,
                 std::vector<Interval>& dend, std::vector<Interval>& second_order) const {
    const std::size_t dim = zt.size();
    // out = J([Z~]) d (+ [w] - w_c when add_w), J d as coefficient 1 along the direction d.
    auto jd = [&](const std::vector<Interval>& d, std::vector<Interval>& out, bool add_w = true) -> bool {
      std::vector<S> zs(dim), dzs(dim);
      for (std::size_t i = 0; i < dim; ++i) zs[i] = S{zt[i], i < n_ ? d[i] : Interval(0.0)};
      evaluate_extended<S>(field_, S(tt, 2), std::span<const S>(zs), n_, std::span<const double>(w_center_),
                           std::span<S>(dzs));
      out.assign(dim, Interval(0.0));
      for (std::size_t i = 0; i < n_; ++i) {
        if (!dzs[i].smooth()) return false;
        out[i] = add_w ? dzs[i][1] + w_dev_[i] : dzs[i][1];
      }
      return true;
    };
    std::vector<Interval> d(dim, Interval(0.0)), g, img(dim, Interval(0.0));
    for (std::size_t i = 0; i < n_; ++i) d[i] = h0 * w_dev_[i];
    d = inflate_hull(d, d, settings_.picard_inflation);
    for (std::size_t i = n_; i < dim; ++i) d[i] = Interval(0.0);
    for (int it = 0; it < settings_.picard_iterations; ++it) {
      if (!jd(d, g)) return false;
      for (std::size_t i = 0; i < n_; ++i) img[i] = h0 * g[i];
      if (contracts(img, d, g)) {
        // g = J [D~] + ([w] - w_c) encloses d' over the step, so d(s) in s g, and
        // d(h) = int_0^h (J d(s) + w(s) - w_c) ds lies in (h^2/2) J g + h ([w] - w_c).
        std::vector<Interval> jg;
        if (!jd(g, jg, false)) return false;
        const Interval half_h2 = hI * hI * 0.5;
        dend.assign(dim, Interval(0.0));
        second_order.assign(dim, Interval(0.0));
        for (std::size_t i = 0; i < n_; ++i) {
          second_order[i] = half_h2 * jg[i];
          dend[i] = second_order[i] + hI * w_dev_[i];
        }
        return true;
      }
      d = inflate_hull(img, d, settings_.picard_inflation);
      for (std::size_t i = n_; i < dim; ++i) d[i] = Interval(0.0);
    }
    return false;
  }

  static Interval power(const Interval& x, int k) {
    Interval r(1.0);
    for (int i = 0; i < k; ++i) r = r * x;
    return r;
  }

  struct Attempt {
    bool proved = false;
    double err = 0.0;
    bool non_smooth = false;
    int order_used = 0;  ///< order of the bound used (0: no error control possible)
    std::vector<Interval> enclosure;
    std::vector<Num> end;
  };

  template <class H>
  Attempt attempt(double t_next, const H& h) {
    Attempt a;
    a.order_used = order_;
    const std::size_t dim = z_.size();
    const Interval tt(t_, t_next);
    const Interval hI = Interval(t_next) - Interval(t_);
    const Interval h0(0.0, hI.ub());
    std::vector<Interval> z0(dim);
    for (std::size_t i = 0; i < dim; ++i) z0[i] = Arith::range(z_[i]);
    if (!a_priori(tt, h0, z0, a.enclosure)) return a;

    // Truncation error: Y_{p+1} over (tt, Z~), minus Phi_{p+1} over ([z_j], [0, h]).
    const std::size_t p = static_cast<std::size_t>(order_);
    bool smooth = true;
    const auto yc = solution_taylor_coefficients<Interval>(field_, tt, std::span<const Interval>(a.enclosure), n_,
                                                           std::span<const double>(w_center_), p + 1, smooth);
    std::vector<Interval> lte(dim, Interval(0.0));
    if (smooth) {
      for (std::size_t i = 0; i < n_; ++i) lte[i] = yc[p + 1][i];
      if (settings_.method != IntegrationMethod::kTaylor) {
        std::vector<S> zs(dim);
        for (std::size_t i = 0; i < dim; ++i) zs[i] = S(z0[i], p + 2);
        const S hs = S::variable(h0, p + 2);
        const auto phi = rk_formula<S>(tableau_, field_, t_, std::span<const S>(zs), hs, n_,
                                       std::span<const double>(w_center_));
        for (std::size_t i = 0; i < n_; ++i) {
          if (!phi[i].smooth()) smooth = false;
          lte[i] = lte[i] - phi[i][p + 1];
        }
      }
    }
    std::vector<Interval> dev, dev2;
    if (smooth && has_disturbance_ && !deviation(tt, h0, hI, a.enclosure, dev, dev2)) smooth = false;

    if (!smooth) {
      a.non_smooth = true;
      a.order_used = 1;
      // Lipschitz first-order bound (file comment): D encloses d/ds f(t, z(t)) along every
      // solution, as coefficient 1 of s -> f(tt + s, Z~ + s F~) with Clarke hulls.
      const std::vector<Interval> f = eval_interval(tt, a.enclosure, true);
      std::vector<S> zs(dim), dzs(dim);
      for (std::size_t i = 0; i < dim; ++i) zs[i] = S{a.enclosure[i], i < n_ ? f[i] : Interval(0.0)};
      evaluate_extended<S>(field_, S::variable(tt, 2), std::span<const S>(zs), n_, std::span<const double>(w_center_),
                           std::span<S>(dzs));
      bool lipschitz = true;
      for (std::size_t i = 0; i < n_; ++i) lipschitz = lipschitz && dzs[i].lipschitz();
      a.end = z_;
      if (lipschitz) {
        std::vector<Num> f0(dim, Num(0.0));
        evaluate_extended<Num>(field_, Num(t_), std::span<const Num>(z_), n_, std::span<const double>(w_center_),
                               std::span<Num>(f0));
        const Interval half_h2 = hI * hI * 0.5;
        for (std::size_t i = 0; i < n_; ++i) {
          const Interval e = half_h2 * dzs[i][1];
          const double tol = settings_.abs_tolerance + settings_.rel_tolerance * Arith::range(z_[i]).mag();
          a.err = std::max(a.err, tol > 0.0 ? e.diam() / tol : 0.0);
          Interval extra = e;
          if (!w_dev_.empty()) extra = extra + hI * w_dev_[i];
          a.end[i] = Arith::add_error(z_[i] + h * f0[i], extra, ctx_);
        }
      } else {
        // Zeroth order (any continuous field; Filippov solutions of a discontinuous one).
        a.order_used = 0;
        for (std::size_t i = 0; i < n_; ++i) a.end[i] = Arith::add_error(z_[i], hI * f[i], ctx_);
      }
    } else {
      const Interval hp = power(hI, order_ + 1);
      if (settings_.method == IntegrationMethod::kTaylor) {
        bool s2 = true;
        const auto c = solution_taylor_coefficients<Num>(field_, Num(t_), std::span<const Num>(z_), n_,
                                                         std::span<const double>(w_center_), p, s2);
        a.end.assign(dim, Num(0.0));
        for (std::size_t i = 0; i < dim; ++i) {
          Num acc = c[p][i];
          for (std::size_t k = p; k-- > 0;) acc = c[k][i] + h * acc;  // Horner in h
          a.end[i] = acc;
        }
      } else {
        a.end = rk_formula<Num>(tableau_, field_, t_, std::span<const Num>(z_), h, n_,
                                std::span<const double>(w_center_));
      }
      for (std::size_t i = 0; i < n_; ++i) {
        const Interval e = hp * lte[i];
        // (the range is only needed for a relative tolerance: it is not free for every Num)
        const double tol = settings_.rel_tolerance == 0.0
                               ? settings_.abs_tolerance
                               : settings_.abs_tolerance + settings_.rel_tolerance * Arith::range(a.end[i]).mag();
        // The deviation's second-order part is an over-estimate of the same order as a
        // local error: it is controlled by the same tolerance.
        const double w2 = has_disturbance_ ? dev2[i].diam() : 0.0;
        a.err = std::max(a.err, tol > 0.0 ? (e.diam() + w2) / tol : 0.0);
        Interval total = e;
        if (has_disturbance_) total = total + dev[i];
        a.end[i] = Arith::add_error(a.end[i], total, ctx_);
      }
      // Parameters are constant: carry them unchanged (exact, keeps their symbols).
      for (std::size_t i = n_; i < dim; ++i) a.end[i] = z_[i];
    }
    for (std::size_t i = 0; i < n_; ++i) {
      const Interval r = Arith::range(a.end[i]);
      if (r.is_empty() || !r.is_bounded()) return a;  // never pass on an unbounded box
    }
    a.proved = true;
    return a;
  }

  void step_towards(double b) {
    for (;;) {
      if (stats_.steps >= settings_.max_steps)
        throw ValidationError("integrator: max_steps reached at t = " + std::to_string(t_));
      double h = settings_.adaptive ? std::min(h_, settings_.max_step) : settings_.fixed_step;
      double t_next = t_ + h;
      // Land on the breakpoint instead of leaving a sliver shorter than 1 % of h.
      bool truncated = false;
      if (t_next >= b || (b - t_next) < 0.01 * h) {
        t_next = b;
        truncated = true;
      }
      if (!(t_next > t_)) throw ValidationError("integrator: step underflow at t = " + std::to_string(t_));
      const double hd = t_next - t_;
      Attempt a = (rounding::sub_down(t_next, t_) == rounding::sub_up(t_next, t_))
                      ? attempt(t_next, hd)                                   // h exact as a double
                      : attempt(t_next, Interval(t_next) - Interval(t_));   // h enclosed
      const bool ok = a.proved && (!settings_.adaptive || a.err <= 1.0);
      if (!ok) {
        if (!settings_.adaptive)
          throw ValidationError("integrator: fixed step of " + std::to_string(hd) + " at t = " + std::to_string(t_) +
                                " could not be validated (a priori enclosure not proved)");
        if (!a.proved) {
          ++stats_.picard_failures;
          h_ = 0.5 * hd;
        } else {
          ++stats_.rejected_steps;
          h_ = hd * std::max(0.1, 0.9 * std::pow(a.err, -1.0 / (a.order_used + 1.0)));
        }
        if (h_ < settings_.min_step)
          throw ValidationError("integrator: step at t = " + std::to_string(t_) + " could not be validated with h >= " +
                                std::to_string(settings_.min_step));
        continue;
      }
      commit(a, t_next);
      if (a.non_smooth) ++stats_.non_smooth_steps;
      if (settings_.adaptive) {
        // No error estimate at order 0: keep h (growing it would only widen the bound).
        const double factor = a.order_used == 0 ? 1.0
                              : a.err > 0.0   ? std::min(4.0, 0.9 * std::pow(a.err, -1.0 / (a.order_used + 1.0)))
                                              : 4.0;
        const double next = std::min(hd * factor, settings_.max_step);
        if (!truncated || next < h_) h_ = std::max(next, settings_.min_step);
      }
      return;
    }
  }

  void commit(Attempt& a, double t_next) {
    TubeStep s;
    s.time = Interval(t_, t_next);
    s.enclosure.assign(a.enclosure.begin(), a.enclosure.begin() + static_cast<std::ptrdiff_t>(n_));
    z_ = std::move(a.end);
    Arith::finish_step(z_, ctx_);
    s.end = state_box();
    // The end box is also inside the a priori enclosure (both are enclosures of y(t_{j+1})).
    for (std::size_t i = 0; i < n_; ++i) s.end[i] &= s.enclosure[i];
    t_ = t_next;
    ++stats_.steps;
    for (const auto& o : observers_) o(s);
    if (record_) tube_.push(std::move(s));
  }

  Field field_;
  InitialValueProblem problem_;
  IntegratorSettings settings_;
  typename Arith::Context ctx_;
  ButcherTableau tableau_;
  int order_ = 2;
  std::size_t n_ = 0;
  std::vector<Num> z_;
  std::vector<double> w_center_;
  std::vector<Interval> w_dev_;
  bool has_disturbance_ = false;
  double t_ = 0.0;
  double h_ = 0.0;
  bool record_ = true;
  std::vector<StepObserver> observers_;
  Tube tube_;
  IntegrationStats stats_;
};

/// Convenience: integrates the problem from problem.t0 to t_end and returns the tube.
/// `stats`, when given, receives the counters.
template <class Num = AffineForm, class Field>
Tube integrate(Field field, const InitialValueProblem& problem, double t_end, const IntegratorSettings& settings,
               std::span<const double> breakpoints = {}, IntegrationStats* stats = nullptr) {
  ValidatedIntegrator<Field, Num> integrator(std::move(field), problem, settings);
  integrator.advance_to(t_end, breakpoints);
  if (stats != nullptr) *stats = integrator.stats();
  return integrator.tube();
}

}  // namespace tubewatch
