#pragma once
// Condensation of an integration's state in a moving orthogonal frame: Lohner's
// QR method, the classical cure of the wrapping effect (R. Lohner, "Enclosing the
// solutions of ordinary initial and boundary value problems", 1987; in zonotope
// terms W. Kuehn, "Rigorously computed orbits of dynamical systems without the
// wrapping effect", Computing 61, 1998; N. Nedialkov, K. Jackson, "A new
// perspective on the wrapping effect in interval methods for IVPs for ODEs",
// 2001). Enclosure, outward-rounded.
//
// Why. The per-component condensation (symbol_condensation.hpp) absorbs a
// component's small symbols into its own error term, and the error terms are
// then named one fresh symbol per component: an axis-aligned box of everything
// that was condensed. The flow rotates and shears that box, the next step boxes
// the result again in the axes, and on a problem whose flow turns the state
// (Laub-Loomis, a limit cycle) the boxes grow step after step: wrapping.
// Lohner boxes the same deviations in a frame that turns with the flow: the
// columns of the deviations' matrix, largest first, orthonormalised (Householder
// QR with column pivoting); the box in that frame is mapped by the next step
// almost without wrapping, because its edges are along what the flow did.
//
// What it does. Let A be the components with a deviation to condense, S the
// symbols that are neither of the initial state nor of the parameters (those
// are never touched: they carry the correlation with the initial set), and
// H = [G | diag(e)] the |A| x (|S| + |A|) matrix of the coefficients of S and of
// the error terms e. Every point of the set is c + (initial part) + g, g = H z,
// z in [-1, 1]^m. With T the QR frame (doubles, |A| x |A|, only approximately
// orthogonal), each component i of A becomes
//   c_i + (initial part)_i + sum_k fl(T_ik r_k) eta_k + [-err_i, err_i]
// with n_a fresh symbols eta_k and
//   r_k   >= sum_j |(T^T H)_kj|                       (interval arithmetic, rounded up)
//   err_i >= sum_k |T_ik r_k - fl(T_ik r_k)|           (the coefficients' rounding)
//          + sum_l |(I - T T^T)_il| sum_j |H_lj|      (T not exactly orthogonal)
// Proof (enclosure): for the actual z, let y = T^T g (exact reals, T the doubles
// used); |y_k| <= sum_j |(T^T H)_kj| |z_j| <= r_k, so eta_k = y_k / r_k lies in
// [-1, 1] (eta_k = 0 when r_k = 0, then y_k = 0). g = T y + (I - T T^T) g, and
// (T y)_i = sum_k T_ik r_k eta_k, which differs from sum_k fl(T_ik r_k) eta_k by at
// most the first part of err_i; |((I - T T^T) g)_i| <= sum_l |(I - T T^T)_il| |g_l|
// and |g_l| <= sum_j |H_lj|: the second part. So g_i = sum_k fl(T_ik r_k) eta_k + d_i,
// |d_i| <= err_i: the new forms hold the old set for one value of (eta, d). The
// symbols of S disappear from every component at once; forms outside A (the
// parameters) hold none of them. The choice of T only decides how tight the
// result is, never whether it encloses.
// Second-order forms (QuadraticForm): the same, on their first-order terms and
// error terms; their second-order terms involve only kept (primary) symbols, so
// the part of the set they describe is untouched and g above is the rest.
// Cost: a QR of an |A| x m matrix per call (|A| = 7, m ~ 21 on Laub-Loomis): a few
// microseconds, small beside a step's field evaluations on affine forms.
#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "tubewatch/arithmetic/affine_form.hpp"
#include "tubewatch/arithmetic/noise_symbols.hpp"
#include "tubewatch/arithmetic/quadratic_form.hpp"

namespace tubewatch {

/// Condenses the symbols of z that are not in `keep_ids` (sorted), and the error
/// terms, into one fresh symbol per component that has any, in the QR frame of
/// the file comment (an enclosure). Returns false, leaving z unchanged, when
/// there is nothing to condense or a coefficient is not finite (the unbounded
/// form: the caller's per-component condensation then applies).
bool condense_in_qr_frame(std::span<AffineForm> z, std::span<const NoiseSymbolId> keep_ids, NoiseSymbols& symbols);
/// The same for second-order forms: their first-order terms and error terms
/// (the second-order terms are among the kept symbols and stay as they are; a
/// second-order term with a condensed symbol returns false).
bool condense_in_qr_frame(std::span<QuadraticForm> z, std::span<const NoiseSymbolId> keep_ids, NoiseSymbols& symbols);

/// The integrator states' step end with SymbolCondensation::kQrFrame
/// (affine_state.hpp, quadratic_state.hpp): once a component holds max_terms
/// symbols or more (0: at every step), the QR condensation above; then every
/// error term left (the frame's own rounding, or this step's errors between
/// condensations) is named with a fresh symbol, so the flow carries it.
template <class Form>
void finish_step_in_qr_frame(std::vector<Form>& z, std::span<const NoiseSymbolId> keep_ids, std::size_t max_terms,
                             NoiseSymbols& symbols) {
  const bool full = std::any_of(z.begin(), z.end(), [&](const Form& x) { return x.size() + 1 > max_terms; });
  if (full) condense_in_qr_frame(std::span<Form>(z), keep_ids, symbols);
  for (auto& x : z) x.name_error_term(symbols.fresh());
}

}  // namespace tubewatch
