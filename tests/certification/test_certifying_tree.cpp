// The certifying tree (certification/certifying_tree.hpp) and the incremental
// certificate it is built on (certificate_stepper.hpp): a node's tube continued
// towards a child equals a fresh certification of the child's path, box for box;
// the tree finds a certified plan around a post on the way, which sampled flights
// of the model confirm and which a moved obstacle makes the re-check refuse; and
// a gap narrower than the tube gets "no certified plan" with the reason, never a
// certificate.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "certification/certification_fixtures.hpp"
#include "tubewatch/certification/certificate_file.hpp"
#include "tubewatch/certification/certificate_stepper.hpp"
#include "tubewatch/certification/certifying_tree.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/planning/path_postprocess.hpp"
#include "tubewatch/scene/scene_checker.hpp"
#include "tubewatch/simulation/flight_simulator.hpp"

namespace tubewatch {
namespace {

using namespace certification_fixtures;

void expect_same_tube(const FlightCertificate& a, const FlightCertificate& b) {
  EXPECT_EQ(a.certified, b.certified) << a.reason << " / " << b.reason;
  EXPECT_EQ(a.reason, b.reason);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    for (std::size_t i = 0; i < 3; ++i) {
      ASSERT_EQ(a.steps[k].over[i].lb(), b.steps[k].over[i].lb()) << "step " << k << " axis " << i;
      ASSERT_EQ(a.steps[k].over[i].ub(), b.steps[k].over[i].ub()) << "step " << k << " axis " << i;
    }
    ASSERT_EQ(a.steps[k].branches, b.steps[k].branches) << "step " << k;
  }
  EXPECT_EQ(a.flight_time_s, b.flight_time_s);
  EXPECT_EQ(a.clearance_m, b.clearance_m);
}

// Flies start -> a -> b with a way point `beyond` after b until every branch flies to b,
// then continues the same tube on start -> a -> goal: the tube must be exactly
// the fresh certification's of start -> a -> goal (rebind's claim), with boxes
// and with the zonotope, and whatever `beyond` is.
void check_continuation(bool zonotope, Vec3 beyond) {
  const UncertainModel m = narrow_model();
  const PiSettings pi = controller();
  CertificateSettings cs;
  cs.zonotope = zonotope;
  const Vec3 start{0, 0, 1}, a{0.6, -0.5, 1}, b{1.2, 0, 1}, goal{1.0, 0.6, 1};
  Scene empty = hall();
  empty.obstacles.clear();
  CertificateStepper s(empty, m, pi, {start, a, b, beyond}, cs);
  while (s.min_planned_index() < 2 && s.step() == CertificateStepper::Status::kFlying) {
  }
  if (s.status() != CertificateStepper::Status::kFlying || s.max_planned_index() != 2) {
    // Only the box engine, whose tube spans way points at once: nothing to continue.
    EXPECT_FALSE(zonotope) << s.certificate().reason;
    EXPECT_FALSE(certify_flight(empty, m, pi, {start, a, b, goal}, cs).certified);
    return;
  }
  CertificateStepper copy = s;  // the node's tube, kept; continued on its own
  copy.extend({start, a, b, goal});
  while (copy.step() == CertificateStepper::Status::kFlying) {
  }
  const FlightCertificate fresh = certify_flight(empty, m, pi, {start, a, b, goal}, cs);
  if (zonotope) {
    EXPECT_TRUE(fresh.certified) << fresh.reason;
  }
  expect_same_tube(copy.certificate(), fresh);
  // A path that changes a way point already flown to is refused.
  EXPECT_THROW(s.extend({start, a, {1.2, 0.1, 1}, goal}), SettingError);
}

TEST(CertificateStepper, AContinuedTubeIsTheFreshCertificationOfTheLongerPath) {
  check_continuation(false, {1.2, -1.0, 1});
  check_continuation(true, {1.2, -1.0, 1});
  check_continuation(true, {-2.0, 3.0, 2});
}

TEST(CertificateStepper, CertifyFlightIsTheStepperToItsVerdict) {
  const UncertainModel m = narrow_model();
  CertificateStepper s(hall(), m, controller(), kPath, zonotope_settings());
  while (s.step() == CertificateStepper::Status::kFlying) {
  }
  expect_same_tube(s.certificate(), certify_flight(hall(), m, controller(), kPath, zonotope_settings()));
}

// The hall's flight in an arena of the U2IS lab's size around it (the tree
// samples the whole arena: a 10 x 10 m hall would only slow it down).
Scene small(Scene s) {
  s.arena = {{-1.0, -1.5, 0.0}, {2.2, 1.5, 2.0}};
  return s;
}

CertifyingTreeSettings tree_settings(std::uint64_t seed) {
  CertifyingTreeSettings t;
  t.seed = seed;
  t.max_iterations = 60;
  t.stop_at_first_solution = true;
  return t;
}

TEST(CertifyingTree, CertifiesAPlanAroundAPostOnTheWayAndSampledFlightsConfirmIt) {
  const Scene scene = small(hall(/*pillar_on_the_way=*/true));
  const UncertainModel m = narrow_model();
  const PiSettings pi = controller();
  // The straight flight goes through the post.
  ASSERT_FALSE(certify_flight(scene, m, pi, kPath, zonotope_settings()).certified);
  const CertifyingTreeResult r = CertifyingTree().plan(scene, m, pi, zonotope_settings(), tree_settings(3));
  std::printf("tree: %zu iterations, %zu nodes, %zu/%zu extensions proved, %zu rewires, %zu solutions, cost %.3f m, "
              "flight %.2f s, clearance %.3f m, %.2f s\n",
              r.iterations, r.nodes, r.extensions_proved, r.extensions_tried, r.rewires, r.solutions, r.cost_m,
              r.certificate.flight_time_s, r.certificate.clearance_m, r.time_s);
  ASSERT_TRUE(r.certified) << r.reason;
  ASSERT_TRUE(r.certificate.certified);
  EXPECT_EQ(r.path.front(), scene.start);
  EXPECT_EQ(r.path.back(), scene.goal);
  EXPECT_GT(r.certificate.clearance_m, 0.0);
  EXPECT_NEAR(r.cost_m, path_length(r.path), 1e-9);
  const CollisionChecker free = make_collision_checker(scene);
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i) EXPECT_TRUE(free.is_free(r.path[i], r.path[i + 1])) << i;
  // The oracle: sampled flights of the model on the plan stay in its certificate,
  // reach the goal, and never come within the inflation of the post.
  std::mt19937_64 rng(23);
  const AlignedBox post = scene.inflated(scene.obstacles.size() - 1);
  for (int n = 0; n < 40; ++n) {
    const SampledFlight f = sample_flight(m, pi, r.certificate, rng);
    EXPECT_EQ(escapes(r.certificate, f), 0u) << "flight " << n;
    EXPECT_LT(f.at_tick.size(), r.certificate.steps.size()) << "flight " << n;
    for (const auto& w : f.at_tick) {
      EXPECT_FALSE(post.contains({static_cast<double>(w[0]), static_cast<double>(w[1]), static_cast<double>(w[2])}));
    }
  }
  // The same seed gives the same plan.
  const CertifyingTreeResult again = CertifyingTree().plan(scene, m, pi, zonotope_settings(), tree_settings(3));
  EXPECT_EQ(again.path, r.path);
}

