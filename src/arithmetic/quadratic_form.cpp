// QuadraticForm arithmetic and range (see quadratic_form.hpp for the method and
// the proof of each enclosure; the rounding of every coefficient is accounted for
// as in AffineForm: TwoSum errors for sums, mul_rounding_bound / rounding_bound for
// products and quotients, all added to the error term with up_add).
#include "tubewatch/arithmetic/quadratic_form.hpp"

#include <algorithm>
#include <cmath>

namespace tubewatch {
namespace {

using affine_detail::mul_rounding_bound;
using affine_detail::rounding_bound;
using affine_detail::two_sum_error;
using affine_detail::up_add;
using quadratic_detail::key_equal;
using quadratic_detail::key_less;

/// Upper bound of a*b for a, b >= 0: next_up(fl(a*b)). Proof: a correctly rounded
/// product is within half an ulp of a*b when normal, within 2^-1075 when subnormal
/// or 0; next_up moves up by at least that much (at least denorm_min = 2^-1074).
/// An overflow gives +inf (an upper bound).
inline double up_mul(double a, double b) noexcept {
  return (a == 0.0 || b == 0.0) ? 0.0 : rounding::next_up(a * b);  // a zero factor: exact
}

/// out = a + sb*b for sorted first-order lists (sb = +-1, exact); the TwoSum error
/// of every combined coefficient is added to rerr. Exact zeros are dropped.
void merge_linear(std::span<const AffineTerm> a, std::span<const AffineTerm> b, double sb, AffineTermList& out,
                  double& rerr) {
  out.clear();
  out.reserve(a.size() + b.size());
  AffineTerm* o = out.data();
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i].id < b[j].id) {
      *o++ = a[i++];
    } else if (b[j].id < a[i].id) {
      *o++ = {b[j].id, sb * b[j].coef};
      ++j;
    } else {
      const double yb = sb * b[j].coef, c = a[i].coef + yb;
      rerr = up_add(rerr, std::fabs(two_sum_error(a[i].coef, yb, c)));
      if (c != 0.0) *o++ = {a[i].id, c};
      ++i;
      ++j;
    }
  }
  for (; i < a.size(); ++i) *o++ = a[i];
  for (; j < b.size(); ++j) *o++ = {b[j].id, sb * b[j].coef};
  out.set_size(static_cast<std::size_t>(o - out.data()));
}

/// The same for sorted second-order lists.
void merge_quadratic(std::span<const QuadraticTerm> a, std::span<const QuadraticTerm> b, double sb,
                     QuadraticForm::QuadraticTermList& out, double& rerr) {
  out.clear();
  out.reserve(a.size() + b.size());
  QuadraticTerm* o = out.data();
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (key_less(a[i], b[j])) {
      *o++ = a[i++];
    } else if (key_less(b[j], a[i])) {
      *o++ = {b[j].i, b[j].j, sb * b[j].coef};
      ++j;
    } else {
      const double yb = sb * b[j].coef, c = a[i].coef + yb;
      rerr = up_add(rerr, std::fabs(two_sum_error(a[i].coef, yb, c)));
      if (c != 0.0) *o++ = {a[i].i, a[i].j, c};
      ++i;
      ++j;
    }
  }
  for (; i < a.size(); ++i) *o++ = a[i];
  for (; j < b.size(); ++j) *o++ = {b[j].i, b[j].j, sb * b[j].coef};
  out.set_size(static_cast<std::size_t>(o - out.data()));
}

}  // namespace

QuadraticForm QuadraticForm::add(const QuadraticForm& x, const QuadraticForm& y, bool negate_y) {
  if (x.is_empty() || y.is_empty()) return empty();
  if (!x.is_bounded() || !y.is_bounded()) return entire();
  const double sy = negate_y ? -1.0 : 1.0;
  QuadraticForm z;
  z.limit_ = std::max(x.limit_, y.limit_);
  const double yc = sy * y.center_;
  z.center_ = x.center_ + yc;
  double rerr = std::fabs(two_sum_error(x.center_, yc, z.center_));
  merge_linear(x.lin_.span(), y.lin_.span(), sy, z.lin_, rerr);
  merge_quadratic(x.quad_.span(), y.quad_.span(), sy, z.quad_, rerr);
  z.err_ = up_add(up_add(x.err_, y.err_), rerr);
  if (rerr != rerr) z.err_ = rerr;  // an overflow inside TwoSum: unbounded
  z.normalize();
  return z;
}

