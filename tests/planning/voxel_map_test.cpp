// The five-state voxel map against analytic answers: boxes and a sphere seen
// from cameras 1 km away (rays parallel to within 1e-4 voxel over the grid, so
// the voxel sets follow from the geometry by counting), the DDA against an
// exact brute-force traversal, ocplane on the unseen bottom, the file format,
// and castViews on hand-built maps.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>

#include <unistd.h>

#include <aom/errors.hpp>
#include <aom/planning/voxel_map.hpp>

namespace aom::planning {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFar = 1000.0;  // camera distance, m

Obb boxObb(const Eigen::Vector3d& centre, const Eigen::Vector3d& extents) {
  Obb obb;
  obb.T_W_B = Eigen::Translation3d(centre) * Eigen::Isometry3d::Identity();
  obb.extents = extents;
  return obb;
}

VoxelMapSettings settings(double voxel, double margin) {
  VoxelMapSettings s;
  s.voxel = voxel;
  s.margin = margin;
  return s;
}

/// W point of a G point given in voxel units.
Eigen::Vector3d toW(const VoxelMap& map, const Eigen::Vector3d& g) { return map.T_W_G() * (g * map.voxelSize()); }

/// A box in voxel units of G; faces on half-voxel planes keep every sampled
/// surface point well inside one voxel layer.
struct GridBox {
  Eigen::Vector3d lo, hi;
  /// Voxels the box spans along an axis: (hi - lo) + 1 for half-voxel faces.
  int span(int a) const { return int(std::floor(hi[a]) - std::floor(lo[a])) + 1; }
};

/// Surface points of one face (axis a, side +1 or -1) on a 1/4-voxel raster
/// kept 1/8 voxel inside the edges: what a camera far along that side sees
/// when the face points towards it (the box is convex, nothing else occludes).
std::vector<Eigen::Vector3f> facePoints(const VoxelMap& map, const GridBox& box, int a, int side) {
  std::vector<Eigen::Vector3f> points;
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  for (double x = box.lo[b] + 0.125; x < box.hi[b]; x += 0.25)
    for (double y = box.lo[c] + 0.125; y < box.hi[c]; y += 0.25) {
      Eigen::Vector3d g;
      g[a] = side > 0 ? box.hi[a] : box.lo[a];
      g[b] = x, g[c] = y;
      points.push_back(toW(map, g).cast<float>());
    }
  return points;
}

void expectWithin(std::int64_t actual, double expected, double tolerance, const char* what) {
  EXPECT_NEAR(double(actual), expected, tolerance * expected) << what << ": " << actual << " vs analytic " << expected;
}

// ---------------------------------------------------------------------------
// Analytic counts

// A box seen along one grid axis by a far camera: only the face towards the
// camera is visible. With A the face's extent in voxels along its two axes
// (half-voxel faces add one voxel per axis: "area / voxel^2 corrected for
// voxelisation"):
//   occupied = (A1 + 1)(A2 + 1)                  the face's voxel layer
//   empty    = occupied x layers between the face and the grid boundary
//   occluded = occupied x layers behind the face  (the shadow prism in the grid)
//   ocplane  = 2 (A1 + A2 + 2) x layers in front   (unknown ring around the carved prism)
void checkAxisView(int axis) {
  VoxelMap map(boxObb({0.01, -0.02, 0.05}, {0.090, 0.072, 0.060}), settings(0.003, 0.015));
  ASSERT_EQ(map.dims(), Eigen::Vector3i(40, 34, 30));
  const GridBox box{{8.5, 6.5, 5.5}, {30.5, 26.5, 20.5}};
  Eigen::Vector3d dir = Eigen::Vector3d::Zero();
  dir[axis] = 1.0;
  const Eigen::Vector3d centre = toW(map, (box.lo + box.hi) / 2);
  map.integrate(centre + kFar * map.T_W_G().linear() * dir, facePoints(map, box, axis, +1));

  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  const double face = box.span(b) * box.span(c);
  const double in_front = map.dims()[axis] - 1 - std::floor(box.hi[axis]);
  const double behind = std::floor(box.hi[axis]);
  VoxelCounts n = map.counts();
  expectWithin(n.occupied, face, 0.02, "occupied");
  expectWithin(n.empty, face * in_front, 0.02, "empty");
  expectWithin(n.occluded, face * behind, 0.02, "occluded");
  EXPECT_EQ(n.ocplane, 0);
  map.labelOcplane();
  n = map.counts();
  expectWithin(n.ocplane, 2.0 * (box.span(b) + box.span(c)) * in_front, 0.02, "ocplane");
  EXPECT_EQ(n.total(), map.voxelCount());
}

TEST(VoxelMapAnalytic, BoxSeenFromAbove) { checkAxisView(2); }
TEST(VoxelMapAnalytic, BoxSeenFromTheSide) { checkAxisView(0); }

/// Points where rays from a camera far above (+z of G) meet a sphere (centre
/// and radius in voxel units); rays on a raster of `spacing` voxels.
std::vector<Eigen::Vector3f> spherePoints(const VoxelMap& map, const Eigen::Vector3d& centre, double radius,
                                          double spacing, Eigen::Vector3d& camera_W) {
  const Eigen::Vector3d eye = centre + Eigen::Vector3d(0, 0, kFar / map.voxelSize());
  camera_W = toW(map, eye);
  std::vector<Eigen::Vector3f> points;
  for (double x = -radius + spacing / 2; x < radius; x += spacing)
    for (double y = -radius + spacing / 2; y < radius; y += spacing) {
      const Eigen::Vector3d u = (centre + Eigen::Vector3d(x, y, 0) - eye).normalized();
      const Eigen::Vector3d oc = eye - centre;
      const double half_b = oc.dot(u), disc = half_b * half_b - (oc.squaredNorm() - radius * radius);
      if (disc <= 0.0) continue;
      points.push_back(toW(map, eye + (-half_b - std::sqrt(disc)) * u).cast<float>());
    }
  return points;
}

// A sphere of radius R voxels (centre at height c above the grid floor, grid
// nz high) seen from far above through a raster of rays s voxels apart. Rays
// are vertical, so per voxel column the states are: empty above the highest
// hit, occupied from the lowest to the highest hit, occluded below. With
// rho = R - s/2 the outermost sampled radius and h0 = sqrt(R^2 - rho^2) the
// height of the rim band no ray reaches:
//   columns  = pi rho^2 + 4 rho + 1   (squares meeting the sampled disc: Steiner
//                                      formula for the disc grown by a voxel square)
//   touched  = columns x nz            (every ray crosses the whole grid height)
//   occupied = columns + (1 - s) x 4 A (a column holds 1 + its height range of
//              voxels; the ranges add up to the integral of |nx| + |ny| over the
//              sampled zone, i.e. its projections on the xz and yz planes, two
//              circular segments each: A = R^2 acos(h0/R) - h0 rho; the raster
//              spans 1 - s of a column's width)
//   occluded + occupied / 2 = shadow volume in the grid
//            = pi R^2 c + 2/3 pi R^3 + (4R + 1) c
//              (the cylinder below the hemisphere plus the rim columns' part
//              outside the disc; the occupied shell is split by the surface)
//   empty    = touched - occupied - occluded
TEST(VoxelMapAnalytic, SphereSeenFromAbove) {
  const double radius_m = 0.09;
  VoxelMap map(boxObb({0.0, 0.0, 0.2}, Eigen::Vector3d::Constant(2 * radius_m)), settings(0.003, 0.015));
  ASSERT_EQ(map.dims(), Eigen::Vector3i(70, 70, 70));
  const double R = radius_m / map.voxelSize(), c = 35.0, nz = 70.0, s = 1.0 / 16;
  Eigen::Vector3d camera_W;
  const std::vector<Eigen::Vector3f> points = spherePoints(map, Eigen::Vector3d::Constant(c), R, s, camera_W);
  map.integrate(camera_W, points);

  const VoxelCounts n = map.counts();
  const double rho = R - s / 2, h0 = std::sqrt(R * R - rho * rho);
  const double segment = R * R * std::acos(h0 / R) - h0 * rho;
  const double columns = kPi * rho * rho + 4 * rho + 1;
  const double occupied = columns + (1 - s) * 4 * segment;
  const double occluded = kPi * R * R * c + 2.0 / 3.0 * kPi * R * R * R + (4 * R + 1) * c - occupied / 2;
  expectWithin(n.empty + n.occupied + n.occluded, columns * nz, 0.02, "touched");
  expectWithin(n.occupied, occupied, 0.02, "occupied");
  expectWithin(n.occluded, occluded, 0.02, "occluded");
  expectWithin(n.empty, columns * nz - occupied - occluded, 0.02, "empty");
}

TEST(VoxelMapAnalytic, SolidCentroidOfTheSeenBoxShadow) {
  // From above, the solid (occupied + occluded) is the footprint prism from
  // the floor to the top face layer 20: 21 layers, centre at 10.5 voxels.
  VoxelMap map(boxObb({0.01, -0.02, 0.05}, {0.090, 0.072, 0.060}), settings(0.003, 0.015));
  const GridBox box{{8.5, 6.5, 5.5}, {30.5, 26.5, 20.5}};
  const Eigen::Vector3d centre = toW(map, (box.lo + box.hi) / 2);
  map.integrate(centre + Eigen::Vector3d(0, 0, kFar), facePoints(map, box, 2, +1));
  const Eigen::Vector3d expected = toW(map, {(8 + 31) / 2.0, (6 + 27) / 2.0, 10.5});
  EXPECT_LT((map.solidCentroid() - expected).norm(), 1e-9);
  VoxelMap fresh(boxObb({0.01, -0.02, 0.05}, {0.090, 0.072, 0.060}), settings(0.003, 0.015));
  EXPECT_LT((fresh.solidCentroid() - Eigen::Vector3d(0.01, -0.02, 0.05)).norm(), 1e-9);
}

// ---------------------------------------------------------------------------
// Ocplane on the unseen bottom

// A view of 40 k noisy points is cast on several threads; in calls of 1000
// points (below the threshold for a second thread) it is cast one ray after
// another in the same order. Both must leave every voxel in the same state,
// after a labelling too (ocplane voxels that a later view lowers).
TEST(VoxelMapParallel, ManyRaysAtOnceGiveExactlyTheSerialMap) {
  const Obb obb = boxObb({0, 0, 0.05}, {0.09, 0.07, 0.1});
  VoxelMap together(obb, settings(0.003, 0.015)), in_chunks(obb, settings(0.003, 0.015));
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> across(-0.06f, 0.06f), noise(-0.004f, 0.004f);
  const auto view = [&](const Eigen::Vector3d& camera, bool label) {
    std::vector<Eigen::Vector3f> points, around;
    for (int i = 0; i < 40000; ++i) points.push_back({across(rng), across(rng), 0.1f + noise(rng)});
    for (int i = 0; i < 5000; ++i) around.push_back({1.5f * across(rng), 1.5f * across(rng), 0.0f});
    together.integrateFreeSpace(camera, around);
    together.integrate(camera, points);
    for (std::size_t i = 0; i < around.size(); i += 1000)
      in_chunks.integrateFreeSpace(camera, {around.begin() + long(i), around.begin() + long(std::min(around.size(), i + 1000))});
    for (std::size_t i = 0; i < points.size(); i += 1000)
      in_chunks.integrate(camera, {points.begin() + long(i), points.begin() + long(std::min(points.size(), i + 1000))});
    if (label) together.labelOcplane(), in_chunks.labelOcplane();
  };
  view({0.3, 0.1, 0.5}, true);
  view({-0.4, -0.2, 0.3}, false);
  ASSERT_EQ(together.data(), in_chunks.data());
  const VoxelCounts c = together.counts();
  EXPECT_GT(c.occupied, 0);
  EXPECT_GT(c.empty, 0);
  EXPECT_GT(c.occluded, 0) << "the views leave shadows: the comparison covers every rule";
}

TEST(VoxelMapOcplane, UnseenBottomOfABoxOnTheTableIsOcplane) {
  VoxelMap map(boxObb({0, 0, 0.03}, {0.06, 0.045, 0.06}), settings(0.003, 0.009));
  // Table at the voxel plane k = 3 (W z of that plane); box on it with
  // half-voxel sides and top.
  const int kb = 3;
  const double table_z = toW(map, {0, 0, double(kb)}).z();
  const GridBox box{{4.5, 3.5, double(kb)}, {21.5, 16.5, 19.5}};
  map.markSupport(table_z);
  const Eigen::Vector3d centre = toW(map, (box.lo + box.hi) / 2);
  for (int view = 0; view < 5; ++view) {
    // Above, then four cameras at 45 degrees elevation between the sides.
    const double az = kPi / 4 + view * kPi / 2;
    const Eigen::Vector3d dir = view == 0 ? Eigen::Vector3d::UnitZ()
                                          : Eigen::Vector3d(std::cos(az), std::sin(az), 1.0).normalized();
    std::vector<Eigen::Vector3f> points = facePoints(map, box, 2, +1);
    for (int a = 0; a < 2; ++a)
      for (int side : {-1, 1})
        if (side * dir[a] > 0) {
          const auto face = facePoints(map, box, a, side);
          points.insert(points.end(), face.begin(), face.end());
        }
    map.integrate(centre + kFar * dir, points);
  }
  map.labelOcplane();
  int bottom_ocplane = 0, inner_occluded = 0, inner = 0;
  for (int i = 5; i <= 20; ++i)
    for (int j = 4; j <= 15; ++j) {
      bottom_ocplane += map.at({i, j, kb}) == VoxelState::Ocplane;
      for (int k = kb + 1; k < 19; ++k, ++inner) inner_occluded += map.at({i, j, k}) == VoxelState::Occluded;
    }
  // Bottom layer inside the occupied walls: (18 - 2) x (14 - 2) voxels.
  EXPECT_EQ(bottom_ocplane, 16 * 12);
  EXPECT_EQ(inner_occluded, inner);
  EXPECT_EQ(map.at({4, 3, kb}), VoxelState::Occupied);       // the walls reach down to the table
  EXPECT_EQ(map.at({10, 10, kb - 1}), VoxelState::Empty);     // the support
  EXPECT_EQ(map.at({10, 10, 19}), VoxelState::Occupied);      // the top
}

// ---------------------------------------------------------------------------
// DDA against brute force

using VoxelSet = std::set<std::int64_t>;

/// Voxels the line o + t d (voxel units) meets over [t_from, t_to] with a
/// positive length (> 1e-6 voxel), by a slab test of every voxel.
VoxelSet exactVoxels(const VoxelMap& map, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_from,
                     double t_to) {
  VoxelSet set;
  const Eigen::Vector3i& n = map.dims();
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        double t0 = t_from, t1 = t_to;
        const Eigen::Vector3d lo(i, j, k);
        bool hit = true;
        for (int a = 0; a < 3 && hit; ++a) {
          if (d[a] == 0.0) {
            hit = o[a] >= lo[a] && o[a] < lo[a] + 1;
            continue;
          }
          double ta = (lo[a] - o[a]) / d[a], tb = (lo[a] + 1 - o[a]) / d[a];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta), t1 = std::min(t1, tb);
        }
        if (hit && (t1 - t0) * d.norm() > 1e-6) set.insert(map.index({i, j, k}));
      }
  return set;
}

