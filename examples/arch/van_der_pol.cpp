// ARCH-COMP VDP (mu = 1): x' = y, y' = (1 - x^2) y - x, X0 = [1.25, 1.55] x
// [2.35, 2.45], T = 7, the property y < 2.75 throughout. One enclosure of the whole
// set does not get through: the set is bisected where it fails.
//   ./build/examples/arch/arch_van_der_pol           Exit 0 when proved.
#include <cstdio>

#include "tubewatch/integration/subdivision.hpp"
using namespace tubewatch;

int main() {
  auto vdp = [](const auto&, auto x, auto, auto dx) {
    dx[0] = x[1];
    dx[1] = (1.0 - x[0] * x[0]) * x[1] - x[0];
  };
  InitialValueProblem p;
  p.initial_state = {Interval(1.25, 1.55), Interval(2.35, 2.45)};
  IntegratorSettings s;
  s.method = IntegrationMethod::kRk4;
  s.abs_tolerance = 1e-8;
  s.condensation = SymbolCondensation::kQrFrame;
  s.max_noise_symbols = 64;
  SubdivisionSettings sub;  // bisect where it fails, up to depth 10
  sub.accept = [](const Tube& t) { return t.hull()[1].ub() < 2.75; };
  const SubdividedTube r = integrate_subdivided<QuadraticForm>(vdp, p, 7.0, s, sub);
  double y_max = -1.0;
  for (const SubdivisionPiece& piece : r.pieces) y_max = std::max(y_max, piece.tube.hull()[1].ub());
  std::printf("VDP: %s, %zu pieces, max y %.4f\n", r.complete() ? "verified" : "not verified", r.pieces.size(), y_max);
  return r.complete() ? 0 : 1;
}
