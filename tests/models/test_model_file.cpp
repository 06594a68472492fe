// Model files: write-then-read is exact for every kind, and every malformed
// input throws InputError naming the field and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tubewatch/core/error.hpp"
#include "tubewatch/models/model_file.hpp"

namespace tubewatch {
namespace {

bool same(const UncertainModel& a, const UncertainModel& b) {
  if (a.variation != b.variation || a.is_affine() != b.is_affine() || a.sensor_box_m != b.sensor_box_m) return false;
  if (a.is_affine()) {
    const auto &x = a.affine(), &y = b.affine();
    if (x.diagonal != y.diagonal) return false;
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(x.beta[i] == y.beta[i])) return false;
      for (std::size_t j = 0; j < 3; ++j) {
        if (!(x.alpha[i][j] == y.alpha[i][j])) return false;
      }
    }
    return true;
  }
  if (a.observation != b.observation) return false;
  const auto &x = a.lag(), &y = b.lag();
  if (!(x.latency == y.latency) || !(x.heading == y.heading) || x.u_max != y.u_max) return false;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(x.k[i] == y.k[i]) || !(x.tau[i] == y.tau[i]) || !(x.beta_v[i] == y.beta_v[i]) ||
        x.v_max[i] != y.v_max[i]) {
      return false;
    }
  }
  return true;
}

TEST(ModelFile, RoundTripIsExact) {
  UncertainModel coupled;
  AffineVelocityModel a;
  a.diagonal = false;
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) a.alpha[i][j] = Interval(0.1 * i - 0.3 / 7.0, 0.1 * j + 1.0 / 3.0);
    a.beta[i] = Interval(-1e-3 / 3.0, 2.0 / 3.0);
  }
  coupled.dynamics = a;
  coupled.variation = ParameterVariation::kConstant;
  coupled.name = "coupled";
  UncertainModel lag;
  LagVelocityModel l;
  l.k = {Interval(0.4, 0.55), Interval(0.41, 0.5), Interval(0.1, 0.3)};
  l.tau = {Interval(0.3, 0.8), Interval(1.0 / 3.0, 0.7), Interval(0.5)};
  l.beta_v = {Interval(-0.1, 0.1), Interval(0.0), Interval(-0.05, 0.05)};
  l.v_max = {1.5, 2.0, 0.7};
  lag.dynamics = l;
  UncertainModel drone = sim_drone_model();  // latency, heading, u_max, noisy, sensor box
  drone.sensor_box_m = 1.0 / 300.0;
  for (const UncertainModel& m : {paper_model(), paper_eq8_model(), coupled, lag, drone}) {
    const std::string text = model_to_yaml(m);
    const UncertainModel back = parse_model(text, "roundtrip.yaml");
    EXPECT_TRUE(same(m, back)) << text;
  }
  const auto path = std::filesystem::temp_directory_path() / "tubewatch_test_model.yaml";
  save_model(lag, path);
  EXPECT_TRUE(same(load_model(path), lag));
  EXPECT_EQ(load_model(path).name, "tubewatch_test_model");  // unnamed: the file's stem
  coupled.name = "a \"quoted\" name";
  EXPECT_EQ(parse_model(model_to_yaml(coupled), "x.yaml").name, coupled.name);
  std::filesystem::remove(path);
}

TEST(ModelFile, ExampleFilesLoad) {
  const auto dir = std::filesystem::path(TUBEWATCH_SOURCE_DIR) / "examples" / "models";
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_model(e.path())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 2u);
  // paper.yaml is the preset written out.
  EXPECT_TRUE(same(load_model(dir / "paper.yaml"), paper_model()));
}

TEST(ModelPresets, SimDroneIsItsFile) {
  // The preset `sim-drone` (mission's default) is examples/models/sim-drone.yaml,
  // every bound to the last bit, and the file's name and kind say what it is.
  const auto file = std::filesystem::path(TUBEWATCH_SOURCE_DIR) / "examples" / "models" / "sim-drone.yaml";
  const UncertainModel m = load_model(file);
  EXPECT_TRUE(same(m, sim_drone_model()));
  EXPECT_EQ(m.name, "sim-drone");
  ASSERT_TRUE(model_preset("sim-drone").has_value());
  EXPECT_TRUE(same(*model_preset("sim-drone"), m));
  EXPECT_TRUE(m.lag().delayed());
  EXPECT_EQ(m.variation, ParameterVariation::kConstant);
}

void expect_error(const std::string& yaml, const std::string& field, std::size_t line) {
  try {
    parse_model(yaml, "bad.yaml");
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "bad.yaml");
    EXPECT_EQ(e.where().field, field) << e.what();
    if (line != 0) {
      EXPECT_EQ(e.where().line, line) << e.what();
    }
  }
}

TEST(ModelFile, MalformedInputsNameTheField) {
  const std::string ok_beta = "beta: [[-0.1, 0.1], [-0.1, 0.1], [0, 0.1]]\n";
  expect_error("alpha: [[0,1],[0,1],[0,1]]\n" + ok_beta, "kind", 0);
  expect_error("kind: cubic\n", "kind", 1);
  expect_error("kind: affine\nalpha: [[0,1],[0,1]]\n" + ok_beta, "alpha", 2);
  expect_error("kind: affine\nalpha: [[1,0],[0,1],[0,1]]\n" + ok_beta, "alpha.x", 2);
  expect_error("kind: affine\nalpha: [[0,1],[0,x],[0,1]]\n" + ok_beta, "alpha.y[1]", 2);
  expect_error("kind: affine\nalpha: [[0,1],[0,1],[0,.nan]]\n" + ok_beta, "alpha.z[1]", 2);
  expect_error("kind: affine\nalpha: [[0,1],[0,1],[0,1]]\n", "beta", 0);
  expect_error("kind: affine\nalpha: [[0,1],[0,1],[0,1]]\n" + ok_beta + "gamma: 1\n", "gamma", 4);
  expect_error("kind: affine\nparameters: sometimes\nalpha: [[0,1],[0,1],[0,1]]\n" + ok_beta, "parameters", 2);
  expect_error("kind: lag\nk: [1, 1, 1]\ntau: [[0, 1], 1, 1]\nbeta_v: [0, 0, 0]\n", "tau.x", 0);
  expect_error("kind: lag\nk: [1, 1, 1]\ntau: [1, 1, 1]\nbeta_v: [0, 0, 0]\nv_max: [1, -1, 1]\n", "v_max.y", 5);
  expect_error("kind: [affine\n", "", 0);
  expect_error("kind: lag\nk: [1, 1, 1]\ntau: [1, 1, 1]\nbeta_v: [0, 0, 0]\nsensor_box: -0.1\n", "sensor_box", 5);
  expect_error("kind: affine\nalpha: [1, 1, 1]\nbeta: [0, 0, 0]\nsensor_box: 2\n", "sensor_box", 4);
  EXPECT_THROW(load_model("/nonexistent/model.yaml"), InputError);
}

}  // namespace
}  // namespace tubewatch
