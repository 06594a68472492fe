// FlightLog <-> bag: exact round trips (synthetic and the authors' real flight),
// the time alignment of commands, cross-checks with the ROS command-line tools
// (`rosbag info`, `rostopic echo -b`), and the same monitor scores from the bag
// as from the CSV.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>

#include "ros_test_util.hpp"
#include "support/shared_data.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch_ros/bag_records.hpp"
#include "tubewatch_ros/flight_bag.hpp"

namespace tubewatch::rosbridge {
namespace {

using test::run_command;
using test::sh_quote;

void expect_same_log(const FlightLog& a, const FlightLog& b) {
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const FlightSample &x = a.samples[i], &y = b.samples[i];
    ASSERT_EQ(x.t, y.t) << "sample " << i;  // exact: times go through integer ns
    ASSERT_EQ(x.position, y.position) << "sample " << i;
    ASSERT_EQ(x.command, y.command) << "sample " << i;
    ASSERT_EQ(x.waypoint, y.waypoint) << "sample " << i;
    ASSERT_EQ(x.waypoint_index, y.waypoint_index) << "sample " << i;
    ASSERT_EQ(x.truth.has_value(), y.truth.has_value());
    if (x.truth) {
      ASSERT_EQ(*x.truth, *y.truth);
    }
  }
}

FlightLog random_log(std::uint64_t seed, std::size_t n, bool truth) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  std::uniform_int_distribution<int> dt_us(9200, 11700);
  FlightLog log;
  double t = 0.0;
  long long us = 0;
  for (std::size_t i = 0; i < n; ++i) {
    FlightSample s;
    us += dt_us(rng);
    t = static_cast<double>(us) / 1e6;  // microsecond times, like a CSV with 6 decimals
    s.t = t;
    s.position = {d(rng), d(rng), d(rng)};
    s.command = {d(rng), d(rng), d(rng)};
    s.waypoint = {d(rng), d(rng), d(rng)};
    s.waypoint_index = static_cast<int>(n - i) / 50;
    if (truth) s.truth = Vec3{d(rng), d(rng), d(rng)};
    log.samples.push_back(s);
  }
  return log;
}

BagWriteSettings write_settings() {
  BagWriteSettings s;
  s.topics.pose = vrpn_pose_topic("tello");
  return s;
}

TEST(FlightBag, RandomFlightsRoundTripExactly) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const FlightLog log = random_log(seed, 300, seed == 2);
    const auto bag = test::ros_temp_dir() / ("random" + std::to_string(seed) + ".bag");
    write_flight_bag(bag, log, write_settings());
    BagReadReport rep;
    const FlightLog back = read_flight_bag(bag, {}, &rep);  // pose topic auto-detected
    expect_same_log(log, back);
    EXPECT_EQ(rep.pose_topic, "/vrpn_client_node/tello/pose");
    EXPECT_EQ(rep.skipped_without_command, 0u);
    EXPECT_EQ(rep.truth, seed == 2);
    BagReadSettings response;
    response.alignment = CommandAlignment::kResponseToPose;
    expect_same_log(log, read_flight_bag(bag, response));  // both rules agree on a written bag
  }
}

