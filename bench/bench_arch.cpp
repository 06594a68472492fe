// ARCH-COMP "nonlinear dynamics" problems (issue 17), measured the way
// ../shared/anchors/dynibex-arch/ measures DynIbex: one core, wall time, the
// final set's measure. Each case sets the counters `verified` (1: the
// integration reached T and the property holds; 0: it did not) and `width` (the
// measure the competition reports for that problem).
//
// Arch/LOVO21: Lotka-Volterra x' = 3x - 3xy, y' = xy - y, X0 = [1.288, 1.312] x
//   [1, 1], T = 3.64, the flow only; width = the area of the final box (product of
//   its widths). DynIbex: Heun 0.10 s, area 8.2e-5; tuned RK4 0.34 s, 3.07e-5.
// Arch/VDP: Van der Pol mu = 1, x' = y, y' = mu (1 - x^2) y - x, X0 = [1.25, 1.55] x
//   [2.35, 2.45], T = 7, property y < 2.75 throughout; width = the largest y
//   bound reached. Automatic subdivision (integration/subdivision.hpp; counters
//   pieces, attempts), one thread, and /threads:2. /no-split: one enclosure of
//   the whole set (not verified, as DynIbex's). DynIbex: a hand-made 8 x 4
//   split, 18.1 s, max y 2.689.
// Arch/LALO20/W{0.01,0.05,0.1}: Laub-Loomis, 7-D, X0 = centre +- W, T = 20,
//   property x4 < 4.5 (W = 0.1: < 5); width = the width of x4 at T (counter
//   x4_max: its largest bound). Lohner's QR frame for the condensed symbols
//   (integration/qr_condensation.hpp); W = 0.1 with second-order forms. DynIbex:
//   W = 0.01 tuned RK4 9.21 s, width 0.0154; W = 0.05 tuned RK4 12.5 s, 0.741
//   (tuned Heun 13.9 s, 0.314); W = 0.1 not verified.
// Arch/CVDP23: coupled Van der Pol, b in [1, 3], T = 7, y1, y2 < 2.75; width = the
//   largest y bound. Automatic subdivision (state and b), second-order forms, QR
//   frame. DynIbex: not verified.
// Arch/ROBE21/{1,2,3}: Robertson, stiff, (beta, gamma) = (1e2, 1e3), (1e3, 1e5),
//   (1e3, 1e7), X0 = (1, 0, 0), T = 40; width = that of x + y + z at T, from the
//   final box (the sum of its widths: an upper bound). Affine forms, RK4, tol 1e-8.
//   DynIbex: case 1 tuned Heun (h0 = 1e-5) 40 s, width 4.6e-3; case 2 538 s, 0.099.
// LOVO21 and VDP use second-order forms (QuadraticForm) and RK4 at 1e-8; the
// variants show the affine forms and Heun. Soundness: sampled solutions inside
// (tests/integration/test_subdivision.cpp).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>

#include "tubewatch/core/error.hpp"
#include "tubewatch/integration/reference_fields.hpp"
#include "tubewatch/integration/subdivision.hpp"
#include "tubewatch/integration/validated_integrator.hpp"

using namespace tubewatch;

