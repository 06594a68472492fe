#pragma once
// PointIndex: points for nearest and radius queries in any space (no bounds
// needed). The planners use GridPointIndex (grid_point_index.hpp), twice as fast
// in their bounded arena; this one stays as the library baseline it is measured
// against (BM_PointIndex beside BM_GridPointIndex). The bulk is
// an incremental k-d tree (nanoflann's KDTreeSingleIndexDynamicAdaptor: a
// logarithmic family of static trees of sizes 2^k, so an insertion costs
// amortised O(log^2 n) and a query O(log^2 n)); the newest points, at most
// `linear_batch` of them, wait in a flat buffer that each query scans, and join
// the k-d tree together once the buffer is full (one rebuild per batch instead
// of one per point). A linear scan therefore only ever covers a bounded batch:
// for n <= linear_batch it is the whole index (a tree over a few hundred points
// costs more to maintain and to descend than it saves), beyond that the k-d
// tree holds all but the last < linear_batch points. The crossover is measured
// by `tubewatch_bench --benchmark_filter=PointIndex` (bench/bench_planning.cpp).
// Distances are exact Euclidean distances squared (rounded to nearest, the same
// formula in the buffer and in the tree).
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "tubewatch/geometry/vec3.hpp"

namespace tubewatch {

class PointIndex {
 public:
  /// Default size of the linear batch (points scanned without the tree): 128,
  /// the fastest of 1, 32, 128, 512 and "all" at 1k, 5k and 20k points in
  /// BM_PointIndex (bench/bench_planning.cpp: the planners' mix of one nearest
  /// query, one radius query and one insertion). At 1k points it takes 0.45x the
  /// CPU time of batch 1 (every point in the tree at once) and 0.57x that of a
  /// pure linear scan; at 20k, 0.81x and 0.15x.
  static constexpr std::size_t kDefaultLinearBatch = 128;

  /// `capacity_hint`: the expected number of points (sizes the tree family).
  /// `linear_batch`: the most points kept out of the k-d tree (>= 1; 1 means
  /// every point goes into the tree at once).
  explicit PointIndex(std::size_t capacity_hint = 1 << 20, std::size_t linear_batch = kDefaultLinearBatch);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  /// Adds p; its index is the number of points added before it.
  std::size_t add(Vec3 p);
  std::size_t size() const noexcept;
  const Vec3& point(std::size_t i) const noexcept;

  /// Index of a point nearest to q (ties: any); requires size() > 0.
  std::size_t nearest(Vec3 q) const;
  /// Indices of every point p with |p - q|^2 < r^2 (strict), into `out`
  /// (cleared), with their squared distances, in no particular order.
  void within(Vec3 q, double r, std::vector<std::pair<std::size_t, double>>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tubewatch
