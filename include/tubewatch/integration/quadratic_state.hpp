#pragma once
// StateArithmetic<QuadraticForm>: the integrator's state in second-order forms
// (quadratic_form.hpp; contract in state_arithmetic.hpp), so that
// `ValidatedIntegrator<Field, QuadraticForm>` / `integrate<QuadraticForm>(...)`
// keep the products of the uncertainties of the initial state and of the
// constant parameters (the primary symbols) as exact second-order terms.
//
// It mirrors affine_state.hpp, and the same two arguments make it sound:
//   * after each step the error term e of every state component is named, e*eta
//     with a fresh symbol eta (exact: [-e, e] = {e eta}); one fresh symbol per
//     component covers every choice of the per-component errors (see
//     affine_state.hpp). The eta are NOT primary (their ids are above every
//     primary id), so their products are bounded, never kept as second-order terms.
//   * condensation absorbs the smallest first-order terms into e
//     (|x_k eps_k| <= |x_k|), keeping the symbols of the initial state and of the
//     parameters first. Second-order terms are never condensed: there are at most
//     |P|(|P| + 1)/2 of them, P the primary symbols.
// Primary symbols: make() is called first for every component of the initial
// state and for every parameter, so their ids are the smallest of the
// integration; each form made gets primary_limit = its id + 1 and binary
// operations take the larger limit, so after the first step every component
// treats all of them as primary. Cost: second-order terms only arise between
// symbols that actually meet in a product (the drone model: 3 per axis).
#include <algorithm>
#include <cstddef>
#include <vector>

#include "tubewatch/arithmetic/quadratic_form.hpp"
#include "tubewatch/integration/integrator_settings.hpp"
#include "tubewatch/integration/number_traits.hpp"
#include "tubewatch/integration/qr_condensation.hpp"
#include "tubewatch/integration/state_arithmetic.hpp"
#include "tubewatch/integration/symbol_condensation.hpp"

namespace tubewatch {

/// The range of a quadratic form (an enclosure, QuadraticForm::to_interval).
inline Interval range_of(const QuadraticForm& x) noexcept { return x.to_interval(); }

template <>
struct StateArithmetic<QuadraticForm> {
  struct Context {
    explicit Context(std::size_t max_terms_per_component = 0,
                     SymbolCondensation mode = SymbolCondensation::kPerComponent)
        : max_terms(max_terms_per_component), condensation(mode) {}
    NoiseSymbols symbols;
    std::size_t max_terms = 0;               ///< 0: no condensation (first-order terms only)
    SymbolCondensation condensation = SymbolCondensation::kPerComponent;
    std::vector<NoiseSymbolId> initial_ids;  ///< symbols of the initial state and parameters (sorted)
  };

  /// A form with a fresh primary symbol for x (enclosure; exact constant if x is a point).
  static QuadraticForm make(const Interval& x, Context& c) {
    QuadraticForm f(x, c.symbols, true);
    for (const auto& t : f.terms()) c.initial_ids.push_back(t.id);  // ids increase: stays sorted
    return f;
  }
  /// x + e with e in the error term (named at the end of the step).
  static QuadraticForm add_error(const QuadraticForm& x, const Interval& e, Context&) { return x + e; }
  /// The tight range (vertex enumeration of the second-order part).
  static Interval range(const QuadraticForm& x) { return x.to_interval(); }

  /// Condenses and names the error terms of every component (see the file comment).
  static void finish_step(std::vector<QuadraticForm>& z, Context& c) {
    const NoiseSymbolId primary = c.initial_ids.empty() ? 0 : c.initial_ids.back() + 1;
    if (c.condensation == SymbolCondensation::kQrFrame) {  // as the affine state (affine_state.hpp)
      for (auto& x : z) x.raise_primary_limit(primary);
      finish_step_in_qr_frame(z, c.initial_ids, c.max_terms, c.symbols);
      return;
    }
    for (auto& x : z) {
      x.raise_primary_limit(primary);
      if (c.max_terms > 0 && x.size() + 1 > c.max_terms) condense_keeping_initial(x, c.initial_ids, c.max_terms);
      x.name_error_term(c.symbols.fresh());
    }
  }
};

}  // namespace tubewatch
