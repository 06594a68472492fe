// ARCH-COMP LALO20: Laub-Loomis, 7-D, the initial box centre +- W, T = 20;
// the property x4 < 4.5 (W = 0.01, 0.05) or x4 < 5 (W = 0.1) throughout.
//   ./build/examples/arch/arch_laub_loomis [W]      (default 0.05)
// Exit 0 when the property is proved, 1 when it is not.
#include <cstdio>
#include <cstdlib>

#include "tubewatch/integration/validated_integrator.hpp"
using namespace tubewatch;

int main(int argc, char** argv) {
  const double W = argc > 1 ? std::atof(argv[1]) : 0.05;
  auto laub_loomis = [](const auto&, auto x, auto, auto dx) {
    dx[0] = 1.4 * x[2] - 0.9 * x[0];
    dx[1] = 2.5 * x[4] - 1.5 * x[1];
    dx[2] = 0.6 * x[6] - 0.8 * (x[1] * x[2]);
    dx[3] = 2.0 - 1.3 * (x[2] * x[3]);
    dx[4] = 0.7 * x[0] - x[3] * x[4];
    dx[5] = 0.3 * x[0] - 3.1 * x[5];
    dx[6] = 1.8 * x[5] - 1.5 * (x[1] * x[6]);
  };
  InitialValueProblem p;
  for (double c : {1.2, 1.05, 1.5, 2.4, 1.0, 0.1, 0.45}) p.initial_state.push_back(Interval(c - W, c + W));
  IntegratorSettings s;
  s.method = IntegrationMethod::kRk4;
  s.condensation = SymbolCondensation::kQrFrame;  // Lohner's frame: no wrapping
  s.max_noise_symbols = 512;                      // condensed once a component holds 512
  s.abs_tolerance = W > 0.075 ? 1e-4 : 1e-5;
  const double bound = W > 0.075 ? 5.0 : 4.5;
  try {
    // Second-order forms for the wide set (products of the initial symbols kept).
    const Tube t = W > 0.075 ? integrate<QuadraticForm>(laub_loomis, p, 20.0, s) : integrate(laub_loomis, p, 20.0, s);
    const bool ok = t.hull()[3].ub() < bound;
    std::printf("LALO20 W = %g: %s, max x4 %.4f, width of x4 at T %.4g\n", W, ok ? "verified" : "not verified",
                t.hull()[3].ub(), t.final_box()[3].diam());
    return ok ? 0 : 1;
  } catch (const ValidationError& e) {
    std::printf("LALO20 W = %g: not verified (%s)\n", W, e.what());
    return 1;
  }
}
