#pragma once
// Condensation of a form's first-order terms, shared by the affine and the
// quadratic integrator states (affine_state.hpp, quadratic_state.hpp).
//
// Keeps about half of max_terms symbols (so that condensation is amortized over
// steps): the symbols of the initial state and the parameters first (they carry
// the correlation that matters: a parameter and the states it drives), then the
// largest; every other term is absorbed into the error term. Sound:
// |x_k eps_k| <= |x_k| (Form::absorb_terms_into_error); only the correlation the
// absorbed symbols carried is lost, never the enclosure.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <utility>
#include <vector>

#include "tubewatch/arithmetic/noise_symbols.hpp"

namespace tubewatch {

/// Condenses x (a form with terms() and absorb_terms_into_error) as above;
/// `initial_ids` sorted.
template <class Form>
void condense_keeping_initial(Form& x, std::span<const NoiseSymbolId> initial_ids, std::size_t max_terms) {
  const auto is_initial = [&](NoiseSymbolId id) {
    return std::binary_search(initial_ids.begin(), initial_ids.end(), id);
  };
  const std::size_t keep_count = std::max<std::size_t>(1, max_terms / 2);
  std::vector<std::pair<double, NoiseSymbolId>> ranked;  // larger key = kept first
  ranked.reserve(x.size());
  for (const auto& t : x.terms()) ranked.emplace_back(std::fabs(t.coef) + (is_initial(t.id) ? 1e300 : 0.0), t.id);
  std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<NoiseSymbolId> kept;
  for (std::size_t k = 0; k < ranked.size() && k < keep_count; ++k) kept.push_back(ranked[k].second);
  std::sort(kept.begin(), kept.end());
  x.absorb_terms_into_error([&](NoiseSymbolId id) { return std::binary_search(kept.begin(), kept.end(), id); });
}

}  // namespace tubewatch
