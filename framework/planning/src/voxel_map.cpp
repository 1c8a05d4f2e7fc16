// The five-state voxel map: construction, DDA integration, ocplane labelling,
// counts and the binary file. Hot loops work in voxel units of the grid frame
// G with integer stepping (dda::walkGrid) and touch the byte array
// directly; nothing is allocated per ray or per voxel.
#include "aom/planning/voxel_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <aom/errors.hpp>
#include <aom/parallel.hpp>

namespace aom::planning {
namespace {

constexpr const char* kMagic = "AOM_VOXEL_MAP_1";
constexpr std::uint8_t kEmpty = std::uint8_t(VoxelState::Empty);
constexpr std::uint8_t kOccupied = std::uint8_t(VoxelState::Occupied);
constexpr std::uint8_t kOccluded = std::uint8_t(VoxelState::Occluded);
constexpr std::uint8_t kOcplane = std::uint8_t(VoxelState::Ocplane);

std::string fmt(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

std::string metres(double value) { return fmt("%.4g", value); }

void checkPositive(double value, const std::string& name) {
  if (!std::isfinite(value) || value <= 0.0)
    throw InvalidInputError("voxel map: " + name + " is " + fmt("%g", value) +
                            "; it must be a finite length > 0 m: fix the " + name);
}

/// Maps W points to voxel units of G; the camera is transformed once per view.
struct ToGrid {
  Eigen::Matrix3d R;
  Eigen::Vector3d t, o;
  ToGrid(const Pose3& T_W_G, double voxel, const Eigen::Vector3d& camera_W) {
    const Pose3 T_G_W = T_W_G.inverse(Eigen::Isometry);
    R = T_G_W.linear() / voxel, t = T_G_W.translation() / voxel;
    o = R * camera_W + t;
  }
  /// The segment from the camera to the point: p(t) = o + t d, point at t = 1.
  dda::GridRay ray(const Eigen::Vector3f& point_W) const {
    const Eigen::Vector3d d = R * point_W.cast<double>() + t - o;
    return dda::GridRay(o.data(), d.data());
  }
};

/// Rank of a state in what a ray can make of a voxel: behind a hit occluded
/// unless seen, before it empty unless occupied, at it occupied. Every ray
/// only raises voxels in this order (ocplane, left by an earlier labelling,
/// is lowered to occluded behind a hit, so it ranks below).
constexpr std::uint8_t kRank[] = {/*Unlabeled*/ 0, /*Empty*/ 3, /*Occupied*/ 4, /*Occluded*/ 2, /*Ocplane*/ 1};

/// Casts every point's ray with cast(states, point) on up to the machine's
/// cores. Since each ray only raises voxels in kRank's order, a voxel ends at
/// the highest state any ray gave it, whatever the order of the rays: each
/// thread casts its share into its own copy of the map and the copies are
/// merged by rank, which is exactly the serial result (VoxelMap tests compare
/// the two). On one thread the voxel maps are a large share of the default
/// run's framework time (metrics.json framework_seconds.voxel_map).
template <class Cast>
void castRays(std::vector<std::uint8_t>& states, const std::vector<Eigen::Vector3f>& points, Cast cast) {
  constexpr std::size_t kMinRaysPerThread = 2048;
  const std::size_t threads = std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()),
                                                    std::max<std::size_t>(1, points.size() / kMinRaysPerThread));
  if (threads == 1) {
    for (const Eigen::Vector3f& p : points) cast(states.data(), p);
    return;
  }
  std::vector<std::vector<std::uint8_t>> copies(threads - 1, states);
  const std::size_t chunk = (points.size() + threads - 1) / threads;
  parallelFor(
      threads,
      [&](std::size_t t) {
        std::uint8_t* const s = t == 0 ? states.data() : copies[t - 1].data();
        for (std::size_t i = t * chunk; i < std::min(points.size(), (t + 1) * chunk); ++i) cast(s, points[i]);
      },
      1);
  for (const auto& copy : copies)
    for (std::size_t n = 0; n < states.size(); ++n)
      if (kRank[copy[n]] > kRank[states[n]]) states[n] = copy[n];
}

bool finite(const Eigen::Vector3f& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

void checkCamera(const Eigen::Vector3d& camera_W, const char* method) {
  if (!camera_W.allFinite())
    throw InvalidInputError(std::string("VoxelMap::") + method + ": camera_W is not finite (" +
                            fmt("%g", camera_W.x()) + ", " + fmt("%g", camera_W.y()) + ", " +
                            fmt("%g", camera_W.z()) + "): pass the camera centre of the frame in W");
}

}  // namespace

const char* toString(VoxelState state) {
  switch (state) {
    case VoxelState::Unlabeled: return "unlabeled";
    case VoxelState::Empty: return "empty";
    case VoxelState::Occupied: return "occupied";
    case VoxelState::Occluded: return "occluded";
    case VoxelState::Ocplane: return "ocplane";
  }
  return "invalid";
}

VoxelMap::VoxelMap(const Obb& obb, const VoxelMapSettings& settings) {
  checkPositive(settings.voxel, "voxel size (settings.voxel)");
  for (int a = 0; a < 3; ++a)
    checkPositive(obb.extents[a], std::string("OBB extent along ") + "xyz"[a] + " (obb.extents)");
  if (!std::isfinite(settings.margin) || settings.margin < 0.0)
    throw InvalidInputError("voxel map: margin (settings.margin) is " + fmt("%g", settings.margin) +
                            "; it must be a finite length >= 0 m: fix the margin");
  if (!isRigid(obb.T_W_B))
    throw InvalidInputError("voxel map: the OBB pose (obb.T_W_B) is not a rigid transform: "
                            "orthonormalise its rotation");
  const Eigen::Vector3d size = obb.extents.array() + 2.0 * settings.margin;
  // The 1e-9 keeps an exact multiple of the voxel (0.09 / 0.003) from gaining
  // a layer through rounding. Sizes are doubles so a huge request cannot overflow.
  Eigen::Vector3d dims_d;
  for (int a = 0; a < 3; ++a) dims_d[a] = std::max(1.0, std::ceil(size[a] / settings.voxel - 1e-9));
  const double voxels = dims_d.prod();
  if (voxels > double(settings.max_bytes) || dims_d.maxCoeff() > 1e9) {
    throw InvalidInputError(
        "voxel map: a " + fmt("%g", settings.voxel * 1e3) + " mm map over " + metres(size.x()) + " x " +
        metres(size.y()) + " x " + metres(size.z()) + " m needs " + fmt("%.0f", voxels / (1 << 20)) + " MB (" +
        fmt("%.0f", dims_d.x()) + " x " + fmt("%.0f", dims_d.y()) + " x " + fmt("%.0f", dims_d.z()) +
        " voxels); the cap is " + fmt("%.0f", double(settings.max_bytes) / (1 << 20)) +
        " MB (max_bytes): use a coarser voxel or a smaller margin");
  }
  dims_ = dims_d.cast<int>();
  voxel_ = settings.voxel;
  carve_margin_ = std::isfinite(settings.carve_margin) ? std::max(0.0, settings.carve_margin) : 0.0;
  T_W_G_ = obb.T_W_B * Eigen::Translation3d(-0.5 * voxel_ * dims_d);
  states_.assign(std::size_t(voxels), std::uint8_t(VoxelState::Unlabeled));
}

Eigen::Vector3i VoxelMap::voxelOf(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d g = (T_W_G_.inverse(Eigen::Isometry) * p_W) / voxel_;
  return {int(std::floor(g.x())), int(std::floor(g.y())), int(std::floor(g.z()))};
}

Eigen::Vector3d VoxelMap::centreOf(const Eigen::Vector3i& v) const {
  return T_W_G_ * ((v.cast<double>().array() + 0.5) * voxel_).matrix();
}

void VoxelMap::markSupport(double table_z_W) {
  // The W height of a voxel centre is linear in (i, j, k).
  const Eigen::Vector3d step = T_W_G_.linear().row(2).transpose() * voxel_;
  const double base = centreOf(Eigen::Vector3i::Zero()).z();
  std::size_t n = 0;
  for (int k = 0; k < dims_.z(); ++k)
    for (int j = 0; j < dims_.y(); ++j) {
      const double row = base + j * step.y() + k * step.z();
      for (int i = 0; i < dims_.x(); ++i, ++n)
        if (row + i * step.x() < table_z_W) states_[n] = kEmpty;
    }
}

void VoxelMap::integrate(const Eigen::Vector3d& camera_W, const std::vector<Eigen::Vector3f>& points_W) {
  checkCamera(camera_W, "integrate");
  const ToGrid to_grid(T_W_G_, voxel_, camera_W);
  castRays(states_, points_W, [&](std::uint8_t* s, const Eigen::Vector3f& p) {
    if (!finite(p)) return;
    const dda::GridRay ray = to_grid.ray(p);
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    if (!dda::clipToGrid(ray, dims_, t0, t1)) return;
    // The point is at t = 1. A point in front of the grid (t0 > 1) leaves the
    // whole crossing behind it: occluded. Voxels past t_carve stay as they are.
    bool behind = t0 > 1.0;
    const double t_carve = 1.0 - carve_margin_ / std::max(1e-9, (p.cast<double>() - camera_W).norm());
    dda::walkGrid(ray, dims_, t0, [&](std::int64_t n, double t_leave) {
      std::uint8_t& v = s[n];
      if (behind) {
        if (v != kEmpty && v != kOccupied) v = kOccluded;
      } else if (t_leave < t_carve) {
        if (v != kOccupied) v = kEmpty;
      } else if (t_leave < 1.0) {
        // within the margin before the hit: neither carved nor hit
      } else {
        v = kOccupied;
        behind = true;
      }
      return true;
    });
  });
}

void VoxelMap::integrateFreeSpace(const Eigen::Vector3d& camera_W, const std::vector<Eigen::Vector3f>& ends_W) {
  checkCamera(camera_W, "integrateFreeSpace");
  const ToGrid to_grid(T_W_G_, voxel_, camera_W);
  castRays(states_, ends_W, [&](std::uint8_t* s, const Eigen::Vector3f& p) {
    if (!finite(p)) return;
    const dda::GridRay ray = to_grid.ray(p);
    double t0 = 0.0, t1 = 1.0;
    if (!dda::clipToGrid(ray, dims_, t0, t1)) return;
    const double t_carve = 1.0 - carve_margin_ / std::max(1e-9, (p.cast<double>() - camera_W).norm());
    dda::walkGrid(ray, dims_, t0, [&](std::int64_t n, double t_leave) {
      if (t_leave >= t_carve) return false;  // the end voxel and the margin before it stay as they are
      if (s[n] != kOccupied) s[n] = kEmpty;
      return true;
    });
  });
}

void VoxelMap::labelOcplane() {
  const int nx = dims_.x(), ny = dims_.y(), nz = dims_.z();
  const std::int64_t sy = nx, sz = std::int64_t(nx) * ny;
  std::uint8_t* const s = states_.data();
  // Only unknown voxels change and the test reads only empty ones, so the
  // update can be done in place. Outside the grid counts as not empty.
  std::int64_t n = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i, ++n) {
        std::uint8_t& v = s[n];
        if (v == kEmpty || v == kOccupied) continue;
        const bool near_empty = (i > 0 && s[n - 1] == kEmpty) || (i + 1 < nx && s[n + 1] == kEmpty) ||
                                (j > 0 && s[n - sy] == kEmpty) || (j + 1 < ny && s[n + sy] == kEmpty) ||
                                (k > 0 && s[n - sz] == kEmpty) || (k + 1 < nz && s[n + sz] == kEmpty);
        if (near_empty) v = kOcplane;
        else if (v == kOcplane) v = kOccluded;
      }
}

