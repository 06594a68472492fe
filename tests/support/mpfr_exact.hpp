#pragma once
// An MPFR number wide enough (8192 bits) that sums and products of a few
// hundred doubles are exact: an oracle for comparisons that must hold without
// any tolerance (tests of enclosures that claim to account for every rounding).
#include <mpfr.h>

namespace tubewatch::test {

class ExactReal {
 public:
  static constexpr mpfr_prec_t kPrec = 8192;
  ExactReal() { mpfr_init2(v_, kPrec); mpfr_set_zero(v_, 1); }
  explicit ExactReal(double d) { mpfr_init2(v_, kPrec); mpfr_set_d(v_, d, MPFR_RNDN); }
  ExactReal(const ExactReal& o) { mpfr_init2(v_, kPrec); mpfr_set(v_, o.v_, MPFR_RNDN); }
  ExactReal& operator=(const ExactReal& o) {
    mpfr_set(v_, o.v_, MPFR_RNDN);
    return *this;
  }
  ~ExactReal() { mpfr_clear(v_); }

  friend ExactReal operator+(const ExactReal& a, const ExactReal& b) { return op(mpfr_add, a, b); }
  friend ExactReal operator-(const ExactReal& a, const ExactReal& b) { return op(mpfr_sub, a, b); }
  friend ExactReal operator*(const ExactReal& a, const ExactReal& b) { return op(mpfr_mul, a, b); }
  friend bool operator<=(const ExactReal& a, const ExactReal& b) { return mpfr_lessequal_p(a.v_, b.v_) != 0; }
  friend ExactReal abs(const ExactReal& a) {
    ExactReal r;
    mpfr_abs(r.v_, a.v_, MPFR_RNDN);
    return r;
  }
  double to_double() const { return mpfr_get_d(v_, MPFR_RNDN); }

 private:
  template <class F>
  static ExactReal op(F f, const ExactReal& a, const ExactReal& b) {
    ExactReal r;
    f(r.v_, a.v_, b.v_, MPFR_RNDN);
    return r;
  }
  mpfr_t v_;
};

}  // namespace tubewatch::test
