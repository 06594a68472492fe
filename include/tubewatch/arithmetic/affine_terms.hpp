#pragma once
// AffineTermList: the sparse part sum_i x_i*eps_i of an affine form, stored as
// (symbol id, coefficient) pairs sorted by strictly increasing id.
//
// Stored in a SmallList (small_list.hpp): a few terms inside the object, the
// heap only beyond, because the integrator's hot loop makes many temporaries.
#include <cmath>
#include <span>
#include <stdexcept>
#include <type_traits>

#include "tubewatch/arithmetic/noise_symbols.hpp"
#include "tubewatch/arithmetic/small_list.hpp"

namespace tubewatch {

/// One term x_i * eps_i of an affine form.
struct AffineTerm {
  NoiseSymbolId id;  ///< the noise symbol eps_i
  double coef;       ///< its coefficient x_i (finite, non-zero in a normalized form)
};
static_assert(std::is_trivially_copyable_v<AffineTerm>);

/// The terms of an affine form: up to 8 inline (no heap), sorted by strictly
/// increasing id (the invariant is AffineForm's, not the list's).
/// AffineTermList::kInline is the inline capacity.
using AffineTermList = SmallList<AffineTerm, 8>;

/// Keeps the terms of `list` that keep(id) accepts, then appends `added` (ids
/// increasing and larger than every kept id; zero coefficients skipped): the
/// term part of AffineForm's and QuadraticForm's replace_terms_and_error.
/// Returns false when an added coefficient is not finite (the form is then
/// unbounded); ids out of order throw std::invalid_argument (a logic error).
template <class Keep>
bool replace_terms(AffineTermList& list, Keep&& keep, std::span<const AffineTerm> added) {
  AffineTerm* out = list.begin();
  for (const AffineTerm& t : list) {
    if (keep(t.id)) *out++ = t;
  }
  list.set_size(static_cast<std::size_t>(out - list.begin()));
  for (const AffineTerm& t : added) {
    if (t.coef == 0.0) continue;
    if (list.size() > 0 && !(list.span().back().id < t.id))
      throw std::invalid_argument("replace_terms: ids not increasing");
    if (!std::isfinite(t.coef)) return false;
    list.push_back(t);
  }
  return true;
}

}  // namespace tubewatch
