// MonitoredTube windows along a log (tube_windows.hpp).
#include "tubewatch/monitoring/tube_windows.hpp"

#include <algorithm>
#include <cmath>

namespace tubewatch {

std::size_t tube_end(const FlightLog& log, std::size_t s, double h, const ReplayVariant& v,
                     bool* truncated) {
  const std::size_t n = log.samples.size();
  *truncated = false;
  if (v.nominal_rate_hz > 0.0) {
    const auto count = static_cast<std::size_t>(std::llround(std::max(1.0, h * v.nominal_rate_hz)));
    if (s + count <= n - 1) return s + count;
    *truncated = true;
    return n - 1;
  }
  const double t_s = log.samples[s].t;
  for (std::size_t j = s + 1; j < n; ++j) {
    if (log.samples[j].t - t_s >= h) return j;
  }
  *truncated = true;
  return n - 1;
}

std::vector<std::size_t> tube_starts(const FlightLog& log, double horizon_s, const MonitorSettings& settings) {
  return tube_starts(log, horizon_s, settings, 0.0);
}

std::vector<std::size_t> tube_starts(const FlightLog& log, double horizon_s, const MonitorSettings& settings,
                                     double warm_up_s) {
  const std::size_t n = log.samples.size();
  std::size_t first = 0;
  if (warm_up_s > 0.0) {
    while (first < n && log.samples[first].t - log.samples.front().t < warm_up_s) ++first;
  }
  std::vector<char> start(n, 0);
  for (std::size_t s = first; s + 1 < n;) {
    start[s] = 1;
    bool truncated = false;
    const std::size_t e = tube_end(log, s, horizon_s, settings.variant, &truncated);
    if (truncated) break;
    s = e;
  }
  if (settings.stride > 0) {
    for (std::size_t s = 0; s + 1 < n; s += settings.stride) {
      if (s >= first) start[s] = 1;
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t s = 0; s + 1 < n; ++s) {
    if (start[s]) out.push_back(s);
  }
  return out;
}

}  // namespace tubewatch
