// Flight log CSV: the real log, round trips, and malformed inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "support/shared_data.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"

namespace tubewatch {
namespace {

const char* kHeader = "t,x,y,z,ux,uy,uz,wx,wy,wz,wp_index\n";

FlightLog read_text(const std::string& text) {
  std::istringstream in(text);
  return read_flight_log(in, "mem.csv");
}

// Expects an InputError at the given line (and field when non-empty).
void expect_bad(const std::string& text, std::size_t line, const std::string& field) {
  try {
    read_text(text);
    ADD_FAILURE() << "accepted a bad log:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "mem.csv") << e.what();
    EXPECT_EQ(e.where().line, line) << e.what();
    if (!field.empty()) {
      EXPECT_EQ(e.where().field, field) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find("mem.csv"), std::string::npos);
  }
}

TEST(FlightLogCsv, ReadsTheAuthorsRealFlight) {
  TW_REQUIRE_SHARED(file, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(file);
  EXPECT_EQ(log.format, LogFormat::kAuthorsCommandTxt);
  ASSERT_EQ(log.samples.size(), 2394u);
  const double duration = log.samples.back().t - log.samples.front().t;
  EXPECT_GT(duration, 24.0);
  EXPECT_LT(duration, 26.0);
  // First row of the file, read independently of the reader.
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  std::istringstream row(first);
  double v[11];
  char comma;
  for (int i = 0; i < 11; ++i) {
    row >> v[i];
    if (i < 10) row >> comma;
  }
  const FlightSample& s = log.samples.front();
  EXPECT_EQ(s.command, (Vec3{v[0], v[1], v[2]}));
  EXPECT_EQ(s.position, (Vec3{v[3], v[4], v[5]}));
  EXPECT_EQ(s.waypoint, (Vec3{v[6], v[7], v[8]}));
  EXPECT_EQ(s.waypoint_index, static_cast<int>(v[9]));
  EXPECT_EQ(s.t, v[10]);
  EXPECT_FALSE(s.truth.has_value());
  // The index counts down to 0 (README of the data).
  EXPECT_EQ(log.samples.back().waypoint_index, 0);
  for (std::size_t i = 1; i < log.samples.size(); ++i) {
    EXPECT_LE(log.samples[i].waypoint_index, log.samples[i - 1].waypoint_index);
  }
}

TEST(FlightLogCsv, RealFlightRoundTripsExactlyInBothFormats) {
  TW_REQUIRE_SHARED(file, "data/tello-u2is/command.txt");
  const FlightLog log = read_flight_log(file);
  for (LogFormat f : {LogFormat::kTubewatchCsv, LogFormat::kAuthorsCommandTxt}) {
    std::stringstream io;
    write_flight_log(io, log, f);
    const FlightLog back = read_flight_log(io, "round-trip");
    EXPECT_EQ(back.format, f);
    ASSERT_EQ(back.samples.size(), log.samples.size());
    for (std::size_t i = 0; i < log.samples.size(); ++i) {
      EXPECT_EQ(back.samples[i].t, log.samples[i].t);
      EXPECT_EQ(back.samples[i].position, log.samples[i].position);
      EXPECT_EQ(back.samples[i].command, log.samples[i].command);
      EXPECT_EQ(back.samples[i].waypoint, log.samples[i].waypoint);
      EXPECT_EQ(back.samples[i].waypoint_index, log.samples[i].waypoint_index);
    }
  }
}

TEST(FlightLogCsv, RandomLogsWithTruthRoundTripBitExactThroughAFile) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  FlightLog log;
  double t = -1.0;
  for (int i = 0; i < 500; ++i) {
    FlightSample s;
    t += std::ldexp(1.0, -20) + std::fabs(u(rng)) * 1e-3;
    s.t = t;
    // Magnitudes from 1e-9 to the physical limits (10 km, commands 100).
    s.position = {u(rng), u(rng) * 1e-9, u(rng) * 10.0};
    s.command = {u(rng) * 0.1, std::nextafter(0.1, 1.0), -0.0};
    s.waypoint = {u(rng), u(rng), u(rng)};
    s.waypoint_index = static_cast<int>(rng() % 50);
    s.truth = Vec3{u(rng), 5e-324, -u(rng)};
    log.samples.push_back(s);
  }
  const auto path = std::filesystem::temp_directory_path() / "tw_h4_roundtrip.csv";
  write_flight_log(path, log);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".partial"));
  const FlightLog back = read_flight_log(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.samples.size(), log.samples.size());
  EXPECT_EQ(back.source, path.string());
  for (std::size_t i = 0; i < log.samples.size(); ++i) {
    EXPECT_EQ(back.samples[i].t, log.samples[i].t);
    EXPECT_EQ(back.samples[i].position, log.samples[i].position);
    EXPECT_EQ(back.samples[i].command, log.samples[i].command);
    EXPECT_EQ(back.samples[i].waypoint, log.samples[i].waypoint);
    EXPECT_EQ(back.samples[i].waypoint_index, log.samples[i].waypoint_index);
    ASSERT_TRUE(back.samples[i].truth.has_value());
    EXPECT_EQ(*back.samples[i].truth, *log.samples[i].truth);
  }
}

