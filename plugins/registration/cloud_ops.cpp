#include "cloud_ops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace aom::registration {
namespace {

bool usableNormal(const Eigen::Vector3f& n) { return n.allFinite() && n.squaredNorm() > 1e-12f; }

using Scatter = Eigen::Matrix<float, 6, 1>;  // xx xy xz yy yz zz

constexpr std::uint64_t kEmptyKey = std::numeric_limits<std::uint64_t>::max();

/// Voxel coordinates packed into 63 bits (21 per axis, offset so that
/// negative coordinates stay positive): +-1 km at 1 mm voxels.
std::uint64_t packCell(const Eigen::Matrix<std::int32_t, 3, 1>& c) {
  constexpr std::int64_t kOffset = 1 << 20, kMask = (1 << 21) - 1;
  const auto axis = [&](std::int32_t v) { return std::uint64_t(std::clamp<std::int64_t>(v + kOffset, 0, kMask)); };
  return axis(c.x()) | (axis(c.y()) << 21) | (axis(c.z()) << 42);
}

Eigen::Matrix<std::int32_t, 3, 1> cellOf(const Eigen::Vector3f& p, float inverse_voxel) {
  return (p * inverse_voxel).array().floor().cast<std::int32_t>();
}

Scatter outer(const Eigen::Vector3f& d, float weight) {
  Scatter s;
  s << d.x() * d.x(), d.x() * d.y(), d.x() * d.z(), d.y() * d.y(), d.y() * d.z(), d.z() * d.z();
  return weight * s;
}

Eigen::Matrix3d toMatrix(const Scatter& s) {
  Eigen::Matrix3d m;
  m << s(0), s(1), s(2), s(1), s(3), s(4), s(2), s(4), s(5);
  return m;
}

}  // namespace

WorkCloud sanitize(const PointCloud& cloud) {
  WorkCloud out;
  out.xyz.reserve(cloud.size());
  out.origin.reserve(cloud.size());
  bool normals_ok = cloud.hasNormals();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.xyz[i].allFinite()) continue;
    out.xyz.push_back(cloud.xyz[i]);
    out.origin.push_back(std::int32_t(i));
    if (normals_ok && !usableNormal(cloud.normals[i])) normals_ok = false;
  }
  if (cloud.hasColors()) {
    out.color.reserve(out.size());
    for (const std::int32_t i : out.origin) {
      const Rgb& c = cloud.rgb[std::size_t(i)];
      out.color.emplace_back(c.r / 255.0f, c.g / 255.0f, c.b / 255.0f);
    }
  }
  if (normals_ok) {
    out.normals.reserve(out.size());
    for (const std::int32_t i : out.origin) out.normals.push_back(cloud.normals[std::size_t(i)].normalized());
  }
  return out;
}

// --- VoxelMap ---------------------------------------------------------------
// Open addressing with linear probing: std::unordered_map allocates a node
// per voxel, and inserting the keys of a 20 k-point frame (4 mm voxels) cost
// about as much as this whole level. Fibonacci hashing: the top bits of the product depend on every
// key bit (the low ones would ignore z, and a vertical face would probe long
// runs).

void VoxelMap::reset(std::size_t expected) {
  std::size_t capacity = 16;
  int bits = 4;
  for (; capacity < 2 * expected; capacity *= 2) ++bits;
  keys_.assign(capacity, kEmptyKey);
  slots_.resize(capacity);
  size_ = 0;
  shift_ = 64 - bits;
  mask_ = capacity - 1;
}

void VoxelMap::grow() {
  std::vector<std::uint64_t> keys;
  std::vector<std::int32_t> slots;
  keys.swap(keys_);
  slots.swap(slots_);
  reset(keys.size());  // twice the old capacity
  for (std::size_t i = 0; i < keys.size(); ++i)
    if (keys[i] != kEmptyKey) findOrInsert(keys[i], slots[i]);
}

