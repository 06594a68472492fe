// Path CSV (x,y,z) and tree CSV (x0,y0,z0,x1,y1,z1) files.
#include "tubewatch/io/path_csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <string>

#include "tubewatch/core/bad_input.hpp"
#include "tubewatch/core/error.hpp"
#include "tubewatch/core/atomic_file.hpp"

namespace tubewatch {
namespace {

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && (s[b] == ' ' || s[b] == '\t')) ++b;
  return s.substr(b);
}

std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

std::vector<Vec3> read_path_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError({file.string(), 0, ""}, "cannot open path file");
  return read_path_csv(in, file.string());
}

std::vector<Vec3> read_path_csv(std::istream& in, const std::string& name) {
  std::string line;
  std::size_t lineno = 0;
  bool header = false;
  std::vector<Vec3> path;
  const char* fields[3] = {"x", "y", "z"};
  while (std::getline(in, line)) {
    ++lineno;
    line = trim(line);
    if (line.empty()) continue;
    if (!header) {
      std::string h;
      for (char c : line) {
        if (c != ' ') h += c;
      }
      if (h != "x,y,z") throw InputError({name, lineno, "header"}, "expected the header 'x,y,z', got " + quote_text(line));
      header = true;
      continue;
    }
    std::vector<std::string> cells;
    for (std::size_t pos = 0;;) {
      const std::size_t comma = line.find(',', pos);
      cells.push_back(trim(line.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos)));
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    if (cells.size() < 3) {
      throw InputError({name, lineno, fields[cells.size()]}, "missing column: expected 3 columns x,y,z");
    }
    if (cells.size() > 3) {
      throw InputError({name, lineno, "column " + std::to_string(4)}, "expected 3 columns x,y,z, got " +
                                                                          std::to_string(cells.size()));
    }
    double v[3];
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string& cell = cells[k];
      const char* first = cell.data();
      const char* last = cell.data() + cell.size();
      if (first != last && *first == '+') ++first;
      const auto r = std::from_chars(first, last, v[k]);
      if (r.ec != std::errc() || r.ptr != last || first == last) {
        throw InputError({name, lineno, fields[k]}, "not a number: " + quote_text(cell));
      }
      if (!std::isfinite(v[k])) throw InputError({name, lineno, fields[k]}, "not a finite number: " + quote_text(cell));
      if (!(std::fabs(v[k]) <= kMaxAbsPosition)) {
        throw InputError({name, lineno, fields[k]},
                         quote_text(cell) + " is a way point beyond +/-10 km (1e4 m)");
      }
    }
    path.push_back({v[0], v[1], v[2]});
  }
  if (!header) throw InputError({name, lineno == 0 ? 1 : lineno, "header"}, "empty file: expected the header 'x,y,z'");
  if (path.empty()) throw InputError({name, lineno, "x"}, "the path has no way point");
  return path;
}

void write_path_csv(const std::filesystem::path& file, const std::vector<Vec3>& path) {
  write_file_atomically(file, [&](std::ostream& out) {
    out << "x,y,z\n";
    for (const Vec3& p : path) out << num(p.x) << ',' << num(p.y) << ',' << num(p.z) << '\n';
  });
}

void write_tree_csv(const std::filesystem::path& file, const std::vector<Vec3>& nodes,
                    const std::vector<int>& parents) {
  write_file_atomically(file, [&](std::ostream& out) {
    out << "x0,y0,z0,x1,y1,z1\n";
    for (std::size_t i = 0; i < nodes.size() && i < parents.size(); ++i) {
      if (parents[i] < 0) continue;
      const Vec3& a = nodes[static_cast<std::size_t>(parents[i])];
      const Vec3& b = nodes[i];
      out << num(a.x) << ',' << num(a.y) << ',' << num(a.z) << ',' << num(b.x) << ',' << num(b.y) << ','
          << num(b.z) << '\n';
    }
  });
}

}  // namespace tubewatch
