#pragma once
// Path CSV: the header `x,y,z` then one way point a row (metres), from start to
// goal. Also the tree CSV of `tubewatch plan --tree`: `x0,y0,z0,x1,y1,z1`, one
// edge (parent -> child) a row.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "tubewatch/geometry/vec3.hpp"

namespace tubewatch {

/// Reads a path CSV. Throws InputError with the file, the line and the field on
/// a missing or wrong header, a wrong column count, a non-number, a non-finite
/// value or a way point beyond +/-10 km (core/bad_input.hpp), and on an empty
/// path. A message quotes at most 60 characters of the offending text,
/// non-printable bytes escaped.
std::vector<Vec3> read_path_csv(const std::filesystem::path& file);

/// Reads a path CSV from a stream; `source_name` is the file named in error
/// messages. Throws InputError like the file version.
std::vector<Vec3> read_path_csv(std::istream& in, const std::string& source_name);

/// Writes `path` as a path CSV (shortest round-trip numbers). Throws InputError
/// when the file cannot be written.
void write_path_csv(const std::filesystem::path& file, const std::vector<Vec3>& path);

/// Writes a tree as edges: nodes[parents[i]] -> nodes[i] for every i with a
/// parent (>= 0). Throws InputError when the file cannot be written.
void write_tree_csv(const std::filesystem::path& file, const std::vector<Vec3>& nodes,
                    const std::vector<int>& parents);

}  // namespace tubewatch