std::int32_t VoxelMap::findOrInsert(std::uint64_t key, std::int32_t next_slot) {
  if (2 * (size_ + 1) > keys_.size()) grow();
  std::size_t i = std::size_t((key * 0x9E3779B97F4A7C15ull) >> shift_);
  while (keys_[i] != kEmptyKey) {
    if (keys_[i] == key) return slots_[i];
    i = (i + 1) & mask_;
  }
  keys_[i] = key;
  slots_[i] = next_slot;
  ++size_;
  return next_slot;
}

std::int32_t VoxelMap::find(std::uint64_t key) const {
  std::size_t i = std::size_t((key * 0x9E3779B97F4A7C15ull) >> shift_);
  while (keys_[i] != kEmptyKey) {
    if (keys_[i] == key) return slots_[i];
    i = (i + 1) & mask_;
  }
  return -1;
}

// --- VoxelLevel -------------------------------------------------------------

/// What a voxel is built from: an input point (count 1, no scatter) or a
/// voxel of a finer level.
struct VoxelLevel::Element {
  Eigen::Vector3f mean;
  Eigen::Vector3f color;   // mean colour (if any)
  Eigen::Vector3f normal;  // input normal or a finer voxel's (if any)
  Scatter scatter;
  std::int32_t count;
  std::int32_t origin;
};

void VoxelLevel::assign(const WorkCloud& cloud, float voxel) {
  // Elements are made on the fly, not copied into an array first.
  const auto element = [&](std::size_t i) {
    return Element{cloud.xyz[i], cloud.hasColor() ? cloud.color[i] : Eigen::Vector3f::Zero(),
                   cloud.hasNormals() ? cloud.normals[i] : Eigen::Vector3f::Zero(), Scatter::Zero(), 1, cloud.origin[i]};
  };
  build(cloud.size(), element, voxel, cloud.hasColor(), cloud.hasNormals());
}

void VoxelLevel::assign(const VoxelLevel& finer, float voxel) {
  const WorkCloud& f = finer.points_;
  const auto element = [&](std::size_t i) {
    return Element{f.xyz[i], f.hasColor() ? f.color[i] : Eigen::Vector3f::Zero(),
                   f.hasNormals() ? f.normals[i] : Eigen::Vector3f::Zero(), finer.scatter_[i], finer.count_[i], f.origin[i]};
  };
  build(f.size(), element, voxel, f.hasColor(), f.hasNormals());
}

