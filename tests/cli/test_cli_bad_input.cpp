// What bad input gets through the CLI (issue 13, item 4): `tubewatch monitor --log
// BAD.csv` on random bytes and on values beyond the physical ranges exits non-zero
// with a short, printable message on stderr that names the file, line and field.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "support/cli_runner.hpp"

namespace tubewatch {
namespace {

namespace fs = std::filesystem;

using test::CliRun;

fs::path temp_dir() { return test::cli_temp_dir("cli_bad_input"); }

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
  return p;
}

CliRun monitor(const fs::path& log) {
  return test::run_tubewatch("monitor --log '" + log.string() + "' --horizons 0.5 --sensor-box 0", temp_dir());
}

// Printable ASCII and line breaks only: no raw byte of the input on the terminal.
bool printable(const std::string& s) {
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c != '\n' && (c < 0x20 || c >= 0x7f)) return false;
  }
  return true;
}

// A short straight flight in the tubewatch CSV format; row `bad_row` (0-based) gets
// `value` in column `col` of t,x,y,z,ux,uy,uz,wx,wy,wz,wp_index.
std::string straight_log(int bad_row = -1, int col = 0, const std::string& value = "") {
  std::string text = "t,x,y,z,ux,uy,uz,wx,wy,wz,wp_index\n";
  for (int k = 0; k < 100; ++k) {
    const double t = 0.01 * k;
    std::string f[11] = {std::to_string(t), std::to_string(0.5 * t), "0", "1", "1", "0", "0", "1", "0", "1", "0"};
    if (k == bad_row) f[col] = value;
    for (int i = 0; i < 11; ++i) text += (i ? "," : "") + f[i];
    text += '\n';
  }
  return text;
}

void expect_rejected(const CliRun& r, const std::string& where) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(printable(r.err)) << r.err.size() << " bytes on stderr";  // the raw \x1b and \x07 not printed
  EXPECT_LT(r.err.size(), 400u) << r.err;
  EXPECT_NE(r.err.find(where), std::string::npos) << r.err;
}

TEST(CliBadInput, TheGoodLogIsAccepted) {
  const CliRun r = monitor(write_file("good.csv", straight_log()));
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(CliBadInput, RandomBytesGiveAShortPrintableMessage) {
  std::mt19937_64 rng(2013);
  for (int k = 0; k < 6; ++k) {
    std::string bytes(64 + rng() % 8192, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
    if (k == 0) bytes.erase(std::remove(bytes.begin(), bytes.end(), '\n'), bytes.end());  // one long line
    const fs::path p = write_file("random.csv", bytes);
    const CliRun r = monitor(p);
    EXPECT_NE(r.status, 0) << "case " << k;
    EXPECT_EQ(r.status, 2) << "case " << k;
    EXPECT_TRUE(printable(r.err)) << "case " << k << ": " << r.err.size() << " bytes on stderr";
    EXPECT_LT(r.err.size(), 400u) << r.err;
    EXPECT_NE(r.err.find(p.string() + ":"), std::string::npos) << r.err;  // names the file and line
    EXPECT_TRUE(r.out.empty()) << r.out.size();
  }
}

TEST(CliBadInput, APositionOf1e308IsAnErrorNamingTheField) {
  const fs::path p = write_file("far.csv", straight_log(40, 1, "1e308"));
  const CliRun r = monitor(p);
  expect_rejected(r, p.string() + ":42: x: '1e308'");
  EXPECT_NE(r.err.find("10 km"), std::string::npos) << r.err;
}

TEST(CliBadInput, ACommandOf1e3IsAnErrorNamingTheField) {
  const fs::path p = write_file("fast.csv", straight_log(7, 4, "1e3"));
  const CliRun r = monitor(p);
  expect_rejected(r, p.string() + ":9: ux: '1e3'");
  EXPECT_NE(r.err.find("100"), std::string::npos) << r.err;
}

TEST(CliBadInput, ATimeOf2e7IsAnErrorNamingTheField) {
  const fs::path p = write_file("late.csv", straight_log(99, 0, "2e7"));
  const CliRun r = monitor(p);
  expect_rejected(r, p.string() + ":101: t: '2e7'");
  EXPECT_NE(r.err.find("1e7 s"), std::string::npos) << r.err;
}

TEST(CliBadInput, AGarbledFieldIsQuotedShortAndEscaped) {
  const fs::path p = write_file("garbled.csv", straight_log(3, 2, std::string(500, 'y') + "\x1b[2J\x07"));
  const CliRun r = monitor(p);
  expect_rejected(r, p.string() + ":5: y: not a number: '" + std::string(60, 'y') + "'... (505 bytes)");
}

// A model file whose bounds are finite but beyond any drone (k = 1e300 printed a
// 300-digit tube width): rejected, naming the file and the parameter.
TEST(CliBadInput, ModelBoundsBeyondThePhysicalRangesNameTheParameter) {
  const fs::path log = write_file("ok.csv", straight_log());
  const std::pair<const char*, const char*> cases[] = {
      {"kind: lag\nk: [1e300, 1, 1]\ntau: [1, 1, 1]\nbeta_v: [0, 0, 0]\n", "k.x"},
      {"kind: lag\nk: [1, 1, 1]\ntau: [1, 1e6, 1]\nbeta_v: [0, 0, 0]\n", "tau.y"},
      {"kind: lag\nk: [1, 1, 1]\ntau: [1, 1, 1]\nbeta_v: [0, 0, [-1e9, 1]]\n", "beta_v.z"},
      {"kind: affine\nalpha: [1, 1e200, 1]\nbeta: [0, 0, 0]\n", "alpha[y][y]"},
      {"kind: affine\nalpha: [1, 1, 1]\nbeta: [0, 0, [0, 1e9]]\n", "beta.z"},
  };
  for (const auto& [yaml, field] : cases) {
    const fs::path model = write_file("bad-model.yaml", yaml);
    const CliRun r = test::run_tubewatch("monitor --log '" + log.string() + "' --model '" + model.string() +
                                             "' --horizons 0.5 --sensor-box 0",
                                         temp_dir());
    expect_rejected(r, model.string());
    EXPECT_NE(r.err.find(field), std::string::npos) << r.err;
  }
}

// An output that cannot be written (its directory is missing, or it is a directory):
// a non-zero exit, the file named, and nothing left behind (core/atomic_file.hpp).
TEST(CliBadInput, AnOutputThatCannotBeWrittenNamesTheFileAndLeavesNothing) {
  const fs::path missing = temp_dir() / "no-such-dir" / "path.csv";
  CliRun r = test::run_tubewatch("plan --seed 1 --out '" + missing.string() + "'", temp_dir());
  EXPECT_NE(r.status, 0) << r.err;
  EXPECT_NE(r.err.find(missing.string()), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(missing.parent_path()));

  const fs::path busy = temp_dir() / "busy.csv";
  fs::create_directories(busy / "inside");
  r = test::run_tubewatch("fly --seed 1 --out '" + busy.string() + "'", temp_dir());
  EXPECT_NE(r.status, 0) << r.err;
  EXPECT_NE(r.err.find(busy.string()), std::string::npos) << r.err;
  for (const auto& e : fs::directory_iterator(temp_dir())) {
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
  }
}

}  // namespace
}  // namespace tubewatch
