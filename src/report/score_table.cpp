#include "tubewatch/report/score_table.hpp"

#include <cmath>
#include <iomanip>
#include <string>
#include <sstream>

#include "tubewatch/monitoring/paper_reference.hpp"

namespace tubewatch {
namespace {
const char* yes_no(bool b) { return b ? "Yes" : "No"; }

// One table cell: 3 decimals, "-" for a score that is undefined (no comparison),
// "unbounded" for a width without a finite bound, and 3 significant digits from
// 10^5 on (a diverged tube's 10^12 m ran into the next column and read as one
// number). Never a NaN or an inf on the terminal.
std::string cell(double x) {
  if (const char* missing = missing_score_text(x)) return missing;
  std::ostringstream o;
  if (std::fabs(x) >= 1e5) {
    o << std::setprecision(3) << std::scientific << x;
  } else {
    o << std::fixed << std::setprecision(3) << x;
  }
  return o.str();
}
}  // namespace

std::string format_score_table(const std::vector<HorizonResult>& horizons, bool paper_columns) {
  std::ostringstream os;
  os << std::left << std::setw(9) << "horizon" << std::setw(13) << "mode" << std::setw(7) << "tubes"
     << std::setw(8) << "compar." << std::setw(8) << "c_cap" << std::setw(8) << "c_sub" << std::setw(11)
     << "collision" << std::setw(10) << "first_t" << std::setw(9) << "depth" << std::setw(9) << "mean_w"
     << std::setw(9) << "max_w";
  if (paper_columns) os << "| paper: c_cap c_sub collision";
  os << '\n' << std::fixed;
  for (const HorizonResult& h : horizons) {
    std::ostringstream hz;
    hz << std::setprecision(3) << std::defaultfloat << h.horizon_s << " s";
    os << std::setw(9) << hz.str() << std::setw(13) << to_string(h.mode) << std::setw(7) << h.tubes.size()
       << std::setw(8) << h.scores.comparisons << std::setprecision(3) << std::setw(8) << cell(h.scores.c_cap)
       << std::setw(8) << cell(h.scores.c_sub) << std::setw(11) << yes_no(h.collision);
    if (h.collision) {
      os << std::setw(10) << cell(h.first_collision_t) << std::setw(9) << cell(h.max_depth_m);
    } else {
      os << std::setw(10) << "-" << std::setw(9) << "-";
    }
    os << std::setw(9) << cell(h.scores.mean_width_m) << ' ' << std::setw(8) << cell(h.scores.max_width_m);
    if (paper_columns) {
      if (const auto p = paper_table_column(h.horizon_s)) {
        os << "|        " << std::setw(6) << p->c_cap << std::setw(6) << p->c_sub << yes_no(p->collision);
      }
    }
    os << '\n';
  }
  for (const HorizonResult& h : horizons) {
    if (h.collision) {
      os << "collision possible (" << to_string(h.mode) << ", " << std::defaultfloat << h.horizon_s
         << " s horizon): obstacle '" << h.first_collision_obstacle << "' from t >= " << std::fixed
         << std::setprecision(3) << h.first_collision_t << " s\n";
    }
  }
  return os.str();
}

}  // namespace tubewatch
