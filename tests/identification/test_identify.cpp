// Model identification (monitoring/identify.hpp): the identified model explains
// its training data (c_sub = 1, checked by the monitor's own code), it is optimal
// against other valid models, and synthetic logs from known parameters give
// those parameters back.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "tubewatch/core/error.hpp"
#include "tubewatch/io/flight_log_csv.hpp"
#include "tubewatch/identification/identify.hpp"
#include "tubewatch/models/uncertain_model.hpp"
#include "support/shared_data.hpp"

namespace tubewatch {
namespace {

// A log of the per-sample affine model: at every sample each axis draws its
// command from {-U, 0, +U} and its parameters from the CORNERS of the true
// boxes (so that the data exercise the extremes), and moves exactly by
// dt (alpha u + beta). No sensor noise: the tubes must contain the exact path.
FlightLog corner_log(std::uint64_t seed, std::size_t n, const std::array<Interval, 3>& alpha,
                     const std::array<Interval, 3>& beta, double U) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> cmd(-1, 1), corner(0, 1);
  std::uniform_real_distribution<double> jitter(0.009, 0.012);
  FlightLog log;
  log.source = "synthetic-corners";
  Vec3 p{0.1, -0.2, 1.0};
  double t = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    FlightSample s;
    s.t = t;
    s.position = p;
    for (int i = 0; i < 3; ++i) s.command[i] = U * cmd(rng);
    log.samples.push_back(s);
    const double dt = jitter(rng);
    for (int i = 0; i < 3; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      const double a = corner(rng) ? alpha[ii].ub() : alpha[ii].lb();
      const double b = corner(rng) ? beta[ii].ub() : beta[ii].lb();
      p[i] += dt * (a * s.command[i] + b);
    }
    t += dt;
  }
  return log;
}

// A smoother log: commands that drift, positions from the true model with random
// (not corner) parameters, plus bounded sensor noise.
FlightLog drifting_log(std::uint64_t seed, std::size_t n, double noise) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> du(-0.05, 0.05), a(0.4, 0.6), b(-0.03, 0.03), nz(-noise, noise);
  FlightLog log;
  log.source = "synthetic-drift";
  Vec3 p{0, 0, 1}, u{0.2, -0.1, 0.05};
  double t = 0;
  for (std::size_t k = 0; k < n; ++k) {
    FlightSample s;
    s.t = t;
    s.position = p + Vec3{nz(rng), nz(rng), nz(rng)};
    s.command = u;
    log.samples.push_back(s);
    for (int i = 0; i < 3; ++i) {
      p[i] += 0.0105 * (a(rng) * u[i] + b(rng));
      u[i] = std::clamp(u[i] + du(rng), -0.8, 0.8);
    }
    t += 0.0105;
  }
  return log;
}

TEST(Identify, RecoversTheTrueParametersFromCornerData) {
  const std::array<Interval, 3> alpha{Interval(0.4, 0.55), Interval(0.3, 0.6), Interval(0.15, 0.25)};
  const std::array<Interval, 3> beta{Interval(-0.05, 0.05), Interval(-0.02, 0.08), Interval(0.0, 0.03)};
  const FlightLog log = corner_log(2024, 1500, alpha, beta, 0.5);
  IdentifySettings st;
  st.horizon_s = 0.04;
  st.stride = 1;  // every sample starts a tube: every one-step velocity is a constraint
  st.sensor_box_m = 0.0;
  const Identification id = identify_model({log}, st);
  ASSERT_TRUE(id.verified);
  // With commands in {-U, 0, U} and every corner realised, the true box is the
  // unique minimiser of J (docs/identification.md, "Recovering known parameters"):
  // the result equals it to the search tolerance, and the tolerance is all the
  // difference: each identified bound is within 1e-5 of the true one.
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(id.axes[i].alpha.lb(), alpha[i].lb(), 1e-5);
    EXPECT_NEAR(id.axes[i].alpha.ub(), alpha[i].ub(), 1e-5);
    EXPECT_NEAR(id.axes[i].beta.lb(), beta[i].lb(), 1e-5);
    EXPECT_NEAR(id.axes[i].beta.ub(), beta[i].ub(), 1e-5);
    EXPECT_FALSE(id.axes[i].at_search_bound);
  }
  // The identified velocity set contains every velocity the data realised: the
  // true box's velocity set at each command of the log, up to 1e-5 m/s.
  const AffineVelocityModel& m = id.model.affine();
  for (const double u : {-0.5, 0.0, 0.5}) {
    const IntervalVector3 uu{Interval(u), Interval(u), Interval(u)};
    const IntervalVector3 v = m.velocity(uu);
    for (std::size_t i = 0; i < 3; ++i) {
      const Interval truth = alpha[i] * Interval(u) + beta[i];
      EXPECT_LE(v[i].lb(), truth.lb() + 1e-5);
      EXPECT_GE(v[i].ub(), truth.ub() - 1e-5);
    }
  }
  // The true model itself gives c_sub = 1 (a sanity check of the generator and the windows).
  UncertainModel truth;
  truth.dynamics = AffineVelocityModel::per_axis(alpha, {beta[0].inflate(1e-9), beta[1].inflate(1e-9), beta[2].inflate(1e-9)});
  truth.variation = ParameterVariation::kPerSample;
  EXPECT_EQ(open_loop_scores({log}, truth, st.horizon_s, st.stride, 0.0).c_sub, 1.0);
}

