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

#include "certification/certification_fixtures.hpp"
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

using namespace certification_fixtures;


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

// A start taken over in flight (mission --certify's replan): the file keeps the
// commands sent before it, and the re-check recomputes the very tube from them.
TEST(CertificateFile, AStartTakenOverInFlightKeepsItsCommandsAndRechecks) {
  const UncertainModel m = airframe_at_midpoints();
  const PiSettings pi = controller();
  CertificateSettings s = zonotope_settings();
  s.start_time_s = 5.0;
  s.start_velocity = IntervalVector3{Interval(0.05, 0.12), Interval(-0.02, 0.02), Interval(-0.02, 0.02)};
  // The last half second: the controller steered along +x and a little +y.
  std::vector<SentCommand> sent;
  for (int k = 0; k <= 50; ++k) {
    sent.push_back({4.5 + 0.01 * k, {Interval(0.3, 0.31), Interval(0.05), Interval(0.0)}});
  }
  s.sent_before = sent;
  const FlightCertificate c = certify_flight(hall(), m, pi, kPath, s);
  ASSERT_TRUE(c.certified) << c.reason;
  const auto file = temp_file("certificate-in-flight.json");
  write_certificate(file, c, pi, s, m.name, "test:hall");
  const CertificateInputs in = read_certificate(file);
  ASSERT_TRUE(in.settings.sent_before.has_value());
  ASSERT_EQ(in.settings.sent_before->size(), sent.size());
  EXPECT_EQ(in.settings.sent_before->back().t, sent.back().t);
  EXPECT_EQ(in.settings.sent_before->front().u[0].ub(), 0.31);
  EXPECT_EQ(in.settings.start_time_s, 5.0);
  const CertificateCheck ok = recheck_certificate(in, hall(), m);
  EXPECT_TRUE(ok.confirmed) << ok.reason;
  ASSERT_EQ(ok.recomputed.steps.size(), c.steps.size());
  for (std::size_t k = 0; k < c.steps.size(); ++k) {
    for (std::size_t a = 0; a < 3; ++a) {
      EXPECT_EQ(ok.recomputed.steps[k].over[a].lb(), c.steps[k].over[a].lb()) << k;
      EXPECT_EQ(ok.recomputed.steps[k].over[a].ub(), c.steps[k].over[a].ub()) << k;
    }
  }
  // The commands matter: without them (a hovering start) the tube is another one.
  CertificateInputs hovering = in;
  hovering.settings.sent_before.reset();
  const CertificateCheck other = recheck_certificate(hovering, hall(), m);
  bool differs = other.recomputed.steps.size() != c.steps.size();
  for (std::size_t k = 0; !differs && k < c.steps.size(); ++k) {
    for (std::size_t a = 0; a < 3; ++a) {
      differs = differs || other.recomputed.steps[k].over[a].ub() != c.steps[k].over[a].ub();
    }
  }
  EXPECT_TRUE(differs);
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
  // fuzz_certificate's finding: a number beyond double's range made nlohmann-json
  // throw out_of_range, which escaped as an uncaught exception.
  {
    const std::filesystem::path kept =
        std::filesystem::path(TUBEWATCH_SOURCE_DIR) / "tests/certification/fuzz_regressions/certificate-number-overflow.json";
    try {
      read_certificate(kept);
      ADD_FAILURE() << "accepted " << kept;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("out of the range of a double"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("certificate-number-overflow.json"), std::string::npos) << e.what();
    }
  }
  // The commands sent before a start in flight: in time order, none after the start.
  {
    const UncertainModel m = airframe_at_midpoints();
    CertificateSettings st = zonotope_settings();
    st.start_time_s = 1.0;
    st.sent_before = std::vector<SentCommand>{{0.9, {Interval(0.0), Interval(0.0), Interval(0.0)}}};
    const FlightCertificate c = certify_flight(hall(), m, controller(), kPath, st);
    write_certificate(file, c, controller(), st, m.name, "test:hall");
    std::ifstream in(file);
    const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string key = "\"t\": 0.9";
    ASSERT_NE(good.find(key), std::string::npos) << good.substr(0, 400);
    std::string late = good;
    late.replace(late.find(key), key.size(), "\"t\": 1.5");
    expect_error(late, "sent_before[0].t");
    std::string bad_u = good;
    const std::string u = "\"u\": [";
    bad_u.replace(bad_u.find(u), u.size(), "\"u\": 3, \"v\": [");
    expect_error(bad_u, "sent_before[0].u");
  }
  std::filesystem::remove(file);
}

// --- Certified repair (path_repair.hpp) -------------------------------------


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
