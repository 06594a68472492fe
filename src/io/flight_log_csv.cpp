// Flight log CSV reader and writer (formats in flight_log_csv.hpp).
#include "tubewatch/io/flight_log_csv.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <iterator>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>
#include <string_view>
#include <system_error>
#include <vector>

#include "tubewatch/core/bad_input.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/core/atomic_file.hpp"
#include "tubewatch/io/px4_flight_log.hpp"
#include "tubewatch/io/ulog.hpp"

namespace tubewatch {
namespace {

// Column roles, in the tubewatch CSV's canonical order.
enum Column : int {
  kT, kX, kY, kZ, kUx, kUy, kUz, kWx, kWy, kWz, kWpIndex, kTrueX, kTrueY, kTrueZ, kColumnCount
};
constexpr std::array<std::string_view, kColumnCount> kColumnNames = {
    "t", "x", "y", "z", "ux", "uy", "uz", "wx", "wy", "wz", "wp_index", "true_x", "true_y", "true_z"};
// The authors' headerless order: ux,uy,uz,x,y,z,wx,wy,wz,wp_index,t.
constexpr std::array<int, 11> kAuthorsOrder = {kUx, kUy, kUz, kX, kY, kZ, kWx, kWy, kWz, kWpIndex, kT};

// The physical range of a column (bad_input.hpp) and what it is called in a message.
struct Range {
  double limit;
  const char* what;
};
Range range_of(int role) {
  switch (role) {
    case kT: return {kMaxAbsTime, "a time beyond +/-1e7 s"};
    case kUx: case kUy: case kUz: return {kMaxAbsCommand, "a command beyond +/-100"};
    case kWx: case kWy: case kWz: return {kMaxAbsPosition, "a way point beyond +/-10 km (1e4 m)"};
    case kWpIndex: return {std::numeric_limits<double>::infinity(), ""};  // checked as an int below
    default: return {kMaxAbsPosition, "a position beyond +/-10 km (1e4 m)"};
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos
                                                                           : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

// A whole field as a double, or nothing (empty, trailing garbage, out of range).
std::optional<double> parse_number(std::string_view f) {
  if (f.empty()) return std::nullopt;
  // from_chars does not accept a leading '+'; a CSV written by other tools may have one.
  if (f.front() == '+') f.remove_prefix(1);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (ec != std::errc() || ptr != f.data() + f.size()) return std::nullopt;
  return v;
}

bool is_blank(std::string_view line) { return trim(line).empty(); }

class Reader {
 public:
  Reader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}

  FlightLog read() {
    FlightLog log;
    log.source = source_;
    std::string line;
    bool first = true;
    while (std::getline(in_, line)) {
      ++line_no_;
      // A UTF-8 byte order mark (spreadsheet exports) before the first line.
      if (line_no_ == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
      if (is_blank(line)) continue;
      const std::vector<std::string_view> fields = split(line);
      if (first) {
        first = false;
        if (looks_like_header(fields)) {
          parse_header(fields);
          log.format = LogFormat::kTubewatchCsv;
          continue;
        }
        set_authors_layout(fields);
        log.format = LogFormat::kAuthorsCommandTxt;
      }
      log.samples.push_back(parse_row(fields));
    }
    if (in_.bad()) fail("", "read error");
    if (log.samples.empty()) {
      fail("", first ? "empty flight log (no header, no data row)" : "flight log has no data row");
    }
    return log;
  }

 private:
  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw InputError({source_, line_no_, field}, message);
  }

  // A header has at least one field that is not a number.
  static bool looks_like_header(const std::vector<std::string_view>& fields) {
    for (auto f : fields) {
      if (!f.empty() && !parse_number(f)) return true;
    }
    return false;
  }

  void parse_header(const std::vector<std::string_view>& fields) {
    layout_.clear();
    std::array<bool, kColumnCount> seen{};
    for (auto f : fields) {
      int role = -1;
      for (int c = 0; c < kColumnCount; ++c) {
        if (kColumnNames[static_cast<std::size_t>(c)] == f) role = c;
      }
      // The field is the column's name as written, escaped and cut (bad_input.hpp):
      // a file of random bytes reads as a header of unknown columns.
      if (role < 0) {
        fail(escape_text(f), "unknown column (expected t,x,y,z,ux,uy,uz,wx,wy,wz,wp_index"
                             "[,true_x,true_y,true_z])");
      }
      if (seen[static_cast<std::size_t>(role)]) fail(escape_text(f), "column appears twice");
      seen[static_cast<std::size_t>(role)] = true;
      layout_.push_back(role);
    }
    for (int c = 0; c < kTrueX; ++c) {
      if (!seen[static_cast<std::size_t>(c)]) {
        fail(std::string(kColumnNames[static_cast<std::size_t>(c)]), "missing column in the header");
      }
    }
    const int truth = int(seen[kTrueX]) + int(seen[kTrueY]) + int(seen[kTrueZ]);
    if (truth != 0 && truth != 3) {
      fail("true_x,true_y,true_z", "the truth columns must come all three or not at all");
    }
    has_truth_ = truth == 3;
  }

  void set_authors_layout(const std::vector<std::string_view>& fields) {
    if (fields.size() != kAuthorsOrder.size()) {
      fail("", "first line is neither a header nor a row of the authors' 11-column format (" +
                   std::to_string(fields.size()) + " numeric columns)");
    }
    layout_.assign(kAuthorsOrder.begin(), kAuthorsOrder.end());
    has_truth_ = false;
  }

  FlightSample parse_row(const std::vector<std::string_view>& fields) {
    if (fields.size() != layout_.size()) {
      fail("", "expected " + std::to_string(layout_.size()) + " columns, found " +
                   std::to_string(fields.size()));
    }
    std::array<double, kColumnCount> v{};
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const int role = layout_[i];
      const std::string name(kColumnNames[static_cast<std::size_t>(role)]);
      const std::optional<double> x = parse_number(fields[i]);
      if (!x) fail(name, "not a number: " + quote_text(fields[i]));
      if (!std::isfinite(*x)) fail(name, "not a finite number: " + quote_text(fields[i]));
      const Range r = range_of(role);
      if (!(std::fabs(*x) <= r.limit)) fail(name, quote_text(fields[i]) + " is " + r.what);
      v[static_cast<std::size_t>(role)] = *x;
    }
    FlightSample s;
    s.t = v[kT];
    s.position = {v[kX], v[kY], v[kZ]};
    s.command = {v[kUx], v[kUy], v[kUz]};
    s.waypoint = {v[kWx], v[kWy], v[kWz]};
    const double wp = v[kWpIndex];
    if (wp != std::floor(wp) || std::fabs(wp) > double(std::numeric_limits<int>::max())) {
      fail("wp_index", "not an integer way point index");
    }
    s.waypoint_index = static_cast<int>(wp);
    if (has_truth_) s.truth = Vec3{v[kTrueX], v[kTrueY], v[kTrueZ]};
    if (have_last_t_ && !(s.t > last_t_)) {
      std::ostringstream m;
      m.precision(17);
      m << "time " << s.t << (s.t == last_t_ ? " repeats" : " goes backwards from ") ;
      if (s.t != last_t_) m << last_t_;
      m << " (times must be strictly increasing)";
      fail("t", m.str());
    }
    last_t_ = s.t;
    have_last_t_ = true;
    return s;
  }

  std::istream& in_;
  std::string source_;
  std::size_t line_no_ = 0;
  std::vector<int> layout_;  // role of each column of a row
  bool has_truth_ = false;
  bool have_last_t_ = false;
  double last_t_ = 0.0;
};

// Shortest representation that reads back to the same double (std::to_chars).
void put(std::string& out, double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
}

void check_writable(const FlightLog& log, LogFormat format) {
  const bool truth = !log.samples.empty() && log.samples.front().truth.has_value();
  for (std::size_t i = 0; i < log.samples.size(); ++i) {
    const FlightSample& s = log.samples[i];
    const std::string where = "sample " + std::to_string(i) + ": ";
    const Vec3 vs[] = {s.position, s.command, s.waypoint};
    bool finite = std::isfinite(s.t);
    for (const Vec3& v : vs) finite = finite && std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    if (s.truth) finite = finite && std::isfinite(s.truth->x) && std::isfinite(s.truth->y) && std::isfinite(s.truth->z);
    if (!finite) throw SettingError(where + "a value is not finite; refusing to write the flight log");
    if (i > 0 && !(s.t > log.samples[i - 1].t)) {
      throw SettingError(where + "time is not strictly increasing; refusing to write the flight log");
    }
    if (format == LogFormat::kTubewatchCsv && s.truth.has_value() != truth) {
      throw SettingError(where + "some samples have a true position and others not");
    }
  }
}

}  // namespace

FlightLog read_flight_log(std::istream& in, const std::string& source_name) {
  return Reader(in, source_name).read();
}

FlightLog read_flight_log(const std::filesystem::path& file) { return read_flight_log(file, nullptr); }

FlightLog read_flight_log(const std::filesystem::path& file, Px4Conversion* px4_report) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file.string(), 0, ""}, "cannot open the flight log");
  // Read whole (a pipe such as /dev/stdin cannot be rewound after a look at its
  // first bytes); a PX4 ULog file (its magic bytes) goes to the ULog reader
  // (px4_flight_log.hpp), anything else to the CSV reader.
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError({file.string(), 0, ""}, "read error");
  const std::vector<std::uint8_t> head(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(text.size(), 7)));
  if (is_ulog(head)) {
    return px4_flight_log(parse_ulog(std::vector<std::uint8_t>(text.begin(), text.end()), file.string()), px4_report);
  }
  std::istringstream csv(std::move(text));
  return read_flight_log(csv, file.string());
}

