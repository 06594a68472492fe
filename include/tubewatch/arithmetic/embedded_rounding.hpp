#pragma once
// Directed rounding by the instruction itself: AVX-512's static rounding
// override ("embedded rounding", Intel SDM vol. 1, 15.6.4; AMD APM vol. 4,
// VADDSD/VMULSD with EVEX.b set on register operands). `vaddsd %{rd-sae%}`
// returns the IEEE 754 roundTowardNegative result of x + y (IEEE 754-2019,
// 4.3.2: the largest double <= the exact sum, -inf if there is none), and
// `%{ru-sae%}` the roundTowardPositive one, without touching MXCSR: no global
// rounding mode is changed, so nothing else in the program can see it (the
// reason rounding.hpp never changes the mode holds here too).
//
// Why: the portable bounds (rounding.hpp, branchless_rounding.hpp) run each
// operation in round-to-nearest and then find the side of the error (TwoSum:
// six dependent operations, or one fma) and step one ulp by a bit mask: some
// twenty cycles of latency for an add_down. The closed-loop tick is a chain of
// such operations (closed_loop_stepper.cpp); one instruction of four cycles
// replaces each. `./build/tubewatch_bench --benchmark_filter=ClosedLoop`
// measures every path (closed_loop_stepper.hpp, TickRounding).
//
// Same bounds as rounding.hpp? rounding::add_down/up and mul_down/up return
// the correctly rounded directed result (TwoSum and the fma sign test are
// exact; rounding.hpp's comments) except where they widen by one more step
// without asking: a TwoSum whose error term overflows (|x| or |y| near
// DBL_MAX), a product below kExactTiny (2^-960) in magnitude, a product or
// sum that overflows (rounding:: gives DBL_MAX for a lower bound of +inf, as
// IEEE does). So for finite operands these functions give the same value as
// rounding.hpp's, or a tighter one that is still a bound (IEEE's guarantee),
// in those far ranges. Two differences of form, not of value: a zero result
// may have the other sign (x + (-x) rounded down is -0 in IEEE, +0 in
// rounding::add_down), and a zero factor times an infinite one is NaN here
// (rounding:: takes it as 0): callers pass finite operands only.
// tests/arithmetic/test_embedded_rounding.cpp checks every function against
// an MPFR oracle (exact sums and products at 2,200 bits) and against
// rounding.hpp on the special and random operands of the branchless test.
//
// Availability: x86-64 with GCC or Clang (inline assembly: the assembler
// knows the instructions whatever the compiler's -m flags, so these functions
// can live in code compiled for baseline x86-64 and be called only after
// available() said yes). Elsewhere kCompiled and available() are false and the
// names are rounding.hpp's functions.
#include "tubewatch/arithmetic/rounding.hpp"

namespace tubewatch {

/// The six directed operations as static members, the shape UpwardWindow and
/// the closed-loop stepper's operation sets share (closed_loop_stepper.cpp
/// instantiates its tick with this type directly).
struct EmbeddedRounding {
#if defined(__x86_64__) && defined(__GNUC__)
  static constexpr bool kCompiled = true;

  /// True when the CPU has AVX-512F (asked once).
  static bool available() noexcept {
    static const bool ok = [] {
      __builtin_cpu_init();
      return __builtin_cpu_supports("avx512f") != 0;
    }();
    return ok;
  }

  // Each asm is a pure function of its operands (not volatile: the compiler may
  // share or drop it like any arithmetic), and opaque, so no constant folding in
  // round-to-nearest can replace it. AT&T order: `op {rc}, src2, src1, dst`
  // computes dst = src1 op src2; "%{" is a brace (a bare one would start
  // GCC's dialect alternatives).
  [[gnu::always_inline]] static double add_down(double x, double y) noexcept {
    double r;
    asm("vaddsd %{rd-sae%}, %2, %1, %0" : "=v"(r) : "v"(x), "v"(y));
    return r;
  }
  [[gnu::always_inline]] static double add_up(double x, double y) noexcept {
    double r;
    asm("vaddsd %{ru-sae%}, %2, %1, %0" : "=v"(r) : "v"(x), "v"(y));
    return r;
  }
  [[gnu::always_inline]] static double sub_down(double x, double y) noexcept {
    double r;
    asm("vsubsd %{rd-sae%}, %2, %1, %0" : "=v"(r) : "v"(x), "v"(y));
    return r;
  }
  [[gnu::always_inline]] static double sub_up(double x, double y) noexcept {
    double r;
    asm("vsubsd %{ru-sae%}, %2, %1, %0" : "=v"(r) : "v"(x), "v"(y));
    return r;
  }
  [[gnu::always_inline]] static double mul_down(double x, double y) noexcept {
    double r;
    asm("vmulsd %{rd-sae%}, %2, %1, %0" : "=v"(r) : "v"(x), "v"(y));
    return r;
  }
  [[gnu::always_inline]] static double mul_up(double x, double y) noexcept {
    double r;
    asm("vmulsd %{ru-sae%}, %2, %1, %0" : "=v"(r) : "v"(x), "v"(y));
    return r;
  }
#else
  // Elsewhere: rounding.hpp's functions under the same names (never faster;
  // available() keeps callers on their portable path).
  static constexpr bool kCompiled = false;
  static bool available() noexcept { return false; }
  static double add_down(double x, double y) noexcept { return rounding::add_down(x, y); }
  static double add_up(double x, double y) noexcept { return rounding::add_up(x, y); }
  static double sub_down(double x, double y) noexcept { return rounding::sub_down(x, y); }
  static double sub_up(double x, double y) noexcept { return rounding::sub_up(x, y); }
  static double mul_down(double x, double y) noexcept { return rounding::mul_down(x, y); }
  static double mul_up(double x, double y) noexcept { return rounding::mul_up(x, y); }
#endif
};

}  // namespace tubewatch
