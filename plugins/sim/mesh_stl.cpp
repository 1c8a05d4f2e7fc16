// Collision parts: the `*_coacd_*.stl` convex pieces beside a mesh (ASCII or
// binary STL), fitted to it, or the hull of its vertices.
#include "mesh_files.hpp"

#include <cstring>
#include <limits>

namespace aom::sim {
namespace {

std::vector<Eigen::Vector3f> readBinaryStl(const std::string& data, std::uint32_t triangles) {
  std::vector<Eigen::Vector3f> points;
  points.reserve(std::size_t(triangles) * 3);
  for (std::uint32_t t = 0; t < triangles; ++t) {
    const char* record = data.data() + 84 + std::size_t(t) * 50;  // normal, 3 vertices, attribute bytes
    for (int v = 0; v < 3; ++v) {
      float xyz[3];
      std::memcpy(xyz, record + 12 + v * 12, sizeof(xyz));
      points.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
  }
  return points;
}

std::vector<Eigen::Vector3f> readAsciiStl(const std::string& data, const fs::path& path) {
  std::vector<Eigen::Vector3f> points;
  forEachLine(data, [&](std::string_view line, int number) {
    const Tokens tokens = split(line);
    if (tokens.empty() || tokens[0] != "vertex") return;
    points.emplace_back(float(numberAt(tokens, 1, path, number)), float(numberAt(tokens, 2, path, number)),
                        float(numberAt(tokens, 3, path, number)));
  });
  return points;
}

/// The distinct vertices of an STL file, binary or ASCII.
std::vector<Eigen::Vector3f> readStlPoints(const fs::path& path) {
  const std::string data = readWholeFile(path, "collision STL");
  std::vector<Eigen::Vector3f> points;
  std::uint32_t triangles = 0;
  if (data.size() >= 84) std::memcpy(&triangles, data.data() + 80, sizeof(triangles));
  // Size decides, not the first word: many binary STLs start their header with "solid" too.
  if (data.size() >= 84 && data.size() == 84 + std::size_t(triangles) * 50) {
    points = readBinaryStl(data, triangles);
  } else if (const Tokens first = split(std::string_view(data).substr(0, 80)); !first.empty() && first[0] == "solid") {
    points = readAsciiStl(data, path);
  } else {
    fail("collision STL " + quoted(path) + " is unreadable: neither a binary STL (84 + 50 x triangles bytes, it has " +
         std::to_string(data.size()) + ") nor an ASCII STL starting with 'solid'; re-export it or delete it");
  }
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) fail("collision STL " + quoted(path) + " has a non-finite vertex; re-export it");
  }
  points = uniquePoints(std::move(points));
  if (points.size() < 4) {
    fail("collision STL " + quoted(path) + " has " + std::to_string(points.size()) +
         " distinct vertices; a convex part needs at least 4 around a volume: re-export it or delete it");
  }
  return points;
}

bool isCoacdPart(const fs::path& file) {
  return lower(file.extension().string()) == ".stl" && file.stem().string().find("_coacd_") != std::string::npos;
}

/// Facet planes (n, d: n.x <= d inside) of the convex hull of a few points, by
/// brute force over point triples; empty when there are too many points or
/// they span no volume.
std::vector<Eigen::Vector4d> hullPlanes(const std::vector<Eigen::Vector3f>& points_f) {
  std::vector<Eigen::Vector4d> planes;
  const std::size_t n = points_f.size();
  if (n < 4 || n > 128) return planes;
  std::vector<Eigen::Vector3d> p;
  for (const auto& q : points_f) p.push_back(q.cast<double>());
  constexpr double kEps = 1e-7;  // m; coplanar points on a facet
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        Eigen::Vector3d normal = (p[j] - p[i]).cross(p[k] - p[i]);
        if (normal.norm() < 1e-10) continue;
        normal.normalize();
        double above = 0, below = 0;
        for (const auto& q : p) {
          const double s = normal.dot(q - p[i]);
          above = std::max(above, s), below = std::min(below, s);
        }
        if (above > kEps && below < -kEps) continue;  // points on both sides: not a facet
        if (above > kEps) normal = -normal;
        const Eigen::Vector4d plane(normal.x(), normal.y(), normal.z(), normal.dot(p[i]));
        bool known = false;
        for (const auto& other : planes) known |= (other - plane).norm() < 1e-6;
        if (!known) planes.push_back(plane);
      }
  return planes;
}

