// Latency of the online monitor (issue 6): time per OnlineMonitor::update over the
// authors' whole real flight (../shared/data/tello-u2is/command.txt), replayed
// sample by sample, closed loop (the PI law inside the tube), the paper model, the
// U2IS paper scene, one core. Cases OnlineUpdate/1 and OnlineUpdate/3: the horizon
// in seconds. Counters p50_us, p99_us, max_us: percentiles of the time of one update
// over every update of every iteration. Target: p99 < 100 us (the sensor period is
// 10.5 ms).
//
// Cases OnlineUpdateLag/1 and /3: the same with the lag model identified on that
// flight (examples/models/tello-u2is-lag.yaml, sensor box 4 mm, build budget 96: the
// setting of tests/monitoring/test_online_replay.cpp, which has no false alarm at 1 s).
//
//   build/tubewatch_bench --benchmark_filter=OnlineUpdate
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

#include <time.h>

#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/online_monitor.hpp"
#include "tubewatch/scene/default_scene.hpp"

namespace {

using namespace tubewatch;

// The calling thread's CPU time, us: on a machine shared with other jobs a wall
// clock measures their preemptions too; p99_wall_us reports the wall clock.
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

const FlightLog* online_bench_log() {
  static const FlightLog* log = []() -> const FlightLog* {
    const std::filesystem::path p = std::filesystem::path(TUBEWATCH_SHARED_DIR) / "data/tello-u2is/command.txt";
    if (!std::filesystem::exists(p)) return nullptr;
    return new FlightLog(read_flight_log(p));
  }();
  return log;
}

void replay_online(benchmark::State& state, const UncertainModel& model, OnlineMonitorSettings st) {
  const FlightLog* log = online_bench_log();
  if (log == nullptr) {
    state.SkipWithError("../shared/data/tello-u2is/command.txt not found (set TUBEWATCH_SHARED_DIR)");
    return;
  }
  const Scene scene = u2is_paper_scene();
  const ClosedLoopRoute route = closed_loop_route(*log, MonitorSettings{});
  const std::vector<OnlineMeasurement> inputs = online_inputs(*log, route);
  st.horizon_s = static_cast<double>(state.range(0));
  st.control_period_s = (log->samples.back().t - log->samples.front().t) / static_cast<double>(log->samples.size() - 1);
  std::vector<double> us, wall;
  us.reserve(inputs.size() * 64);
  wall.reserve(inputs.size() * 64);
  std::size_t alarms = 0;
  for (auto _ : state) {
    OnlineMonitor mon(scene, model, route, st);
    alarms = 0;
    for (const OnlineMeasurement& m : inputs) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_us();
      const tubewatch::OnlineUpdate u = mon.update(m);
      const double c1 = thread_cpu_us();
      const auto t1 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(u);
      alarms += u.verdict.kind == OnlineVerdictKind::kCollisionPossible;
      if (us.size() < us.capacity()) {
        us.push_back(c1 - c0);
        wall.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
    }
  }
  std::sort(us.begin(), us.end());
  std::sort(wall.begin(), wall.end());
  auto pct = [&](double p) { return us.empty() ? 0.0 : us[static_cast<std::size_t>(p * static_cast<double>(us.size() - 1))]; };
  state.counters["p50_us"] = pct(0.50);
  state.counters["p99_us"] = pct(0.99);
  state.counters["max_us"] = us.empty() ? 0.0 : us.back();
  state.counters["p99_wall_us"] = wall.empty() ? 0.0 : wall[static_cast<std::size_t>(0.99 * static_cast<double>(wall.size() - 1))];
  state.counters["updates"] = static_cast<double>(inputs.size());
  state.counters["alarms"] = static_cast<double>(alarms);
}

void BM_OnlineUpdate(benchmark::State& state) { replay_online(state, paper_model(), OnlineMonitorSettings{}); }

void BM_OnlineUpdateLag(benchmark::State& state) {
  const std::filesystem::path p = std::filesystem::path(TUBEWATCH_SOURCE_DIR) / "examples/models/tello-u2is-lag.yaml";
  OnlineMonitorSettings st;
  st.sensor_box_m = 0.004;  // the model's identification setting (its header)
  replay_online(state, load_model(p), st);
}

// Issue 12's target: the drone model (latency, heading, noisy measurements), p99 <
// 100 us at 1 s and 3 s.
void BM_OnlineUpdateDrone(benchmark::State& state) {
  const UncertainModel m =
      load_model(std::filesystem::path(TUBEWATCH_SOURCE_DIR) / "examples/models/tello-u2is-drone.yaml");
  OnlineMonitorSettings st;
  st.sensor_box_m = m.sensor_box_m.value_or(0.005);
  replay_online(state, m, st);
}

BENCHMARK(BM_OnlineUpdate)->Name("OnlineUpdate")->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OnlineUpdateDrone)->Name("OnlineUpdateDrone")->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OnlineUpdateLag)->Name("OnlineUpdateLag")->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);

}  // namespace