TEST(Identify, ModelGivesCsubOneUnderTheMonitorAndIsOptimal) {
  const FlightLog log = drifting_log(99, 900, 0.002);
  for (const auto& [variation, stride] : {std::pair{ParameterVariation::kPerSample, std::size_t{0}},
                                          std::pair{ParameterVariation::kConstant, std::size_t{7}}}) {
    {
      SCOPED_TRACE(static_cast<int>(variation) * 100 + static_cast<int>(stride));
      IdentifySettings st;
      st.horizon_s = 1.0;
      st.stride = stride;
      st.sensor_box_m = 0.002;
      st.variation = variation;
      const Identification id = identify_model({log}, st);
      ASSERT_TRUE(id.verified);
      EXPECT_EQ(id.model.variation, variation);
      // Independent check: the monitor's own outward-rounded tubes contain every measurement box.
      const PooledScores s = open_loop_scores({log}, id.model, st.horizon_s, st.stride, st.sensor_box_m);
      EXPECT_EQ(s.comparisons, id.comparisons);
      EXPECT_EQ(s.inclusions, s.comparisons);
      EXPECT_EQ(s.c_sub, 1.0);
      // The guaranteed check agrees.
      EXPECT_TRUE(check_affine_inclusion({log}, id.model, st.horizon_s, st.stride, st.sensor_box_m).all_proved());
      // Tightness of [beta]: shrinking any bound of any axis by 1e-4 m/s loses c_sub = 1.
      for (std::size_t i = 0; i < 3; ++i) {
        for (const int side : {0, 1}) {
          UncertainModel m = id.model;
          auto& a = std::get<AffineVelocityModel>(m.dynamics);
          const Interval b = a.beta[i];
          a.beta[i] = side == 0 ? Interval(b.lb() + 1e-4, std::max(b.lb() + 1e-4, b.ub()))
                                : Interval(std::min(b.lb(), b.ub() - 1e-4), b.ub() - 1e-4);
          EXPECT_LT(open_loop_scores({log}, m, st.horizon_s, st.stride, st.sensor_box_m).c_sub, 1.0)
              << "axis " << i << " side " << side;
        }
      }
      // Optimality: any other [alpha] on a grid, with its own tightest [beta],
      // has a mean width no smaller than the identified one (up to 1e-6 m).
      for (std::size_t i = 0; i < 3; ++i) {
        const AxisIdentification self = fit_affine_axis({log}, st, i, id.axes[i].alpha);
        EXPECT_NEAR(self.mean_width_m, id.axes[i].mean_width_m, 1e-9);
        for (double A = -0.5; A <= 1.5; A += 0.25) {
          for (double B = A; B <= 1.5; B += 0.25) {
            const AxisIdentification other = fit_affine_axis({log}, st, i, Interval(A, B));
            EXPECT_GE(other.mean_width_m, id.axes[i].mean_width_m - 1e-6)
                << "axis " << i << " alpha [" << A << ", " << B << "]";
          }
        }
      }
    }
  }
}

