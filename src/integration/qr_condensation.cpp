#include "tubewatch/integration/qr_condensation.hpp"

// Eigen only here (a private dependency of the integration layer): its
// Householder QR with column pivoting gives the frame. The frame only has to be
// a matrix of doubles; the enclosure is proved in interval arithmetic below,
// whatever Eigen returns (qr_condensation.hpp).
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/arithmetic/rounding.hpp"

namespace tubewatch {

namespace {

// The second-order terms of a QuadraticForm are among its primary symbols, the
// kept ones; a form that had one with a condensed symbol would keep it while
// the symbol is reinterpreted: refuse (never happens in the integrator).
bool second_order_is_kept(const AffineForm&, const auto&) { return true; }
bool second_order_is_kept(const QuadraticForm& x, const auto& kept) {
  for (const QuadraticTerm& q : x.quadratic_terms()) {
    if (!kept(q.i) || !kept(q.j)) return false;
  }
  return true;
}

template <class Form>
bool condense(std::span<Form> z, std::span<const NoiseSymbolId> keep_ids, NoiseSymbols& symbols) {
  const auto kept = [&](NoiseSymbolId id) { return std::binary_search(keep_ids.begin(), keep_ids.end(), id); };
  // The components with something to condense, and the symbols to condense.
  std::vector<std::size_t> rows;
  std::vector<NoiseSymbolId> ids;
  for (std::size_t i = 0; i < z.size(); ++i) {
    const Form& x = z[i];
    if (x.is_empty() || !x.is_bounded() || !second_order_is_kept(x, kept)) return false;
    bool any = x.error() > 0.0;
    for (const AffineTerm& t : x.terms()) {
      if (!kept(t.id)) {
        ids.push_back(t.id);
        any = true;
      }
    }
    if (any) rows.push_back(i);
  }
  if (rows.empty()) return false;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const auto na = static_cast<Eigen::Index>(rows.size());

  // H = [G | diag(e)] (the error columns only for e_i > 0).
  std::vector<Eigen::Index> error_col(rows.size(), -1);
  Eigen::Index m = static_cast<Eigen::Index>(ids.size());
  for (std::size_t a = 0; a < rows.size(); ++a) {
    if (z[rows[a]].error() > 0.0) error_col[a] = m++;
  }
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(na, m);
  for (std::size_t a = 0; a < rows.size(); ++a) {
    const Form& x = z[rows[a]];
    for (const AffineTerm& t : x.terms()) {
      if (kept(t.id)) continue;
      const auto j = std::lower_bound(ids.begin(), ids.end(), t.id) - ids.begin();
      h(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(j)) = t.coef;
    }
    if (error_col[a] >= 0) h(static_cast<Eigen::Index>(a), error_col[a]) = x.error();
  }

  // The frame: the columns largest first, orthonormalised.
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(h);
  const Eigen::MatrixXd frame = qr.householderQ() * Eigen::MatrixXd::Identity(na, na);
  if (!frame.allFinite()) return false;

  // r_k >= sum_j |(T^T H)_kj|, in interval arithmetic.
  std::vector<double> r(rows.size(), 0.0);
  for (Eigen::Index k = 0; k < na; ++k) {
    double rk = 0.0;
    for (Eigen::Index j = 0; j < m; ++j) {
      Interval s(0.0);
      for (Eigen::Index i = 0; i < na; ++i) {
        if (h(i, j) != 0.0) s = s + Interval(frame(i, k)) * Interval(h(i, j));
      }
      rk = rounding::add_up(rk, s.mag());
    }
    r[static_cast<std::size_t>(k)] = rk;
  }
  // sum_j |H_lj|, rounded up.
  std::vector<double> row_sum(rows.size(), 0.0);
  for (Eigen::Index l = 0; l < na; ++l) {
    double s = 0.0;
    for (Eigen::Index j = 0; j < m; ++j) s = rounding::add_up(s, std::fabs(h(l, j)));
    row_sum[static_cast<std::size_t>(l)] = s;
  }

  std::vector<NoiseSymbolId> eta(rows.size());
  for (auto& e : eta) e = symbols.fresh();  // larger than every id in z
  std::vector<AffineTerm> added(rows.size());
  for (std::size_t a = 0; a < rows.size(); ++a) {
    const auto i = static_cast<Eigen::Index>(a);
    double err = 0.0;
    for (Eigen::Index k = 0; k < na; ++k) {
      const Interval p = Interval(frame(i, k)) * Interval(r[static_cast<std::size_t>(k)]);
      const double coef = p.mid();
      added[static_cast<std::size_t>(k)] = {eta[static_cast<std::size_t>(k)], coef};
      err = rounding::add_up(err, (p - Interval(coef)).mag());
    }
    // sum_l |(I - T T^T)_il| sum_j |H_lj|.
    for (Eigen::Index l = 0; l < na; ++l) {
      Interval e(i == l ? 1.0 : 0.0);
      for (Eigen::Index k = 0; k < na; ++k) e = e - Interval(frame(i, k)) * Interval(frame(l, k));
      err = rounding::add_up(err, rounding::mul_up(e.mag(), row_sum[static_cast<std::size_t>(l)]));
    }
    z[rows[a]].replace_terms_and_error(kept, added, err);
  }
  return true;
}

}  // namespace

bool condense_in_qr_frame(std::span<AffineForm> z, std::span<const NoiseSymbolId> keep_ids, NoiseSymbols& symbols) {
  return condense(z, keep_ids, symbols);
}
bool condense_in_qr_frame(std::span<QuadraticForm> z, std::span<const NoiseSymbolId> keep_ids, NoiseSymbols& symbols) {
  return condense(z, keep_ids, symbols);
}

}  // namespace tubewatch