QuadraticForm QuadraticForm::add_constant(const QuadraticForm& x, double c) {
  if (x.is_empty() || !std::isfinite(c)) return empty();
  QuadraticForm z(x);
  if (!z.is_bounded()) return z;
  z.drop_cached_range();
  z.center_ = x.center_ + c;
  const double e = two_sum_error(x.center_, c, z.center_);
  if (e != e) return entire();
  z.err_ = up_add(z.err_, std::fabs(e));
  z.normalize();
  return z;
}

QuadraticForm QuadraticForm::constant_minus(double c, const QuadraticForm& x) {
  if (x.is_empty() || !std::isfinite(c)) return empty();
  if (!x.is_bounded()) return entire();
  QuadraticForm z(x);  // negated in place (exact), then c added as in add_constant
  z.drop_cached_range();
  for (AffineTerm& t : z.lin_) t.coef = -t.coef;
  for (QuadraticTerm& q : z.quad_) q.coef = -q.coef;
  z.center_ = c - x.center_;
  const double e = two_sum_error(c, -x.center_, z.center_);
  if (e != e) return entire();
  z.err_ = up_add(z.err_, std::fabs(e));
  z.normalize();
  return z;
}

QuadraticForm QuadraticForm::add_interval(const QuadraticForm& x, const Interval& i) {
  if (x.is_empty() || i.is_empty()) return empty();
  if (!i.is_bounded()) return entire();
  QuadraticForm z = add_constant(x, i.mid());
  if (z.is_empty()) return z;
  z.err_ = up_add(z.err_, i.rad());  // [mid - rad, mid + rad] contains i
  z.normalize();
  return z;
}

QuadraticForm QuadraticForm::scale(const QuadraticForm& x, double a) {
  if (x.is_empty() || !std::isfinite(a)) return empty();
  if (a == 0.0) return QuadraticForm();  // 0 * x = 0 exactly
  if (!x.is_bounded()) return entire();
  if (a == 1.0) return x;  // exact

  QuadraticForm z;
  z.limit_ = x.limit_;
  z.center_ = a * x.center_;
  double rerr = mul_rounding_bound(a, x.center_, z.center_);
  z.lin_.reserve(x.lin_.size());
  affine_detail::scale_terms(x.lin_.span(), a, z.lin_, &rerr);
  z.quad_.reserve(x.quad_.size());
  QuadraticTerm* q = z.quad_.data();
  for (const QuadraticTerm& t : x.quad_) {
    const double c = a * t.coef;
    rerr = up_add(rerr, mul_rounding_bound(a, t.coef, c));
    if (c != 0.0) *q++ = {t.i, t.j, c};
  }
  z.quad_.set_size(static_cast<std::size_t>(q - z.quad_.data()));
  z.err_ = up_add(up_mul(std::fabs(a), x.err_), rerr);
  z.normalize();
  return z;
}

QuadraticForm QuadraticForm::divide(const QuadraticForm& x, double a) {
  if (x.is_empty() || !std::isfinite(a) || a == 0.0) return empty();
  if (!x.is_bounded()) return entire();
  QuadraticForm z;
  z.limit_ = x.limit_;
  z.center_ = x.center_ / a;
  double rerr = rounding_bound(z.center_, x.center_ == 0.0);
  z.lin_.reserve(x.lin_.size());
  AffineTerm* o = z.lin_.data();
  for (const AffineTerm& t : x.lin_) {
    const double c = t.coef / a;
    rerr = up_add(rerr, rounding_bound(c, false));
    if (c != 0.0) *o++ = {t.id, c};
  }
  z.lin_.set_size(static_cast<std::size_t>(o - z.lin_.data()));
  z.quad_.reserve(x.quad_.size());
  QuadraticTerm* q = z.quad_.data();
  for (const QuadraticTerm& t : x.quad_) {
    const double c = t.coef / a;
    rerr = up_add(rerr, rounding_bound(c, false));
    if (c != 0.0) *q++ = {t.i, t.j, c};
  }
  z.quad_.set_size(static_cast<std::size_t>(q - z.quad_.data()));
  z.err_ = up_add(rounding::div_up(x.err_, std::fabs(a)), rerr);
  z.normalize();
  return z;
}

