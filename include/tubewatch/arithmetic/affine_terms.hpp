#pragma once
// AffineTermList: the sparse part sum_i x_i*eps_i of an affine form, stored as
// (symbol id, coefficient) pairs sorted by strictly increasing id.
//
// Stored in a SmallList (small_list.hpp): a few terms inside the object, the
// heap only beyond, because the integrator's hot loop makes many temporaries.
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

}  // namespace tubewatch
