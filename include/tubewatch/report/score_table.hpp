#pragma once
// The score table as plain text, one line per horizon (and mode): the paper's
// eq. 7 scores, the collision verdict, the tube sharpness, and optionally the
// paper's published values beside them. Shared by `tubewatch monitor` and
// `tubewatch demo` so both print the same table.
#include <limits>
#include <string>
#include <vector>

#include "tubewatch/monitoring/monitor.hpp"

namespace tubewatch {

/// The table for `horizons`. With `paper_columns`, a row whose horizon is one of
/// the paper's (1, 3, 12, 15 s) also shows the paper's c_cap, c_sub and collision.
/// Ends with a newline; a line per possible collision follows the table.
std::string format_score_table(const std::vector<HorizonResult>& horizons, bool paper_columns);

/// What a score or width without a number reads, the one rule of the terminal
/// table and the HTML report: "-" when undefined (NaN: nothing was compared),
/// "unbounded" when infinite; nullptr for a finite value (format it).
inline const char* missing_score_text(double v) noexcept {
  if (v != v) return "-";
  if (v == std::numeric_limits<double>::infinity() || v == -std::numeric_limits<double>::infinity()) return "unbounded";
  return nullptr;
}

}  // namespace tubewatch