QuadraticForm QuadraticForm::mul_interval(const QuadraticForm& x, const Interval& i) {
  if (x.is_empty() || i.is_empty()) return empty();
  if (i == Interval(0.0)) return QuadraticForm();
  if (!i.is_bounded()) return x.is_exact_zero() ? QuadraticForm() : entire();
  QuadraticForm z = scale(x, i.mid());
  if (z.is_empty() || !z.is_bounded()) return z;
  // x*i - mid(i)*x = x*(i - mid(i)), |.| <= mag(range of x) * rad(i)
  z.err_ = up_add(z.err_, rounding::mul_up(x.to_interval().mag(), i.rad()));
  z.normalize();
  return z;
}

QuadraticForm QuadraticForm::mul(const QuadraticForm& x, const QuadraticForm& y) {
  using namespace rounding;
  if (x.is_empty() || y.is_empty()) return empty();
  if (!x.is_bounded() || !y.is_bounded()) {
    const bool x0 = x.is_bounded() && x.is_exact_zero(), y0 = y.is_bounded() && y.is_exact_zero();
    return (x0 || y0) ? QuadraticForm() : entire();
  }
  const NoiseSymbolId lim = std::max(x.limit_, y.limit_);
  QuadraticForm z;
  z.limit_ = lim;
  const double xc = x.center_, yc = y.center_;
  double rerr = 0.0;  // rounding errors of the computed coefficients
  double rem = 0.0;   // magnitude of the terms bounded instead of represented

  // ---- first order X0 L_y + Y0 L_x, and the shared non-primary symbols --------
  z.lin_.reserve(x.lin_.size() + y.lin_.size());
  // shared non-primary symbol k: x_k y_k eps_k^2 in [min(0, .), max(0, .)]
  affine_detail::DiagonalSums d;
  affine_detail::product_first_order(x.lin_.span(), xc, y.lin_.span(), yc, z.lin_, &rerr, &d,
                                     [lim](NoiseSymbolId id) { return id >= lim; });
  const double pos_lo = d.pos_lo, pos_hi = d.pos_hi, neg_lo = d.neg_lo, neg_hi = d.neg_hi;

  // ---- second order: X0 Q_y + Y0 Q_x + (primary part of L_x L_y) --------------
  SmallList<QuadraticTerm, 48> qb;
  qb.reserve(x.quad_.size() + y.quad_.size());
  for (const QuadraticTerm& q : y.quad_) {
    const double c = xc * q.coef;
    rerr = up_add(rerr, mul_rounding_bound(xc, q.coef, c));
    if (c != 0.0) qb.push_back({q.i, q.j, c});
  }
  for (const QuadraticTerm& q : x.quad_) {
    const double c = yc * q.coef;
    rerr = up_add(rerr, mul_rounding_bound(yc, q.coef, c));
    if (c != 0.0) qb.push_back({q.i, q.j, c});
  }
  double px = 0.0, nx = 0.0, py = 0.0, ny = 0.0;  // |P_x|, |N_x|, |P_y|, |N_y| rounded up
  for (const AffineTerm& t : x.lin_) {
    double& acc = t.id < lim ? px : nx;
    acc = up_add(acc, std::fabs(t.coef));
  }
  for (const AffineTerm& t : y.lin_) {
    double& acc = t.id < lim ? py : ny;
    acc = up_add(acc, std::fabs(t.coef));
  }
  for (const AffineTerm& a : x.lin_) {
    if (a.id >= lim) break;  // sorted ids: the primary symbols come first
    for (const AffineTerm& b : y.lin_) {
      if (b.id >= lim) break;
      const double c = a.coef * b.coef;
      rerr = up_add(rerr, mul_rounding_bound(a.coef, b.coef, c));
      if (c != 0.0) qb.push_back({std::min(a.id, b.id), std::max(a.id, b.id), c});
    }
  }
  std::sort(qb.begin(), qb.end(), key_less);
  z.quad_.reserve(qb.size());
  {
    QuadraticTerm* out = z.quad_.data();
    for (std::size_t k = 0; k < qb.size();) {
      double c = qb[k].coef;
      std::size_t l = k + 1;
      for (; l < qb.size() && key_equal(qb[l], qb[k]); ++l) {
        const double s = c + qb[l].coef;
        rerr = up_add(rerr, std::fabs(two_sum_error(c, qb[l].coef, s)));
        c = s;
      }
      if (c != 0.0) *out++ = {qb[k].i, qb[k].j, c};
      k = l;
    }
    z.quad_.set_size(static_cast<std::size_t>(out - z.quad_.data()));
  }

  // ---- the products of L_x L_y that involve a non-primary symbol -------------
  const double t_lo = std::max(0.0, sub_down(pos_lo, neg_hi));  // sum |x_k y_k| (shared non-primary)
  const double o_up =
      std::max(0.0, sub_up(up_add(up_add(up_mul(nx, ny), up_mul(nx, py)), up_mul(px, ny)), t_lo));
  const double q_lo = sub_down(neg_lo, o_up), q_hi = add_up(pos_hi, o_up);
  double shift = 0.0, q_rad = o_up;
  if (pos_hi != 0.0 || neg_lo != 0.0) {
    shift = 0.5 * q_lo + 0.5 * q_hi;  // any double will do; this one is central
    if (!std::isfinite(shift)) return entire();
    q_rad = std::max(sub_up(q_hi, shift), sub_up(shift, q_lo));
  }

  // ---- third order: L_x Q_y + L_y Q_x, Chebyshev-reduced monomials -------------
  SmallList<AffineTerm, 32> lb;
  auto cubic = [&](const AffineTerm& k, const QuadraticTerm& q) {
    const double c = k.coef * q.coef;
    rerr = up_add(rerr, mul_rounding_bound(k.coef, q.coef, c));
    if (c == 0.0) return;
    NoiseSymbolId target;
    double factor, residual;
    if (q.i == q.j && k.id == q.i) {  // c eps^3 = (3c/4) eps + (c/4) T3(eps)
      target = k.id;
      factor = 0.75;
      residual = 0.25;
    } else if (q.i == q.j) {  // c eps_i^2 eps_k = (c/2) eps_k + c eps_k (eps_i^2 - 1/2)
      target = k.id;
      factor = 0.5;
      residual = 0.5;
    } else if (k.id == q.i || k.id == q.j) {  // c eps_k^2 eps_o = (c/2) eps_o + ...
      target = k.id == q.i ? q.j : q.i;
      factor = 0.5;
      residual = 0.5;
    } else {
      rem = up_add(rem, std::fabs(c));
      return;
    }
    const double l = factor * c;
    rerr = up_add(rerr, mul_rounding_bound(factor, c, l));
    if (l != 0.0) lb.push_back({target, l});
    rem = up_add(rem, up_mul(std::fabs(c), residual));
  };
  if (!y.quad_.empty())
    for (const AffineTerm& k : x.lin_)
      for (const QuadraticTerm& q : y.quad_) cubic(k, q);
  if (!x.quad_.empty())
    for (const AffineTerm& k : y.lin_)
      for (const QuadraticTerm& q : x.quad_) cubic(k, q);
  if (!lb.empty()) {
    std::sort(lb.begin(), lb.end(), [](const AffineTerm& a, const AffineTerm& b) { return a.id < b.id; });
    // combine equal ids of lb (exactly as a merge would), then merge into z.lin_
    AffineTerm* out = lb.begin();
    for (std::size_t k = 0; k < lb.size();) {
      double c = lb[k].coef;
      std::size_t l = k + 1;
      for (; l < lb.size() && lb[l].id == lb[k].id; ++l) {
        const double s = c + lb[l].coef;
        rerr = up_add(rerr, std::fabs(two_sum_error(c, lb[l].coef, s)));
        c = s;
      }
      if (c != 0.0) *out++ = {lb[k].id, c};
      k = l;
    }
    lb.set_size(static_cast<std::size_t>(out - lb.begin()));
    AffineTermList merged;
    merge_linear(z.lin_.span(), lb.span(), 1.0, merged, rerr);
    z.lin_ = std::move(merged);
  }

  // ---- fourth order and the error parts ---------------------------------------
  const double qx = x.quadratic_norm(), qy = y.quadratic_norm();
  rem = up_add(rem, up_mul(qx, qy));
  const double mx = up_add(up_add(std::fabs(xc), up_add(px, nx)), qx);  // |X'| bound
  const double my = up_add(up_add(std::fabs(yc), up_add(py, ny)), qy);
  double e = up_add(up_mul(mx, y.err_), up_mul(my, x.err_));
  e = up_add(e, up_mul(x.err_, y.err_));

  const double p0 = xc * yc;
  rerr = up_add(rerr, mul_rounding_bound(xc, yc, p0));
  z.center_ = p0 + shift;
  rerr = up_add(rerr, std::fabs(two_sum_error(p0, shift, z.center_)));
  e = up_add(e, q_rad);
  e = up_add(e, rem);
  z.err_ = up_add(e, rerr);
  if (rerr != rerr || rem != rem) z.err_ = rounding::kInf;
  z.normalize();
  return z;
}

