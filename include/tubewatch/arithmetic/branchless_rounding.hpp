#pragma once
// The outward-rounded +, - and * of arithmetic/rounding.hpp with the last step
// (round the bound one ulp outward or not) done by a bit mask instead of a
// branch. Same results, bit for bit, for every input: the common case
// (finite error term; for a product, a result of magnitude in
// [kExactTiny, DBL_MAX]) is computed here, everything else is handed to the
// rounding:: function itself.
//
// Why: the side of a rounding error is a coin toss, so the branch in
// rounding::add_down and friends is mispredicted about half the time, and the
// closed-loop tick (closed_loop_stepper.cpp) is a chain of some sixty of them
// per way point branch and control period.
//
// Proof of equality, add_down (the others are alike). rounding::add_down
// returns, when s = fl(x + y) is finite, next_down(s) if e < 0 or e is not
// finite, else s, with e the TwoSum error term computed by the same
// expressions as here. A non-finite s makes e NaN (s - x or s - bb is then
// inf - inf or NaN), so one test of e sends every non-finite case to
// rounding::add_down. When s = 0 the sum is exact (a sum that rounds to 0 or
// into the subnormals is exact in binary floating point), so e = 0 and s
// itself is returned, whatever the mask's other operand. For finite non-zero
// s, next_down(s) = -next_up(-s) is the bit pattern of s minus one when s > 0
// (one ulp towards 0, down to +0 from denorm_min) and plus one when s < 0 (one
// ulp away from 0, to -inf from -DBL_MAX), which is what step_down computes.
// For mul_down: rounding::mul_down returns 0 for a zero factor, p for an
// infinite one, next_down(p) when p is infinite or below kExactTiny in
// magnitude, else next_down(p) if fma(x, y, -p) < 0, else p. The last case
// (kExactTiny <= |p| <= DBL_MAX, which excludes all the others) is computed
// here, a zero factor returns 0 here too, the rest goes to rounding::mul_down.
// tests/monitoring/test_closed_loop_regression.cpp compares all six functions
// with rounding.hpp's, bit for bit, on random and special operands.
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>

#include "tubewatch/arithmetic/rounding.hpp"

namespace tubewatch::branchless {

namespace detail {

/// The bits of next_down(s) for a finite non-zero s (see the file comment).
inline std::uint64_t step_down(double s) noexcept {
  const auto b = std::bit_cast<std::uint64_t>(s);
  return b + (s > 0.0 ? ~std::uint64_t{0} : std::uint64_t{1});
}
/// The bits of next_up(s) for a finite non-zero s.
inline std::uint64_t step_up(double s) noexcept {
  const auto b = std::bit_cast<std::uint64_t>(s);
  return b + (s > 0.0 ? std::uint64_t{1} : ~std::uint64_t{0});
}
/// kExactTiny <= |p| <= DBL_MAX (false for NaN). For p = fl(x y) this excludes
/// every case rounding::mul_down/mul_up treat apart: a zero factor gives p = 0,
/// an infinite one p = inf or NaN, a NaN one p = NaN.
inline bool in_fma_range(double p) noexcept {
  const double a = std::fabs(p);
  return a >= rounding::kExactTiny && a <= DBL_MAX;
}
/// `stepped` when `take`, else s (no branch).
inline double select(double s, std::uint64_t stepped, bool take) noexcept {
  const auto b = std::bit_cast<std::uint64_t>(s);
  const std::uint64_t mask = std::uint64_t{0} - static_cast<std::uint64_t>(take);
  return std::bit_cast<double>(b ^ ((b ^ stepped) & mask));
}

// The rare cases, out of line so that the common path stays short.
[[gnu::noinline]] inline double slow_add_down(double x, double y) noexcept { return rounding::add_down(x, y); }
[[gnu::noinline]] inline double slow_add_up(double x, double y) noexcept { return rounding::add_up(x, y); }
[[gnu::noinline]] inline double slow_mul_down(double x, double y) noexcept { return rounding::mul_down(x, y); }
[[gnu::noinline]] inline double slow_mul_up(double x, double y) noexcept { return rounding::mul_up(x, y); }

}  // namespace detail

/// rounding::add_down(x, y), the same double for every input.
[[gnu::always_inline]] inline double add_down(double x, double y) noexcept {
  const double s = x + y;
  const double bb = s - x;
  const double e = (x - (s - bb)) + (y - bb);
  if (!std::isfinite(e)) [[unlikely]] return detail::slow_add_down(x, y);  // also every non-finite s
  return detail::select(s, detail::step_down(s), e < 0.0);
}
/// rounding::add_up(x, y), the same double for every input.
[[gnu::always_inline]] inline double add_up(double x, double y) noexcept {
  const double s = x + y;
  const double bb = s - x;
  const double e = (x - (s - bb)) + (y - bb);
  if (!std::isfinite(e)) [[unlikely]] return detail::slow_add_up(x, y);  // also every non-finite s
  return detail::select(s, detail::step_up(s), e > 0.0);
}
/// rounding::sub_down(x, y) (= add_down(x, -y)).
[[gnu::always_inline]] inline double sub_down(double x, double y) noexcept { return add_down(x, -y); }
/// rounding::sub_up(x, y) (= add_up(x, -y)).
[[gnu::always_inline]] inline double sub_up(double x, double y) noexcept { return add_up(x, -y); }

/// rounding::mul_down(x, y), the same double for every input.
[[gnu::always_inline]] inline double mul_down(double x, double y) noexcept {
  const double p = x * y;
  if (detail::in_fma_range(p)) [[likely]] {
    return detail::select(p, detail::step_down(p), std::fma(x, y, -p) < 0.0);
  }
  if (x == 0.0 || y == 0.0) return 0.0;  // as rounding::mul_down, without the call
  return detail::slow_mul_down(x, y);
}
/// rounding::mul_up(x, y), the same double for every input.
[[gnu::always_inline]] inline double mul_up(double x, double y) noexcept {
  const double p = x * y;
  if (detail::in_fma_range(p)) [[likely]] {
    return detail::select(p, detail::step_up(p), std::fma(x, y, -p) > 0.0);
  }
  if (x == 0.0 || y == 0.0) return 0.0;  // as rounding::mul_up, without the call
  return detail::slow_mul_up(x, y);
}

}  // namespace tubewatch::branchless
