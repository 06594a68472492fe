#pragma once
// How the integrator carries the state from one step to the next in a given
// number type Num (the type of phase 2): Interval (simple, suffers the wrapping
// effect) or AffineForm (keeps the linear correlations between the states, the
// parameters and the initial box: the paper's and DynIbex's choice).
//
// StateArithmetic<Num> provides
//   Context                      per-integration state (the noise symbol allocator)
//   make(Interval, Context&)     a Num enclosing the interval (exact for Interval;
//                                a fresh noise symbol for AffineForm)
//   add_error(x, e, Context&)    a Num enclosing {a + b : a in x, b in e}: e enters as
//                                a fresh independent noise symbol for AffineForm, so a
//                                later contraction of the flow also contracts it
//   range(x)                     an interval enclosing x
//   finish_step(z, Context&)     sound bookkeeping after a step (condensation of the
//                                noise symbols for AffineForm; nothing for Interval)
#include <cstddef>
#include <vector>

#include "tubewatch/arithmetic/interval.hpp"
#include "tubewatch/integration/integrator_settings.hpp"

namespace tubewatch {

template <class Num>
struct StateArithmetic;

template <>
struct StateArithmetic<Interval> {
  struct Context {
    explicit Context(std::size_t /*max_symbols*/ = 0, SymbolCondensation /*mode*/ = {}) {}
  };
  static Interval make(const Interval& x, Context&) { return x; }
  static Interval add_error(const Interval& x, const Interval& e, Context&) { return x + e; }
  static Interval range(const Interval& x) { return x; }
  static void finish_step(std::vector<Interval>&, Context&) {}
};

}  // namespace tubewatch