/// Voxels met by 20000 samples of the segment (offset so that no sample lands
/// on a voxel corner of the special rays).
VoxelSet sampledVoxels(const VoxelMap& map, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_to) {
  VoxelSet set;
  for (int s = 0; s < 20000; ++s) {
    const Eigen::Vector3d p = o + (s + 0.318309886) / 20000.0 * t_to * d;
    const Eigen::Vector3i v(int(std::floor(p.x())), int(std::floor(p.y())), int(std::floor(p.z())));
    if (map.contains(v)) set.insert(map.index(v));
  }
  return set;
}

VoxelSet withState(const VoxelMap& map, VoxelState state) {
  VoxelSet set;
  for (std::int64_t n = 0; n < map.voxelCount(); ++n)
    if (map.data()[std::size_t(n)] == std::uint8_t(state)) set.insert(n);
  return set;
}

/// One ray through a fresh map: empty = the exact voxels of the segment
/// without the end voxel, occupied = the end voxel, occluded = the exact
/// voxels beyond it to the grid boundary.
void checkRay(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  // 1/256 m voxels and a grid corner at a multiple of them: voxel coordinates
  // with quarters are exact in float and double, so corner rays stay exact.
  VoxelMap map(boxObb(Eigen::Vector3d::Zero(), Eigen::Vector3d(20, 16, 12) / 256.0), settings(1.0 / 256, 0.0));
  map.integrate(toW(map, from), {toW(map, to).cast<float>()});
  const Eigen::Vector3d d = to - from;
  const Eigen::Vector3i end(int(std::floor(to.x())), int(std::floor(to.y())), int(std::floor(to.z())));
  VoxelSet before = exactVoxels(map, from, d, 0.0, 1.0), after = exactVoxels(map, from, d, 1.0, 1e9);
  VoxelSet occupied;
  if (map.contains(end)) {
    occupied.insert(map.index(end));
    before.erase(map.index(end));
    after.erase(map.index(end));
  }
  const std::string where = "ray from (" + std::to_string(from.x()) + ", " + std::to_string(from.y()) + ", " +
                            std::to_string(from.z()) + ") to (" + std::to_string(to.x()) + ", " +
                            std::to_string(to.y()) + ", " + std::to_string(to.z()) + ")";
  EXPECT_EQ(withState(map, VoxelState::Empty), before) << where;
  EXPECT_EQ(withState(map, VoxelState::Occupied), occupied) << where;
  EXPECT_EQ(withState(map, VoxelState::Occluded), after) << where;
  const VoxelSet sampled = sampledVoxels(map, from, d, 1.0);
  VoxelSet walked = before;
  walked.insert(occupied.begin(), occupied.end());
  for (std::int64_t n : sampled) EXPECT_TRUE(walked.count(n)) << where << " misses sampled voxel " << n;
}

