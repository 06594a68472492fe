// The fast closed-loop tube (src/monitoring/closed_loop_stepper.cpp,
// closed_loop_tube.cpp) against the pre-change implementation kept in
// test_closed_loop_reference.hpp: every tube of every case must be the same,
// field by field and box by box, as doubles (==, so the sign of a zero is not
// compared; nothing downstream depends on it). Cases: the authors' real flight
// (paper model, the authors' table model, a coupled 3x3 model, the lag model,
// ki > 0, a control rate other than the log's, a small saturation) and
// simulated closed-loop flights of several models with way points close enough
// for switches and branches, obstacles on the way; and the stepper itself on
// random periods (the online monitor's use: switches allowed at every tick,
// periods long enough to break the monotone condition, zero-length ones).
// The Long suite runs the benchmark's own case (1 s, stride 1, 2393 tubes).
#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "support/shared_data.hpp"
#include "synthetic_flight.hpp"
#include "test_closed_loop_reference.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/arithmetic/branchless_rounding.hpp"
#include "tubewatch/monitoring/closed_loop_stepper.hpp"
#include "tubewatch/monitoring/closed_loop_tube.hpp"
#include "tubewatch/monitoring/obstacle_sets.hpp"
#include "tubewatch/scene/default_scene.hpp"

namespace tubewatch {
namespace {

bool same(const Interval& a, const Interval& b) { return a.lb() == b.lb() && a.ub() == b.ub(); }
bool same(const PositionBox& a, const PositionBox& b) {
  return same(a[0], b[0]) && same(a[1], b[1]) && same(a[2], b[2]);
}
std::string show(const PositionBox& b) {
  std::ostringstream o;
  o.precision(17);
  for (const Interval& c : b) o << "[" << c.lb() << ", " << c.ub() << "] ";
  return o.str();
}

// The first difference between two lists of tubes, or "" when they are the same.
std::string first_difference(const std::vector<MonitoredTube>& fast, const std::vector<MonitoredTube>& ref) {
  if (fast.size() != ref.size()) {
    return "tube count " + std::to_string(fast.size()) + " vs " + std::to_string(ref.size());
  }
  for (std::size_t k = 0; k < fast.size(); ++k) {
    const MonitoredTube& a = fast[k];
    const MonitoredTube& b = ref[k];
    const std::string at = "tube " + std::to_string(k) + " (start " + std::to_string(b.start_sample) + "): ";
    if (a.start_sample != b.start_sample || a.end_sample != b.end_sample || a.t_start != b.t_start ||
        a.t_end != b.t_end || a.truncated != b.truncated) {
      return at + "window";
    }
    if (!same(a.start_box, b.start_box)) return at + "start box";
    if (a.steps.size() != b.steps.size()) return at + "step count";
    for (std::size_t i = 0; i < a.steps.size(); ++i) {
      const PositionStep& x = a.steps[i];
      const PositionStep& y = b.steps[i];
      if (x.t0 != y.t0 || x.t1 != y.t1) return at + "step " + std::to_string(i) + " times";
      if (!same(x.at_end, y.at_end)) {
        return at + "step " + std::to_string(i) + " at_end " + show(x.at_end) + "vs " + show(y.at_end);
      }
      if (!same(x.over_step, y.over_step)) {
        return at + "step " + std::to_string(i) + " over_step " + show(x.over_step) + "vs " + show(y.over_step);
      }
    }
    if (a.comparisons.size() != b.comparisons.size()) return at + "comparison count";
    for (std::size_t i = 0; i < a.comparisons.size(); ++i) {
      const Comparison& x = a.comparisons[i];
      const Comparison& y = b.comparisons[i];
      if (x.sample != y.sample || x.t != y.t || x.meets != y.meets || x.inside != y.inside ||
          x.box_width_m != y.box_width_m) {
        return at + "comparison " + std::to_string(i);
      }
    }
    const CollisionVerdict& x = a.collision;
    const CollisionVerdict& y = b.collision;
    if (x.possible != y.possible || x.obstacle != y.obstacle || x.obstacle_index != y.obstacle_index ||
        !(x.first_t == y.first_t) || x.depth_m != y.depth_m) {
      return at + "collision verdict";
    }
    if (a.waypoint_index != b.waypoint_index || !(a.waypoint == b.waypoint)) return at + "way point";
    if (a.reach_guaranteed != b.reach_guaranteed || a.reach_possible != b.reach_possible) return at + "reach";
    if (a.may_leave_arena != b.may_leave_arena) return at + "arena";
    if (a.branches != b.branches) return at + "branches";
  }
  return "";
}

// What a case exercised, so that a test can insist that its cases reach the
// parts of the code they are meant to (switches, merges, collisions).
struct Coverage {
  std::size_t tubes = 0, comparisons = 0, collisions = 0, branched = 0, arena = 0;
};

Coverage compare_monitors(const FlightLog& log, const Scene& scene, const UncertainModel& model,
                          const MonitorSettings& st, double horizon, const std::string& label) {
  const ObstacleSets obstacles(scene, st.inflation_m.value_or(scene.inflation));
  const std::vector<MonitoredTube> fast = closed_loop_tubes(log, obstacles, model, st, horizon);
  const std::vector<MonitoredTube> ref = test::reference::closed_loop_tubes(log, obstacles, model, st, horizon);
  EXPECT_EQ(first_difference(fast, ref), "") << label;
  Coverage c;
  for (const MonitoredTube& t : ref) {
    ++c.tubes;
    c.comparisons += t.comparisons.size();
    if (t.collision.possible) ++c.collisions;
    if (t.branches > 1) ++c.branched;
    if (t.may_leave_arena) ++c.arena;
  }
  return c;
}

MonitorSettings closed_loop_settings(double sensor_box, std::size_t stride) {
  MonitorSettings st;
  st.mode = MonitorMode::kClosedLoop;
  st.sensor_box_m = sensor_box;
  st.stride = stride;
  st.keep_steps = true;
  return st;
}

UncertainModel coupled_model() {
  UncertainModel m;
  m.name = "coupled";
  AffineVelocityModel a;
  a.diagonal = false;
  a.alpha = {{{Interval(0.3, 1.0), Interval(-0.1, 0.1), Interval(0.0)},
              {Interval(-0.1, 0.1), Interval(-0.4, 0.4), Interval(-0.05, 0.05)},
              {Interval(0.0), Interval(0.02, 0.05), Interval(-0.4, 0.4)}}};
  a.beta = {Interval(-0.1, 0.1), Interval(-0.1, 0.1), Interval(0.0, 0.1)};
  m.dynamics = a;
  m.variation = ParameterVariation::kPerSample;
  return m;
}

UncertainModel lag_model() {
  UncertainModel m;
  m.name = "lag-test";
  LagVelocityModel l;
  l.k = {Interval(0.4, 0.55), Interval(0.4, 0.55), Interval(0.15, 0.25)};
  l.tau = {Interval(0.3, 0.8), Interval(0.3, 0.8), Interval(0.3, 0.8)};
  l.beta_v = {Interval(-0.1, 0.1), Interval(-0.1, 0.1), Interval(-0.05, 0.05)};
  l.v_max = {1.5, 1.5, 1.5};
  m.dynamics = l;
  m.variation = ParameterVariation::kConstant;
  return m;
}

UncertainModel model_file(const char* name) {
  return load_model(test::source_dir() / "examples/models" / name);
}

TEST(ClosedLoopRegression, RealFlightTubesAreTheReferenceOnes) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  const Scene scene = u2is_paper_scene();
  struct Case {
    std::string name;
    UncertainModel model;
    double sensor_box;
    std::size_t stride;
    double horizon;
    double ki = 0.0, rate = 0.0, saturation = 0.8;
  };
  const std::vector<Case> cases{
      {"paper 1 s", paper_model(), 0.1, 11, 1.0},
      {"paper 3 s", paper_model(), 0.1, 37, 3.0},
      {"paper 0.5 s, 2 mm", paper_model(), 0.002, 11, 0.5},
      {"paper-table model", model_file("paper-table.yaml"), 0.1, 13, 1.0},
      {"paper-constant model", model_file("paper-constant.yaml"), 0.1, 13, 1.0},
      {"coupled 3x3", coupled_model(), 0.1, 13, 1.0},
      {"lag model file", model_file("tello-lag.yaml"), 0.1, 61, 1.0},
      {"ki 0.02", paper_model(), 0.1, 23, 1.0, 0.02},
      {"control rate 40 Hz", paper_model(), 0.1, 23, 1.0, 0.0, 40.0},
      {"control rate 300 Hz", paper_model(), 0.1, 41, 0.5, 0.0, 300.0},
      {"saturation 0.15", paper_model(), 0.05, 17, 1.0, 0.0, 0.0, 0.15},
  };
  Coverage total;
  for (const Case& c : cases) {
    MonitorSettings st = closed_loop_settings(c.sensor_box, c.stride);
    st.closed_loop.ki = c.ki;
    st.closed_loop.control_rate_hz = c.rate;
    st.closed_loop.saturation = c.saturation;
    const Coverage cov = compare_monitors(log, scene, c.model, st, c.horizon, c.name);
    EXPECT_GT(cov.comparisons, 0u) << c.name;
    total.collisions += cov.collisions;
    total.branched += cov.branched;
  }
  // The cases reach collisions and way point branches (else they would test less).
  EXPECT_GT(total.collisions, 0u);
  EXPECT_GT(total.branched, 0u);
}

// branchless_rounding.hpp promises rounding.hpp's doubles bit for bit: random
// operands over the whole exponent range, and the special values each of
// rounding.hpp's cases is about (zeros, infinities, NaN, subnormals, the
// kExactTiny boundary, overflow, exact sums and products).
TEST(ClosedLoopRegression, BranchlessRoundingIsRoundingBitForBit) {
  std::mt19937_64 rng(1788);
  std::uniform_int_distribution<int> exponent(-1074, 1023);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  std::uniform_int_distribution<int> pick(0, 5);
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> special{0.0, -0.0, inf, -inf, std::numeric_limits<double>::quiet_NaN(),
                                    std::numeric_limits<double>::denorm_min(), -std::numeric_limits<double>::denorm_min(),
                                    DBL_MAX, -DBL_MAX, DBL_MIN, rounding::kExactTiny, -rounding::kExactTiny,
                                    0x1p-480, 0x1p-481, 1.0, -1.0, 0.1, 3.0, 0x1p1000, 0x1p-1000};
  auto draw = [&]() {
    const int k = pick(rng);
    if (k == 0) return special[std::uniform_int_distribution<std::size_t>(0, special.size() - 1)(rng)];
    // Mostly moderate magnitudes (the stepper's), sometimes the whole range.
    const int e = k <= 3 ? std::uniform_int_distribution<int>(-30, 10)(rng) : exponent(rng);
    const double v = std::ldexp(mantissa(rng), e);
    return (rng() & 1) ? v : -v;
  };
  auto same_bits = [](double a, double b) {
    return (std::isnan(a) && std::isnan(b)) || std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
  };
  std::size_t failures = 0;
  for (int k = 0; k < 400000; ++k) {
    const double x = draw();
    double y = draw();
    if (k % 7 == 0) y = -x * (1.0 + std::ldexp(1.0, -52 + static_cast<int>(rng() % 3)));  // near cancellation
    if (k % 11 == 0) y = x;
    if (!same_bits(branchless::add_down(x, y), rounding::add_down(x, y))) ++failures;
    if (!same_bits(branchless::add_up(x, y), rounding::add_up(x, y))) ++failures;
    if (!same_bits(branchless::sub_down(x, y), rounding::sub_down(x, y))) ++failures;
    if (!same_bits(branchless::sub_up(x, y), rounding::sub_up(x, y))) ++failures;
    if (!same_bits(branchless::mul_down(x, y), rounding::mul_down(x, y))) ++failures;
    if (!same_bits(branchless::mul_up(x, y), rounding::mul_up(x, y))) ++failures;
    if (failures > 0) {
      ADD_FAILURE() << "x = " << x << ", y = " << y;
      break;
    }
  }
  EXPECT_EQ(failures, 0u);
}

// Simulated flights: random paths with way points 0.25-0.4 m apart (switches
// and branches often), an obstacle near the path, several models and gains.
TEST(ClosedLoopRegression, SimulatedFlightTubesAreTheReferenceOnes) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> P(-1.0, 1.0);
  struct Case {
    std::string name;
    UncertainModel model;
    double kp, ki, saturation;
  };
  const std::vector<Case> cases{
      {"paper", paper_model(), 1.8, 0.0, 0.8},
      {"paper, kp 0 (no feedback)", paper_model(), 0.0, 0.0, 0.8},
      {"paper, saturating", paper_model(), 3.0, 0.0, 0.2},
      {"coupled", coupled_model(), 1.8, 0.0, 0.8},
      {"coupled, ki", coupled_model(), 1.8, 0.03, 0.8},
      {"lag", lag_model(), 1.8, 0.0, 0.8},
      {"paper, ki", paper_model(), 1.8, 0.02, 0.8},
  };
  Coverage total;
  for (const Case& c : cases) {
    for (int f = 0; f < 3; ++f) {
      if (f == 1 && c.name.find(',') != std::string::npos) continue;  // variants: flights 0 and 2
      std::vector<Vec3> path{{0.0, 0.0, 1.0}};
      for (int i = 0; i < 10; ++i) {
        Vec3 d{P(rng), P(rng), 0.3 * P(rng)};
        d = (0.25 + 0.15 * std::fabs(P(rng))) / norm(d) * d;
        path.push_back(path.back() + d);
      }
      PiSettings pi;
      pi.kp = c.kp == 0.0 ? 1.8 : c.kp;  // the flight itself needs feedback to move
      pi.ki = c.ki;
      pi.saturation = c.saturation;
      pi.reach_margin = 0.2;
      pi.final_margin = 0.15;
      pi.intermediate_spacing = 0.0;
      const double r = f == 0 ? 0.002 : 0.01;
      const test::TrueFlight fl = test::random_closed_loop_flight(c.model, path, pi, 200, r, rng);
      if (fl.log.samples.size() < 3) continue;
      Scene scene;
      scene.arena = {{-3, -3, 0}, {3, 3, 2.5}};
      scene.inflation = 0.05;
      const Vec3 o = path[3];
      scene.obstacles.push_back({"near-wp3", {{o.x + 0.1, o.y - 0.2, 0.0}, {o.x + 0.4, o.y + 0.2, 2.0}}, {}});
      Obstacle moving;
      moving.name = "moving";
      moving.box = {{o.x - 0.6, o.y - 0.6, 0.0}, {o.x - 0.4, o.y - 0.4, 2.0}};
      moving.velocity = std::array<std::array<double, 2>, 3>{{{0.05, 0.1}, {0.0, 0.0}, {0.0, 0.0}}};
      scene.obstacles.push_back(moving);
      for (const double h : {0.3, 1.0, 2.0}) {
        MonitorSettings st = closed_loop_settings(r, h > 1.5 ? 7 : (h > 0.5 ? 2 : 1));
        st.closed_loop.kp = c.kp;
        st.closed_loop.ki = c.ki;
        st.closed_loop.saturation = c.saturation;
        st.closed_loop.reach_margin = pi.reach_margin;
        st.closed_loop.final_margin = pi.final_margin;
        st.closed_loop.path = path;
        st.closed_loop.control_rate_hz = f == 2 ? 70.0 : 0.0;
        const Coverage cov =
            compare_monitors(fl.log, scene, c.model, st, h, c.name + ", flight " + std::to_string(f) + ", h " +
                                                                std::to_string(h));
        total.tubes += cov.tubes;
        total.collisions += cov.collisions;
        total.branched += cov.branched;
        total.arena += cov.arena;
      }
    }
  }
  EXPECT_GT(total.tubes, 600u);
  EXPECT_GT(total.collisions, 0u);
  EXPECT_GT(total.branched, 0u);
}

