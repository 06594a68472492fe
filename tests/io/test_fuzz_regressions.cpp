// The inputs the fuzz targets (fuzz/, scripts/fuzz.sh) found crashing, kept as
// regression tests: tests/io/fuzz_regressions/<target>/* is fed to the parser of
// that target, which must either parse it or throw its documented error
// (InputError); any other exception fails. Then the cases of each fix written out.
#include <gtest/gtest.h>

#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/models/model_file.hpp"
#include "tubewatch/io/path_csv.hpp"
#include "tubewatch/mission/mission.hpp"
#include "tubewatch/scene/scene_file.hpp"
#include "tubewatch/tello/tello_state.hpp"

namespace tubewatch {
namespace {

namespace fs = std::filesystem;

fs::path regressions() { return fs::path(TUBEWATCH_SOURCE_DIR) / "tests/io/fuzz_regressions"; }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Each fuzz target's parser, as the target calls it (fuzz/fuzz_<target>.cpp).
using Parser = std::function<void(const std::string&)>;
const std::map<std::string, Parser>& parsers() {
  static const std::map<std::string, Parser> p = {
      {"scene", [](const std::string& s) { (void)parse_scene(s, "fuzz.yaml"); }},
      {"model", [](const std::string& s) { (void)parse_model(s, "fuzz.yaml"); }},
      {"mission", [](const std::string& s) { (void)parse_mission_file(s, "fuzz/mission.yaml"); }},
      {"flight_log",
       [](const std::string& s) {
         std::istringstream in(s);
         (void)read_flight_log(in, "fuzz.csv");
       }},
      {"path_csv",
       [](const std::string& s) {
         std::istringstream in(s);
         (void)read_path_csv(in, "fuzz.csv");
       }},
      {"tello_state", [](const std::string& s) { (void)parse_tello_state(s); }},
  };
  return p;
}

enum class Outcome { kParsed, kInputError, kOther };

Outcome feed(const Parser& parse, const std::string& text, std::string& what) {
  try {
    parse(text);
    return Outcome::kParsed;
  } catch (const InputError&) {
    return Outcome::kInputError;
  } catch (const std::exception& e) {
    what = std::string(typeid(e).name()) + ": " + e.what();
  } catch (...) {
    what = "an exception of unknown type";
  }
  return Outcome::kOther;
}

TEST(FuzzRegressions, EveryKeptInputParsesOrThrowsInputError) {
  ASSERT_TRUE(fs::is_directory(regressions())) << regressions();
  std::size_t fed = 0;
  for (const auto& dir : fs::directory_iterator(regressions())) {
    if (!dir.is_directory()) continue;
    const std::string target = dir.path().filename().string();
    const auto it = parsers().find(target);
    ASSERT_NE(it, parsers().end()) << "no parser for the folder " << dir.path();
    for (const auto& file : fs::directory_iterator(dir.path())) {
      if (!file.is_regular_file()) continue;
      std::string what;
      EXPECT_NE(feed(it->second, slurp(file.path()), what), Outcome::kOther)
          << file.path() << " threw " << what;
      ++fed;
    }
  }
  EXPECT_GE(fed, 2u);
}

// The inputs the fuzzers found, minimized (libFuzzer -minimize_crash): both are
// bad input, so InputError, never yaml-cpp's own YAML::BadConversion.
TEST(FuzzRegressions, ModelComplexKeyIsAnInputError) {
  // "? :" is a key that is itself a mapping (found by fuzz_model).
  EXPECT_THROW((void)parse_model(slurp(regressions() / "model/complex-key.yaml"), "m.yaml"), InputError);
}

TEST(FuzzRegressions, MissionIterationsWithoutValueIsAnInputError) {
  // "planner: {iterations}": iterations is null, not a whole number (found by fuzz_mission).
  EXPECT_THROW((void)parse_mission_file(slurp(regressions() / "mission/iterations-null.yaml"), "m.yaml"),
               InputError);
}

// The same fixes, case by case: every yaml-cpp conversion of the mission, model and
// scene readers on a node of the wrong type.
TEST(FuzzRegressions, MissionConversionsOfWrongTypesAreInputErrors) {
  for (const char* text : {"seed: abc", "seed: [1]", "seed: ~", "replan: {max_replans: x}",
                           "planner: {iterations: {a: 1}}", "scene: [a, b]", "model: {a: 1}",
                           "? [a]\n: 1", "? {a: 1}\n: 1", "replan: {? [a]: 1}", "gusts: [{? [t0]: 1}]"}) {
    SCOPED_TRACE(text);
    try {
      (void)parse_mission_file(text, "m.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("m.yaml"), std::string::npos) << e.what();
    }
  }
}

TEST(FuzzRegressions, YamlComplexKeysAreInputErrors) {
  for (const char* text : {"kind: affine\n? [a]\n: 1", "kind: lag\n? {a: 1}\n: 1", "? [kind]\n: affine"}) {
    SCOPED_TRACE(text);
    EXPECT_THROW((void)parse_model(text, "m.yaml"), InputError);
  }
  for (const char* text : {"? [arena]\n: 1", "arena: {? [min]: 1}"}) {
    SCOPED_TRACE(text);
    EXPECT_THROW((void)parse_scene(text, "s.yaml"), InputError);
  }
}

TEST(FuzzRegressions, ParsedMissionStillReadsItsFields) {
  // The string overload reads what load_mission_file reads; the scene resolves
  // against the mission file's folder.
  const MissionFile mf = parse_mission_file("scene: s.yaml\nseed: 7\nplanner: {iterations: 123}\n", "dir/m.yaml");
  ASSERT_TRUE(mf.scene.has_value());
  EXPECT_EQ(*mf.scene, fs::path("dir/s.yaml"));
  EXPECT_EQ(mf.settings.seed, 7u);
  EXPECT_EQ(mf.settings.planner.max_iterations, 123u);
}

TEST(FuzzRegressions, PathCsvFromAStreamMatchesTheFile) {
  std::istringstream in("x,y,z\n1,2,3\n-4, 5.5 ,6\n");
  const std::vector<Vec3> p = read_path_csv(in, "p.csv");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1].x, -4.0);
  EXPECT_EQ(p[1].y, 5.5);
  std::istringstream bad("x,y,z\n1,2\n");
  try {
    (void)read_path_csv(bad, "p.csv");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "p.csv");
    EXPECT_EQ(e.where().line, 2u);
  }
}

}  // namespace
}  // namespace tubewatch
