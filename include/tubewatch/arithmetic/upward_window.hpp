#pragma once
// UpwardWindow: a scope in which the SSE rounding mode (MXCSR.RC) is "toward
// +inf", and the rounded operations meant to run in it. The classic way to
// get directed rounding cheaply on any x86-64 CPU (Boost.Interval's
// rounded_arith_std, CGAL's Protect_FPU_rounding), kept here to the one
// kernel that needs it (closed_loop_stepper.cpp, the monotone tick on CPUs
// without AVX-512: embedded_rounding.hpp is preferred, as it changes no state).
//
// Soundness. In the window, addsd / subsd / mulsd return the IEEE 754
// roundTowardPositive result (IEEE 754-2019 4.3.2 and 5.4.1; Intel SDM vol. 1,
// 4.8.4 and 10.2.3.1): the least double >= the exact value. The lower bounds
// come from the same mode by negation, which is exact: RU(-v) = -RD(v), so
//   add_down(x, y) = -RU(-x - y),  sub_down(x, y) = -RU(y - x),
//   mul_down(x, y) = -RU(-x * y).
// These are then the tightest bounds, the values embedded_rounding.hpp gives
// (and rounding.hpp's, or tighter where it widens without asking; the sign of
// a zero may differ; see there).
//
// What keeps the compiler from breaking it. GCC does not model MXCSR: a plain
// `a + b` may be moved into or out of the window, constant-folded in
// round-to-nearest, or merged with an identical expression outside. So:
//   * every rounded operation of the window is an asm statement (opaque: no
//     folding, no merging with plain arithmetic), and each reads and writes
//     the window's token, as does the asm that sets the mode (which creates
//     it) and the one that restores it (which consumes it): the token chain
//     orders every operation after the switch to upward and before the switch
//     back, in the compiler's view (the CPU needs no such order: MXCSR writes
//     are ordered with the instructions that read it);
//   * the code in a window must do no plain floating-point arithmetic that
//     rounds (+, -, *, /, sqrt, conversions): comparisons, min, max, negation
//     and fabs are exact in any mode. And no plain arithmetic from around the
//     window may be moved into it: open windows only in a function of their
//     own, [[gnu::noinline, gnu::noclone]], whose whole body is the window
//     (code of its callers cannot move into it; the "memory" clobbers of the
//     mode switches also keep loads, stores and calls on their side). closed_loop_stepper.cpp says so where it
//     opens a window, and its regression test (every box compared with the
//     pre-change implementation, on random flights) fails if a rounding plain
//     operation ever runs upward or one of these runs to nearest;
//   * the window restores the caller's MXCSR as it found it (every other bit
//     kept), also when the scope is left by an exception (destructor; none is
//     thrown in the stepper's window). Signal handlers get their own FPU state
//     on Linux and give it back on return; other threads have their own MXCSR.
//   * FLT_EVAL_METHOD == 0 (rounding.hpp's static_assert): doubles are SSE2.
//
// Cost: two LDMXCSR and one STMXCSR per window (tens of cycles), against some
// twenty cycles saved on each of the tick's ~60 operations.
#include "tubewatch/arithmetic/rounding.hpp"

namespace tubewatch {

#if defined(__x86_64__) && defined(__GNUC__)
class UpwardWindow {
 public:
  static constexpr bool kCompiled = true;

  UpwardWindow() noexcept {
    asm volatile("stmxcsr %0" : "=m"(saved_));
    const unsigned up = (saved_ & ~0x6000u) | 0x4000u;  // RC (bits 13-14) = 10b: toward +inf
    asm volatile("ldmxcsr %1" : "=r"(token_) : "m"(up) : "memory");
  }
  ~UpwardWindow() { asm volatile("ldmxcsr %1" : "+r"(token_) : "m"(saved_) : "memory"); }
  UpwardWindow(const UpwardWindow&) = delete;
  UpwardWindow& operator=(const UpwardWindow&) = delete;

  [[gnu::always_inline]] double add_up(double x, double y) noexcept {
    asm("addsd %2, %0" : "+x"(x), "+r"(token_) : "x"(y));
    return x;
  }
  [[gnu::always_inline]] double sub_up(double x, double y) noexcept {
    asm("subsd %2, %0" : "+x"(x), "+r"(token_) : "x"(y));
    return x;
  }
  [[gnu::always_inline]] double mul_up(double x, double y) noexcept {
    asm("mulsd %2, %0" : "+x"(x), "+r"(token_) : "x"(y));
    return x;
  }
  [[gnu::always_inline]] double add_down(double x, double y) noexcept { return -add_up(-x, -y); }
  [[gnu::always_inline]] double sub_down(double x, double y) noexcept { return -sub_up(y, x); }
  [[gnu::always_inline]] double mul_down(double x, double y) noexcept { return -mul_up(-x, y); }

 private:
  unsigned saved_ = 0;
  unsigned long token_ = 0;  // no value: an order between asm statements
};
#else
// Elsewhere no window: rounding.hpp's functions (callers keep their own path).
class UpwardWindow {
 public:
  static constexpr bool kCompiled = false;
  double add_up(double x, double y) noexcept { return rounding::add_up(x, y); }
  double sub_up(double x, double y) noexcept { return rounding::sub_up(x, y); }
  double mul_up(double x, double y) noexcept { return rounding::mul_up(x, y); }
  double add_down(double x, double y) noexcept { return rounding::add_down(x, y); }
  double sub_down(double x, double y) noexcept { return rounding::sub_down(x, y); }
  double mul_down(double x, double y) noexcept { return rounding::mul_down(x, y); }
};
#endif

}  // namespace tubewatch