VoxelCounts VoxelMap::counts() const {
  std::int64_t histogram[256] = {};
  for (std::uint8_t v : states_) ++histogram[v];
  VoxelCounts c;
  c.unlabeled = histogram[0], c.empty = histogram[kEmpty], c.occupied = histogram[kOccupied];
  c.occluded = histogram[kOccluded], c.ocplane = histogram[kOcplane];
  return c;
}

Eigen::Vector3d VoxelMap::solidCentroid() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::int64_t count = 0, n = 0;
  for (int k = 0; k < dims_.z(); ++k)
    for (int j = 0; j < dims_.y(); ++j)
      for (int i = 0; i < dims_.x(); ++i, ++n) {
        const std::uint8_t v = states_[std::size_t(n)];
        if (v == kOccupied || v == kOccluded) {
          sum += Eigen::Vector3d(i, j, k);
          ++count;
        }
      }
  const Eigen::Vector3d g = count == 0 ? Eigen::Vector3d(dims_.cast<double>() * 0.5)
                                       : Eigen::Vector3d(sum / double(count) + Eigen::Vector3d::Constant(0.5));
  return T_W_G_ * (g * voxel_);
}

void VoxelMap::save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Error("voxel map: cannot write '" + path + "': check that the folder exists and is writable");
  std::ostringstream header;
  header.precision(17);
  header << kMagic << ' ' << dims_.x() << ' ' << dims_.y() << ' ' << dims_.z() << ' ' << voxel_;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) header << ' ' << T_W_G_.matrix()(r, c);
  header << '\n';
  const std::string text = header.str();
  out.write(text.data(), std::streamsize(text.size()));
  out.write(reinterpret_cast<const char*>(states_.data()), std::streamsize(states_.size()));
  if (!out) throw Error("voxel map: writing '" + path + "' failed (disk full?)");
}