template <class ElementAt>
void VoxelLevel::build(std::size_t count, const ElementAt& element, float voxel, bool colors, bool normals) {
  if (!(voxel > 0.0f)) throw std::invalid_argument("VoxelLevel: the voxel edge must be positive");
  voxel_ = voxel;
  const float inverse = 1.0f / voxel;
  map_.reset(count / 2);
  cell_.clear();
  count_.clear();
  for (auto* channel : {&points_.xyz, &points_.color, &points_.normals}) channel->clear();
  points_.origin.clear();
  // Running sums per voxel, relative to its first element (keeps float
  // precise); scratch kept per thread for the page-fault reason in the header.
  struct Sums {
    Eigen::Vector3f reference, first, color, normal;
    Scatter second;
  };
  thread_local std::vector<Sums> sums;
  thread_local std::vector<std::int32_t> slot_of;
  sums.clear();
  slot_of.resize(count);
  for (std::size_t e = 0; e < count; ++e) {
    const Element el = element(e);
    const Eigen::Matrix<std::int32_t, 3, 1> cell = cellOf(el.mean, inverse);
    const std::int32_t slot = map_.findOrInsert(packCell(cell), std::int32_t(cell_.size()));
    if (std::size_t(slot) == cell_.size()) {
      cell_.push_back(cell);
      count_.push_back(0);
      sums.push_back({el.mean, Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero(), Scatter::Zero()});
    }
    const std::size_t v = std::size_t(slot);
    slot_of[e] = slot;
    Sums& sum = sums[v];
    const Eigen::Vector3f d = el.mean - sum.reference;
    count_[v] += el.count;
    sum.first += float(el.count) * d;
    sum.second += el.scatter + outer(d, float(el.count));
    if (colors) sum.color += float(el.count) * el.color;
    // Normals have no sign that matters here; align each with the sum so far.
    if (normals) sum.normal += sum.normal.dot(el.normal) < 0.0f ? Eigen::Vector3f(-el.normal) : el.normal;
  }
  const std::size_t voxels = cell_.size();
  points_.xyz.resize(voxels);
  scatter_.resize(voxels);
  for (std::size_t v = 0; v < voxels; ++v) {
    const Eigen::Vector3f shift = sums[v].first / float(count_[v]);
    points_.xyz[v] = sums[v].reference + shift;
    scatter_[v] = sums[v].second - outer(shift, float(count_[v]));
  }
  if (colors) {
    points_.color.resize(voxels);
    for (std::size_t v = 0; v < voxels; ++v) points_.color[v] = sums[v].color / float(count_[v]);
  }
  if (normals) {
    points_.normals.resize(voxels);
    for (std::size_t v = 0; v < voxels; ++v)
      points_.normals[v] = usableNormal(sums[v].normal) ? sums[v].normal.normalized() : Eigen::Vector3f::Zero();
  }
  // Each voxel is reported as the element nearest its mean.
  points_.origin.assign(voxels, -1);
  thread_local std::vector<float> best;
  best.assign(voxels, std::numeric_limits<float>::infinity());
  for (std::size_t e = 0; e < count; ++e) {
    const std::size_t v = std::size_t(slot_of[e]);
    const Element el = element(e);
    const float d = (el.mean - points_.xyz[v]).squaredNorm();
    if (d < best[v]) {
      best[v] = d;
      points_.origin[v] = el.origin;
    }
  }
  adjacency_start_.assign(voxels, -1);
  adjacency_.clear();
  normals_.assign(voxels, Eigen::Vector3f::Zero());
  known_.assign(voxels, normals ? 1 : 0);
  if (normals) normals_ = points_.normals;
}

const Eigen::Vector3f& VoxelLevel::normal(std::size_t i) const {
  if (!known_[i]) {
    normals_[i] = pcaNormal(i);
    known_[i] = 1;
  }
  return normals_[i];
}

const std::int32_t* VoxelLevel::neighbours(std::size_t i, int& count) const {
  if (adjacency_start_[i] < 0) {
    adjacency_start_[i] = std::int32_t(adjacency_.size());
    adjacency_.push_back(0);
    Eigen::Matrix<std::int32_t, 3, 1> cell;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          cell << cell_[i].x() + dx, cell_[i].y() + dy, cell_[i].z() + dz;
          const std::int32_t j = map_.find(packCell(cell));
          if (j >= 0) adjacency_.push_back(j);
        }
    adjacency_[std::size_t(adjacency_start_[i])] = std::int32_t(adjacency_.size()) - adjacency_start_[i] - 1;
  }
  const std::int32_t* entry = adjacency_.data() + adjacency_start_[i];
  count = entry[0];
  return entry + 1;
}

Eigen::Vector3f VoxelLevel::pcaNormal(std::size_t i) const {
  // Scatter of the 27 voxels about voxel i's mean: S_j + n_j d_j d_j^T, then
  // moved to the neighbourhood's own mean.
  const Eigen::Vector3f centre = points_.xyz[i];
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  double count = 0.0;
  int found = 0;
  const std::int32_t* around = neighbours(i, found);
  for (int k = 0; k < found; ++k) {
    const std::size_t j = std::size_t(around[k]);
    const double n = count_[j];
    const Eigen::Vector3d d = (points_.xyz[j] - centre).cast<double>();
    scatter += toMatrix(scatter_[j]).cast<double>() + n * d * d.transpose();
    first += n * d;
    count += n;
  }
  if (count < 3.0) return Eigen::Vector3f::Zero();
  scatter -= first * first.transpose() / count;
  // The closed-form 3x3 solver: faster than the iterative one.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(scatter);
  const Eigen::Vector3d values = solver.eigenvalues();
  // Collinear or coincident points leave the plane undefined.
  if (!(values(1) > 1e-3 * values(2)) || !solver.eigenvectors().col(0).allFinite()) return Eigen::Vector3f::Zero();
  return solver.eigenvectors().col(0).normalized().cast<float>();
}