void write_flight_log(std::ostream& out, const FlightLog& log, LogFormat format) {
  check_writable(log, format);
  const bool truth = !log.samples.empty() && log.samples.front().truth.has_value() &&
                     format == LogFormat::kTubewatchCsv;
  std::string text;
  text.reserve(log.samples.size() * 160 + 100);
  if (format == LogFormat::kTubewatchCsv) {
    text += "t,x,y,z,ux,uy,uz,wx,wy,wz,wp_index";
    if (truth) text += ",true_x,true_y,true_z";
    text += '\n';
  }
  for (const FlightSample& s : log.samples) {
    std::array<double, kColumnCount> v{};
    v[kT] = s.t;
    for (int a = 0; a < 3; ++a) {
      v[static_cast<std::size_t>(kX + a)] = s.position[a];
      v[static_cast<std::size_t>(kUx + a)] = s.command[a];
      v[static_cast<std::size_t>(kWx + a)] = s.waypoint[a];
      if (truth) v[static_cast<std::size_t>(kTrueX + a)] = (*s.truth)[a];
    }
    v[kWpIndex] = s.waypoint_index;
    if (format == LogFormat::kTubewatchCsv) {
      const int n = truth ? kColumnCount : kTrueX;
      for (int c = 0; c < n; ++c) {
        if (c > 0) text += ',';
        if (c == kWpIndex) text += std::to_string(s.waypoint_index);
        else put(text, v[static_cast<std::size_t>(c)]);
      }
    } else {
      for (std::size_t i = 0; i < kAuthorsOrder.size(); ++i) {
        if (i > 0) text += ',';
        const int c = kAuthorsOrder[i];
        if (c == kWpIndex) text += std::to_string(s.waypoint_index);
        else put(text, v[static_cast<std::size_t>(c)]);
      }
    }
    text += '\n';
  }
  out << text;
  out.flush();
  if (!out) throw Error("write error while writing the flight log");
}

void write_flight_log(const std::filesystem::path& file, const FlightLog& log, LogFormat format) {
  write_file_atomically(file, [&](std::ostream& out) { write_flight_log(out, log, format); });
}

}  // namespace tubewatch