TEST(VoxelMapDda, RandomRaysVisitExactlyTheBruteForceVoxels) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-4, 24), y(-4, 20), z(-4, 16);
  for (int r = 0; r < 60; ++r) checkRay({x(rng), y(rng), z(rng)}, {x(rng), y(rng), z(rng)});
}

TEST(VoxelMapDda, AxisAndCornerRaysVisitExactlyTheBruteForceVoxels) {
  // Along each axis, inside and from outside, both directions; on a voxel face plane.
  checkRay({0.5, 0.5, 0.5}, {17.25, 0.5, 0.5});
  checkRay({25.0, 3.25, 7.75}, {2.25, 3.25, 7.75});
  checkRay({4.5, -6.0, 2.5}, {4.5, 14.75, 2.5});
  checkRay({9.25, 11.75, 30.0}, {9.25, 11.75, 1.5});
  checkRay({3.0, 5.25, 6.75}, {15.25, 5.25, 6.75});
  // Through voxel corners along the diagonals, every sign, and through edges.
  checkRay({0.25, 0.25, 0.25}, {10.75, 10.75, 10.75});
  checkRay({0.25, 15.75, 0.25}, {11.75, 4.25, 11.75});
  checkRay({19.75, 0.25, 11.75}, {8.25, 11.75, 0.25});
  checkRay({-2.0, -2.0, -2.0}, {9.5, 9.5, 9.5});
  checkRay({0.25, 0.25, 5.5}, {12.75, 12.75, 5.5});
  checkRay({2.0, 1.0, 30.0}, {9.5, 4.75, 7.5});  // direction (2, 1, -6): a corner every step
}

