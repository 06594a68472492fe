// Domain randomisation of the simulator's settings (domain_randomization.hpp).
#include "tubewatch/simulation/domain_randomization.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <utility>

#include "tubewatch/core/error.hpp"
#include "tubewatch/simulation/seed_streams.hpp"

namespace tubewatch {
namespace {

// The randomisation's own master seed, apart from the simulator's streams 1 (wind) and
// 2 (motion capture) of the same seed: the tag is "DOMRAND" in ASCII.
constexpr std::uint64_t kRandomizationStream = 0x444F4D52414E44ull;

// One stream per drawn parameter: a fixed index each, so that adding a parameter does
// not move the others' draws.
enum Stream : std::uint64_t {
  kGainX = 0, kGainY, kGainZ, kTauX, kTauY, kTauZ, kLatency, kYaw, kWindSteady, kWindGust, kNoise
};

// Uniform in [0, 1): the top 53 bits of the stream's value (exact in a double).
double unit(std::uint64_t master, Stream stream) {
  return static_cast<double>(derive_seed(master, stream) >> 11) * 0x1.0p-53;
}

// Uniform in [r.min, r.max], clamped so that rounding cannot leave the range.
double draw(const RandomRange& r, std::uint64_t master, Stream stream) {
  const double v = r.min + unit(master, stream) * (r.max - r.min);
  return std::clamp(v, r.min, r.max);
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

[[noreturn]] void fail(const std::string& field, const std::string& rule) {
  throw SettingError("domain randomization setting " + field + ": must be " + rule);
}

// Both bounds finite and >= lowest (> lowest when strict), and min <= max.
void check(const RandomRange& r, const std::string& name, double lowest, bool strict) {
  for (const auto& [value, field] : {std::pair{r.min, name + ".min"}, std::pair{r.max, name + ".max"}}) {
    if (!std::isfinite(value)) fail(field, "finite (got " + num(value) + ")");
    if (strict ? !(value > lowest) : !(value >= lowest)) {
      fail(field, (strict ? "> " : ">= ") + num(lowest) + " (got " + num(value) + ")");
    }
  }
  if (r.min > r.max) fail(name + ".min", "<= " + name + ".max (got " + num(r.min) + " > " + num(r.max) + ")");
}

}  // namespace

void validate(const DomainRandomization& d) {
  check(d.gain_scale, "gain_scale", 0.0, false);
  check(d.tau_scale, "tau_scale", 0.0, true);
  check(d.latency_s, "latency_s", 0.0, false);
  check(d.yaw_offset_delta_deg, "yaw_offset_delta_deg", -180.0, false);
  if (d.yaw_offset_delta_deg.max > 180.0) {
    fail("yaw_offset_delta_deg.max", "<= 180 (got " + num(d.yaw_offset_delta_deg.max) + ")");
  }
  check(d.wind_steady_scale, "wind_steady_scale", 0.0, false);
  check(d.wind_gust_scale, "wind_gust_scale", 0.0, false);
  check(d.mocap_noise_m, "mocap_noise_m", 0.0, false);
}

SimulatorSettings randomize_settings(const SimulatorSettings& base, std::uint64_t seed,
                                     const DomainRandomization& ranges) {
  validate(ranges);
  validate(base);
  const std::uint64_t master = derive_seed(seed, kRandomizationStream);
  SimulatorSettings s = base;
  for (std::size_t a = 0; a < 3; ++a) {
    AxisDynamics& ax = s.dynamics.axes[a];
    ax.gain *= draw(ranges.gain_scale, master, static_cast<Stream>(kGainX + a));
    ax.tau *= draw(ranges.tau_scale, master, static_cast<Stream>(kTauX + a));
  }
  s.dynamics.latency_s = draw(ranges.latency_s, master, kLatency);
  s.dynamics.yaw_offset_rad += draw(ranges.yaw_offset_delta_deg, master, kYaw) * (std::numbers::pi / 180.0);
  s.wind.steady_max *= draw(ranges.wind_steady_scale, master, kWindSteady);
  s.wind.gust_max *= draw(ranges.wind_gust_scale, master, kWindGust);
  s.mocap.noise = draw(ranges.mocap_noise_m, master, kNoise);
  validate(s);  // e.g. a base yaw near pi plus a delta beyond it
  return s;
}

DrawnParameters drawn_parameters(const SimulatorSettings& s) {
  DrawnParameters p;
  for (std::size_t a = 0; a < 3; ++a) {
    p.gain[a] = s.dynamics.axes[a].gain;
    p.tau[a] = s.dynamics.axes[a].tau;
  }
  p.latency_s = s.dynamics.latency_s;
  p.yaw_offset_deg = s.dynamics.yaw_offset_rad * (180.0 / std::numbers::pi);
  p.wind_steady_max_mps = s.wind.steady_max;
  p.wind_gust_max_mps = s.wind.gust_max;
  p.mocap_noise_m = s.mocap.noise;
  return p;
}

std::string to_string(const DrawnParameters& p) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "gain %.3f/%.3f/%.3f tau %.3f/%.3f/%.3f s latency %.3f s yaw %.1f deg "
                "wind %.3f+%.3f m/s noise %.2f mm",
                p.gain[0], p.gain[1], p.gain[2], p.tau[0], p.tau[1], p.tau[2], p.latency_s,
                p.yaw_offset_deg, p.wind_steady_max_mps, p.wind_gust_max_mps, p.mocap_noise_m * 1e3);
  return buf;
}

}  // namespace tubewatch