namespace {

IntegratorSettings arch_settings(IntegrationMethod method, double tol, std::size_t symbols = 8,
                                 SymbolCondensation condensation = SymbolCondensation::kPerComponent) {
  IntegratorSettings s;
  s.condensation = condensation;
  s.method = method;
  s.abs_tolerance = tol;
  s.max_noise_symbols = symbols;
  return s;
}

// A case of one tube: integrates in the benchmark loop and sets the counters
// verified, width and steps. `measure(tube, st)` returns {verified, width} and may
// set counters of its own; a ValidationError (the integration could not be
// validated) calls it with a null tube and counts as not verified.
template <class State, class Field, class Measure>
void run_tube_case(benchmark::State& st, const Field& field, const InitialValueProblem& p, double t_end,
                   const IntegratorSettings& s, Measure&& measure) {
  std::pair<bool, double> result{false, -1.0};
  double steps = 0.0;
  for (auto _ : st) {
    try {
      const Tube t = integrate<State>(field, p, t_end, s);
      steps = static_cast<double>(t.steps().size());
      result = measure(&t, st);
    } catch (const ValidationError&) {
      steps = 0.0;
      result = measure(nullptr, st);
    }
  }
  st.counters["verified"] = result.first ? 1.0 : 0.0;
  st.counters["width"] = result.second;
  st.counters["steps"] = steps;
}

// A subdivided case: integrate_subdivided in the benchmark loop, then the
// counters verified (complete), width (`width(result)`, -1 when incomplete),
// pieces and attempts.
template <class State, class Field, class Width>
void run_split_case(benchmark::State& st, const Field& field, const InitialValueProblem& p, double t_end,
                    const IntegratorSettings& s, const SubdivisionSettings& sub, Width&& width) {
  bool ok = false;
  double w = -1.0, pieces = 0.0, attempts = 0.0;
  for (auto _ : st) {
    const SubdividedTube r = integrate_subdivided<State>(field, p, t_end, s, sub);
    ok = r.complete();
    w = ok ? width(r) : -1.0;
    pieces = static_cast<double>(r.pieces.size());
    attempts = static_cast<double>(r.attempts);
  }
  st.counters["verified"] = ok ? 1.0 : 0.0;
  st.counters["width"] = w;
  st.counters["pieces"] = pieces;
  st.counters["attempts"] = attempts;
}

// The largest upper bound of the given components over every piece's tube.
double largest_bound(const SubdividedTube& r, std::initializer_list<std::size_t> components) {
  double m = -1.0;
  for (const SubdivisionPiece& piece : r.pieces) {
    const IntervalBox h = piece.tube.hull();
    for (std::size_t i : components) m = std::max(m, h[i].ub());
  }
  return m;
}

template <class State>
void BM_ArchLovo(benchmark::State& st, IntegrationMethod method, double tol, std::size_t symbols) {
  InitialValueProblem p;
  p.initial_state = {Interval(1.288, 1.312), Interval(1.0)};
  run_tube_case<State>(st, reference_fields::LotkaVolterra{}, p, 3.64, arch_settings(method, tol, symbols),
                       [](const Tube* t, benchmark::State&) -> std::pair<bool, double> {
                         if (t == nullptr) return {false, -1.0};
                         const auto& box = t->final_box();
                         return {true, box[0].diam() * box[1].diam()};
                       });
}

template <class State>
void BM_ArchRobertson(benchmark::State& st, double beta, double gamma, IntegrationMethod method, double tol) {
  InitialValueProblem p;
  p.initial_state = {Interval(1.0), Interval(0.0), Interval(0.0)};
  p.parameters = {Interval(beta), Interval(gamma)};
  run_tube_case<State>(st, reference_fields::Robertson{}, p, 40.0, arch_settings(method, tol),
                       [](const Tube* t, benchmark::State&) -> std::pair<bool, double> {
                         if (t == nullptr) return {false, -1.0};
                         const auto& b = t->final_box();  // x + y + z from the box: an upper bound
                         return {true, b[0].diam() + b[1].diam() + b[2].diam()};
                       });
}

// The ARCH Van der Pol problem (mu = 1, a point parameter: never split).
InitialValueProblem arch_vdp() {
  InitialValueProblem p;
  p.initial_state = {Interval(1.25, 1.55), Interval(2.35, 2.45)};
  p.parameters = {Interval(1.0)};
  return p;
}

template <class State>
void BM_ArchVdp(benchmark::State& st, IntegrationMethod method, double tol) {
  run_tube_case<State>(st, reference_fields::VanDerPol{}, arch_vdp(), 7.0, arch_settings(method, tol),
                       [](const Tube* t, benchmark::State& s) -> std::pair<bool, double> {
                         s.counters["reached_t"] = t != nullptr ? 7.0 : 0.0;
                         if (t == nullptr) return {false, -1.0};
                         const double y_max = t->hull()[1].ub();
                         return {y_max < 2.75, y_max};
                       });
}


template <class State>
void BM_ArchVdpSplit(benchmark::State& st, IntegrationMethod method, double tol, unsigned threads,
                     std::size_t symbols = 8, SymbolCondensation condensation = SymbolCondensation::kPerComponent) {
  const InitialValueProblem p = arch_vdp();
  const IntegratorSettings s = arch_settings(method, tol, symbols, condensation);
  SubdivisionSettings sub;
  sub.threads = threads;
  sub.max_depth = 8;
  sub.accept = [](const Tube& t) { return t.hull()[1].ub() < 2.75; };
  run_split_case<State>(st, reference_fields::VanDerPol{}, p, 7.0, s, sub,
                        [](const SubdividedTube& r) { return largest_bound(r, {1}); });
}

template <class State>
void BM_ArchLalo(benchmark::State& st, double W, IntegrationMethod method, double tol, std::size_t symbols,
                 SymbolCondensation condensation = SymbolCondensation::kPerComponent) {
  InitialValueProblem p;
  for (double c : {1.2, 1.05, 1.5, 2.4, 1.0, 0.1, 0.45}) p.initial_state.push_back(Interval(c - W, c + W));
  const double bound = W > 0.075 ? 5.0 : 4.5;
  run_tube_case<State>(st, reference_fields::LaubLoomis{}, p, 20.0, arch_settings(method, tol, symbols, condensation),
                       [bound](const Tube* t, benchmark::State& s) -> std::pair<bool, double> {
                         const double x4 = t != nullptr ? t->hull()[3].ub() : -1.0;
                         s.counters["x4_max"] = x4;
                         if (t == nullptr) return {false, -1.0};
                         return {x4 < bound, t->final_box()[3].diam()};
                       });
}

// CVDP23: two coupled Van der Pol oscillators, b in [1, 3] (a parameter, split
// like the state), X0 = [1.25, 1.55] x [2.35, 2.45] twice, T = 7, y1, y2 < 2.75
// throughout; width = the largest y bound reached. Second-order forms in the QR
// frame (64 symbols), automatic subdivision on `threads` threads.
void BM_ArchCvdp(benchmark::State& st, unsigned threads, double tol) {
  InitialValueProblem p;
  p.initial_state = {Interval(1.25, 1.55), Interval(2.35, 2.45), Interval(1.25, 1.55), Interval(2.35, 2.45)};
  p.parameters = {Interval(1.0, 3.0)};
  SubdivisionSettings sub;
  sub.threads = threads;
  sub.max_depth = 14;
  sub.max_pieces = 1u << 14;
  sub.accept = [](const Tube& t) {
    const IntervalBox h = t.hull();
    return h[1].ub() < 2.75 && h[3].ub() < 2.75;
  };
  const IntegratorSettings s = arch_settings(IntegrationMethod::kRk4, tol, 64, SymbolCondensation::kQrFrame);
  run_split_case<QuadraticForm>(st, reference_fields::CoupledVanDerPol{}, p, 7.0, s, sub,
                                [](const SubdividedTube& r) { return largest_bound(r, {1, 3}); });
}

// LALO20 W = 0.1 with affine forms, which one enclosure does not get through:
// automatic subdivision (x4 < 5 throughout), on `threads` threads: the two-core
// speed-up of the subdivision (the table's W = 0.1 needs no split).
void BM_ArchLaloSplit(benchmark::State& st, unsigned threads) {
  InitialValueProblem p;
  for (double c : {1.2, 1.05, 1.5, 2.4, 1.0, 0.1, 0.45}) p.initial_state.push_back(Interval(c - 0.1, c + 0.1));
  SubdivisionSettings sub;
  sub.threads = threads;
  sub.max_depth = 6;
  sub.accept = [](const Tube& t) { return t.hull()[3].ub() < 5.0; };
  const IntegratorSettings s = arch_settings(IntegrationMethod::kRk4, 1e-5, 512, SymbolCondensation::kQrFrame);
  run_split_case<AffineForm>(st, reference_fields::LaubLoomis{}, p, 20.0, s, sub,
                             [](const SubdividedTube& r) { return r.final_hull()[3].diam(); });
}

}  // namespace

