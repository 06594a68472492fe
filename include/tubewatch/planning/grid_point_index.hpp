#pragma once
// GridPointIndex: the planners' vertices in a uniform grid over the arena, for
// nearest and radius queries. Same interface and answers as PointIndex (the
// nanoflann k-d tree family it replaced in the planners).
//
// Why not nanoflann here: the planners' queries are one nearest query and one
// radius query of r <= step per iteration, in a bounded box, with a new point
// after each. nanoflann's dynamic adaptor keeps log2(n) static trees and
// searches each of them per query; a radius query there was 34 % of RRT*'s run
// time and the nearest query 14 % (perf, wall-gap, 20k iterations). A grid of
// cells of side `cell` (the step: the radius never exceeds it) answers a radius
// query from the 27 cells around the query and a nearest query from shells of
// cells around it, and an insertion is one link, with no rebuild.
// `tubewatch_bench --benchmark_filter=PointIndex` measures both on the planners'
// mix.
//
// Layout: a point is filed under the cell of its coordinates, clamped into the
// grid (points outside the box still work: clamping is monotone, so a point
// within r of q is filed between the cells of q - r and q + r on every axis);
// cells are singly linked lists through one array (head per cell, next per
// point): no allocation per point beyond the points' own arrays. While there
// are at most `linear_batch` points every query is a linear scan (cheaper than
// walking mostly empty cells).
//
// Exactness: a radius query checks every point of every cell that can hold a
// point within r (the argument above), with the same squared distance as
// PointIndex. A nearest query stops at shell s when the best squared distance
// found is at most the squared distance from q to the outside of the block of
// shells 0..s, computed from the cells' nominal bounds less a margin of 1e-9
// cell (a point filed by a rounded division may sit a few ulps outside its
// cell's nominal bounds): no point outside the block can be nearer.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "tubewatch/geometry/aligned_box.hpp"
#include "tubewatch/geometry/vec3.hpp"

namespace tubewatch {

class GridPointIndex {
 public:
  /// Points scanned without the grid while there are at most this many.
  static constexpr std::size_t kDefaultLinearBatch = 128;
  /// The most cells the grid holds; past it the cells are made larger.
  static constexpr std::size_t kMaxCells = std::size_t{1} << 22;

  /// `bounds`: the box the points are expected in (any point is accepted);
  /// `cell`: the side of a cell (> 0; the largest radius queried is the natural
  /// choice); `capacity_hint`: the expected number of points. Throws
  /// SettingError for a non-finite or empty box or a cell that is not > 0.
  GridPointIndex(const AlignedBox& bounds, double cell, std::size_t capacity_hint = 0,
                 std::size_t linear_batch = kDefaultLinearBatch);

  /// Adds p; its index is the number of points added before it.
  std::size_t add(Vec3 p);
  std::size_t size() const noexcept { return pts_.size(); }
  const Vec3& point(std::size_t i) const noexcept { return pts_[i]; }

  /// Index of a point nearest to q (ties: any); requires size() > 0.
  std::size_t nearest(Vec3 q) const;
  /// Indices of every point p with |p - q|^2 < r^2 (strict), into `out`
  /// (cleared), with their squared distances, in no particular order.
  void within(Vec3 q, double r, std::vector<std::pair<std::size_t, double>>& out) const;

 private:
  int cell_of(double x, int axis) const noexcept;
  std::size_t cell_index(int ix, int iy, int iz) const noexcept {
    return (static_cast<std::size_t>(iz) * static_cast<std::size_t>(n_[1]) + static_cast<std::size_t>(iy)) *
               static_cast<std::size_t>(n_[0]) +
           static_cast<std::size_t>(ix);
  }
  void file(std::uint32_t i);
  /// Visits the points of cell (ix, iy, iz), updating best / best_d2.
  void scan_cell(std::size_t c, Vec3 q, std::uint32_t& best, double& best_d2) const noexcept;

  static constexpr std::uint32_t kNone = 0xffffffffu;
  Vec3 origin_;
  double cell_ = 1.0, inv_cell_ = 1.0;
  int n_[3] = {1, 1, 1};
  std::size_t batch_;
  bool gridded_ = false;  // the points are filed in the grid (size() > batch_ once)
  std::vector<Vec3> pts_;
  std::vector<std::uint32_t> head_, next_;
};

}  // namespace tubewatch