/// How far a point lies outside a hull (negative: inside), the largest facet
/// distance: exact inside and across a facet, a lower bound near edges.
double outside(const std::vector<Eigen::Vector4d>& planes, const Eigen::Vector3d& x) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& plane : planes) worst = std::max(worst, plane.head<3>().dot(x) - plane.w());
  return worst;
}

/// The points of `points` that lie furthest along 256 directions spread over
/// the sphere (a Fibonacci lattice): the hull's shape in a few hundred points.
/// MuJoCo 2.2 lets a hull of thousands of scanned vertices sink into the table
/// (the cracker box rests tilted) and then blows up.
std::vector<Eigen::Vector3f> supportPoints(const std::vector<Eigen::Vector3f>& points) {
  constexpr int kDirections = 256;
  std::vector<Eigen::Vector3f> extreme;
  for (int i = 0; i < kDirections; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / kDirections, r = std::sqrt(1.0 - z * z);
    const double phi = i * M_PI * (3.0 - std::sqrt(5.0));
    const Eigen::Vector3f d(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
    std::size_t best = 0;
    for (std::size_t k = 1; k < points.size(); ++k)
      if (points[k].dot(d) > points[best].dot(d)) best = k;
    extreme.push_back(points[best]);
  }
  return uniquePoints(std::move(extreme));
}

/// Convex decompositions are approximations: the YCB `*_coacd_*` parts have
/// 18 vertices each and stand up to 1.5 mm below the scanned bottom of the
/// cracker box, so unrefitted its bottom is a bulge that it rocks on and
/// topples from after a few pushes. Each part's points become the mesh
/// vertices that belong to it: the vertices within `kShare` of the part's hull
/// (so parts cut by a plane still touch), and each other vertex with the part
/// it lies nearest. The hulls then follow the scanned surface; a part that
/// would get too few vertices keeps its own points.
void fitPartsToMesh(std::vector<CollisionPart>& parts, const RenderMesh& mesh) {
  constexpr double kShare = 0.002;  // m
  std::vector<std::vector<Eigen::Vector4d>> planes;
  for (const CollisionPart& part : parts) planes.push_back(hullPlanes(part.points));
  for (const auto& p : planes)
    if (p.empty()) return;  // a part too large or flat for the brute-force hull: keep the decomposition as it is
  std::vector<std::vector<Eigen::Vector3f>> members(parts.size());
  for (const Eigen::Vector3f& v : uniquePoints(mesh.positions)) {
    std::size_t nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    bool shared = false;
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const double d = outside(planes[k], v.cast<double>());
      if (d <= kShare) members[k].push_back(v), shared = true;
      if (d < best) best = d, nearest = k;
    }
    if (!shared) members[nearest].push_back(v);
  }
  for (std::size_t k = 0; k < parts.size(); ++k)
    if (members[k].size() >= 10) parts[k].points = supportPoints(members[k]);
}

}  // namespace

/// One ConvexHull part per `*_coacd_*.stl` beside the mesh, in name order,
/// fitted to the mesh's vertices (fitPartsToMesh); without any, the hull of
/// all mesh vertices. All STLs of the folder count, so keep one object per
/// folder (as the YCB layout does).
std::vector<CollisionPart> collisionParts(const fs::path& mesh_path, const RenderMesh& mesh) {
  std::vector<fs::path> files;
  std::error_code error;
  const fs::path folder = mesh_path.parent_path().empty() ? fs::path(".") : mesh_path.parent_path();
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
    if (entry.is_regular_file(error) && isCoacdPart(entry.path())) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<CollisionPart> parts;
  for (const fs::path& file : files) {
    CollisionPart part;
    part.points = readStlPoints(file);
    parts.push_back(std::move(part));
  }
  if (parts.empty()) {
    CollisionPart hull;
    hull.points = uniquePoints(mesh.positions);
    parts.push_back(std::move(hull));
  } else {
    fitPartsToMesh(parts, mesh);
  }
  return parts;
}

}  // namespace aom::sim
