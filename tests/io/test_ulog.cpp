// The ULog reader and the PX4 mapping (io/ulog.hpp, io/px4_flight_log.hpp; issue
// 16, item 2): PX4's own sample logs in ../shared/data/px4-ulog read whole, with
// the counts their topics hold; a synthetic log checks the mapping rule by rule
// (NED to ENU, NaN "not set" components held, the land detector, setpoints as
// arrays, nested formats, rows shorter than their format); every truncation and
// the corruptions a disk or a radio link makes are errors with the byte offset.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"
#include "support/shared_data.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/io/px4_flight_log.hpp"
#include "tubewatch/io/ulog.hpp"

namespace tubewatch {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

Bytes read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A ULog writer for the tests: header, messages, little endian.
class UlogBuilder {
 public:
  explicit UlogBuilder(bool flags = true) {
    const std::uint8_t magic[] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35, 1};
    bytes_.assign(magic, magic + 8);
    put<std::uint64_t>(bytes_, 1000);
    if (flags) {
      Bytes b(40, 0);
      message('B', b);
    }
  }
  void format(const std::string& text) { message('F', Bytes(text.begin(), text.end())); }
  void subscribe(std::uint16_t id, const std::string& name, std::uint8_t multi = 0) {
    Bytes b{multi};
    put<std::uint16_t>(b, id);
    b.insert(b.end(), name.begin(), name.end());
    message('A', b);
  }
  void data(std::uint16_t id, const Bytes& row) {
    Bytes b;
    put<std::uint16_t>(b, id);
    b.insert(b.end(), row.begin(), row.end());
    message('D', b);
  }
  void message(char type, const Bytes& payload) {
    put<std::uint16_t>(bytes_, static_cast<std::uint16_t>(payload.size()));
    bytes_.push_back(static_cast<std::uint8_t>(type));
    bytes_.insert(bytes_.end(), payload.begin(), payload.end());
  }
  template <class T>
  static void put(Bytes& b, T v) {
    std::uint8_t raw[sizeof v];
    std::memcpy(raw, &v, sizeof v);
    b.insert(b.end(), raw, raw + sizeof v);
  }
  Bytes& bytes() { return bytes_; }

 private:
  Bytes bytes_;
};