Interval QuadraticForm::compute_interval() const noexcept {
  using namespace rounding;
  if (is_empty()) return Interval::empty();
  if (!is_bounded()) return Interval::entire();
  double r = err_;  // magnitude of the part independent of the second-order symbols
  if (quad_.empty()) {
    for (const AffineTerm& t : lin_) r = up_add(r, std::fabs(t.coef));
    return Interval::from_bounds_unchecked(sub_down(center_, r), add_up(center_, r));
  }
  constexpr std::size_t K = kMaxEnumeratedSymbols;
  NoiseSymbolId ids[K];
  std::size_t k = 0;
  bool enumerate = true;
  auto find = [&](NoiseSymbolId id) -> std::size_t {
    for (std::size_t i = 0; i < k; ++i)
      if (ids[i] == id) return i;
    return K;
  };
  for (const QuadraticTerm& q : quad_) {
    for (NoiseSymbolId id : {q.i, q.j}) {
      if (find(id) != K) continue;
      if (k == K) {
        enumerate = false;
        break;
      }
      ids[k++] = id;
    }
    if (!enumerate) break;
  }
  if (!enumerate) {
    // Per-term bound: x_ii eps_i^2 in [min(0, x_ii), max(0, x_ii)], |x_ij eps_i eps_j| <= |x_ij|.
    double lo = 0.0, hi = 0.0;
    for (const AffineTerm& t : lin_) r = up_add(r, std::fabs(t.coef));
    for (const QuadraticTerm& q : quad_) {
      if (q.i != q.j) r = up_add(r, std::fabs(q.coef));
      else if (q.coef > 0.0) hi = add_up(hi, q.coef);
      else lo = add_down(lo, q.coef);
    }
    return Interval::from_bounds_unchecked(sub_down(add_down(center_, lo), r), add_up(add_up(center_, hi), r));
  }
  double l[K] = {}, d[K] = {}, g[K] = {};
  constexpr std::size_t kOff = K * (K - 1) / 2;
  std::size_t oa[kOff], ob[kOff];
  double oc[kOff];
  std::size_t no = 0;
  for (const AffineTerm& t : lin_) {
    const std::size_t i = find(t.id);
    if (i == K) r = up_add(r, std::fabs(t.coef));
    else l[i] = t.coef;
  }
  for (const QuadraticTerm& q : quad_) {
    const std::size_t a = find(q.i), b = find(q.j);
    if (a == b) {
      d[a] = q.coef;  // one term per monomial in a normalized form
    } else {
      oa[no] = a;
      ob[no] = b;
      oc[no] = q.coef;
      ++no;
      g[a] = up_add(g[a], std::fabs(q.coef));
      g[b] = up_add(g[b], std::fabs(q.coef));
    }
  }
  // D_i for the max (sum rounded up) and for the min (rounded down), see the header.
  double dmax = 0.0, dmin = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    const double grad_rad = up_add(g[i], 2.0 * std::fabs(d[i]));  // 2|d| exact (or +inf)
    const bool monotone = std::fabs(l[i]) > grad_rad;
    if (d[i] >= 0.0 || monotone) dmax = add_up(dmax, d[i]);
    if (d[i] <= 0.0 || monotone) dmin = add_down(dmin, d[i]);
  }
  // The vertex values P(v) = sum_i v_i l_i + sum_{i<j} v_i v_j x_ij (without the D_i)
  // are first summed in round-to-nearest: every term is a coefficient or its
  // negation (exact), and any order of recursive summation of n terms errs by at
  // most gamma_{n-1} sum |terms| (Higham, "Accuracy and stability of numerical
  // algorithms", 2nd ed., sec. 4.2, eq. (4.4); additions have no underflow error),
  // gamma_m = m u / (1 - m u) <= m 2^-52 for m u <= 1/2, u = 2^-53: the bound
  // `slack`. v and -v share the bilinear part: P(-v) = -L(v) + B(v). Then only the
  // vertices whose value is within 2 slack of the best are summed again with
  // directed rounding: any other vertex w has P(w) <= fl(w) + slack < best - slack
  // <= P(v_best) <= the directed bound of v_best, so it cannot be the maximum.
  double abs_sum = 0.0;
  for (std::size_t i = 0; i < k; ++i) abs_sum = up_add(abs_sum, std::fabs(l[i]));
  for (std::size_t t = 0; t < no; ++t) abs_sum = up_add(abs_sum, std::fabs(oc[t]));
  const double slack = up_mul(abs_sum, static_cast<double>(k + no) * 0x1p-52);
  double vals[std::size_t{1} << K];
  const std::size_t vertices = std::size_t{1} << k, half = vertices / 2;  // k >= 1
  double best_hi = -kInf, best_lo = kInf;
  for (std::size_t mask = 0; mask < half; ++mask) {
    double lin = 0.0, bil = 0.0;
    for (std::size_t i = 0; i < k; ++i) lin += ((mask >> i) & 1u) ? l[i] : -l[i];
    for (std::size_t t = 0; t < no; ++t) bil += ((((mask >> oa[t]) ^ (mask >> ob[t])) & 1u) == 0) ? oc[t] : -oc[t];
    const double p1 = lin + bil, p2 = bil - lin;  // mask and its complement
    vals[mask] = p1;
    vals[mask ^ (vertices - 1)] = p2;
    best_hi = std::max(best_hi, std::max(p1, p2));
    best_lo = std::min(best_lo, std::min(p1, p2));
  }
  const double cut_hi = sub_down(best_hi, 2.0 * slack), cut_lo = add_up(best_lo, 2.0 * slack);
  if (!std::isfinite(cut_hi) || !std::isfinite(cut_lo)) return Interval::entire();
  double up = -kInf, down = kInf;
  for (std::size_t mask = 0; mask < vertices; ++mask) {
    const bool hi_candidate = vals[mask] >= cut_hi, lo_candidate = vals[mask] <= cut_lo;
    if (!hi_candidate && !lo_candidate) continue;
    double h = 0.0, w = 0.0;
    for (std::size_t i = 0; i < k; ++i) {
      const double v = ((mask >> i) & 1u) ? l[i] : -l[i];
      h = add_up(h, v);
      w = add_down(w, v);
    }
    for (std::size_t t = 0; t < no; ++t) {
      const double v = ((((mask >> oa[t]) ^ (mask >> ob[t])) & 1u) == 0) ? oc[t] : -oc[t];
      h = add_up(h, v);
      w = add_down(w, v);
    }
    if (hi_candidate) up = std::max(up, h);
    if (lo_candidate) down = std::min(down, w);
  }
  const double hi = add_up(add_up(add_up(center_, dmax), up), r);
  const double lo = sub_down(add_down(add_down(center_, dmin), down), r);
  if (hi != hi || lo != lo) return Interval::entire();
  return Interval::from_bounds_unchecked(lo, hi);
}