TEST(Identify, TighterThanThePaperPresetMadeValid) {
  // The paper's shape of model, alpha = ([0,1], [-0.4,0.4], [-0.4,0.4]), with the
  // smallest [beta] widening that gives c_sub = 1, versus the identified model.
  const FlightLog log = drifting_log(5, 1200, 0.002);
  IdentifySettings st;
  st.horizon_s = 3.0;
  st.sensor_box_m = 0.002;
  const Identification id = identify_model({log}, st);
  const UncertainModel paper = paper_model();
  const PooledScores paper_scores = open_loop_scores({log}, paper, st.horizon_s, 0, st.sensor_box_m);
  // The identified model is valid (c_sub = 1) ...
  const PooledScores ours = open_loop_scores({log}, id.model, st.horizon_s, 0, st.sensor_box_m);
  EXPECT_EQ(ours.c_sub, 1.0);
  // ... and narrower than the paper's preset, which is not even valid here or is wider.
  double lo = 0.0, hi = 10.0;
  while (hi - lo > 1e-4) {
    const double w = 0.5 * (lo + hi);
    UncertainModel m = paper;
    auto& a = std::get<AffineVelocityModel>(m.dynamics);
    for (auto& b : a.beta) b = b.inflate(w);
    (open_loop_scores({log}, m, st.horizon_s, 0, st.sensor_box_m).c_sub == 1.0 ? hi : lo) = w;
  }
  UncertainModel valid_paper = paper;
  for (auto& b : std::get<AffineVelocityModel>(valid_paper.dynamics).beta) b = b.inflate(hi);
  const PooledScores vp = open_loop_scores({log}, valid_paper, st.horizon_s, 0, st.sensor_box_m);
  EXPECT_EQ(vp.c_sub, 1.0);
  EXPECT_LT(ours.mean_width_m, vp.mean_width_m);
  EXPECT_LT(ours.max_width_m, vp.max_width_m);
  EXPECT_LE(ours.mean_width_m, paper_scores.mean_width_m);
}

TEST(Identify, RealFlightHalvesCsubOneOnTrainingAndScoredOnTheOtherHalf) {
  TW_REQUIRE_SHARED(path, "data/tello-u2is/command.txt");
  const FlightLog full = read_flight_log(path);
  const std::size_t half = full.samples.size() / 2;
  const FlightLog train = slice_log(full, 0, half), test = slice_log(full, half, full.samples.size());
  for (const double h : {1.0}) {
    IdentifySettings st;
    st.horizon_s = h;
    st.stride = 5;
    st.sensor_box_m = 0.1;
    const Identification id = identify_model({train}, st);
    EXPECT_EQ(open_loop_scores({train}, id.model, h, st.stride, st.sensor_box_m).c_sub, 1.0);
    // On the held-out half the model is not guaranteed anything; it must at
    // least be scored, and it does much better than the paper's preset there.
    const PooledScores held = open_loop_scores({test}, id.model, h, st.stride, st.sensor_box_m);
    const PooledScores paper = open_loop_scores({test}, paper_model(), h, st.stride, st.sensor_box_m);
    EXPECT_GT(held.comparisons, 0u);
    EXPECT_GT(held.c_sub, paper.c_sub);
  }
}

TEST(Identify, WindowsAreTheMonitorsAndSlicesKeepSamples) {
  const FlightLog log = drifting_log(1, 300, 0.0);
  const auto chain = open_loop_windows(log, 0.5, 0);
  ASSERT_FALSE(chain.empty());
  EXPECT_EQ(chain.front().first, 0u);
  for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
    EXPECT_EQ(chain[k].second, chain[k + 1].first);  // each tube starts where the last ended
    EXPECT_GE(log.samples[chain[k].second].t - log.samples[chain[k].first].t, 0.5);
    EXPECT_LT(log.samples[chain[k].second - 1].t - log.samples[chain[k].first].t, 0.5);
  }
  const auto sliding = open_loop_windows(log, 0.5, 10);
  for (std::size_t s = 0; s + 1 < log.samples.size(); s += 10) {
    EXPECT_TRUE(std::any_of(sliding.begin(), sliding.end(), [&](auto w) { return w.first == s; }));
  }
  const FlightLog part = slice_log(log, 10, 20);
  ASSERT_EQ(part.samples.size(), 10u);
  EXPECT_EQ(part.samples[0].t, log.samples[10].t);
  EXPECT_THROW(slice_log(log, 5, 5), SettingError);
  EXPECT_THROW(slice_log(log, 0, 301), SettingError);
}