Bytes row(std::uint64_t t_us, std::initializer_list<float> floats, std::initializer_list<std::uint8_t> tail = {}) {
  Bytes b;
  UlogBuilder::put<std::uint64_t>(b, t_us);
  for (float f : floats) UlogBuilder::put<float>(b, f);
  b.insert(b.end(), tail.begin(), tail.end());
  return b;
}

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// A 1 s hop at 10 Hz: on the ground for 0.2 s, then airborne; the setpoint topic is
// trajectory_setpoint with arrays, its vz "not set" (NaN) on one row.
UlogBuilder synthetic_hop() {
  UlogBuilder u;
  u.format("vehicle_local_position:uint64_t timestamp;float x;float y;float z;bool xy_valid;bool z_valid;uint8_t[2] _padding0;");
  u.format("vec3:float x;float y;float z;");
  u.format("trajectory_setpoint:uint64_t timestamp;float[3] position;float[3] velocity;vec3 extra;");
  u.format("vehicle_land_detected:uint64_t timestamp;bool landed;");
  u.subscribe(1, "vehicle_local_position");
  u.subscribe(2, "trajectory_setpoint");
  u.subscribe(3, "vehicle_land_detected");
  u.data(3, [] { Bytes b = row(0, {}); b.push_back(1); return b; }());
  u.data(2, row(50'000, {1, 2, -3, 0.5f, 0.25f, -1, 7, 8, 9}));
  u.data(3, [] { Bytes b = row(200'000, {}); b.push_back(0); return b; }());
  u.data(2, row(500'000, {1, 2, -3, 0.5f, 0.25f, kNaN, 7, 8, 9}));
  for (int k = 0; k <= 10; ++k) {
    const std::uint64_t t = 100'000 * static_cast<std::uint64_t>(k) + 1'000;
    // x north, y east, z down (the drone climbs: z goes negative)
    u.data(1, row(t, {0.1f * k, 0.2f * k, -0.3f * k}, {1, 1, 0, 0}));
  }
  return u;
}

TEST(Ulog, TheSyntheticHopMapsRuleByRule) {
  UlogBuilder b = synthetic_hop();
  const UlogFile u = parse_ulog(b.bytes(), "hop.ulg");
  const UlogTopic* tsp = u.topic("trajectory_setpoint");
  ASSERT_NE(tsp, nullptr);
  EXPECT_EQ(u.series(*tsp, "extra.y"), (std::vector<double>{8, 8}));  // a nested format's field
  EXPECT_EQ(u.series(*tsp, "velocity[1]"), (std::vector<double>{0.25, 0.25}));
  EXPECT_THROW(u.series(*tsp, "velocity[3]"), InputError);
  Px4Conversion rep;
  const FlightLog log = px4_flight_log(u, &rep);
  EXPECT_EQ(rep.command_topic, "trajectory_setpoint");
  EXPECT_TRUE(rep.land_detector);
  EXPECT_EQ(rep.position_rows, 11u);
  EXPECT_EQ(rep.on_ground, 2u);  // t = 1 ms and 101 ms: landed until 200 ms
  ASSERT_EQ(log.samples.size(), 9u);
  EXPECT_NEAR(log.samples.front().t, 0.2, 1e-12);  // seconds since the file's first measurement
  const FlightSample& s = log.samples[3];         // k = 5
  EXPECT_NEAR(s.position.x, 0.2 * 5, 1e-6);       // east = y_ned
  EXPECT_NEAR(s.position.y, 0.1 * 5, 1e-6);       // north = x_ned
  EXPECT_NEAR(s.position.z, 0.3 * 5, 1e-6);       // up = -z_ned
  EXPECT_DOUBLE_EQ(s.command.x, 0.25);
  EXPECT_DOUBLE_EQ(s.command.y, 0.5);
  EXPECT_DOUBLE_EQ(s.command.z, 1.0);             // vz NaN from 0.5 s: the last set value held
  EXPECT_DOUBLE_EQ(s.waypoint.z, 3.0);
  EXPECT_GT(rep.held_components, 0u);
}

TEST(Ulog, ARowShorterThanItsFormatReadsNaNBeyondItsEnd) {
  UlogBuilder b;
  b.format("t:uint64_t timestamp;float a;float b;");
  b.subscribe(1, "t");
  b.data(1, row(5, {1.5f}));  // b not logged
  const UlogFile u = parse_ulog(b.bytes(), "short.ulg");
  const std::vector<double> vb = u.series(*u.topic("t"), "b");
  ASSERT_EQ(vb.size(), 1u);
  EXPECT_TRUE(std::isnan(vb[0]));
  EXPECT_EQ(u.series(*u.topic("t"), "a"), std::vector<double>{1.5});
}

// Every cut of the file is either a whole file (cut at a message boundary) or an
// InputError with the byte offset; never a crash or a read past the end.
TEST(Ulog, EveryTruncationIsAnErrorWithTheByteOffset) {
  UlogBuilder b = synthetic_hop();
  const Bytes whole = b.bytes();
  std::size_t errors = 0;
  for (std::size_t n = 0; n < whole.size(); ++n) {
    const Bytes cut(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(n));
    try {
      (void)parse_ulog(cut, "cut.ulg");
    } catch (const InputError& e) {
      ++errors;
      EXPECT_NE(std::string(e.what()).find("cut.ulg: byte "), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(errors, whole.size() * 9 / 10);
}

TEST(Ulog, CorruptionsAreErrorsThatSayWhere) {
  auto expect_error = [](const Bytes& bytes, const std::string& where, const std::string& what) {
    try {
      (void)parse_ulog(bytes, "bad.ulg");
      FAIL() << "no error for " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.ulg: byte " + where), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const Bytes good = synthetic_hop().bytes();
  Bytes b = good;
  b[1] = 'X';
  expect_error(b, "0", "magic");
  b = good;
  b[16 + 3 + 8] = 0x02;  // an incompatible flag this reader does not know
  expect_error(b, "16", "incompatible");
  b = good;
  b[16 + 3 + 40] = 0xff;  // the first format's size byte: runs past the end
  b[16 + 3 + 40 + 1] = 0xff;
  expect_error(b, std::to_string(16 + 3 + 40), "runs past the end");
  UlogBuilder d;
  d.data(9, row(1, {}));
  expect_error(d.bytes(), std::to_string(16 + 3 + 40), "no subscription");
}

TEST(Ulog, ALogWithoutSetpointsSaysTheCommandsAreUnknown) {
  UlogBuilder b;
  b.format("vehicle_local_position:uint64_t timestamp;float x;float y;float z;");
  b.subscribe(1, "vehicle_local_position");
  b.data(1, row(1, {0, 0, 0}));
  const UlogFile u = parse_ulog(b.bytes(), "nosp.ulg");
  try {
    (void)px4_flight_log(u);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("commands are unknown"), std::string::npos) << e.what();
  }
}

// PX4's sample logs: the topics' row counts of SOURCE.md, and the hop.
TEST(UlogShared, PX4SampleLogsReadWhole) {
  TW_REQUIRE_SHARED(dir, "data/px4-ulog");
  const UlogFile a = read_ulog(dir / "sample.ulg");
  EXPECT_EQ(a.version, 0);
  ASSERT_NE(a.topic("vehicle_local_position"), nullptr);
  EXPECT_EQ(a.topic("vehicle_local_position")->rows.size(), 678u);
  const UlogFile s = read_ulog(dir / "sample_log_small.ulg");
  EXPECT_EQ(s.topic("vehicle_local_position")->rows.size(), 636u);
  const UlogFile ap = read_ulog(dir / "sample_appended_multiple.ulg");
  EXPECT_TRUE(ap.data_appended);
  EXPECT_GT(ap.topic("vehicle_local_position")->rows.size(), 0u);
  const UlogFile tg = read_ulog(dir / "sample_logging_tagged_and_default_params.ulg");
  EXPECT_GT(tg.messages.size(), 0u);
  EXPECT_EQ(tg.topic("vehicle_local_position")->rows.size(), 1268u);
}

TEST(UlogShared, TheRealHopIsItsAirbornePartInENU) {
  TW_REQUIRE_SHARED(f, "data/px4-ulog/sample_px4_events.ulg");
  Px4Conversion rep;
  const FlightLog log = read_px4_flight_log(f, &rep);
  EXPECT_EQ(rep.position_rows, 313u);
  EXPECT_EQ(rep.command_topic, "vehicle_local_position_setpoint");
  EXPECT_TRUE(rep.land_detector);
  ASSERT_GT(log.samples.size(), 100u);
  const double duration = log.samples.back().t - log.samples.front().t;
  EXPECT_GT(duration, 10.0);  // airborne from 16.7 s to 28.1 s of the log
  EXPECT_LT(duration, 12.0);
  double top = -1e9;
  for (const FlightSample& s : log.samples) top = std::max(top, s.position.z - log.samples.front().position.z);
  EXPECT_GT(top, 1.5);  // a climb to about 2 m: up is +z
  EXPECT_LT(top, 2.5);
  // read_flight_log detects ULog by its magic bytes.
  EXPECT_EQ(read_flight_log(f).samples.size(), log.samples.size());
}

// Through the CLI: convert writes a CSV that reads back the same, from a file or a
// pipe; a truncated ULog is refused with its byte offset.
TEST(UlogShared, TheCliConvertsAndRefusesATruncatedLog) {
  TW_REQUIRE_SHARED(f, "data/px4-ulog/sample_px4_events.ulg");
  const fs::path dir = test::cli_temp_dir("ulog");
  const fs::path out = dir / "hop.csv";
  test::CliRun r = test::run_tubewatch("convert --log '" + f.string() + "' --out '" + out.string() + "' --json", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_flight_log(out).samples.size(), read_px4_flight_log(f).samples.size());
  r = test::run_tubewatch("monitor --log '" + f.string() + "' --horizons 1", dir);
  EXPECT_EQ(r.status, 0) << r.err;
  // From a pipe (read once: a pipe cannot be rewound after a look at its magic).
  const fs::path piped = dir / "piped.csv";
  r = test::run_tubewatch("convert --log /dev/stdin --out '" + piped.string() + "' < '" + f.string() + "'", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_flight_log(piped).samples.size(), read_flight_log(out).samples.size());
  Bytes bytes = read_bytes(f);
  bytes.resize(bytes.size() / 2 + 1);
  const fs::path cut = dir / "cut.ulg";
  std::ofstream(cut, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                              static_cast<std::streamsize>(bytes.size()));
  r = test::run_tubewatch("convert --log '" + cut.string() + "' --out '" + (dir / "cut.csv").string() + "'", dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("byte "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "cut.csv"));
}

}  // namespace
}  // namespace tubewatch