namespace {
// Arch/<problem> is the configuration of the table (docs/integration.md); the
// variants after it show what each choice buys.
const bool kRegistered = [] {
  using M = IntegrationMethod;
  auto lovo = [](const char* name, bool quadratic, M method, double tol) {
    if (quadratic) {
      benchmark::RegisterBenchmark(name, [=](benchmark::State& st) { BM_ArchLovo<QuadraticForm>(st, method, tol, 8); })
          ->Unit(benchmark::kMillisecond);
    } else {
      benchmark::RegisterBenchmark(name, [=](benchmark::State& st) { BM_ArchLovo<AffineForm>(st, method, tol, 8); })
          ->Unit(benchmark::kMillisecond);
    }
  };
  lovo("Arch/LOVO21", true, M::kRk4, 1e-8);
  lovo("Arch/LOVO21/affine/heun/1e-6", false, M::kHeun, 1e-6);
  lovo("Arch/LOVO21/affine/rk4/1e-8", false, M::kRk4, 1e-8);
  lovo("Arch/LOVO21/quadratic/heun/1e-6", true, M::kHeun, 1e-6);
  // VDP: the QR frame with 64 symbols (2 pieces); /per-component: the axis-aligned
  // condensation of before (10 pieces).
  constexpr auto kQrVdp = SymbolCondensation::kQrFrame;
  benchmark::RegisterBenchmark("Arch/VDP", [=](benchmark::State& st) { BM_ArchVdpSplit<QuadraticForm>(st, M::kRk4, 1e-8, 1, 64, kQrVdp); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("Arch/VDP/threads:2", [=](benchmark::State& st) { BM_ArchVdpSplit<QuadraticForm>(st, M::kRk4, 1e-8, 2, 64, kQrVdp); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("Arch/VDP/per-component", [](benchmark::State& st) { BM_ArchVdpSplit<QuadraticForm>(st, M::kRk4, 1e-8, 1); })
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("Arch/VDP/no-split", [](benchmark::State& st) { BM_ArchVdp<QuadraticForm>(st, M::kRk4, 1e-8); })
      ->Unit(benchmark::kMillisecond);
  // LALO20: affine forms, RK4, Lohner's QR frame for the condensed symbols
  // (qr_condensation.hpp) once a component holds `symbols` of them. /per-component:
  // the axis-aligned condensation of before, for the record (50x wider at W = 0.01,
  // W = 0.05 fails).
  // W = 0.1 with second-order forms (QuadraticForm: the products of the initial
  // symbols kept), the same frame.
  struct LaloCase {
    const char* name;
    bool quadratic;
    double W, tol;
    std::size_t symbols;
    SymbolCondensation condensation;
  };
  constexpr auto kQr = SymbolCondensation::kQrFrame;
  constexpr auto kBox = SymbolCondensation::kPerComponent;
  for (const LaloCase& c : {LaloCase{"Arch/LALO20/W0.01", false, 0.01, 1e-6, 256, kQr},
                            LaloCase{"Arch/LALO20/W0.05", false, 0.05, 1e-5, 512, kQr},
                            LaloCase{"Arch/LALO20/W0.1", true, 0.1, 1e-4, 512, kQr},
                            LaloCase{"Arch/LALO20/W0.01/quadratic", true, 0.01, 1e-5, 256, kQr},
                            LaloCase{"Arch/LALO20/W0.05/quadratic", true, 0.05, 1e-5, 256, kQr},
                            LaloCase{"Arch/LALO20/W0.1/quadratic/1024", true, 0.1, 1e-5, 1024, kQr},
                            LaloCase{"Arch/LALO20/W0.1/affine", false, 0.1, 1e-5, 512, kQr},
                            LaloCase{"Arch/LALO20/W0.01/qr/64", false, 0.01, 1e-6, 64, kQr},
                            LaloCase{"Arch/LALO20/W0.01/per-component", false, 0.01, 1e-8, 16, kBox},
                            LaloCase{"Arch/LALO20/W0.05/per-component", false, 0.05, 1e-8, 16, kBox}}) {
    benchmark::RegisterBenchmark(c.name, [c](benchmark::State& st) {
      if (c.quadratic) {
        BM_ArchLalo<QuadraticForm>(st, c.W, M::kRk4, c.tol, c.symbols, c.condensation);
      } else {
        BM_ArchLalo<AffineForm>(st, c.W, M::kRk4, c.tol, c.symbols, c.condensation);
      }
    })->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark("Arch/LALO20/W0.1/affine-split", [](benchmark::State& st) { BM_ArchLaloSplit(st, 1); })
      ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
  benchmark::RegisterBenchmark("Arch/LALO20/W0.1/affine-split/threads:2", [](benchmark::State& st) { BM_ArchLaloSplit(st, 2); })
      ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
  benchmark::RegisterBenchmark("Arch/CVDP23", [](benchmark::State& st) { BM_ArchCvdp(st, 1, 1e-5); })
      ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
  benchmark::RegisterBenchmark("Arch/CVDP23/threads:2", [](benchmark::State& st) { BM_ArchCvdp(st, 2, 1e-5); })
      ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
  benchmark::RegisterBenchmark("Arch/ROBE21/1", [](benchmark::State& st) { BM_ArchRobertson<AffineForm>(st, 1e2, 1e3, M::kRk4, 1e-8); })
      ->Unit(benchmark::kMillisecond)->Iterations(1);
  benchmark::RegisterBenchmark("Arch/ROBE21/2", [](benchmark::State& st) { BM_ArchRobertson<AffineForm>(st, 1e3, 1e5, M::kRk4, 1e-8); })
      ->Unit(benchmark::kMillisecond)->Iterations(1);
  benchmark::RegisterBenchmark("Arch/ROBE21/3", [](benchmark::State& st) { BM_ArchRobertson<AffineForm>(st, 1e3, 1e7, M::kRk4, 1e-8); })
      ->Unit(benchmark::kMillisecond)->Iterations(1);
  benchmark::RegisterBenchmark("Arch/ROBE21/1/affine/heun/1e-6", [](benchmark::State& st) { BM_ArchRobertson<AffineForm>(st, 1e2, 1e3, M::kHeun, 1e-6); })
      ->Unit(benchmark::kMillisecond)->Iterations(1);
  return true;
}();
}  // namespace
