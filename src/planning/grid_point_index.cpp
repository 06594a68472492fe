// The planners' uniform grid of vertices (method and exactness argument in
// grid_point_index.hpp).
#include "tubewatch/planning/grid_point_index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tubewatch/core/error.hpp"

namespace tubewatch {
namespace {

// The squared distance as PointIndex computes it (sum of squared differences in
// axis order).
inline double dist2(const Vec3& a, const Vec3& b) noexcept {
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

GridPointIndex::GridPointIndex(const AlignedBox& bounds, double cell, std::size_t capacity_hint,
                               std::size_t linear_batch)
    : origin_(bounds.min), batch_(linear_batch) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(bounds.min[a]) || !std::isfinite(bounds.max[a]) || bounds.min[a] > bounds.max[a]) {
      throw SettingError("GridPointIndex: the bounds must be a finite, non-empty box");
    }
  }
  if (!(cell > 0.0) || !std::isfinite(cell)) throw SettingError("GridPointIndex: the cell must be > 0");
  if (linear_batch == 0) throw SettingError("GridPointIndex: linear_batch must be >= 1");
  for (;;) {
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) {
      const double n = std::max(1.0, std::ceil((bounds.max[a] - bounds.min[a]) / cell));
      cells *= n;
      n_[a] = n < 1e9 ? static_cast<int>(n) : 1000000000;
    }
    if (cells <= static_cast<double>(kMaxCells)) break;
    cell *= 2.0;
  }
  cell_ = cell;
  inv_cell_ = 1.0 / cell;
  pts_.reserve(capacity_hint);
  next_.reserve(capacity_hint);
}

int GridPointIndex::cell_of(double x, int axis) const noexcept {
  // Monotone in x (a rounded subtraction and product by a positive constant,
  // then floor), the property the radius query relies on.
  const double t = (x - origin_[axis]) * inv_cell_;
  if (!(t >= 0.0)) return 0;  // below the grid, or NaN
  if (t >= static_cast<double>(n_[axis])) return n_[axis] - 1;
  return static_cast<int>(t);
}

void GridPointIndex::file(std::uint32_t i) {
  const Vec3& p = pts_[i];
  const std::size_t c = cell_index(cell_of(p.x, 0), cell_of(p.y, 1), cell_of(p.z, 2));
  next_[i] = head_[c];
  head_[c] = i;
}

std::size_t GridPointIndex::add(Vec3 p) {
  const std::size_t i = pts_.size();
  pts_.push_back(p);
  next_.push_back(kNone);
  if (gridded_) {
    file(static_cast<std::uint32_t>(i));
  } else if (pts_.size() > batch_) {
    // Past the linear batch: the grid is made once and every point filed.
    gridded_ = true;
    head_.assign(static_cast<std::size_t>(n_[0]) * static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(n_[2]),
                 kNone);
    for (std::size_t k = 0; k < pts_.size(); ++k) file(static_cast<std::uint32_t>(k));
  }
  return i;
}

void GridPointIndex::scan_cell(std::size_t c, Vec3 q, std::uint32_t& best, double& best_d2) const noexcept {
  for (std::uint32_t i = head_[c]; i != kNone; i = next_[i]) {
    const double d = dist2(pts_[i], q);
    if (d < best_d2) {
      best_d2 = d;
      best = i;
    }
  }
}

std::size_t GridPointIndex::nearest(Vec3 q) const {
  std::uint32_t best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  if (!gridded_) {
    for (std::size_t i = 0; i < pts_.size(); ++i) {
      const double d = dist2(pts_[i], q);
      if (d < best_d2) {
        best_d2 = d;
        best = static_cast<std::uint32_t>(i);
      }
    }
    return best;
  }
  const int c[3] = {cell_of(q.x, 0), cell_of(q.y, 1), cell_of(q.z, 2)};
  for (int s = 0;; ++s) {
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max(c[a] - s, 0);
      hi[a] = std::min(c[a] + s, n_[a] - 1);
    }
    // The cells at Chebyshev distance s from c (the shell), within the grid.
    for (int iz = lo[2]; iz <= hi[2]; ++iz) {
      const bool z_face = iz == c[2] - s || iz == c[2] + s;
      for (int iy = lo[1]; iy <= hi[1]; ++iy) {
        if (z_face || iy == c[1] - s || iy == c[1] + s) {
          for (int ix = lo[0]; ix <= hi[0]; ++ix) scan_cell(cell_index(ix, iy, iz), q, best, best_d2);
        } else {
          if (c[0] - s >= 0) scan_cell(cell_index(c[0] - s, iy, iz), q, best, best_d2);
          if (s > 0 && c[0] + s < n_[0]) scan_cell(cell_index(c[0] + s, iy, iz), q, best, best_d2);
        }
      }
    }
    // Every point not yet seen is filed outside the block [lo, hi]: at least
    // `bound` from q on some axis where the block does not reach the grid's edge.
    double bound = std::numeric_limits<double>::infinity();
    bool covered = true;
    for (int a = 0; a < 3; ++a) {
      if (lo[a] > 0) {
        covered = false;
        bound = std::min(bound, q[a] - (origin_[a] + lo[a] * cell_));
      }
      if (hi[a] < n_[a] - 1) {
        covered = false;
        bound = std::min(bound, origin_[a] + (hi[a] + 1) * cell_ - q[a]);
      }
    }
    if (covered) break;
    bound -= 1e-9 * cell_;
    if (bound > 0.0 && best_d2 <= bound * bound) break;
  }
  return best;
}

void GridPointIndex::within(Vec3 q, double r, std::vector<std::pair<std::size_t, double>>& out) const {
  out.clear();
  if (!(r > 0)) return;
  const double r2 = r * r;
  if (!gridded_) {
    for (std::size_t i = 0; i < pts_.size(); ++i) {
      const double d = dist2(pts_[i], q);
      if (d < r2) out.emplace_back(i, d);
    }
    return;
  }
  // Widened by 1e-9 cell so that the rounded q -+ r cannot cut off a point
  // within r by an ulp across a cell boundary; cell_of is monotone, so every
  // point within r is filed between these cells.
  const double w = r + 1e-9 * cell_;
  const int lo[3] = {cell_of(q.x - w, 0), cell_of(q.y - w, 1), cell_of(q.z - w, 2)};
  const int hi[3] = {cell_of(q.x + w, 0), cell_of(q.y + w, 1), cell_of(q.z + w, 2)};
  for (int iz = lo[2]; iz <= hi[2]; ++iz) {
    for (int iy = lo[1]; iy <= hi[1]; ++iy) {
      for (int ix = lo[0]; ix <= hi[0]; ++ix) {
        for (std::uint32_t i = head_[cell_index(ix, iy, iz)]; i != kNone; i = next_[i]) {
          const double d = dist2(pts_[i], q);
          if (d < r2) out.emplace_back(i, d);
        }
      }
    }
  }
}

}  // namespace tubewatch
