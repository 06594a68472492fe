// What bad input gets (issue 13, item 4), for the flight log CSV reader (both
// formats) and the path CSV reader: messages that quote at most 60 escaped
// characters of the offending text, and numbers outside the physical ranges
// (core/bad_input.hpp) rejected with the file, line and field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tubewatch/core/bad_input.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/io/path_csv.hpp"
#include "tubewatch/scene/scene_file.hpp"
#include "tubewatch/tello/tello_state.hpp"

namespace tubewatch {
namespace {

namespace fs = std::filesystem;

bool all_printable(const std::string& s) {
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7f) return false;
  }
  return true;
}

// The longest run between single quotes in `s` (escaped quotes \' skipped).
std::size_t longest_quote(const std::string& s) {
  std::size_t best = 0;
  bool in = false;
  std::size_t len = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size()) {
      if (in) len += 2;
      ++i;
      continue;
    }
    if (s[i] == '\'') {
      if (in) best = std::max(best, len);
      in = !in;
      len = 0;
      continue;
    }
    if (in) ++len;
  }
  return best;
}

// ---------------------------------------------------------------------------
// The quoting helper
// ---------------------------------------------------------------------------

TEST(QuoteText, PrintableTextIsKeptAndQuoted) {
  EXPECT_EQ(escape_text("t,x,y"), "t,x,y");
  EXPECT_EQ(quote_text("1e308"), "'1e308'");
  EXPECT_EQ(quote_text(""), "''");
  EXPECT_EQ(quote_text("a'b\\c"), "'a\\'b\\\\c'");
}

TEST(QuoteText, NonPrintableBytesAreEscaped) {
  EXPECT_EQ(escape_text(std::string("a\x07z", 3)), "a\\x07z");
  EXPECT_EQ(escape_text(std::string("\0\x1b[2J", 5)), "\\x00\\x1b[2J");  // NUL, a terminal escape
  EXPECT_EQ(escape_text("\t\r\n"), "\\t\\r\\n");
  EXPECT_EQ(escape_text("\x7f\x80\xff"), "\\x7f\\x80\\xff");
  EXPECT_EQ(escape_text("\xc3\xa9"), "\\xc3\\xa9");  // UTF-8 too: never a raw byte
  // Every byte gives printable ASCII.
  std::string all;
  for (int c = 0; c < 256; ++c) all += static_cast<char>(c);
  const std::string e = escape_text(all, std::string::npos);
  EXPECT_TRUE(all_printable(e)) << e;
  EXPECT_EQ(e.find("..."), std::string::npos);
}

TEST(QuoteText, AtMostSixtyCharactersAndAnEscapeIsNeverCut) {
  const std::string long_text(500, 'a');
  const std::string e = escape_text(long_text);
  EXPECT_EQ(e, std::string(60, 'a') + "...");
  EXPECT_EQ(quote_text(long_text), "'" + std::string(60, 'a') + "'... (500 bytes)");
  EXPECT_EQ(quote_text(std::string(60, 'b')), "'" + std::string(60, 'b') + "'");  // exactly 60: not cut
  // 58 characters then an escape of 4: the escape does not fit, it is left out whole.
  const std::string mixed = std::string(58, 'c') + "\x07" + "d";
  EXPECT_EQ(escape_text(mixed), std::string(58, 'c') + "...");
  for (std::size_t n : {0u, 1u, 59u, 60u, 61u, 240u, 10000u}) {
    std::string bytes(n, '\x01');
    const std::string q = escape_text(bytes);
    EXPECT_LE(q.size(), kMaxQuotedChars + 3) << n;
    EXPECT_TRUE(all_printable(q));
  }
}

// ---------------------------------------------------------------------------
// Flight log CSV: both formats
// ---------------------------------------------------------------------------

const std::string kHeader = "t,x,y,z,ux,uy,uz,wx,wy,wz,wp_index,true_x,true_y,true_z\n";
const std::string kRow0 = "0,1,2,3,0.5,0,0,1,1,1,2,1,2,3\n";

