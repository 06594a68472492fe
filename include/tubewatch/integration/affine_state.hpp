#pragma once
// StateArithmetic<AffineForm>: the integrator's state in affine arithmetic
// (see state_arithmetic.hpp for the contract).
//
// Why the error terms are named after each step. An AffineForm keeps an
// anonymous error term [-e, e] (rounding, the quadratic remainders of products,
// the truncation error added at the end of a step). The anonymous term never
// cancels: in x + h*(a*(w - x) + b) the error of x enters once with +1 and
// once with -h*a, and the form adds both magnitudes, (1 + h*a)*e, where the
// flow actually contracts it to (1 - h*a)*e. Over many steps that is an
// exponential blow-up of e. So after each step every state component's error
// term is replaced by e*eta with a fresh symbol eta (AffineForm::name_error_term,
// exact: [-e, e] = {e*eta : eta in [-1, 1]}): from then on the flow transforms
// it linearly like any other uncertainty, and contraction is kept.
// Soundness of one fresh symbol per component: the form of component i says
// "y_i = x_i(eps) + d_i for some d_i in [-e_i, e_i]"; the d_i may depend on
// everything, and independent fresh eta_i, one per component, cover every
// choice of (d_1, ..., d_n) in the product box. Later computations are then
// functions of (eps, eta), valid for the actual value of (eps, eta).
//
// Condensation (bounded cost): when a component holds `max_terms` symbols or
// more, its smallest terms are absorbed into its error term
// (AffineForm::absorb_terms_into_error, sound: |x_k eps_k| <= |x_k|), keeping
// the symbols of the initial state and of the parameters first (they carry the
// correlation that matters: a parameter and the states it drives), then the
// largest; the error is then named as above. Only the correlation carried by
// the absorbed symbols is lost, never the enclosure. With
// SymbolCondensation::kQrFrame, the condensed deviations are boxed in a frame
// that turns with the flow instead (Lohner's method, qr_condensation.hpp).
#include <algorithm>
#include <cstddef>
#include <vector>

#include "tubewatch/arithmetic/affine_form.hpp"
#include "tubewatch/integration/integrator_settings.hpp"
#include "tubewatch/integration/number_traits.hpp"
#include "tubewatch/integration/qr_condensation.hpp"
#include "tubewatch/integration/state_arithmetic.hpp"
#include "tubewatch/integration/symbol_condensation.hpp"

namespace tubewatch {

/// The range of an affine form (an enclosure).
inline Interval range_of(const AffineForm& x) noexcept { return x.to_interval(); }

template <>
struct StateArithmetic<AffineForm> {
  struct Context {
    explicit Context(std::size_t max_terms_per_component = 0,
                     SymbolCondensation mode = SymbolCondensation::kPerComponent)
        : max_terms(max_terms_per_component), condensation(mode) {}
    NoiseSymbols symbols;
    std::size_t max_terms = 0;                 ///< 0: no condensation (kPerComponent)
    SymbolCondensation condensation = SymbolCondensation::kPerComponent;
    std::vector<NoiseSymbolId> initial_ids;    ///< symbols of the initial state and parameters (sorted)
  };

  /// A form with a fresh symbol for x (enclosure; exact constant if x is a point).
  static AffineForm make(const Interval& x, Context& c) {
    AffineForm f(x, c.symbols);
    for (const auto& t : f.terms()) c.initial_ids.push_back(t.id);  // ids increase: stays sorted
    return f;
  }
  /// x + e with e in the error term (named at the end of the step, see above).
  static AffineForm add_error(const AffineForm& x, const Interval& e, Context&) { return x + e; }
  static Interval range(const AffineForm& x) { return x.to_interval(); }

  /// Condenses and names the error terms of every component (see the file comment).
  /// Constant parameters carry no error term (the integrator copies them), so they
  /// keep their single symbol.
  /// With kQrFrame: once a component holds max_terms symbols or more, every
  /// deviation that is not of the initial state or the parameters, this step's
  /// errors included, goes into the QR frame (qr_condensation.hpp), one symbol
  /// per component; between condensations the symbols are carried by the flow,
  /// which never wraps them (condensing at every step wrapped a little at every
  /// step: Laub-Loomis grew 100x its first-order width).
  static void finish_step(std::vector<AffineForm>& z, Context& c) {
    if (c.condensation == SymbolCondensation::kQrFrame) {
      finish_step_in_qr_frame(z, c.initial_ids, c.max_terms, c.symbols);
      return;
    }
    for (auto& x : z) {
      if (c.max_terms > 0 && x.size() + 1 > c.max_terms) condense_keeping_initial(x, c.initial_ids, c.max_terms);
      x.name_error_term(c.symbols.fresh());
    }
  }
};

}  // namespace tubewatch
