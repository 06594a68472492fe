// ARCH-COMP CVDP23: two coupled Van der Pol oscillators, x_i' = y_i,
// y1' = (1 - x1^2) y1 + b (x2 - x1) - x1, y2' = (1 - x2^2) y2 - b (x2 - x1) - x2,
// x_i in [1.25, 1.55], y_i in [2.35, 2.45], the coupling b in [1, 3]; T = 7, the
// property y1, y2 < 2.75 throughout. The state and b are bisected where the
// enclosure fails (a few thousand pieces: minutes; both cores by default).
//   ./build/examples/arch/arch_coupled_van_der_pol [threads]     Exit 0 when proved.
#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "tubewatch/integration/subdivision.hpp"
using namespace tubewatch;

int main(int argc, char** argv) {
  auto cvdp = [](const auto&, auto x, auto p, auto dx) {
    const auto coupling = p[0] * (x[2] - x[0]);
    dx[0] = x[1];
    dx[1] = (1.0 - x[0] * x[0]) * x[1] + coupling - x[0];
    dx[2] = x[3];
    dx[3] = (1.0 - x[2] * x[2]) * x[3] - coupling - x[2];
  };
  InitialValueProblem p;
  p.initial_state = {Interval(1.25, 1.55), Interval(2.35, 2.45), Interval(1.25, 1.55), Interval(2.35, 2.45)};
  p.parameters = {Interval(1.0, 3.0)};
  IntegratorSettings s;
  s.method = IntegrationMethod::kRk4;
  s.abs_tolerance = 1e-5;
  s.condensation = SymbolCondensation::kQrFrame;
  s.max_noise_symbols = 64;
  SubdivisionSettings sub;
  sub.threads = argc > 1 ? static_cast<unsigned>(std::atoi(argv[1])) : 2;
  sub.max_depth = 14;
  sub.max_pieces = 1u << 14;
  sub.accept = [](const Tube& t) { return t.hull()[1].ub() < 2.75 && t.hull()[3].ub() < 2.75; };
  const SubdividedTube r = integrate_subdivided<QuadraticForm>(cvdp, p, 7.0, s, sub);
  double y_max = -1.0;
  for (const SubdivisionPiece& piece : r.pieces)
    y_max = std::max({y_max, piece.tube.hull()[1].ub(), piece.tube.hull()[3].ub()});
  std::printf("CVDP23: %s, %zu pieces (%zu integrations), max y %.6f\n", r.complete() ? "verified" : "not verified",
              r.pieces.size(), r.attempts, y_max);
  return r.complete() ? 0 : 1;
}
