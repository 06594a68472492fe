// The uncertain models: presets against the authors' code, validation, and the
// velocity set as an enclosure (sampled) that is also tight (its bounds are attained).
#include <gtest/gtest.h>

#include <random>

#include "tubewatch/core/error.hpp"
#include "tubewatch/models/uncertain_model.hpp"

namespace tubewatch {
namespace {

TEST(UncertainModel, PaperPresetIsTheAuthorsCode) {
  const UncertainModel m = paper_model();
  ASSERT_TRUE(m.is_affine());
  EXPECT_EQ(m.variation, ParameterVariation::kPerSample);
  const auto& a = m.affine();
  EXPECT_TRUE(a.diagonal);
  // ../shared/data/tello-u2is/README.md: alpha = ([0,1], [-0.4,0.4], [-0.4,0.4]),
  // beta = ([-0.1,0.1], [-0.1,0.1], [0,0.1]).
  EXPECT_EQ(a.alpha[0][0], Interval(0.0, 1.0));
  EXPECT_EQ(a.alpha[1][1], Interval(-0.4, 0.4));
  EXPECT_EQ(a.alpha[2][2], Interval(-0.4, 0.4));
  EXPECT_EQ(a.beta[0], Interval(-0.1, 0.1));
  EXPECT_EQ(a.beta[1], Interval(-0.1, 0.1));
  EXPECT_EQ(a.beta[2], Interval(0.0, 0.1));
  EXPECT_EQ(a.alpha[0][1], Interval(0.0));
  EXPECT_EQ(paper_eq8_model().affine().beta[2], Interval(-0.1, 0.1));
  EXPECT_TRUE(model_preset("paper").has_value());
  EXPECT_FALSE(model_preset("no-such-model").has_value());
}

TEST(UncertainModel, VelocitySetEnclosesAndIsTight) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> U(-1.0, 1.0), t01(0.0, 1.0);
  AffineVelocityModel full;
  full.diagonal = false;
  for (auto& row : full.alpha) {
    for (auto& x : row) {
      const double a = U(rng), b = U(rng);
      x = Interval(std::min(a, b), std::max(a, b));
    }
  }
  full.beta = {Interval(-0.1, 0.1), Interval(0.0, 0.2), Interval(-0.3, -0.1)};
  for (int trial = 0; trial < 200; ++trial) {
    const std::array<double, 3> u{U(rng), U(rng), U(rng)};
    const IntervalVector3 v = full.velocity({Interval(u[0]), Interval(u[1]), Interval(u[2])});
    for (std::size_t i = 0; i < 3; ++i) {
      // Enclosure: any parameter choice gives a velocity inside.
      for (int s = 0; s < 20; ++s) {
        double w = full.beta[i].lb() + t01(rng) * (full.beta[i].ub() - full.beta[i].lb());
        for (std::size_t j = 0; j < 3; ++j) {
          const Interval& a = full.alpha[i][j];
          w += (a.lb() + t01(rng) * (a.ub() - a.lb())) * u[j];
        }
        EXPECT_TRUE(v[i].inflate(1e-12).contains(w));
      }
      // Tight: the extreme choice (each alpha at the end point that the sign of u picks).
      double hi = full.beta[i].ub(), lo = full.beta[i].lb();
      for (std::size_t j = 0; j < 3; ++j) {
        const Interval& a = full.alpha[i][j];
        hi += u[j] >= 0 ? a.ub() * u[j] : a.lb() * u[j];
        lo += u[j] >= 0 ? a.lb() * u[j] : a.ub() * u[j];
      }
      EXPECT_NEAR(v[i].ub(), hi, 1e-12);
      EXPECT_NEAR(v[i].lb(), lo, 1e-12);
    }
  }
}

TEST(UncertainModel, ValidateRejectsBadParameters) {
  UncertainModel m = paper_model();
  std::get<AffineVelocityModel>(m.dynamics).beta[1] = Interval::empty();
  EXPECT_THROW(m.validate(), SettingError);
  m = paper_model();
  std::get<AffineVelocityModel>(m.dynamics).alpha[0][1] = Interval(0.1, 0.2);  // diagonal flag lies
  EXPECT_THROW(m.validate(), SettingError);
  m = paper_model();
  std::get<AffineVelocityModel>(m.dynamics).alpha[2][2] = Interval(0.0, rounding::kInf);
  EXPECT_THROW(m.validate(), SettingError);

  UncertainModel l;
  LagVelocityModel lag;
  lag.k = {Interval(0.4, 0.6), Interval(0.4, 0.6), Interval(0.1, 0.3)};
  lag.tau = {Interval(0.3, 0.8), Interval(0.0, 0.8), Interval(0.3, 0.8)};  // tau_y may be 0
  lag.beta_v = {Interval(-0.1, 0.1), Interval(-0.1, 0.1), Interval(-0.1, 0.1)};
  l.dynamics = lag;
  EXPECT_THROW(l.validate(), SettingError);
  lag.tau[1] = Interval(0.3, 0.8);
  lag.v_max[2] = 0.0;
  l.dynamics = lag;
  EXPECT_THROW(l.validate(), SettingError);
  lag.v_max[2] = 2.0;
  l.dynamics = lag;
  EXPECT_NO_THROW(l.validate());
}

}  // namespace
}  // namespace tubewatch