AffineForm QuadraticForm::to_affine() const {
  using namespace rounding;
  if (is_empty()) return AffineForm::empty();
  if (!is_bounded()) return AffineForm::entire();
  double lo = 0.0, hi = 0.0, off = 0.0;
  for (const QuadraticTerm& q : quad_) {
    if (q.i != q.j) off = add_up(off, std::fabs(q.coef));
    else if (q.coef > 0.0) hi = add_up(hi, q.coef);
    else lo = add_down(lo, q.coef);
  }
  const double q_lo = sub_down(lo, off), q_hi = add_up(hi, off);
  const double shift = 0.5 * q_lo + 0.5 * q_hi;
  if (!std::isfinite(shift)) return AffineForm::entire();
  const double q_rad = std::max(sub_up(q_hi, shift), sub_up(shift, q_lo));
  // center + terms: sums of forms with distinct symbols are exact (no common id).
  AffineForm a(center_);
  for (const AffineTerm& t : lin_) a = a + AffineForm::with_symbol(0.0, t.id, t.coef);
  a = a + shift;  // rounding accounted for by AffineForm (TwoSum)
  const double e = up_add(err_, q_rad);
  if (!(e < kInf)) return AffineForm::entire();
  return a + Interval(-e, e);
}

// ---- non-polynomial functions (through to_affine, see the header) -------------