// ---------------------------------------------------------------------------
// Settings, files, determinism

TEST(VoxelMapSettings, RefusesAGridOverTheCapNamingBothSizes) {
  VoxelMapSettings s = settings(0.003, 0.015);
  s.max_bytes = 16ll << 20;
  try {
    VoxelMap map(boxObb(Eigen::Vector3d::Zero(), {1.17, 0.87, 0.77}), s);
    FAIL() << "a 31 MB map passed a 16 MB cap";
  } catch (const InvalidInputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("3 mm map over 1.2 x 0.9 x 0.8 m"), std::string::npos) << m;
    EXPECT_NE(m.find("needs 31 MB (400 x 300 x 267 voxels)"), std::string::npos) << m;
    EXPECT_NE(m.find("the cap is 16 MB (max_bytes)"), std::string::npos) << m;
    EXPECT_NE(m.find("coarser voxel"), std::string::npos) << m;
  }
}

TEST(VoxelMapSettings, RefusesBadVoxelAndExtentsByName) {
  const auto message = [](const Obb& obb, const VoxelMapSettings& s) {
    try {
      VoxelMap map(obb, s);
    } catch (const InvalidInputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const Obb good = boxObb(Eigen::Vector3d::Zero(), {0.1, 0.1, 0.1});
  EXPECT_NE(message(good, settings(0.0, 0.01)).find("settings.voxel"), std::string::npos);
  EXPECT_NE(message(good, settings(std::nan(""), 0.01)).find("settings.voxel"), std::string::npos);
  Obb bad = good;
  bad.extents.y() = -0.1;
  EXPECT_NE(message(bad, settings(0.003, 0.01)).find("extent along y (obb.extents)"), std::string::npos);
  bad.extents.y() = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(bad, settings(0.003, 0.01)).find("obb.extents"), std::string::npos);
  EXPECT_NE(message(good, settings(0.003, -0.01)).find("settings.margin"), std::string::npos);
}

TEST(VoxelMapGeometry, VoxelOfInvertsCentreOfOnARotatedGrid) {
  Obb obb = boxObb({0.3, -0.1, 0.05}, {0.1, 0.2, 0.12});
  obb.T_W_B.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const VoxelMap map(obb, settings(0.004, 0.01));
  for (const Eigen::Vector3i& v : {Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(3, 17, 9), Eigen::Vector3i(map.dims() - Eigen::Vector3i::Ones())})
    EXPECT_EQ(map.voxelOf(map.centreOf(v)), v);
  // The grid is centred on the OBB.
  const Eigen::Vector3d middle = map.T_W_G() * (map.dims().cast<double>() * map.voxelSize() / 2);
  EXPECT_LT((middle - obb.T_W_B.translation()).norm(), 1e-12);
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("aom_voxel_map_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

VoxelMap seenBox() {
  Obb obb = boxObb({0.01, -0.02, 0.05}, {0.090, 0.072, 0.060});
  obb.T_W_B.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  VoxelMap map(obb, settings(0.003, 0.015));
  const GridBox box{{8.5, 6.5, 5.5}, {30.5, 26.5, 20.5}};
  const Eigen::Vector3d centre = toW(map, (box.lo + box.hi) / 2);
  map.integrate(centre + Eigen::Vector3d(0.3, 0.2, 0.7), facePoints(map, box, 2, +1));
  map.integrateFreeSpace(centre + Eigen::Vector3d(0.3, 0.2, 0.7), {toW(map, {2.5, 2.5, 1.5}).cast<float>()});
  map.markSupport(0.03);
  map.labelOcplane();
  return map;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(VoxelMapFile, SaveLoadRoundTripIsExact) {
  const VoxelMap map = seenBox();
  const std::string path = tempPath("round_trip.vox");
  map.save(path);
  const VoxelMap back = VoxelMap::load(path);
  EXPECT_EQ(back.dims(), map.dims());
  EXPECT_EQ(back.voxelSize(), map.voxelSize());
  EXPECT_EQ(back.T_W_G().matrix(), map.T_W_G().matrix());
  EXPECT_EQ(back.data(), map.data());
  std::remove(path.c_str());
}

TEST(VoxelMapFile, TruncatedOrForeignFilesAreRefusedNamingTheFile) {
  const std::string path = tempPath("broken.vox");
  seenBox().save(path);
  std::string bytes = readAll(path);
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(bytes.size() - 10));
  const auto message = [&] {
    try {
      VoxelMap::load(path);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  std::string m = message();
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find("truncated"), std::string::npos) << m;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << "PLY 10 10 10\n";
  m = message();
  EXPECT_NE(m.find(path), std::string::npos) << m;
  EXPECT_NE(m.find("magic"), std::string::npos) << m;
  std::remove(path.c_str());
  m = message();
  EXPECT_NE(m.find(path), std::string::npos) << m;
}

TEST(VoxelMapFile, SameInputGivesTheSameBytes) {
  const std::string a = tempPath("a.vox"), b = tempPath("b.vox");
  seenBox().save(a);
  seenBox().save(b);
  EXPECT_EQ(readAll(a), readAll(b));
  EXPECT_GT(readAll(a).size(), std::size_t(40 * 34 * 30));
  std::remove(a.c_str());
  std::remove(b.c_str());
}

// ---------------------------------------------------------------------------
// castViews on a hand-built map

/// A 20^3 map of 1 cm voxels: all empty except a solid block over voxels
/// 5..14 on every axis, occupied, whose top layer k = 14 is ocplane.
VoxelMap handBuiltBlock() {
  VoxelMap map(boxObb(Eigen::Vector3d::Constant(0.1), Eigen::Vector3d::Constant(0.2)), settings(0.01, 0.0));
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) {
        const bool block = i >= 5 && i < 15 && j >= 5 && j < 15 && k >= 5 && k < 15;
        map.set({i, j, k}, !block ? VoxelState::Empty : k == 14 ? VoxelState::Ocplane : VoxelState::Occupied);
      }
  return map;
}

/// A camera 100 m from `target` (G) looking back at it, 48 x 48 pixels of
/// 2.5 mm at the target: 4 rays per voxel over a 12-voxel window.
VirtualView farView(const Eigen::Vector3d& target, const Eigen::Vector3d& towards_camera, const Eigen::Vector3d& up) {
  VirtualView view;
  const Eigen::Vector3d z = -towards_camera.normalized(), x = z.cross(up).normalized(), y = z.cross(x);
  view.T_G_C.linear() << x, y, z;
  view.T_G_C.translation() = target - 100.0 * z;
  view.intrinsics.width = view.intrinsics.height = 48;
  view.intrinsics.fx = view.intrinsics.fy = 100.0 / 0.0025;
  view.intrinsics.cx = view.intrinsics.cy = 23.5;
  return view;
}

TEST(VoxelMapCastViews, CountsDistinctVoxelsOfAHandBuiltBlock) {
  const VoxelMap map = handBuiltBlock();
  const VirtualView top = farView({0.1, 0.1, 0.15}, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
  const VirtualView side = farView({0.15, 0.1, 0.1}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  ViewHits hits = castViews(map, {top});
  EXPECT_EQ(hits.ocplane, 100);  // the whole ocplane face
  EXPECT_EQ(hits.occupied, 0);
  EXPECT_EQ(hits.rays, 48 * 48);
  hits = castViews(map, {side});
  EXPECT_EQ(hits.ocplane, 10);  // the face's top row
  EXPECT_EQ(hits.occupied, 90);
  hits = castViews(map, {top, side, top});
  EXPECT_EQ(hits.ocplane, 100);  // the side's top row was already counted
  EXPECT_EQ(hits.occupied, 90);
  EXPECT_EQ(hits.rays, 3 * 48 * 48);
}

TEST(VoxelMapCastViews, TheClipPlaneStopsRays) {
  const VoxelMap map = handBuiltBlock();
  // A plane above the block (z >= 0.16 m) stops the top view's rays before it.
  const VirtualView top = farView({0.1, 0.1, 0.15}, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
  ViewHits hits = castViews(map, {top}, Eigen::Vector4d(0, 0, 1, -0.16));
  EXPECT_EQ(hits.ocplane + hits.occupied, 0);
  // From the side at z = 0.105 m with the plane z >= 0.1 m: rays that would
  // meet the face below z = 0.1 cross the plane first; layers 10..14 remain.
  const VirtualView side = farView({0.15, 0.1, 0.105}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  hits = castViews(map, {side}, Eigen::Vector4d(0, 0, 1, -0.1));
  EXPECT_EQ(hits.occupied, 40);
  EXPECT_EQ(hits.ocplane, 10);
  // A camera below the plane sees nothing.
  hits = castViews(map, {side}, Eigen::Vector4d(0, 0, 1, -0.2));
  EXPECT_EQ(hits.rays, 0);
}

TEST(VoxelMapCastViews, UnknownVoxelsStopRaysWithoutCounting) {
  VoxelMap map = handBuiltBlock();
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) map.set({i, j, 16}, VoxelState::Occluded);  // a lid of unknown space
  const VirtualView top = farView({0.1, 0.1, 0.15}, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
  const ViewHits hits = castViews(map, {top});
  EXPECT_EQ(hits.ocplane + hits.occupied, 0);
  EXPECT_EQ(hits.rays, 48 * 48);
}

TEST(VoxelMapInputs, NonFiniteCamerasAndViewsAreRefusedNotLoopedOn) {
  VoxelMap map = handBuiltBlock();
  const double nan = std::nan("");
  EXPECT_THROW(map.integrate({nan, 0, 0}, {Eigen::Vector3f(0.1f, 0.1f, 0.1f)}), InvalidInputError);
  EXPECT_THROW(map.integrateFreeSpace({0, nan, 0}, {Eigen::Vector3f(0.1f, 0.1f, 0.1f)}), InvalidInputError);
  VirtualView view = farView({0.1, 0.1, 0.15}, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY());
  EXPECT_THROW(castViews(map, {view}, Eigen::Vector4d(0, 0, nan, 0)), InvalidInputError);
  view.intrinsics.fx = 0.0;
  EXPECT_THROW(castViews(map, {view}), InvalidInputError);
  // Non-finite points are skipped: the map does not change.
  const std::vector<std::uint8_t> before = map.data();
  map.integrate({0.1, 0.1, 1.0}, {Eigen::Vector3f(nan, 0.1f, 0.1f), Eigen::Vector3f(0.1f, INFINITY, 0.1f)});
  EXPECT_EQ(map.data(), before);
}

}  // namespace
}  // namespace aom::planning
