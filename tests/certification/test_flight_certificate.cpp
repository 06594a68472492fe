// Certified flights (certification/flight_certificate.hpp, certificate_file.hpp):
// a certificate is issued where the closed-loop tube proves the flight, refused
// with the obstacle where it does not, and holds against sampled flights of the
// model (the oracle, which catches a wrong model); the certificate file reads
// back, its independent re-check confirms it, and a tampered or malformed file
// is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "support/shared_data.hpp"
#include "tubewatch/certification/certificate_file.hpp"
#include "tubewatch/certification/flight_certificate.hpp"
#include "tubewatch/certification/path_repair.hpp"
#include "tubewatch/scene/scene_checker.hpp"
#include "tubewatch/control/pi_controller.hpp"
#include "tubewatch/control/waypoint_tracker.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/models/model_file.hpp"

namespace tubewatch {
namespace {

// A hall 10 x 10 x 3 m with one pillar beside a 1.2 m straight flight.
Scene hall(bool pillar_on_the_way = false) {
  Scene s;
  s.arena = {{-5, -5, 0}, {5, 5, 3}};
  s.obstacles.push_back({"pillar", {{1.5, 1.0, 0.0}, {2.0, 1.5, 3.0}}, std::nullopt});
  if (pillar_on_the_way) s.obstacles.push_back({"post", {{0.5, -0.1, 0.0}, {0.7, 0.1, 3.0}}, std::nullopt});
  s.start = {0, 0, 1};
  s.goal = {1.2, 0, 1};
  return s;
}

// The drone model identified on command.txt (examples/models/tello-u2is-drone.yaml)
// with its airframe at the intervals' midpoints and a latency of 0.28125 s
// (exact in binary, 36 control periods of 1/128 s, so the sampled flights below
// have exactly the model's delay); its disturbance and sensor box as identified.
UncertainModel airframe_at_midpoints() {
  UncertainModel m = load_model(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml");
  LagVelocityModel& l = std::get<LagVelocityModel>(m.dynamics);
  for (std::size_t i = 0; i < 3; ++i) {
    l.k[i] = Interval(l.k[i].mid());
    l.tau[i] = Interval(l.tau[i].mid());
  }
  l.latency = Interval(0.28125);
  l.heading = Interval(l.heading.mid());
  return m;
}

PiSettings controller() {
  PiSettings pi;
  pi.rate_hz = 128.0;  // a binary period: the sampled flights tick exactly when the tube does
  pi.intermediate_spacing = 0.0;
  return pi;
}

CertificateSettings zonotope_settings() {
  CertificateSettings s;
  s.zonotope = true;
  return s;
}

const std::vector<Vec3> kPath{{0, 0, 1}, {1.2, 0, 1}};

TEST(FlightCertificate, ProvesAShortFlightBesideAPillar) {
  const UncertainModel m = airframe_at_midpoints();
  const FlightCertificate c = certify_flight(hall(), m, controller(), kPath, zonotope_settings());
  EXPECT_TRUE(c.certified) << c.reason;
  EXPECT_GT(c.flight_time_s, 1.0);
  EXPECT_LT(c.flight_time_s, 20.0);
  EXPECT_GT(c.clearance_m, 0.2);
  ASSERT_FALSE(c.steps.empty());
  // The last box is at the goal (the final margin plus the sensor box and a tick).
  const PositionBox& last = c.steps.back().over;
  EXPECT_TRUE(last[0].contains(1.2));
  EXPECT_LT(last[0].ub() - last[0].lb(), 0.5);
}

TEST(FlightCertificate, RefusesAFlightThroughAnObstacleAndNamesIt) {
  const UncertainModel m = airframe_at_midpoints();
  const FlightCertificate c = certify_flight(hall(true), m, controller(), kPath, zonotope_settings());
  EXPECT_FALSE(c.certified);
  ASSERT_TRUE(c.failed_obstacle.has_value());
  EXPECT_EQ(*c.failed_obstacle, 1u);
  EXPECT_NE(c.reason.find("'post'"), std::string::npos) << c.reason;
  EXPECT_TRUE(std::isinf(c.flight_time_s));
}

TEST(FlightCertificate, RefusesWhenTheModelIsTooLooseForTheHall) {
  // The identified intervals (not the midpoints): the tube outgrows the gap to
  // the pillar, and the answer is "no certificate", with the reason.
  const UncertainModel m = load_model(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml");
  const FlightCertificate c = certify_flight(hall(), m, controller(), kPath, zonotope_settings());
  EXPECT_FALSE(c.certified);
  EXPECT_FALSE(c.reason.empty());
}

TEST(FlightCertificate, RejectsInvalidSettings) {
  const UncertainModel m = airframe_at_midpoints();
  EXPECT_THROW(certify_flight(hall(), m, controller(), {{0, 0, 1}}), SettingError);
  EXPECT_THROW(certify_flight(hall(), m, controller(), {{0, 0, 1}, {NAN, 0, 1}}), SettingError);
  CertificateSettings s;
  s.max_flight_s = -1;
  EXPECT_THROW(certify_flight(hall(), m, controller(), kPath, s), SettingError);
}

// A flight of the model: the airframe's point parameters, the exact latency and
// heading, a disturbance drawn in beta_v every sub-step, measurements within the
// sensor box, the start in the start set, the controller and tracker of the
// certificate. k_scale != 1 flies a drone the model does not describe.
struct SampledFlight {
  std::vector<std::array<long double, 3>> at_tick;  // truth at t_k, k >= 1
  std::vector<std::array<long double, 3>> mid_tick; // truth in the middle of [t_k, t_k+1]
};

SampledFlight sample_flight(const UncertainModel& m, const PiSettings& pi, const FlightCertificate& c,
                            std::mt19937_64& rng, double k_scale = 1.0) {
  const LagVelocityModel& l = m.lag();
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto in = [&](const Interval& x) { return x.lb() + (x.ub() - x.lb()) * u01(rng); };
  const long double dt = 1.0L / 128.0L;
  constexpr int kSub = 16;
  const long double h = dt / kSub;
  // A latency inside the model's interval, a whole number of sub-steps (the
  // bounds are binary fractions in these tests, so the ends are reachable).
  const int lat_lo = static_cast<int>(std::ceil(l.latency.lb() / static_cast<double>(h)));
  const int lat_hi = static_cast<int>(std::floor(l.latency.ub() / static_cast<double>(h)));
  const int latency_sub = std::uniform_int_distribution<int>(lat_lo, lat_hi)(rng);
  const long double cs = std::cos(static_cast<long double>(l.heading.lb()));
  const long double sn = std::sin(static_cast<long double>(l.heading.lb()));
  std::array<long double, 3> w{}, v{};
  for (std::size_t i = 0; i < 3; ++i) {
    w[i] = in(c.start_box[i]);
    v[i] = in(c.start_velocity[i]);
  }
  WaypointTracker tracker(c.path, pi);
  PiState<double> state;
  std::vector<Vec3> sent;  // the command sent at tick k
  SampledFlight f;
  const std::size_t ticks = c.steps.size();
  for (std::size_t k = 0; k < ticks; ++k) {
    Vec3 measured;
    for (int i = 0; i < 3; ++i) measured[i] = static_cast<double>(w[static_cast<std::size_t>(i)]) + in(Interval(-c.sensor_box_m, c.sensor_box_m));
    if (k > 0 && tracker.update(measured)) state = PiState<double>{};
    if (tracker.finished()) break;  // the certified flight is over for this one
    const PiStep<double> step = pi_step(pi, state, measured, tracker.state().target);
    state = step.state;
    sent.push_back({step.command[0], step.command[1], step.command[2]});
    for (int s = 0; s < kSub; ++s) {
      if (s == kSub / 2) f.mid_tick.push_back(w);
      const long long j = static_cast<long long>(k) * kSub + s - latency_sub;  // the sub-step the command was sent in
      Vec3 u{0, 0, 0};
      if (j >= 0) u = sent[static_cast<std::size_t>(j / kSub)];
      const std::array<long double, 3> a{cs * u.x - sn * u.y, sn * u.x + cs * u.y, static_cast<long double>(u.z)};
      for (std::size_t i = 0; i < 3; ++i) {
        const long double kk = k_scale * l.k[i].lb(), tau = l.tau[i].lb(), d = in(l.beta_v[i]);
        // Exact solution over the sub-step for constant a and d.
        const long double target = kk * a[i] + tau * d;
        const long double e = std::exp(-h / tau);
        const long double v1 = target + (v[i] - target) * e;
        w[i] += target * h + (v[i] - target) * tau * (1 - e);
        v[i] = v1;
      }
    }
    f.at_tick.push_back(w);
  }
  return f;
}

std::size_t escapes(const FlightCertificate& c, const SampledFlight& f) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < f.at_tick.size(); ++k) {
    for (std::size_t i = 0; i < 3; ++i) {
      const Interval& b = c.steps[k].over[i];
      const double tol = 1e-9;
      if (!b.inflate(tol).contains(static_cast<double>(f.at_tick[k][i]))) ++n;
      if (!b.inflate(tol).contains(static_cast<double>(f.mid_tick[k][i]))) ++n;
    }
  }
  return n;
}

TEST(FlightCertificate, SampledFlightsOfTheModelStayInTheCertifiedTube) {
  const UncertainModel m = airframe_at_midpoints();
  const PiSettings pi = controller();
  const FlightCertificate c = certify_flight(hall(), m, pi, kPath, zonotope_settings());
  ASSERT_TRUE(c.certified) << c.reason;
  std::mt19937_64 rng(15);
  std::size_t reached = 0;
  for (int n = 0; n < 60; ++n) {
    const SampledFlight f = sample_flight(m, pi, c, rng);
    EXPECT_EQ(escapes(c, f), 0u) << "flight " << n;
    if (f.at_tick.size() < c.steps.size()) ++reached;
  }
  EXPECT_EQ(reached, 60u);  // every sampled flight reached the goal within the certified time
}

// The latency as identified, 0.24-0.34 s (here 0.25-0.3125 s, binary), with the
// airframe at its midpoints: the zonotope's acting command keeps its correlation
// over the window of commands that may be in force, and the flight certifies.
TEST(FlightCertificate, AnUncertainLatencyStillCertifiesAndHolds) {
  UncertainModel m = airframe_at_midpoints();
  std::get<LagVelocityModel>(m.dynamics).latency = Interval(0.25, 0.3125);
  const PiSettings pi = controller();
  const FlightCertificate c = certify_flight(hall(), m, pi, kPath, zonotope_settings());
  ASSERT_TRUE(c.certified) << c.reason;
  std::mt19937_64 rng(17);
  for (int n = 0; n < 40; ++n) EXPECT_EQ(escapes(c, sample_flight(m, pi, c, rng)), 0u) << "flight " << n;
}

TEST(FlightCertificate, TheOracleCatchesAWrongModel) {
  const UncertainModel m = airframe_at_midpoints();
  const PiSettings pi = controller();
  const FlightCertificate c = certify_flight(hall(), m, pi, kPath, zonotope_settings());
  ASSERT_TRUE(c.certified) << c.reason;
  std::mt19937_64 rng(16);
  std::size_t total = 0;
  for (int n = 0; n < 10; ++n) total += escapes(c, sample_flight(m, pi, c, rng, 1.4));
  EXPECT_GT(total, 0u);
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("tubewatch-test-" + name);
}

TEST(CertificateFile, RoundTripsAndTheRecheckConfirmsIt) {
  const UncertainModel m = airframe_at_midpoints();
  const PiSettings pi = controller();
  const CertificateSettings s = zonotope_settings();
  const FlightCertificate c = certify_flight(hall(), m, pi, kPath, s);
  ASSERT_TRUE(c.certified) << c.reason;
  const auto file = temp_file("certificate.json");
  write_certificate(file, c, pi, s, m.name, "test:hall");
  const CertificateInputs in = read_certificate(file);
  EXPECT_TRUE(in.certified);
  EXPECT_EQ(in.path.size(), 2u);
  EXPECT_EQ(in.steps.size(), c.steps.size());
  EXPECT_TRUE(in.settings.zonotope);
  EXPECT_EQ(in.pi.rate_hz, 128.0);
  const CertificateCheck ok = recheck_certificate(in, hall(), m);
  EXPECT_TRUE(ok.confirmed) << ok.reason;

  // Another model (the identified intervals) does not confirm it.
  const UncertainModel loose = load_model(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml");
  EXPECT_FALSE(recheck_certificate(in, hall(), loose).confirmed);
  // Nor does a scene with an obstacle on the way.
  EXPECT_FALSE(recheck_certificate(in, hall(true), m).confirmed);
  // A file whose tube was narrowed by hand is refused.
  CertificateInputs tampered = in;
  tampered.steps[tampered.steps.size() / 2].over[1] = Interval(tampered.steps[tampered.steps.size() / 2].over[1].mid());
  const CertificateCheck bad = recheck_certificate(tampered, hall(), m);
  EXPECT_FALSE(bad.confirmed);
  EXPECT_NE(bad.reason.find("not inside"), std::string::npos) << bad.reason;
  std::filesystem::remove(file);
}

TEST(CertificateFile, MalformedFilesAreClearErrors) {
  const auto file = temp_file("bad-certificate.json");
  auto expect_error = [&](const std::string& content, const std::string& field) {
    {
      std::ofstream o(file);
      o << content;
    }
    try {
      read_certificate(file);
      ADD_FAILURE() << "accepted: " << content;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  expect_error("{not json", "not JSON");
  expect_error("[]", "not a JSON object");
  expect_error(R"({"format": "other"})", "format");
  expect_error(R"({"format": "tubewatch-certificate-1", "certified": true})", "path");
  expect_error(R"({"format": "tubewatch-certificate-1", "certified": true, "path": [[0,0,1],[1,0,"x"]]})", "path[1]");
  std::filesystem::remove(file);
}

// --- Certified repair (path_repair.hpp) -------------------------------------

// The hall with a post beside the straight flight: the path clears the inflated
// post by 8 mm, the tube does not (the heading offset alone turns the flight
// sideways before the feedback corrects it).
Scene hall_with_a_post_beside() {
  Scene s = hall();
  s.obstacles.push_back({"post", {{0.5, 0.13, 0.0}, {0.7, 0.33, 3.0}}, std::nullopt});
  return s;
}

// The midpoint airframe with a small disturbance (+-1 mm/s^2) and a 1 mm sensor
// box: tubes narrow enough for a detour of a few decimetres to matter.
UncertainModel narrow_model() {
  UncertainModel m = airframe_at_midpoints();
  for (auto& d : std::get<LagVelocityModel>(m.dynamics).beta_v) d = Interval(-0.001, 0.001);
  m.sensor_box_m = 0.001;
  return m;
}

TEST(PathRepair, MovesTheFlightAwayFromAPostBesideItAndCertifies) {
  const Scene scene = hall_with_a_post_beside();
  const UncertainModel m = narrow_model();
  const FlightCertificate plain = certify_flight(scene, m, controller(), kPath, zonotope_settings());
  ASSERT_FALSE(plain.certified);
  ASSERT_TRUE(plain.failed_obstacle.has_value());
  EXPECT_EQ(scene.obstacles.at(*plain.failed_obstacle).name, "post");

  const RepairResult r = repair_and_certify(scene, m, controller(), kPath, zonotope_settings());
  std::printf("repair: %zu edits, %zu certifications, %zu way points, clearance %.3f m\n", r.edits,
              r.certifications, r.path.size(), r.certificate.clearance_m);
  ASSERT_TRUE(r.certificate.certified) << r.certificate.reason;
  EXPECT_GE(r.edits, 1u);
  EXPECT_EQ(r.path.front(), kPath.front());
  EXPECT_EQ(r.path.back(), kPath.back());
  const CollisionChecker free = make_collision_checker(scene);
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i) EXPECT_TRUE(free.is_free(r.path[i], r.path[i + 1])) << i;
  // The certificate is certify_flight's own on the returned path: recomputed here.
  const FlightCertificate again = certify_flight(scene, m, controller(), r.path, zonotope_settings());
  EXPECT_TRUE(again.certified) << again.reason;
  EXPECT_EQ(again.steps.size(), r.certificate.steps.size());
  EXPECT_GT(again.clearance_m, 0.0);
  // The oracle: sampled flights of the model on the repaired path stay in its
  // certificate, reach the goal, and never come within the inflation of the post.
  std::mt19937_64 rng(19);
  const AlignedBox post = scene.inflated(scene.obstacles.size() - 1);
  for (int n = 0; n < 40; ++n) {
    const SampledFlight f = sample_flight(m, controller(), r.certificate, rng);
    EXPECT_EQ(escapes(r.certificate, f), 0u) << "flight " << n;
    EXPECT_LT(f.at_tick.size(), r.certificate.steps.size()) << "flight " << n;
    for (const auto& w : f.at_tick) {
      EXPECT_FALSE(post.contains({static_cast<double>(w[0]), static_cast<double>(w[1]), static_cast<double>(w[2])}));
    }
  }
}

TEST(PathRepair, LeavesAFlightItCannotHelpAsItWasWithTheReason) {
  // The identified intervals: the tube grows until it meets the pillar whatever
  // the way points (docs/certification.md); the repair stops at a local minimum
  // and returns a refusal with its reason, never a certificate.
  const UncertainModel m = load_model(std::string(TUBEWATCH_SOURCE_DIR) + "/examples/models/tello-u2is-drone.yaml");
  RepairSettings rs;
  rs.max_edits = 3;
  const RepairResult r = repair_and_certify(hall(), m, controller(), kPath, CertificateSettings{}, rs);
  EXPECT_FALSE(r.certificate.certified);
  EXPECT_FALSE(r.certificate.reason.empty());
  EXPECT_LE(r.edits, 3u);
  EXPECT_GE(r.certifications, 1u);
}

}  // namespace
}  // namespace tubewatch