QuadraticForm sqrt(const QuadraticForm& x) { return x.is_empty() ? x : lift_affine(sqrt(x.to_affine()), x); }
QuadraticForm inv(const QuadraticForm& x) { return x.is_empty() ? x : lift_affine(inv(x.to_affine()), x); }
QuadraticForm exp(const QuadraticForm& x) { return x.is_empty() ? x : lift_affine(exp(x.to_affine()), x); }
QuadraticForm log(const QuadraticForm& x) { return x.is_empty() ? x : lift_affine(log(x.to_affine()), x); }
QuadraticForm sin(const QuadraticForm& x) { return x.is_empty() ? x : lift_affine(sin(x.to_affine()), x); }
QuadraticForm cos(const QuadraticForm& x) { return x.is_empty() ? x : lift_affine(cos(x.to_affine()), x); }
QuadraticForm tan(const QuadraticForm& x) { return x.is_empty() ? x : lift_affine(tan(x.to_affine()), x); }
QuadraticForm atan(const QuadraticForm& x) { return x.is_empty() ? x : lift_affine(atan(x.to_affine()), x); }

QuadraticForm abs(const QuadraticForm& x) {
  if (x.is_empty()) return x;
  const Interval X = x.to_interval();
  if (X.lb() >= 0.0) return x;
  if (X.ub() <= 0.0) return -x;
  return lift_affine(abs(x.to_affine()), x);
}

