// ARCH-COMP ROBE21 (stiff): x' = -0.4x + beta y z, y' = 0.4x - beta y z - gamma y^2,
// z' = gamma y^2, X0 = (1, 0, 0), T = 40; the measure is the width of x + y + z at T.
//   ./build/examples/arch/arch_robertson [case]     (1, 2 or 3; default 1)
#include <cstdio>
#include <cstdlib>

#include "tubewatch/integration/validated_integrator.hpp"
using namespace tubewatch;

int main(int argc, char** argv) {
  const int c = argc > 1 ? std::atoi(argv[1]) : 1;
  const double beta = c == 1 ? 1e2 : 1e3, gamma = c == 1 ? 1e3 : (c == 2 ? 1e5 : 1e7);
  auto robertson = [](const auto&, auto x, auto p, auto dx) {
    const auto byz = p[0] * (x[1] * x[2]);
    const auto gy2 = p[1] * (x[1] * x[1]);
    dx[0] = -0.4 * x[0] + byz;
    dx[1] = 0.4 * x[0] - byz - gy2;
    dx[2] = gy2;
  };
  InitialValueProblem p;
  p.initial_state = {Interval(1.0), Interval(0.0), Interval(0.0)};
  p.parameters = {Interval(beta), Interval(gamma)};
  IntegratorSettings s;
  s.method = IntegrationMethod::kRk4;  // explicit, small adaptive steps where it is stiff
  s.abs_tolerance = 1e-8;
  const Tube t = integrate(robertson, p, 40.0, s);
  const IntervalBox& b = t.final_box();
  std::printf("ROBE21 case %d: %zu steps, width of x + y + z at T %.3g\n", c, t.steps().size(),
              b[0].diam() + b[1].diam() + b[2].diam());
  return 0;
}
