// Output files are whole or absent (core/atomic_file.hpp; issue 13, item 4): a
// writer that fails half-way, a directory that does not exist and a rename that
// cannot happen each leave the target as it was and no temporary file behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tubewatch/core/atomic_file.hpp"
#include "tubewatch/core/error.hpp"

namespace tubewatch {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tubewatch_atomic_" + name + "_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t entries(const fs::path& d) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++n;
  return n;
}

TEST(AtomicFile, WritesTheWholeContentAndLeavesNothingElse) {
  const fs::path d = fresh_dir("whole");
  const fs::path f = d / "out.csv";
  write_file_atomically(f, std::string("x,y,z\n1,2,3\n"));
  EXPECT_EQ(read(f), "x,y,z\n1,2,3\n");
  write_file_atomically(f, [](std::ostream& o) { o << "replaced\n"; });
  EXPECT_EQ(read(f), "replaced\n");
  EXPECT_EQ(entries(d), 1u);
}

TEST(AtomicFile, AWriterThatFailsHalfWayKeepsTheOldFile) {
  const fs::path d = fresh_dir("fails");
  const fs::path f = d / "log.csv";
  write_file_atomically(f, std::string("OLD\n"));
  EXPECT_THROW(write_file_atomically(f,
                                     [](std::ostream& o) {
                                       o << std::string(1 << 20, 'n');  // a megabyte already on its way
                                       throw std::runtime_error("the writer gave up");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read(f), "OLD\n");
  EXPECT_EQ(entries(d), 1u);  // the partial file was removed
}

TEST(AtomicFile, AMissingDirectoryIsAnErrorNamingTheFile) {
  const fs::path d = fresh_dir("missing");
  const fs::path f = d / "no" / "such" / "dir" / "model.yaml";
  try {
    write_file_atomically(f, std::string("kind: affine\n"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(f));
  EXPECT_EQ(entries(d), 0u);
}

TEST(AtomicFile, ARenameThatCannotHappenRemovesTheTemporaryFile) {
  const fs::path d = fresh_dir("rename");
  const fs::path f = d / "report.html";
  fs::create_directories(f / "inside");  // the target is a non-empty directory
  EXPECT_THROW(write_file_atomically(f, std::string("<html/>")), Error);
  EXPECT_TRUE(fs::is_directory(f / "inside"));
  EXPECT_EQ(entries(d), 1u);
}

}  // namespace
}  // namespace tubewatch
