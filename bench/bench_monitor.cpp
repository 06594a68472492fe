// Time to monitor the authors' 25 s real flight (../shared/data/tello-u2is/command.txt)
// per mode and horizon. Targets (issue 5): open loop, all four horizons, < 0.05 s;
// closed loop, 1 s horizon, a tube from every measurement (stride 1, ~2400 tubes),
// < 0.25 s on one core. BM_MonitorClosedLoop1sStride1 runs the stepper's default
// rounding path (the fastest the CPU has, counter `path`); the `Rounding/` rows run
// each path by name (closed_loop_stepper.hpp, TickRounding; a path the CPU lacks
// runs the branchless one, as its counter then says).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/monitor.hpp"
#include "tubewatch/scene/default_scene.hpp"

namespace {

using namespace tubewatch;

const FlightLog* authors_log() {
  static const FlightLog* log = [] () -> const FlightLog* {
    const std::filesystem::path p = std::filesystem::path(TUBEWATCH_SHARED_DIR) / "data/tello-u2is/command.txt";
    if (!std::filesystem::exists(p)) return nullptr;
    return new FlightLog(read_flight_log(p));
  }();
  return log;
}

void run(benchmark::State& state, MonitorMode mode, std::vector<double> horizons, std::size_t stride,
         const UncertainModel& model = paper_model(), double sensor_box = 0.1) {
  const FlightLog* log = authors_log();
  if (log == nullptr) {
    state.SkipWithError("../shared/data/tello-u2is/command.txt not found");
    return;
  }
  const Scene scene = u2is_paper_scene();
  MonitorSettings st;
  st.mode = mode;
  st.horizons_s = std::move(horizons);
  st.stride = stride;
  st.sensor_box_m = sensor_box;
  st.keep_steps = false;
  std::size_t tubes = 0;
  for (auto _ : state) {
    const MonitorResult r = monitor_flight(*log, scene, model, st);
    tubes = 0;
    for (const auto& h : r.horizons) tubes += h.tubes.size();
    benchmark::DoNotOptimize(tubes);
  }
  state.counters["tubes"] = static_cast<double>(tubes);
  if (mode == MonitorMode::kClosedLoop) state.SetLabel(to_string(tick_rounding_in_use()));
}

void BM_MonitorOpenLoopPaperTable(benchmark::State& s) { run(s, MonitorMode::kOpenLoop, {1, 3, 12, 15}, 0); }
void BM_MonitorOpenLoop1sStride1(benchmark::State& s) { run(s, MonitorMode::kOpenLoop, {1}, 1); }
void BM_MonitorClosedLoop1sStride1(benchmark::State& s) { run(s, MonitorMode::kClosedLoop, {1}, 1); }
void BM_MonitorClosedLoopPaperTable(benchmark::State& s) { run(s, MonitorMode::kClosedLoop, {1, 3, 12, 15}, 0); }
void BM_MonitorClosedLoop1sStride1Rounding(benchmark::State& s) {
  const auto path = static_cast<TickRounding>(s.range(0));
  set_tick_rounding(path);
  run(s, MonitorMode::kClosedLoop, {1}, 1);
  set_tick_rounding(TickRounding::kAuto);
}

// Issue 12's target: the drone model, closed loop, 1 s, a tube from every sample of
// command.txt, <= 0.25 s (the general tick: docs/monitor-speed.md).
void BM_MonitorClosedLoop1sStride1Drone(benchmark::State& s) {
  const UncertainModel m =
      load_model(std::filesystem::path(TUBEWATCH_SOURCE_DIR) / "examples/models/tello-u2is-drone.yaml");
  run(s, MonitorMode::kClosedLoop, {1}, 1, m, m.sensor_box_m.value_or(0.005));
}

BENCHMARK(BM_MonitorOpenLoopPaperTable)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MonitorClosedLoop1sStride1Drone)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MonitorOpenLoop1sStride1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MonitorClosedLoop1sStride1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MonitorClosedLoopPaperTable)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MonitorClosedLoop1sStride1Rounding)
    ->ArgName("path")
    ->Arg(static_cast<int>(TickRounding::kEmbedded))
    ->Arg(static_cast<int>(TickRounding::kUpwardWindow))
    ->Arg(static_cast<int>(TickRounding::kBranchless))
    ->Unit(benchmark::kMillisecond);

}  // namespace