TEST(FlightLogCsv, HeaderColumnsInAnyOrderAndCrlfAndBlankLines) {
  const FlightLog log = read_text(
      "wp_index, t ,ux,uy,uz,x,y,z,wx,wy,wz,true_z,true_y,true_x\r\n"
      "\r\n"
      "3,0.5,1,2,3,4,5,6,7,8,9,12,11,10\r\n"
      "2,+0.75,1e-3,-2,3,4,5,6,7,8,9,12,11,10\r\n\n");
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_EQ(log.format, LogFormat::kTubewatchCsv);
  EXPECT_EQ(log.samples[0].waypoint_index, 3);
  EXPECT_EQ(log.samples[0].t, 0.5);
  EXPECT_EQ(log.samples[0].command, (Vec3{1, 2, 3}));
  EXPECT_EQ(log.samples[0].position, (Vec3{4, 5, 6}));
  EXPECT_EQ(log.samples[0].waypoint, (Vec3{7, 8, 9}));
  EXPECT_EQ(*log.samples[0].truth, (Vec3{10, 11, 12}));
  EXPECT_EQ(log.samples[1].t, 0.75);
  EXPECT_EQ(log.samples[1].command.x, 1e-3);
}

TEST(FlightLogCsv, ByteOrderMarkBeforeTheHeaderIsIgnored) {
  const FlightLog log = read_text("\xEF\xBB\xBFt,x,y,z,ux,uy,uz,wx,wy,wz,wp_index\n0,1,2,3,0,0,0,1,1,1,2\n");
  ASSERT_EQ(log.samples.size(), 1u);
  EXPECT_EQ(log.samples[0].position, (Vec3{1, 2, 3}));
}

TEST(FlightLogCsv, AuthorsFormatDetectedWithoutHeader) {
  const FlightLog log = read_text("1,2,3,4,5,6,7,8,9,0,0.1\n1,2,3,4,5,6,7,8,9,0,0.2\n");
  EXPECT_EQ(log.format, LogFormat::kAuthorsCommandTxt);
  ASSERT_EQ(log.samples.size(), 2u);
  EXPECT_EQ(log.samples[1].t, 0.2);
  EXPECT_EQ(log.samples[1].position, (Vec3{4, 5, 6}));
}

