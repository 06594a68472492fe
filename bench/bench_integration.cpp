// Benchmarks of the validated integrator (issue 3).
//
// DroneTube/Heun/{1,3,15}: the problem DynIbex is compared on,
//   x_i' = a_i*Kp*(wp_i - x_i) + b_i, Kp = 1, wp = (2, 1, 1), a_i in [0.8, 1],
//   b_i in [-0.1, 0.1] constant, x(0) in [0,0.002]x[0,0.002]x[1,1.002],
//   Heun, adaptive step, tolerance 1e-6, horizon 1, 3 or 15 s, the state in
//   second-order forms (integrate<QuadraticForm>: the configuration that meets
//   the width target, docs/integration.md).
// Counters: steps, width_x/y/z (final widths), exact_x (the exact final x width,
// from the closed-form solution) and x_over_exact (width_x / exact_x - 1).
// DroneTubeAffine/Heun/{1,3,15}: the same with the default AffineForm state.
//
// DroneTubeSplit/Heun/{1,3,15}: the same problem with each a_i split in two
// (8 sub-problems, each integrated as above, final boxes hulled: sound, since
// the sub-boxes cover the parameter box). Same counters; steps is the total.
// It measures the price of the a_i*b_i cross term that one affine form cannot
// represent (docs/integration.md, "Honest limits").
//
// Integration/<problem>/<method>/<tol>: every problem and method at several
// tolerances, counters steps, final_width, max_width.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "tubewatch/integration/reference_fields.hpp"
#include "tubewatch/integration/validated_integrator.hpp"

using namespace tubewatch;