// More iterations never give a dearer plan: the run's first solution is the
// first-solution run's (the same samples), and the best cost only decreases
// (rewiring and parent choice keep proved costs; pruning drops only nodes that
// cannot beat it).
// The soundness oracle of issue 15: the certified plan flown 200 times by the
// flight simulator configured inside the model's class (the airframe's gains,
// lags and heading, a first-order lag, a latency drawn in the model's interval,
// wind bounded so that its acceleration wind / tau stays within the model's
// +-1 mm/s^2, the mocap's noise uniform within the sensor box, each flight its own
// seed). Every true position at a control period lies in that period's box of
// the certificate, the drone reaches the goal, and it never comes within the
// drone's half-size of an obstacle.
TEST(CertifyingTree, TwoHundredSimulatedFlightsInsideTheModelStayInTheCertificate) {
  const Scene scene = small(hall(true));
  UncertainModel m = narrow_model();
  LagVelocityModel& l = std::get<LagVelocityModel>(m.dynamics);
  l.latency = Interval(0.27, 0.29);
  PiSettings pi = controller();
  pi.rate_hz = 100.0;  // the simulator's mocap rate: one frame per control period
  const CertifyingTreeResult r = CertifyingTree().plan(scene, m, pi, zonotope_settings(), tree_settings(3));
  ASSERT_TRUE(r.certified) << r.reason;
  const FlightCertificate& c = r.certificate;
  ASSERT_FALSE(c.steps.empty());
  std::mt19937_64 rng(29);
  std::size_t reached = 0, outside = 0;
  double closest = std::numeric_limits<double>::infinity();
  // n = 200..209: a drone 40 % faster, outside the model's class, must escape (the
  // oracle can fail).
  std::size_t escaped = 0;
  for (int n = 0; n < 210; ++n) {
    const bool wrong = n >= 200;
    SimulatorSettings sim;
    sim.seed = 1000 + static_cast<std::uint64_t>(n);
    for (std::size_t i = 0; i < 3; ++i) {
      sim.dynamics.axes[i] = {(wrong ? 1.4 : 1.0) * l.k[i].lb(), l.tau[i].lb(), 1, 0.8};
    }
    // On the simulator's 1 ms grid, inside [0.27, 0.29] with a step to spare.
    sim.dynamics.latency_s = 0.001 * static_cast<double>(std::uniform_int_distribution<int>(271, 289)(rng));
    sim.dynamics.yaw_offset_rad = l.heading.lb();
    sim.dynamics.drag = 0.0;
    sim.wind.steady_max = 0.0002;  // (0.0002 + 0.0001) / min tau (0.3375 s) < 0.001 m/s^2
    sim.wind.gust_max = 0.0001;
    sim.mocap.noise = 0.001;
    sim.mocap.drop_probability = 0.0;
    sim.max_duration_s = c.flight_time_s + 1.0;
    const SimulatedFlight f = simulate_flight(r.path, pi, sim);
    if (wrong) {
      for (std::size_t k = 0; k < f.log.samples.size() && k < c.steps.size(); ++k) {
        const Vec3 w = *f.log.samples[k].truth;
        for (int i = 0; i < 3; ++i) escaped += !c.steps[k].over[static_cast<std::size_t>(i)].contains(w[i]);
      }
      continue;
    }
    if (f.reached_goal) ++reached;
    for (std::size_t k = 0; k < f.log.samples.size() && k < c.steps.size(); ++k) {
      const Vec3 w = *f.log.samples[k].truth;
      for (int i = 0; i < 3; ++i) {
        if (!c.steps[k].over[static_cast<std::size_t>(i)].contains(w[i])) ++outside;
      }
      for (std::size_t o = 0; o < scene.obstacles.size(); ++o) {
        const AlignedBox& b = scene.obstacles[o].box;
        const Vec3 q{std::clamp(w.x, b.min.x, b.max.x), std::clamp(w.y, b.min.y, b.max.y),
                     std::clamp(w.z, b.min.z, b.max.z)};
        closest = std::min(closest, distance(w, q));
      }
    }
    EXPECT_LE(f.log.samples.size(), c.steps.size() + 1) << "flight " << n << " outlasted its certificate";
  }
  std::printf("200 simulated flights: %zu reached the goal, %zu coordinates outside the certificate, closest %.3f m "
              "to an obstacle (certified clearance %.3f m beyond the inflation); a drone 40 %% faster: %zu outside\n",
              reached, outside, closest, c.clearance_m, escaped);
  EXPECT_EQ(outside, 0u);
  EXPECT_EQ(reached, 200u);
  EXPECT_GT(escaped, 0u);
  EXPECT_GT(closest, 0.5 * scene.inflation);
}