QuadraticForm min(const QuadraticForm& x, const QuadraticForm& y) {
  const Interval d = (x - y).to_interval();
  if (d.is_empty()) return QuadraticForm::empty();
  if (d.ub() <= 0.0) return x;
  if (d.lb() >= 0.0) return y;
  return (x + y - abs(x - y)) * 0.5;  // exact identity, each step an enclosure
}

QuadraticForm max(const QuadraticForm& x, const QuadraticForm& y) {
  const Interval d = (x - y).to_interval();
  if (d.is_empty()) return QuadraticForm::empty();
  if (d.ub() <= 0.0) return y;
  if (d.lb() >= 0.0) return x;
  return (x + y + abs(x - y)) * 0.5;
}

QuadraticForm pow(const QuadraticForm& x, int n) {
  if (x.is_empty()) return x;
  if (n == 0) return QuadraticForm(1.0);
  const bool negative = n < 0;
  // -(n + 1) + 1 avoids the overflow of -n for INT_MIN.
  const unsigned m = negative ? static_cast<unsigned>(-(n + 1)) + 1u : static_cast<unsigned>(n);
  QuadraticForm p(1.0), base = x;
  for (unsigned k = m; k != 0; k >>= 1) {
    if (k & 1u) p = p * base;
    if (k > 1u) base = sqr(base);
  }
  return negative ? inv(p) : p;
}

}  // namespace tubewatch