TEST(FlightBag, AuthorsFlightRoundTripsExactly) {
  TW_REQUIRE_SHARED(file, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(file);
  ASSERT_EQ(log.samples.size(), 2394u);
  const auto bag = test::ros_temp_dir() / "authors.bag";
  BagWriteSettings s = write_settings();
  s.topics.pose = mocap_pose_topic("tello");
  write_flight_bag(bag, log, s);
  expect_same_log(log, read_flight_bag(bag));
}

TEST(FlightBag, AlignsCommandsByTimeLikeTheController) {
  // A live-style bag: each command arrives 3 ms after the pose it answers.
  BagFlightRecords rec;
  rec.pose_topic = vrpn_pose_topic("d");
  const std::int64_t t0 = 1'600'000'000LL * 1'000'000'000LL;
  for (int i = 0; i < 10; ++i) {
    rec.poses.push_back({t0 + 500'000'000LL + 10'000'000LL * i, {double(i), 0, 0}});
    if (i >= 2) rec.commands.push_back({t0 + 503'000'000LL + 10'000'000LL * i, {10.0 * i, 0, 0}});
  }
  const auto bag = test::ros_temp_dir() / "align.bag";
  write_bag_records(bag.string(), BagTopics{}, rec, "world");

  BagReadReport rep;
  const FlightLog latest = read_flight_bag(bag, {}, &rep);
  // Latest at pose: pose i gets the command answering pose i-1; poses 0..2 have none.
  EXPECT_EQ(rep.skipped_without_command, 3u);
  EXPECT_EQ(rep.time_origin_s, 1'600'000'000);  // the whole second of the first pose
  ASSERT_EQ(latest.samples.size(), 7u);
  for (const FlightSample& s : latest.samples) {
    const int i = static_cast<int>(std::lround(s.position.x));
    EXPECT_EQ(s.command.x, 10.0 * (i - 1));
    EXPECT_NEAR(s.t, 0.5 + 0.01 * i, 1e-12);
  }
  BagReadSettings response;
  response.alignment = CommandAlignment::kResponseToPose;
  const FlightLog answered = read_flight_bag(bag, response, &rep);
  // Response to pose: pose i gets the command sent after it, before pose i+1.
  EXPECT_EQ(rep.skipped_without_command, 2u);
  ASSERT_EQ(answered.samples.size(), 8u);
  for (const FlightSample& s : answered.samples) {
    EXPECT_EQ(s.command.x, 10.0 * std::lround(s.position.x));
  }
  BagReadSettings fixed;
  fixed.time_origin_s = 1'600'000'000 - 10;
  EXPECT_NEAR(read_flight_bag(bag, fixed).samples.front().t, 10.53, 1e-9);
}

TEST(FlightBag, BadInputsThrowTypedErrors) {
  BagFlightRecords rec;
  rec.pose_topic = vrpn_pose_topic("d");
  rec.poses = {{2'000'000'000'000'000'000LL, {0, 0, 0}}, {2'000'000'000'000'000'000LL, {1, 0, 0}}};
  rec.commands = {{2'000'000'000'000'000'000LL, {0, 0, 0}}};
  const auto bag = test::ros_temp_dir() / "repeated.bag";
  write_bag_records(bag.string(), BagTopics{}, rec, "world");
  try {
    read_flight_bag(bag);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 2u);  // the repeated pose time
    EXPECT_EQ(e.where().field, vrpn_pose_topic("d"));
  }
  rec.poses.pop_back();
  rec.commands.clear();
  write_bag_records(bag.string(), BagTopics{}, rec, "world");
  EXPECT_THROW(read_flight_bag(bag), InputError);  // no command at all

  FlightLog log = random_log(5, 3, false);
  log.samples[1].t = log.samples[0].t;
  EXPECT_THROW(write_flight_bag(test::ros_temp_dir() / "x.bag", log, write_settings()), SettingError);
  log = random_log(5, 3, false);
  log.samples[2].position.y = std::nan("");
  EXPECT_THROW(write_flight_bag(test::ros_temp_dir() / "x.bag", log, write_settings()), SettingError);
  EXPECT_THROW(write_flight_bag(test::ros_temp_dir() / "x.bag", random_log(5, 3, false), BagWriteSettings{}),
               SettingError);  // no pose topic
  EXPECT_FALSE(std::filesystem::exists(test::ros_temp_dir() / "x.bag"));
}

// ---- the ROS command-line tools, run from the test ----------------------

TEST(FlightBagTools, RosbagInfoCountsWhatWasWritten) {
  const FlightLog log = random_log(11, 120, false);
  const auto bag = test::ros_temp_dir() / "info.bag";
  write_flight_bag(bag, log, write_settings());
  const auto r = run_command("rosbag info --yaml " + sh_quote(bag.string()) + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("messages: " + std::to_string(4 * 120 + 1)), std::string::npos) << r.out;
  for (const std::string topic : {"/vrpn_client_node/tello/pose", "/tello/cmd_vel", "/tubewatch/waypoint",
                                  "/tubewatch/waypoint_index", "/tubewatch/time_origin"}) {
    EXPECT_NE(r.out.find("topic: " + topic), std::string::npos) << topic << "\n" << r.out;
  }
  EXPECT_NE(r.out.find("type: geometry_msgs/PoseStamped"), std::string::npos);
  EXPECT_NE(r.out.find("type: geometry_msgs/Twist"), std::string::npos);
  // Duration: last minus first pose time, as rosbag computes it from the bag times.
  const double expected = log.samples.back().t - log.samples.front().t;
  const auto pos = r.out.find("duration: ");
  ASSERT_NE(pos, std::string::npos);
  EXPECT_NEAR(std::stod(r.out.substr(pos + 10)), expected, 1e-6);
}

TEST(FlightBagTools, RostopicEchoShowsTheLoggedValues) {
  const FlightLog log = random_log(12, 40, false);
  const auto bag = test::ros_temp_dir() / "echo.bag";
  write_flight_bag(bag, log, write_settings());
  // -p: one CSV line per message (%time,field.linear.x,...).
  const auto r = run_command("rostopic echo -p -b " + sh_quote(bag.string()) + " /tello/cmd_vel 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::istringstream in(r.out);
  std::string line;
  std::getline(in, line);
  ASSERT_NE(line.find("field.linear.x"), std::string::npos) << r.out;
  std::size_t k = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_GE(v.size(), 4u);
    ASSERT_LT(k, log.samples.size());
    // %time in ns of ROS time: origin 1e9 s + t
    EXPECT_NEAR(v[0] / 1e9 - 1e9, log.samples[k].t, 1e-6);
    EXPECT_NEAR(v[1], log.samples[k].command.x, 1e-9 * (1 + std::abs(v[1])));
    EXPECT_NEAR(v[2], log.samples[k].command.y, 1e-9 * (1 + std::abs(v[2])));
    EXPECT_NEAR(v[3], log.samples[k].command.z, 1e-9 * (1 + std::abs(v[3])));
    ++k;
  }
  EXPECT_EQ(k, log.samples.size());
}

// ---- the programs ---------------------------------------------------------

TEST(FlightBagCli, CsvToBagToCsvIsExact) {
  const FlightLog log = random_log(13, 200, true);
  const auto dir = test::ros_temp_dir();
  write_flight_log(dir / "in.csv", log);
  const std::string cli = TUBEWATCH_ROS_CLI;
  auto r = run_command(cli + " bag-from-csv --csv " + sh_quote((dir / "in.csv").string()) + " --bag " +
                       sh_quote((dir / "cli.bag").string()) + " --body drone7 --convention mocap 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  r = run_command(cli + " bag-to-csv --bag " + sh_quote((dir / "cli.bag").string()) + " --csv " +
                  sh_quote((dir / "out.csv").string()) + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("/mocap_node/drone7/pose"), std::string::npos) << r.out;
  expect_same_log(log, read_flight_log(dir / "out.csv"));
  r = run_command(cli + " bag-to-csv --bag /nonexistent.bag --csv " + sh_quote((dir / "no.csv").string()) + " 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "no.csv"));
}

TEST(FlightBagCli, AuthorsFlightFromBagGetsTheSameScoresAsTheCsv) {
  TW_REQUIRE_SHARED(file, "data/tello-u2is/command.txt");
  const auto dir = test::ros_temp_dir();
  const std::string cli = TUBEWATCH_ROS_CLI, core = TUBEWATCH_CLI;
  auto r = run_command(cli + " bag-from-csv --csv " + sh_quote(file.string()) + " --bag " +
                       sh_quote((dir / "flight.bag").string()) + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string opts = " --mode open-loop --model paper --sensor-box 0.1 --horizons 1,3,12,15 --json";
  const std::string scene = " --scene " + sh_quote((test::source_dir() / "examples/scenes/u2is-paper.yaml").string());
  const auto from_csv = run_command(core + " monitor --log " + sh_quote(file.string()) + scene + opts);
  ASSERT_EQ(from_csv.exit_code, 0) << from_csv.out;
  const auto from_bag = run_command(cli + " monitor --bag " + sh_quote((dir / "flight.bag").string()) + " --" +
                                    scene + opts);
  ASSERT_EQ(from_bag.exit_code, 0) << from_bag.out;
  const auto a = nlohmann::json::parse(from_csv.out), b = nlohmann::json::parse(from_bag.out);
  ASSERT_EQ(a["horizons"].size(), 4u);
  ASSERT_EQ(a["horizons"].size(), b["horizons"].size());
  for (std::size_t i = 0; i < a["horizons"].size(); ++i) {
    const auto &x = a["horizons"][i], &y = b["horizons"][i];
    EXPECT_EQ(x["horizon_s"], y["horizon_s"]);
    EXPECT_EQ(x["comparisons"], y["comparisons"]);
    EXPECT_EQ(x["c_cap"], y["c_cap"]);
    EXPECT_EQ(x["c_sub"], y["c_sub"]);
    EXPECT_EQ(x["collision"], y["collision"]);
    EXPECT_EQ(x["tubes"], y["tubes"]);
    EXPECT_GT(x["comparisons"].get<double>(), 0.0);
  }
}

// identify on the bag runs the very same identification as on the CSV: the
// bag's conversion is exact (round-trip tests above), so every interval of the
// identified model, the scores, the counts and the model file must agree (the
// output path aside).
TEST(FlightBagCli, AuthorsFlightFromBagIdentifiesTheSameModelAsTheCsv) {
  TW_REQUIRE_SHARED(file, "data/tello-u2is/command.txt");
  const auto dir = test::ros_temp_dir();
  const std::string cli = TUBEWATCH_ROS_CLI, core = TUBEWATCH_CLI;
  auto r = run_command(cli + " bag-from-csv --csv " + sh_quote(file.string()) + " --bag " +
                       sh_quote((dir / "idflight.bag").string()) + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string opts = " --horizon 1 --sensor-box 0.1 --json";
  const auto csv_model = dir / "from_csv.yaml", bag_model = dir / "from_bag.yaml";
  const auto from_csv = run_command(core + " identify --log " + sh_quote(file.string()) + " --out " +
                                    sh_quote(csv_model.string()) + opts);
  ASSERT_EQ(from_csv.exit_code, 0) << from_csv.out;
  const auto from_bag = run_command(cli + " identify --bag " + sh_quote((dir / "idflight.bag").string()) +
                                    " -- --out " + sh_quote(bag_model.string()) + opts);
  ASSERT_EQ(from_bag.exit_code, 0) << from_bag.out;
  auto a = nlohmann::json::parse(from_csv.out), b = nlohmann::json::parse(from_bag.out);
  ASSERT_EQ(a["axes"].size(), 3u);
  EXPECT_GT(a["comparisons"].get<double>(), 0.0);
  a.erase("out");  // the model file paths differ on purpose (compared below)
  b.erase("out");
  a.erase("runtime_s");  // a measurement, not a result
  b.erase("runtime_s");
  EXPECT_EQ(a, b) << "CSV:\n" << a.dump(1) << "\nbag:\n" << b.dump(1);
  const auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string m1 = slurp(csv_model), m2 = slurp(bag_model);
  EXPECT_FALSE(m1.empty());
  // The default kind, the drone model (latency and heading).
  EXPECT_NE(m1.find("latency:"), std::string::npos);
  EXPECT_NE(m1.find("heading:"), std::string::npos);
  EXPECT_EQ(m1, m2);
}

TEST(FlightBagCli, TubesBagHoldsOneMarkerArrayPerTube) {
  TW_REQUIRE_SHARED(file, "data/tello-u2is/command.txt");
  const auto dir = test::ros_temp_dir();
  const std::string cli = TUBEWATCH_ROS_CLI;
  auto r = run_command(cli + " bag-from-csv --csv " + sh_quote(file.string()) + " --bag " +
                       sh_quote((dir / "flight2.bag").string()) + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  r = run_command(cli + " tubes --bag " + sh_quote((dir / "flight2.bag").string()) + " --out " +
                  sh_quote((dir / "tubes.bag").string()) + " --horizon 3 --sensor-box 0.1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::istringstream in(r.out);
  std::string word;
  std::size_t tubes = 0, boxes = 0, red = 0;
  in >> word >> tubes >> word >> boxes >> word >> red;
  ASSERT_GT(tubes, 0u);
  EXPECT_GE(boxes, tubes);
  EXPECT_GT(red, 0u);  // the paper: a collision is possible at 3 s
  const auto info = run_command("rosbag info --yaml " + sh_quote((dir / "tubes.bag").string()) + " 2>&1");
  ASSERT_EQ(info.exit_code, 0) << info.out;
  EXPECT_NE(info.out.find("messages: " + std::to_string(tubes + 1)), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("type: visualization_msgs/MarkerArray"), std::string::npos);
}

}  // namespace
}  // namespace tubewatch::rosbridge