TEST(CertifyingTree, MoreIterationsNeverGiveADearerPlan) {
  const Scene scene = small(hall(true));
  const UncertainModel m = narrow_model();
  const PiSettings pi = controller();
  const CertifyingTreeResult first = CertifyingTree().plan(scene, m, pi, zonotope_settings(), tree_settings(1));
  CertifyingTreeSettings more = tree_settings(1);
  more.stop_at_first_solution = false;
  more.max_iterations = 40;
  const CertifyingTreeResult r = CertifyingTree().plan(scene, m, pi, zonotope_settings(), more);
  std::printf("first: cost %.3f m after %zu iterations; %zu iterations: cost %.3f m, %zu solutions, %zu rewires\n",
              first.cost_m, first.iterations, r.iterations, r.cost_m, r.solutions, r.rewires);
  ASSERT_TRUE(first.certified) << first.reason;
  ASSERT_TRUE(r.certified) << r.reason;
  EXPECT_LE(r.cost_m, first.cost_m);
  EXPECT_GE(r.solutions, first.solutions);
}

TEST(CertifyingTree, TheRecheckRefusesItsCertificateOnceAnObstacleIsMovedIntoTheWay) {
  const Scene scene = small(hall(true));
  const UncertainModel m = narrow_model();
  const PiSettings pi = controller();
  const CertifyingTreeResult r = CertifyingTree().plan(scene, m, pi, zonotope_settings(), tree_settings(3));
  ASSERT_TRUE(r.certified) << r.reason;
  CertificateInputs in;
  in.path = r.path;
  in.pi = pi;
  in.settings = zonotope_settings();
  in.settings.sensor_box_m = r.certificate.sensor_box_m;
  in.certified = true;
  in.steps = r.certificate.steps;
  EXPECT_TRUE(recheck_certificate(in, scene, m).confirmed);
  // The pillar moved onto the plan's second way point.
  Scene moved = scene;
  const Vec3 p = r.path.at(1);
  moved.obstacles.front().box = {{p.x - 0.05, p.y - 0.05, 0.0}, {p.x + 0.05, p.y + 0.05, 3.0}};
  const CertificateCheck check = recheck_certificate(in, moved, m);
  EXPECT_FALSE(check.confirmed);
  EXPECT_FALSE(check.reason.empty());
}