TEST(Identify, RejectsBadSettingsAndLogs) {
  const FlightLog log = drifting_log(1, 100, 0.0);
  IdentifySettings st;
  st.horizon_s = 0;
  EXPECT_THROW(identify_model({log}, st), SettingError);
  st = {};
  st.sensor_box_m = -1;
  EXPECT_THROW(identify_model({log}, st), SettingError);
  st = {};
  st.alpha_min = 2;
  st.alpha_max = 1;
  EXPECT_THROW(identify_model({log}, st), SettingError);
  st = {};
  EXPECT_THROW(identify_model({}, st), SettingError);
  FlightLog tiny = log;
  tiny.samples.resize(1);
  EXPECT_THROW(identify_model({tiny}, st), InputError);
  const UncertainModel lag = [] {
    UncertainModel m;
    m.dynamics = LagVelocityModel{};
    return m;
  }();
  EXPECT_THROW(check_affine_inclusion({log}, lag, 1.0, 0, 0.0), SettingError);
}

TEST(IdentifyLag, ModelGivesCsubOneUnderTheMonitorsPropagation) {
  // A first-order lag flight: v' = (k u - v) / tau, sampled at ~95 Hz.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> du(-0.1, 0.1);
  FlightLog log;
  log.source = "synthetic-lag";
  Vec3 p{0, 0, 1}, v{0, 0, 0}, u{0.3, -0.2, 0.1};
  const double k = 0.5, tau = 0.6, dt = 0.0105;
  for (int n = 0; n < 400; ++n) {
    FlightSample s;
    s.t = n * dt;
    s.position = p;
    s.command = u;
    log.samples.push_back(s);
    for (int i = 0; i < 3; ++i) {
      for (int sub = 0; sub < 10; ++sub) {  // fine Euler sub-steps of the true dynamics
        const double h = dt / 10;
        p[i] += h * v[i];
        v[i] += h * (k * u[i] - v[i]) / tau;
      }
      if (n % 20 == 0) u[i] = std::clamp(u[i] + du(rng), -0.8, 0.8);
    }
  }
  IdentifySettings st;
  st.kind = IdentifiedKind::kLag;
  st.horizon_s = 0.5;
  st.sensor_box_m = 0.002;
  st.k_max = 1.5;
  st.tau_min = 0.1;
  st.tau_max = 2.0;
  st.v_max = 1.0;
  st.lag_refinements = 3;
  const Identification id = identify_model({log}, st);
  ASSERT_TRUE(id.model.is_lag());
  const PooledScores s = open_loop_scores({log}, id.model, st.horizon_s, 0, st.sensor_box_m);
  EXPECT_EQ(s.c_sub, 1.0);
  EXPECT_EQ(s.comparisons, id.comparisons);
  // The affine model identified on the same data is valid too (compared in
  // docs/identification.md: the lag tube is dominated by the initial-velocity
  // enclosure, so it is not narrower at short horizons).
  IdentifySettings ast = st;
  ast.kind = IdentifiedKind::kAffine;
  const Identification affine = identify_model({log}, ast);
  const PooledScores sa = open_loop_scores({log}, affine.model, st.horizon_s, 0, st.sensor_box_m);
  EXPECT_EQ(sa.c_sub, 1.0);
  for (std::size_t i = 0; i < 3; ++i) {
    RecordProperty("lag_axis_" + std::to_string(i),
                   "k " + std::to_string(id.axes[i].alpha.lb()) + ".." + std::to_string(id.axes[i].alpha.ub()) +
                       " tau " + std::to_string(id.axes[i].tau.lb()) + ".." + std::to_string(id.axes[i].tau.ub()));
    EXPECT_GT(id.axes[i].tau.lb(), 0.0);
    EXPECT_LE(id.axes[i].alpha.lb(), id.axes[i].alpha.ub());
  }
}

}  // namespace
}  // namespace tubewatch
