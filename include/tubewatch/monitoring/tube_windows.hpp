#pragma once
// Where tubes start and end along a log (the authors' windows, monitor.hpp):
// a tube started at sample s ends at the first sample at or after t_s + h (or
// after round(h * nominal_rate_hz) samples in that replay variant), or at the
// log's last sample (then it is truncated); the restart chain starts each
// tube where the previous one ended; a stride K > 0 adds a start at every
// K-th sample. Exact integer and double comparisons, no guarantee involved.
#include <cstddef>
#include <vector>

#include "tubewatch/io/flight_log.hpp"
#include "tubewatch/monitoring/monitor.hpp"

namespace tubewatch {

/// The sample that ends a tube started at s (s < N - 1); sets *truncated.
std::size_t tube_end(const FlightLog& log, std::size_t s, double horizon_s, const ReplayVariant& variant,
                     bool* truncated);

/// The start samples, ascending: the restart chain from 0 and every stride-th sample.
std::vector<std::size_t> tube_starts(const FlightLog& log, double horizon_s, const MonitorSettings& settings);
/// The same after a warm-up: the chain starts at the first sample with
/// t >= t_0 + warm_up_s, and the stride's starts before it are left out.
std::vector<std::size_t> tube_starts(const FlightLog& log, double horizon_s, const MonitorSettings& settings,
                                     double warm_up_s);

}  // namespace tubewatch