namespace {

using reference_fields::Brusselator;
using reference_fields::Lorenz;
using reference_fields::VanDerPol;

struct Drone {
  template <class T>
  void operator()(const T&, std::span<const T> x, std::span<const T> p, std::span<T> dx) const {
    const double kp = 1.0, wp[3] = {2.0, 1.0, 1.0};
    for (int i = 0; i < 3; ++i) dx[i] = p[i] * (kp * (wp[i] - x[i])) + p[3 + i];
  }
};

InitialValueProblem drone_problem() {
  InitialValueProblem d;
  d.initial_state = {Interval(0, 0.002), Interval(0, 0.002), Interval(1, 1.002)};
  d.parameters = {Interval(0.8, 1), Interval(0.8, 1), Interval(0.8, 1),
                  Interval(-0.1, 0.1), Interval(-0.1, 0.1), Interval(-0.1, 0.1)};
  return d;
}

// Exact hull width of x at time t (x monotone in x0 and b; a sampled densely).
double drone_exact_width_x(double t) {
  double lo = 1e300, hi = -1e300;
  for (int k = 0; k <= 4000; ++k) {
    const double a = 0.8 + 0.2 * k / 4000.0;
    for (double b : {-0.1, 0.1})
      for (double x0 : {0.0, 0.002}) {
        const double e = std::exp(-a * t), x = x0 * e + (2.0 + b / a) * (1.0 - e);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
  }
  return hi - lo;
}

template <class Num>
void drone_tube(benchmark::State& state) {
  const double horizon = static_cast<double>(state.range(0));
  const InitialValueProblem problem = drone_problem();
  IntegratorSettings s;
  s.method = IntegrationMethod::kHeun;
  s.abs_tolerance = 1e-6;
  Tube tube;
  IntegrationStats stats;
  for (auto _ : state) {
    tube = integrate<Num>(Drone{}, problem, horizon, s, {}, &stats);
    benchmark::DoNotOptimize(tube);
  }
  const auto w = tube.final_widths();
  const double exact = drone_exact_width_x(horizon);
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["width_x"] = w[0];
  state.counters["width_y"] = w[1];
  state.counters["width_z"] = w[2];
  state.counters["exact_x"] = exact;
  state.counters["x_over_exact"] = w[0] / exact - 1.0;
}

void drone_tube_split(benchmark::State& state) {
  const double horizon = static_cast<double>(state.range(0));
  IntegratorSettings s;
  s.method = IntegrationMethod::kHeun;
  s.abs_tolerance = 1e-6;
  IntervalBox hull;
  std::size_t steps = 0;
  for (auto _ : state) {
    steps = 0;
    for (int k = 0; k < 8; ++k) {
      InitialValueProblem sub = drone_problem();
      for (int i = 0; i < 3; ++i) sub.parameters[i] = ((k >> i) & 1) ? Interval(0.9, 1.0) : Interval(0.8, 0.9);
      IntegrationStats stats;
      const Tube tube = integrate(Drone{}, sub, horizon, s, {}, &stats);
      steps += stats.steps;
      const IntervalBox fin = tube.final_box();
      if (k == 0) hull = fin;
      else
        for (std::size_t i = 0; i < 3; ++i) hull[i] = hull[i] | fin[i];
    }
    benchmark::DoNotOptimize(hull);
  }
  const double exact = drone_exact_width_x(horizon);
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["width_x"] = hull[0].diam();
  state.counters["width_y"] = hull[1].diam();
  state.counters["width_z"] = hull[2].diam();
  state.counters["exact_x"] = exact;
  state.counters["x_over_exact"] = hull[0].diam() / exact - 1.0;
}

struct Rotation {
  template <class T>
  void operator()(const T&, std::span<const T> y, std::span<const T>, std::span<T> dy) const {
    dy[0] = -y[1];
    dy[1] = y[0];
  }
};

template <class Num = AffineForm, class F>
void table_case(benchmark::State& state, F f, InitialValueProblem p, double horizon, IntegrationMethod m, double tol) {
  IntegratorSettings s;
  s.method = m;
  s.abs_tolerance = tol;
  Tube tube;
  IntegrationStats stats;
  for (auto _ : state) {
    tube = integrate<Num>(f, p, horizon, s, {}, &stats);
    benchmark::DoNotOptimize(tube);
  }
  state.counters["steps"] = static_cast<double>(stats.steps);
  state.counters["final_width"] = max_width(tube.final_box());
  state.counters["max_width"] = tube.max_enclosure_width();
}

InitialValueProblem ivp(std::vector<Interval> y0, std::vector<Interval> p = {}) {
  InitialValueProblem q;
  q.initial_state = std::move(y0);
  q.parameters = std::move(p);
  return q;
}

template <class F>
void register_table(const std::string& name, F f, const InitialValueProblem& p, double horizon) {
  for (auto m : {IntegrationMethod::kEuler, IntegrationMethod::kHeun, IntegrationMethod::kRk4, IntegrationMethod::kTaylor}) {
    for (int e : {4, 6, 8}) {
      if (m == IntegrationMethod::kEuler && e > 6) continue;  // order 1 at 1e-8: millions of steps
      const double tol = std::pow(10.0, -e);
      benchmark::RegisterBenchmark(("Integration/" + name + "/" + to_string(m) + "/1e-" + std::to_string(e)).c_str(),
                                   [=](benchmark::State& st) { table_case(st, f, p, horizon, m, tol); })
          ->Unit(benchmark::kMillisecond);
    }
  }
  // The same problems with the state in second-order forms (QuadraticForm), tolerance 1e-6.
  for (auto m : {IntegrationMethod::kHeun, IntegrationMethod::kRk4, IntegrationMethod::kTaylor}) {
    benchmark::RegisterBenchmark(("IntegrationQuadratic/" + name + "/" + to_string(m) + "/1e-6").c_str(),
                                 [=](benchmark::State& st) { table_case<QuadraticForm>(st, f, p, horizon, m, 1e-6); })
        ->Unit(benchmark::kMillisecond);
  }
}

const bool registered = [] {
  benchmark::RegisterBenchmark("DroneTube/Heun", drone_tube<QuadraticForm>)
      ->Arg(1)
      ->Arg(3)
      ->Arg(15)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("DroneTubeAffine/Heun", drone_tube<AffineForm>)
      ->Arg(1)
      ->Arg(3)
      ->Arg(15)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("DroneTubeSplit/Heun", drone_tube_split)
      ->Arg(1)
      ->Arg(3)
      ->Arg(15)
      ->Unit(benchmark::kMillisecond);
  register_table("drone15", Drone{}, drone_problem(), 15.0);
  register_table("rotation", Rotation{}, ivp({Interval(1.0, 1.01), Interval(0.0, 0.01)}), 6.283185307179586);
  register_table("vanderpol", VanDerPol{}, ivp({Interval(1.99, 2.01), Interval(-0.01, 0.01)}, {Interval(0.98, 1.02)}), 3.0);
  register_table("lorenz", Lorenz{},
                 ivp({Interval(14.999, 15.001), Interval(14.999, 15.001), Interval(35.999, 36.001)},
                     {Interval(8.0 / 3.0 - 1e-3, 8.0 / 3.0 + 1e-3)}),
                 0.5);
  register_table("brusselator", Brusselator{}, ivp({Interval(0.9, 1.0), Interval(0.1, 0.2)}, {Interval(1.45, 1.55)}), 4.0);
  return true;
}();

}  // namespace