TEST(FlightLogCsv, MalformedInputsNameFileLineAndField) {
  const std::string h = kHeader;
  const std::string row1 = "0.0,1,2,3,0,0,0,1,1,1,2\n";
  expect_bad("", 0, "");                                            // empty file
  expect_bad("\n\n  \n", 3, "");                                    // only blank lines
  expect_bad(h, 1, "");                                             // header, no data
  expect_bad(h + row1 + "0.1,1,2,3,0,0,0,1,1,1\n", 3, "");          // too few columns
  expect_bad(h + row1 + "0.1,1,2,3,0,0,0,1,1,1,2,5\n", 3, "");      // too many
  expect_bad(h + row1 + "0.1,1,abc,3,0,0,0,1,1,1,2\n", 3, "y");     // not a number
  expect_bad(h + row1 + "0.1,1,2,3,nan,0,0,1,1,1,2\n", 3, "ux");    // NaN
  expect_bad(h + row1 + "0.1,1,2,3,0,0,0,1,1,inf,2\n", 3, "wz");    // inf
  expect_bad(h + row1 + "0.1,1,2,3,0,0,0,1,1,-INF,2\n", 3, "wz");
  expect_bad(h + row1 + "0.1,1,2,3,0,0,0,1e999,1,1,2\n", 3, "wx");  // overflow
  expect_bad(h + row1 + "0.1,1,2,,0,0,0,1,1,1,2\n", 3, "z");        // empty field
  expect_bad(h + row1 + "0.1,1,2,3 4,0,0,0,1,1,1,2\n", 3, "z");     // two numbers
  expect_bad(h + row1 + "0.1,1,2,3,0,0,0,1,1,1,2.5\n", 3, "wp_index");
  expect_bad(h + row1 + "0.0,1,2,3,0,0,0,1,1,1,2\n", 3, "t");       // repeated time
  expect_bad(h + row1 + "-0.1,1,2,3,0,0,0,1,1,1,2\n", 3, "t");      // backwards
  expect_bad(h + row1 + "\n0.2,1,2,3,0,0,0,1,1,1,2\n0.1,1,2,3,0,0,0,1,1,1,2\n", 5, "t");
  expect_bad("t,x,y,z,ux,uy,uz,wx,wy,wz,wpindex\n" + row1, 1, "wpindex");  // typo
  expect_bad("t,x,y,z,ux,uy,uz,wx,wy,wz\n" + row1, 1, "wp_index");          // missing
  expect_bad("t,x,y,z,ux,uy,uz,wx,wy,wz,wp_index,x\n" + row1, 1, "x");      // twice
  expect_bad("t,x,y,z,ux,uy,uz,wx,wy,wz,wp_index,true_x\n" + row1, 1, "");  // partial truth
  expect_bad("1,2,3,4,5,6,7,8,9,0\n", 1, "");                       // 10 headerless columns
  expect_bad("1,2,3,4,5,6,7,8,9,0,0.1\n1,2,3,4,5,6,7,8,9,0,0.1\n", 2, "t");  // authors: repeat
  expect_bad("1,2,3,4,5,6,7,8,9,0,0.1\n1,2,3,4,5,6,7,8,9,0,x\n", 2, "t");    // authors: NaN-ish
}

TEST(FlightLogCsv, MissingFileIsAnInputError) {
  EXPECT_THROW(read_flight_log(std::filesystem::path("/nonexistent/dir/flight.csv")), InputError);
}

TEST(FlightLogCsv, WriterRefusesInvalidLogs) {
  FlightLog log;
  FlightSample a, b;
  a.t = 0.0;
  b.t = 0.0;  // repeated time
  log.samples = {a, b};
  std::ostringstream out;
  EXPECT_THROW(write_flight_log(out, log), SettingError);
  EXPECT_TRUE(out.str().empty());
  log.samples[1].t = 1.0;
  log.samples[1].position.x = std::nan("");
  EXPECT_THROW(write_flight_log(out, log), SettingError);
  log.samples[1].position.x = 0.0;
  log.samples[1].truth = Vec3{};  // only one sample with truth
  EXPECT_THROW(write_flight_log(out, log), SettingError);
  EXPECT_TRUE(out.str().empty());
  // The file version leaves no file behind when it refuses.
  const auto path = std::filesystem::temp_directory_path() / "tw_h4_refused.csv";
  std::filesystem::remove(path);
  EXPECT_THROW(write_flight_log(path, log), SettingError);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".partial"));
}

}  // namespace
}  // namespace tubewatch