// The stepper alone, as the online monitor drives it: switches allowed at
// every tick, arbitrary period lengths (some long enough that the monotone
// condition fails, some zero), starts near way points.
TEST(ClosedLoopRegression, StepperMatchesTheReferenceOnRandomPeriods) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const std::vector<UncertainModel> models{paper_model(), coupled_model(), lag_model()};
  std::size_t split_ticks = 0, checked = 0;
  for (const UncertainModel& model : models) {
    for (int run = 0; run < 40; ++run) {
      ClosedLoopRoute route;
      route.path = {{0.0, 0.0, 1.0}};
      for (int i = 0; i < 6; ++i) {
        route.path.push_back(route.path.back() + Vec3{0.3 * (U(rng) - 0.3), 0.3 * (U(rng) - 0.5), 0.1 * (U(rng) - 0.5)});
      }
      route.pi.kp = run % 5 == 0 ? 0.0 : 0.5 + 2.5 * U(rng);
      route.pi.ki = run % 3 == 0 ? 0.05 * U(rng) : 0.0;
      route.pi.saturation = 0.2 + U(rng);
      route.pi.reach_margin = 0.1 + 0.15 * U(rng);
      route.pi.final_margin = 0.1;
      route.pi.intermediate_spacing = run % 2 == 0 ? 0.0 : 0.12;
      const double r = run % 4 == 0 ? 0.0 : 0.05 * U(rng);
      const std::size_t max_branches = 64;
      ClosedLoopStepper fast(model, route, r, max_branches);
      test::reference::Stepper ref(model, route, r, max_branches);
      const double half = 0.02 + 0.1 * U(rng);
      const Vec3 c = route.path[0] + Vec3{0.1 * (U(rng) - 0.5), 0.1 * (U(rng) - 0.5), 0.0};
      const PositionBox start = box_around(c, half);
      const IntervalVector3 v0{Interval(-0.2, 0.3), Interval(-0.1, 0.1), Interval(0.0, 0.05)};
      PiState<Interval> pi0;
      pi0.integral = {Interval(-0.1, 0.2), Interval(0.0), Interval(0.05, 0.06)};
      const TrackerState tracker = initial_tracker_state(route.path, route.pi);
      fast.reset(OpenLoopPropagator(model, start, v0), pi0, tracker);
      ref.reset(OpenLoopPropagator(model, start, v0), pi0, tracker);
      double t = 10.0 * U(rng);
      for (int k = 0; k < 150; ++k) {
        const double p = U(rng);
        const double len = p < 0.05 ? 0.0 : (p < 0.15 ? 0.2 + 0.5 * U(rng) : 0.005 + 0.02 * U(rng));
        const double t1 = t + len;
        const Interval dt = Interval(t1) - Interval(t);
        const bool allow = k > 0 || U(rng) < 0.5;
        PositionBox over_fast{}, over_ref{};
        bool threw_fast = false, threw_ref = false;
        try {
          over_fast = fast.advance(dt, allow);
        } catch (const ValidationError&) {
          threw_fast = true;
        }
        try {
          over_ref = ref.advance(dt, allow);
        } catch (const ValidationError&) {
          threw_ref = true;
        }
        ASSERT_EQ(threw_fast, threw_ref) << model.name << " run " << run << " tick " << k;
        if (threw_ref) break;
        ++checked;
        ASSERT_TRUE(same(over_fast, over_ref))
            << model.name << " run " << run << " tick " << k << ": " << show(over_fast) << "vs " << show(over_ref);
        ASSERT_TRUE(same(fast.hull(), ref.hull())) << model.name << " run " << run << " tick " << k;
        ASSERT_EQ(fast.branches(), ref.branches()) << model.name << " run " << run << " tick " << k;
        ASSERT_EQ(fast.all_finished(), ref.all_finished()) << model.name << " run " << run << " tick " << k;
        if (ref.branches() > 1) ++split_ticks;
        t = t1;
      }
    }
  }
  EXPECT_GT(checked, 10000u);
  EXPECT_GT(split_ticks, 0u);
}

// The benchmark's case (BM_MonitorClosedLoop1sStride1) and the paper table's
// horizons at stride 1: every tube of the real flight.
TEST(ClosedLoopRegressionLong, RealFlightEveryMeasurement) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(path);
  const Scene scene = u2is_paper_scene();
  for (const double h : {1.0, 3.0, 12.0, 15.0}) {
    MonitorSettings st = closed_loop_settings(0.1, 1);
    st.keep_steps = h <= 3.0;  // the long horizons' steps would take gigabytes
    const Coverage cov = compare_monitors(log, scene, paper_model(), st, h, "paper, stride 1, h " + std::to_string(h));
    EXPECT_GT(cov.tubes, 2000u);
  }
}

}  // namespace
}  // namespace tubewatch
