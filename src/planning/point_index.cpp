#include "tubewatch/planning/point_index.hpp"

// GCC 12 reports a false -Wmaybe-uninitialized inside nanoflann's templates
// (root_bbox of an empty sub-tree, never read before buildIndex sets it) when
// they are instantiated here: silenced for this file only.
#pragma GCC diagnostic push
#if !defined(__clang__)  // a GCC warning only (clang warns of an unknown group)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <nanoflann.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>

#include "tubewatch/core/error.hpp"

namespace tubewatch {

namespace {
// nanoflann's dataset adaptor over the vertex vector.
struct Cloud {
  std::vector<Vec3> pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return pts[i][static_cast<int>(dim)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }  // let nanoflann compute it
};
using Metric = nanoflann::L2_Simple_Adaptor<double, Cloud, double, std::uint32_t>;
using Tree = nanoflann::KDTreeSingleIndexDynamicAdaptor<Metric, Cloud, 3, std::uint32_t>;

// The squared distance exactly as nanoflann's L2_Simple_Adaptor computes it
// (sum of squared differences in axis order), so that the buffer and the tree
// agree on every comparison with r^2.
inline double dist2(const Vec3& a, const Vec3& b) noexcept {
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

// Leaves of up to 16 points (nanoflann's default is 10): fewer levels to
// descend in these 3-D trees; BM_PointIndex measures the index as a whole with
// it, the leaf size alone was not tuned.
constexpr std::size_t kLeafSize = 16;
}  // namespace

struct PointIndex::Impl {
  Cloud cloud;
  std::size_t capacity;
  std::size_t batch;
  std::size_t indexed = 0;  // points [0, indexed) are in the tree, the rest in the buffer
  std::unique_ptr<Tree> tree;
  mutable std::vector<std::pair<std::uint32_t, double>> found;  // reused by within()

  Impl(std::size_t cap, std::size_t b) : capacity(std::max<std::size_t>(cap, 16)), batch(b) {}
  // nanoflann's dynamic index holds log2(capacity) + 1 sub-trees and cannot
  // grow past 2^that points: beyond the capacity, a new family four times as
  // large is built over the points already stored (amortised O(1) rebuilds);
  // its constructor indexes every point of the cloud.
  void rebuild() {
    tree = std::make_unique<Tree>(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize), capacity);
    indexed = cloud.pts.size();
  }
};

PointIndex::PointIndex(std::size_t capacity_hint, std::size_t linear_batch)
    : impl_(std::make_unique<Impl>(capacity_hint, linear_batch)) {
  if (linear_batch == 0) throw SettingError("PointIndex: linear_batch must be >= 1");
}
PointIndex::~PointIndex() = default;

std::size_t PointIndex::add(Vec3 p) {
  Impl& m = *impl_;
  const std::size_t i = m.cloud.pts.size();
  m.cloud.pts.push_back(p);
  if (i + 1 - m.indexed >= m.batch) {
    // The buffer is full: the whole batch joins the k-d tree.
    if (!m.tree || i + 1 >= m.capacity) {
      while (i + 1 >= m.capacity) m.capacity *= 4;
      m.rebuild();
    } else {
      m.tree->addPoints(static_cast<std::uint32_t>(m.indexed), static_cast<std::uint32_t>(i));
      m.indexed = i + 1;
    }
  }
  return i;
}

std::size_t PointIndex::size() const noexcept { return impl_->cloud.pts.size(); }
const Vec3& PointIndex::point(std::size_t i) const noexcept { return impl_->cloud.pts[i]; }

std::size_t PointIndex::nearest(Vec3 q) const {
  const Impl& m = *impl_;
  const std::vector<Vec3>& pts = m.cloud.pts;
  std::uint32_t idx = 0;
  double d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = m.indexed; i < pts.size(); ++i) {
    const double d = dist2(pts[i], q);
    if (d < d2) {
      d2 = d;
      idx = static_cast<std::uint32_t>(i);
    }
  }
  if (m.indexed > 0) {
    // The buffer's best seeds the search: the tree prunes every branch farther
    // than it and only replaces it by a strictly nearer point.
    const double buffer_d2 = d2;
    const std::uint32_t buffer_idx = idx;
    nanoflann::KNNResultSet<double, std::uint32_t> rs(1);
    rs.init(&idx, &d2);  // sets d2 to the largest double
    if (m.indexed < pts.size()) rs.addPoint(buffer_d2, buffer_idx);  // finite: the buffer is not empty
    const double qq[3] = {q.x, q.y, q.z};
    m.tree->findNeighbors(rs, qq, nanoflann::SearchParams());
  }
  return idx;
}

void PointIndex::within(Vec3 q, double r, std::vector<std::pair<std::size_t, double>>& out) const {
  out.clear();
  if (!(r > 0)) return;
  const Impl& m = *impl_;
  const std::vector<Vec3>& pts = m.cloud.pts;
  // nanoflann's L2_Simple metric is the squared distance: the radius is r^2.
  const double r2 = r * r;
  if (m.indexed > 0) {
    nanoflann::RadiusResultSet<double, std::uint32_t> rs(r2, m.found);
    const double qq[3] = {q.x, q.y, q.z};
    m.tree->findNeighbors(rs, qq, nanoflann::SearchParams(32, 0.0f, false));
    for (const auto& f : m.found) out.emplace_back(f.first, f.second);
  }
  for (std::size_t i = m.indexed; i < pts.size(); ++i) {
    const double d = dist2(pts[i], q);
    if (d < r2) out.emplace_back(i, d);
  }
}

}  // namespace tubewatch

#pragma GCC diagnostic pop