InputError read_error(const std::string& text) {
  std::istringstream in(text);
  try {
    read_flight_log(in, "bad.csv");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted a bad log:\n" << text.substr(0, 300);
  return InputError({}, "");
}

void expect_range_error(const std::string& text, std::size_t line, const std::string& field) {
  const InputError e = read_error(text);
  EXPECT_EQ(e.where().file, "bad.csv") << e.what();
  EXPECT_EQ(e.where().line, line) << e.what();
  EXPECT_EQ(e.where().field, field) << e.what();
  EXPECT_TRUE(all_printable(e.what())) << e.what();
}

void expect_read(const std::string& text) {
  std::istringstream in(text);
  EXPECT_NO_THROW(read_flight_log(in, "good.csv")) << text;
}

// Row 1 of the tubewatch CSV (t = 0.1) with column `col` replaced by `value`.
std::string row_with(int col, const std::string& value) {
  std::vector<std::string> f = {"0.1", "1", "2", "3", "0.5", "0", "0", "1", "1", "1", "2", "1", "2", "3"};
  f[static_cast<std::size_t>(col)] = value;
  std::string s;
  for (std::size_t i = 0; i < f.size(); ++i) s += (i ? "," : "") + f[i];
  return s + "\n";
}

TEST(BadFlightLog, RandomBytesGiveAShortPrintableMessage) {
  std::mt19937_64 rng(13);
  for (int k = 0; k < 500; ++k) {
    std::string bytes(16 + rng() % 4000, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
    if (k % 2 == 0) bytes = kHeader + kRow0 + bytes;  // garbage after a good start
    std::istringstream in(bytes);
    try {
      read_flight_log(in, "random.csv");
      ADD_FAILURE() << "random bytes accepted as a flight log (case " << k << ")";
    } catch (const InputError& e) {
      const std::string w = e.what();
      EXPECT_TRUE(all_printable(w)) << "case " << k << ": " << escape_text(w, 1000);
      EXPECT_LE(longest_quote(w), kMaxQuotedChars) << w;
      EXPECT_LE(w.size(), 300u) << w;
      EXPECT_LE(e.where().field.size(), kMaxQuotedChars + 3) << w;
    }
  }
}

TEST(BadFlightLog, ALongBadFieldIsQuotedCut) {
  const std::string junk = std::string(1000, '7') + "\x1b[31m";
  const InputError e = read_error(kHeader + kRow0 + row_with(1, junk));
  EXPECT_EQ(e.where().field, "x");
  const std::string w = e.what();
  EXPECT_NE(w.find("'" + std::string(60, '7') + "'... (1005 bytes)"), std::string::npos) << w;
  EXPECT_TRUE(all_printable(w));
  // An unknown column of control bytes: field and message escaped.
  const InputError h = read_error("t,x,\x07\x08,z\n");
  EXPECT_EQ(h.where().field, "\\x07\\x08");
  EXPECT_NE(std::string(h.what()).find("bad.csv:1: \\x07\\x08: unknown column"), std::string::npos) << h.what();
}

TEST(BadFlightLog, ValuesBeyondThePhysicalRangesNameTheField) {
  const std::string ok = kHeader + kRow0;
  // Positions (measured and true) and way points: +/-10 km.
  expect_range_error(ok + row_with(1, "1e308"), 3, "x");
  expect_range_error(ok + row_with(2, "-10000.001"), 3, "y");
  expect_range_error(ok + row_with(3, "2e4"), 3, "z");
  expect_range_error(ok + row_with(7, "1e5"), 3, "wx");
  expect_range_error(ok + row_with(9, "-1e300"), 3, "wz");
  expect_range_error(ok + row_with(11, "12000"), 3, "true_x");
  expect_range_error(ok + row_with(13, "-1e308"), 3, "true_z");
  expect_read(ok + row_with(1, "10000") + "0.2,-1e4,1e4,-10000,100,-100,1e2,1e4,-1e4,0,2,1e4,-1e4,0\n");
  // Commands: +/-100.
  expect_range_error(ok + row_with(4, "1e3"), 3, "ux");
  expect_range_error(ok + row_with(5, "-100.5"), 3, "uy");
  expect_range_error(ok + row_with(6, "1e308"), 3, "uz");
  // Times: +/-1e7 s, and increasing.
  expect_range_error(ok + row_with(0, "2e7"), 3, "t");
  expect_range_error(kHeader + "-2e7,1,2,3,0,0,0,1,1,1,2,1,2,3\n", 2, "t");
  expect_range_error(ok + row_with(0, "0"), 3, "t");    // repeats
  expect_range_error(ok + row_with(0, "-1"), 3, "t");   // backwards
  expect_read(kHeader + "-1e7,1,2,3,0,0,0,1,1,1,2,1,2,3\n" + row_with(0, "1e7"));
  // The message says what the range is.
  const std::string w = read_error(ok + row_with(1, "1e308")).what();
  EXPECT_NE(w.find("bad.csv:3: x: '1e308'"), std::string::npos) << w;
  EXPECT_NE(w.find("10 km"), std::string::npos) << w;
  EXPECT_NE(std::string(read_error(ok + row_with(4, "1e3")).what()).find("100"), std::string::npos);
  EXPECT_NE(std::string(read_error(ok + row_with(0, "2e7")).what()).find("1e7 s"), std::string::npos);
}

TEST(BadFlightLog, TheAuthorsFormatHasTheSameRanges) {
  // ux,uy,uz,x,y,z,wx,wy,wz,wp_index,t
  const std::string ok = "0.5,0,0,1,2,3,1,1,1,2,0.1\n";
  expect_range_error(ok + "0.5,0,0,1e308,2,3,1,1,1,2,0.2\n", 2, "x");
  expect_range_error(ok + "0.5,0,0,1,2,-3e4,1,1,1,2,0.2\n", 2, "z");
  expect_range_error(ok + "0.5,0,0,1,2,3,1,1e5,1,2,0.2\n", 2, "wy");
  expect_range_error(ok + "1e3,0,0,1,2,3,1,1,1,2,0.2\n", 2, "ux");
  expect_range_error(ok + "0.5,0,-101,1,2,3,1,1,1,2,0.2\n", 2, "uz");
  expect_range_error(ok + "0.5,0,0,1,2,3,1,1,1,2,2e7\n", 2, "t");
  expect_range_error("0.5,0,0,1,2,3,1,1,1,2,2e7\n", 1, "t");
  expect_range_error(ok + "0.5,0,0,1,2,3,1,1,1,2,0.05\n", 2, "t");
  expect_read(ok + "100,-100,0,1e4,-1e4,0,1e4,1e4,-1e4,0,1e7\n");
}

// ---------------------------------------------------------------------------
// Path CSV
// ---------------------------------------------------------------------------

class BadPathCsv : public ::testing::Test {
 protected:
  fs::path file_ = fs::temp_directory_path() /
                  ("tw_bad_path_" + std::to_string(::getpid()) + "_" +
                   ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".csv");
  void TearDown() override { fs::remove(file_); }
  void write(const std::string& text) {
    std::ofstream out(file_, std::ios::binary | std::ios::trunc);
    out << text;
  }
  InputError error(const std::string& text) {
    write(text);
    try {
      (void)read_path_csv(file_);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "accepted a bad path:\n" << text.substr(0, 300);
    return InputError({}, "");
  }
  void expect_error(const std::string& text, std::size_t line, const std::string& field) {
    const InputError e = error(text);
    EXPECT_EQ(e.where().file, file_.string()) << e.what();
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().field, field) << e.what();
    EXPECT_TRUE(all_printable(e.what())) << e.what();
  }
};

TEST_F(BadPathCsv, WayPointsBeyondTenKilometresNameTheField) {
  expect_error("x,y,z\n0,0,1\n1e308,0,1\n", 3, "x");
  expect_error("x,y,z\n0,-10000.5,1\n", 2, "y");
  expect_error("x,y,z\n0,0,2e4\n", 2, "z");
  write("x,y,z\n1e4,-1e4,10000\n");
  EXPECT_EQ(read_path_csv(file_), (std::vector<Vec3>{{1e4, -1e4, 1e4}}));
  const std::string w = error("x,y,z\n0,0,1\n1e308,0,1\n").what();
  EXPECT_NE(w.find(":3: x: '1e308'"), std::string::npos) << w;
  EXPECT_NE(w.find("10 km"), std::string::npos) << w;
}

TEST_F(BadPathCsv, RandomBytesAndLongFieldsAreQuotedShortAndEscaped) {
  std::mt19937_64 rng(1313);
  for (int k = 0; k < 200; ++k) {
    std::string bytes(16 + rng() % 4000, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
    if (k % 2 == 0) bytes = "x,y,z\n1,2,3\n" + bytes;
    const InputError e = error(bytes);
    const std::string w = e.what();
    EXPECT_TRUE(all_printable(w)) << "case " << k << ": " << escape_text(w, 1000);
    EXPECT_LE(longest_quote(w), kMaxQuotedChars) << w;
    EXPECT_LE(w.size(), file_.string().size() + 200) << w;
  }
  const InputError e = error("x,y,z\n1," + std::string(300, '\x07') + ",3\n");
  EXPECT_EQ(e.where().field, "y");
  std::string fifteen;  // 60 characters: 15 escapes of 4
  for (int i = 0; i < 15; ++i) fifteen += "\\x07";
  EXPECT_NE(std::string(e.what()).find("'" + fifteen + "'... (300 bytes)"), std::string::npos) << e.what();
  const InputError h = error("\x01\x02,y,z\n");
  EXPECT_EQ(h.where().field, "header");
  EXPECT_NE(std::string(h.what()).find("got '\\x01\\x02,y,z'"), std::string::npos) << h.what();
}

// The YAML readers and the Tello state parser follow the same rule (found by the
// fuzz targets' review): a key with control bytes, a 500-character value or a
// 500-byte datagram give a short message with every byte escaped, and
// InputError's own formatting escapes whatever a reader left raw.
TEST(BadYamlAndTello, OffendingTextIsQuotedShortAndEscaped) {
  const std::string arena = "arena: {min: [0, 0, 0], max: [4, 4, 2]}\nstart: [1, 1, 1]\ngoal: [3, 3, 1]\n";
  const std::string cases[] = {
      arena + "\"\\e[31mevil\\a\": 1\n",         // an unknown key with ESC and BEL
      arena + "inflation: " + std::string(500, 'y') + "\n",  // a long bad number
  };
  for (const std::string& yaml : cases) {
    try {
      (void)parse_scene(yaml, "bad.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_TRUE(all_printable(m)) << m;
      EXPECT_LT(m.size(), 300u) << m;
    }
  }
  try {
    (void)parse_tello_state(std::string(500, '\x07'));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(all_printable(e.what())) << e.what();
    EXPECT_LT(std::string(e.what()).size(), 200u) << e.what();
  }
  try {
    (void)parse_tello_state("pitch:" + std::string(300, 'z') + ";");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_LT(std::string(e.what()).size(), 200u) << e.what();
  }
  // The last guard: a raw byte put in a field or a message by any reader.
  const InputError raw({"f.yaml", 3, std::string("k\x1b[2J")}, std::string("bad \x07 value \xff"));
  EXPECT_TRUE(all_printable(raw.what())) << raw.what();
  EXPECT_NE(std::string(raw.what()).find("\\x1b"), std::string::npos) << raw.what();
}

}  // namespace
}  // namespace tubewatch