WorkCloud voxelDownsample(const WorkCloud& cloud, float voxel) {
  if (!(voxel > 0.0f) || cloud.empty()) return cloud;
  return VoxelLevel(cloud, voxel).points();
}

WorkCloud subsample(const WorkCloud& cloud, std::size_t budget) {
  if (budget == 0 || cloud.size() <= budget) return cloud;
  WorkCloud out;
  const auto take = [&](std::size_t i) {
    out.xyz.push_back(cloud.xyz[i]);
    out.origin.push_back(cloud.origin[i]);
    if (cloud.hasColor()) out.color.push_back(cloud.color[i]);
    if (cloud.hasNormals()) out.normals.push_back(cloud.normals[i]);
  };
  for (std::size_t j = 0; j < budget; ++j) take(j * cloud.size() / budget);
  return out;
}

Eigen::Vector3f normalAt(const WorkCloud& cloud, const KdTree& tree, std::size_t index, int k) {
  std::int32_t neighbours[KdTree::kMaxK];
  float squared[KdTree::kMaxK];
  const int found = tree.knn(cloud.xyz[index], k, neighbours, squared);
  if (found < 3) return Eigen::Vector3f::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int j = 0; j < found; ++j) mean += cloud.xyz[std::size_t(neighbours[j])].cast<double>();
  mean /= found;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (int j = 0; j < found; ++j) {
    const Eigen::Vector3d d = cloud.xyz[std::size_t(neighbours[j])].cast<double>() - mean;
    covariance += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(covariance);
  const Eigen::Vector3d normal = solver.eigenvectors().col(0);
  // Collinear or coincident neighbours leave the plane undefined.
  if (!normal.allFinite() || solver.eigenvalues()(1) <= 1e-12) return Eigen::Vector3f::Zero();
  return normal.normalized().cast<float>();
}

void estimateNormals(WorkCloud& cloud, const KdTree& tree, int k) {
  cloud.normals.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) cloud.normals[i] = normalAt(cloud, tree, i, k);
}

std::vector<Eigen::Vector3f> intensityGradients(const WorkCloud& cloud, const KdTree& tree, int k) {
  std::vector<Eigen::Vector3f> gradients(cloud.size(), Eigen::Vector3f::Zero());
  if (!cloud.hasColor() || !cloud.hasNormals()) return gradients;
  std::int32_t neighbours[KdTree::kMaxK];
  float squared[KdTree::kMaxK];
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d n = cloud.normals[i].cast<double>();
    if (n.squaredNorm() < 0.5) continue;
    const int found = tree.knn(cloud.xyz[i], k, neighbours, squared);
    if (found < 4) continue;
    const Eigen::Vector3d p = cloud.xyz[i].cast<double>();
    const double intensity = cloud.intensity(i);
    // Normal equations of sum_j (d . u_j - (I_j - I_p))^2 + (n . d)^2, with u_j
    // the neighbour projected onto the tangent plane; the last term (weight
    // = number of neighbours) keeps d in the plane.
    Eigen::Matrix3d A = double(found) * n * n.transpose();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (int j = 0; j < found; ++j) {
      const std::size_t m = std::size_t(neighbours[j]);
      const Eigen::Vector3d d = cloud.xyz[m].cast<double>() - p;
      const Eigen::Vector3d u = d - n * n.dot(d);
      A += u * u.transpose();
      b += u * (double(cloud.intensity(m)) - intensity);
    }
    const Eigen::Vector3d g = A.ldlt().solve(b);
    if (g.allFinite()) gradients[i] = g.cast<float>();
  }
  return gradients;
}

Eigen::Vector3d centroid(const WorkCloud& cloud) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& p : cloud.xyz) sum += p.cast<double>();
  return cloud.empty() ? sum : Eigen::Vector3d(sum / double(cloud.size()));
}

}  // namespace aom::registration
