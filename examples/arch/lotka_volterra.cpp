// ARCH-COMP LOVO21 (the flow only): x' = 3x - 3xy, y' = xy - y,
// X0 = [1.288, 1.312] x [1, 1], T = 3.64; the measure is the area of the final box.
//   ./build/examples/arch/arch_lotka_volterra
#include <cstdio>

#include "tubewatch/integration/validated_integrator.hpp"
using namespace tubewatch;

int main() {
  auto lovo = [](const auto&, auto x, auto, auto dx) {
    dx[0] = 3.0 * x[0] - 3.0 * (x[0] * x[1]);
    dx[1] = x[0] * x[1] - x[1];
  };
  InitialValueProblem p;
  p.initial_state = {Interval(1.288, 1.312), Interval(1.0)};
  IntegratorSettings s;
  s.method = IntegrationMethod::kRk4;
  s.abs_tolerance = 1e-8;
  const Tube t = integrate<QuadraticForm>(lovo, p, 3.64, s);
  const IntervalBox& b = t.final_box();
  std::printf("LOVO21: final box [%.6f, %.6f] x [%.6f, %.6f], area %.3g\n", b[0].lb(), b[0].ub(), b[1].lb(),
              b[1].ub(), b[0].diam() * b[1].diam());
  return 0;
}