// A wall across the hall at x in [0.5, 0.7] with a gap in y of the given width
// (before inflation) around y = 0.
Scene wall_with_gap(double gap) {
  Scene s = small(hall());
  s.obstacles.clear();
  s.obstacles.push_back({"wall-left", {{0.5, -5.0, 0.0}, {0.7, -0.5 * gap, 3.0}}, std::nullopt});
  s.obstacles.push_back({"wall-right", {{0.5, 0.5 * gap, 0.0}, {0.7, 5.0, 3.0}}, std::nullopt});
  return s;
}

TEST(CertifyingTree, ThroughAGapWiderThanTheTubeAndNeverThroughANarrowerOne) {
  const UncertainModel m = narrow_model();
  const PiSettings pi = controller();
  const CertifyingTreeResult wide = CertifyingTree().plan(wall_with_gap(0.6), m, pi, zonotope_settings(), tree_settings(5));
  ASSERT_TRUE(wide.certified) << wide.reason;
  // Inflated by 0.12168 m on each side, a 0.26 m gap leaves 16.7 mm for the
  // drone's centre: the tube is wider, so no plan may be certified, and the
  // refusal says why.
  const CertifyingTreeResult narrow = CertifyingTree().plan(wall_with_gap(0.26), m, pi, zonotope_settings(), tree_settings(5));
  EXPECT_FALSE(narrow.certified);
  EXPECT_FALSE(narrow.certificate.certified);
  EXPECT_TRUE(narrow.path.empty());
  EXPECT_NE(narrow.reason.find("no certified plan"), std::string::npos) << narrow.reason;
  EXPECT_NE(narrow.reason.find("wall"), std::string::npos) << narrow.reason;
}

TEST(CertifyingTree, RejectsInvalidSettingsAndABlockedStart) {
  const UncertainModel m = narrow_model();
  CertifyingTreeSettings t;
  t.step = 0;
  EXPECT_THROW(CertifyingTree().plan(hall(), m, controller(), {}, t), SettingError);
  t = {};
  t.goal_bias = 2;
  EXPECT_THROW(CertifyingTree().plan(hall(), m, controller(), {}, t), SettingError);
  Scene s = hall();
  s.start = {1.7, 1.2, 1};  // in the pillar
  EXPECT_THROW(CertifyingTree().plan(s, m, controller(), {}, {}), InputError);
}

}  // namespace
}  // namespace tubewatch