VoxelMap VoxelMap::load(const std::string& path) {
  const auto fail = [&](const std::string& problem) {
    return Error("voxel map file '" + path + "': " + problem);
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw fail("cannot be opened: check the path");
  std::string line;
  if (!std::getline(in, line) || line.size() > 4096)
    throw fail("has no header line: not a voxel map written by VoxelMap::save");
  std::istringstream header(line);
  std::string magic;
  header >> magic;
  if (magic != kMagic)
    throw fail("starts with '" + magic.substr(0, 40) + "', not the magic word " + kMagic +
               ": not a voxel map written by VoxelMap::save");
  VoxelMap map;
  Eigen::Matrix4d m;
  header >> map.dims_.x() >> map.dims_.y() >> map.dims_.z() >> map.voxel_;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) header >> m(r, c);
  if (!header) throw fail("header is incomplete: expected dims, voxel and a 4x4 pose after the magic word");
  if ((map.dims_.array() <= 0).any() || !std::isfinite(map.voxel_) || map.voxel_ <= 0.0)
    throw fail("header has dims " + std::to_string(map.dims_.x()) + " x " + std::to_string(map.dims_.y()) +
               " x " + std::to_string(map.dims_.z()) + " and voxel " + fmt("%g", map.voxel_) +
               "; both must be positive");
  map.T_W_G_.matrix() = m;
  if (!isRigid(map.T_W_G_)) throw fail("header pose is not a rigid transform");
  const std::streamoff start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff bytes = in.tellg() - start;
  const std::int64_t expected = std::int64_t(map.dims_.x()) * map.dims_.y() * map.dims_.z();
  if (bytes != expected)
    throw fail("holds " + std::to_string(bytes) + " voxel bytes but its header says " +
               std::to_string(expected) + (bytes < expected ? " (truncated)" : " (trailing data)"));
  in.seekg(start);
  map.states_.resize(std::size_t(expected));
  in.read(reinterpret_cast<char*>(map.states_.data()), std::streamsize(expected));
  if (!in) throw fail("could not be read to the end");
  for (std::uint8_t v : map.states_)
    if (v > kOcplane) throw fail("holds the byte " + std::to_string(v) + ", not a voxel state (0 to 4)");
  return map;
}

}  // namespace aom::planning
