#include "neighbour_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aom::perception {

namespace {

constexpr std::size_t kMaxCells = std::size_t(1) << 24;

/// The bounding box of the points: min corner and extent.
std::pair<Eigen::Vector3f, Eigen::Vector3f> boundsOf(const std::vector<Eigen::Vector3f>& points) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (const Eigen::Vector3f& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (points.empty()) lo = hi = Eigen::Vector3f::Zero();
  return {lo, hi - lo};
}

/// FLANN's L2_Simple for three floats, in its order of operations.
float squaredDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  float result = dx * dx;
  result += dy * dy;
  result += dz * dz;
  return result;
}

}  // namespace

NeighbourGrid::NeighbourGrid(const std::vector<Eigen::Vector3f>& points, float cell) : cell_(cell) {
  const auto [lo, extent] = boundsOf(points);
  origin_ = lo;
  for (;;) {
    dims_ = (extent / cell_).array().floor().cast<int>() + 1;
    if (std::size_t(dims_.x()) * std::size_t(dims_.y()) * std::size_t(dims_.z()) <= kMaxCells) break;
    cell_ *= 2.0f;  // a far outlier stretches the box: coarser cells, same answers
  }
  const std::size_t cells = std::size_t(dims_.x()) * std::size_t(dims_.y()) * std::size_t(dims_.z());
  std::vector<std::uint32_t> cell_of(points.size());
  start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3i c = cellOf(points[i]);
    cell_of[i] = std::uint32_t(indexOf(c.x(), c.y(), c.z()));
    ++start_[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  std::vector<std::uint32_t> next(start_.begin(), start_.end() - 1);
  sorted_.resize(points.size());
  order_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint32_t k = next[cell_of[i]]++;
    sorted_[k] = points[i];
    order_[k] = std::uint32_t(i);
  }
}

float NeighbourGrid::cellFor(const std::vector<Eigen::Vector3f>& points, std::size_t count) {
  // The spacing from the share of a 64^3 grid the points occupy: a surface
  // of area A sampled every s fills A / c^2 cells of edge c with A / s^2 points.
  const auto [lo, extent] = boundsOf(points);
  const float coarse = std::max(extent.maxCoeff() / 64.0f, 1e-6f);
  const Eigen::Vector3i dims = (extent / coarse).array().floor().cast<int>() + 1;
  std::vector<bool> occupied(std::size_t(dims.x()) * std::size_t(dims.y()) * std::size_t(dims.z()), false);
  std::size_t filled = 0;
  for (const Eigen::Vector3f& p : points) {
    const Eigen::Vector3i c = ((p - lo) / coarse).array().floor().cast<int>().min(dims.array() - 1);
    const std::size_t i = (std::size_t(c.z()) * std::size_t(dims.y()) + std::size_t(c.y())) * std::size_t(dims.x()) +
                          std::size_t(c.x());
    if (!occupied[i]) occupied[i] = true, ++filled;
  }
  const float spacing = coarse * std::sqrt(float(filled) / float(std::max<std::size_t>(1, points.size())));
  // `count` points of a surface lie within s sqrt(count / pi); cells half
  // that wide keep them inside the 5 x 5 x 5 block around the query's cell,
  // which is 2.5 such widths across where a 3 x 3 x 3 block of cells as wide
  // is 3: fewer candidates for the same guarantee (aom-bench-model, outlier
  // removal; 7 x 7 x 7 blocks of thirds are no faster).
  return std::max(0.6f * spacing * std::sqrt(float(count) / float(M_PI)), 1e-6f);
}

Eigen::Vector3i NeighbourGrid::cellOf(const Eigen::Vector3f& p) const {
  const Eigen::Vector3i c = ((p - origin_) / cell_).array().floor().cast<int>();
  return c.cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones());
}

void NeighbourGrid::nearestSquared(const Eigen::Vector3f& query, std::size_t count, std::vector<float>& out,
                                   std::vector<float>& scratch) const {
  out.clear();
  count = std::min(count, sorted_.size());
  if (count == 0) return;
  const Eigen::Vector3i centre = cellOf(query);
  for (int reach = 2;; ++reach) {  // see cellFor
    const Eigen::Vector3i lo = (centre.array() - reach).max(0);
    const Eigen::Vector3i hi = (centre.array() + reach).min(dims_.array() - 1);
    scratch.clear();
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y) {
        const std::size_t first = indexOf(lo.x(), y, z), last = indexOf(hi.x(), y, z);
        for (std::uint32_t k = start_[first]; k < start_[last + 1]; ++k)
          scratch.push_back(squaredDistance(query, sorted_[k]));
      }
    // Points outside the block lie at least `clear` away; a side at the
    // grid's border has none beyond it.
    double clear = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (lo[a] > 0) clear = std::min(clear, double(query[a]) - (double(origin_[a]) + double(lo[a]) * cell_));
      if (hi[a] < dims_[a] - 1)
        clear = std::min(clear, double(origin_[a]) + double(hi[a] + 1) * cell_ - double(query[a]));
    }
    if (scratch.size() < count && std::isfinite(clear)) continue;
    std::nth_element(scratch.begin(), scratch.begin() + std::ptrdiff_t(count - 1), scratch.end());
    // 1 um covers the float rounding of the distances and of the cell a point fell in.
    const double safe = clear - 1e-6;
    if (std::isfinite(clear) && (safe <= 0.0 || double(scratch[count - 1]) > safe * safe)) continue;
    out.assign(scratch.begin(), scratch.begin() + std::ptrdiff_t(count));
    std::sort(out.begin(), out.end());
    return;
  }
}

std::size_t NeighbourGrid::countWithin(const Eigen::Vector3f& query, float radius) const {
  const Eigen::Vector3i lo = cellOf(query - Eigen::Vector3f::Constant(radius));
  const Eigen::Vector3i hi = cellOf(query + Eigen::Vector3f::Constant(radius));
  const float squared = radius * radius;
  std::size_t count = 0;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y) {
      const std::size_t first = indexOf(lo.x(), y, z), last = indexOf(hi.x(), y, z);
      for (std::uint32_t k = start_[first]; k < start_[last + 1]; ++k) count += squaredDistance(query, sorted_[k]) <= squared;
    }
  return count;
}

}  // namespace aom::perception
