#include "objects_builder.hpp"

#include <cmath>

namespace aom::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

UvRect uvRectOfPixels(int x, int y, int w, int h, int atlas_width, int atlas_height) {
  UvRect uv;
  uv.u0 = float(double(x) / atlas_width);
  uv.u1 = float(double(x + w) / atlas_width);
  uv.v1 = float(1.0 - double(y) / atlas_height);  // row y is the top edge: the highest v
  uv.v0 = float(1.0 - double(y + h) / atlas_height);
  return uv;
}

std::vector<double> profileArcLengths(const std::vector<LathePoint>& profile) {
  std::vector<double> arc(profile.size(), 0.0);
  for (std::size_t j = 1; j < profile.size(); ++j) {
    arc[j] = arc[j - 1] + std::hypot(profile[j].r - profile[j - 1].r, profile[j].z - profile[j - 1].z);
  }
  return arc;
}

FaceAxes boxFaceAxes(BoxFace face) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  switch (face) {
    case kPlusX: return {x, y, z};
    case kMinusX: return {-x, -y, z};
    case kPlusY: return {y, -x, z};
    case kMinusY: return {-y, x, z};
    case kPlusZ: return {z, x, y};
    default: return {-z, x, -y};  // the bottom read from below, +x still to the right
  }
}

std::int32_t MeshBuilder::addVertex(const Eigen::Vector3d& p, const Eigen::Vector2f& uv) {
  mesh_.positions.push_back(p.cast<float>());
  mesh_.uvs.push_back(uv);
  return std::int32_t(mesh_.positions.size() - 1);
}

void MeshBuilder::addTriangle(std::size_t a, std::size_t b, std::size_t c) {
  mesh_.faces.push_back({std::int32_t(a), std::int32_t(b), std::int32_t(c)});
}

void MeshBuilder::addBox(const Eigen::Isometry3d& T, const Eigen::Vector3d& half, const std::array<UvRect, 6>& uv) {
  for (int f = 0; f < 6; ++f) {
    const FaceAxes axes = boxFaceAxes(BoxFace(f));
    const Eigen::Vector3d centre = axes.normal.cwiseProduct(half);
    const Eigen::Vector3d a = axes.right.cwiseProduct(half), b = axes.up.cwiseProduct(half);
    const std::size_t first = vertexCount();
    addVertex(T * (centre - a - b), uv[f].at(0, 0));
    addVertex(T * (centre + a - b), uv[f].at(1, 0));
    addVertex(T * (centre + a + b), uv[f].at(1, 1));
    addVertex(T * (centre - a + b), uv[f].at(0, 1));
    addTriangle(first, first + 1, first + 2);
    addTriangle(first, first + 2, first + 3);
  }
}

void MeshBuilder::addLathe(const Eigen::Isometry3d& T, const std::vector<LathePoint>& profile, int segments,
                           const UvRect& side, const UvRect* bottom_cap, const UvRect* top_cap) {
  const std::vector<double> arc = profileArcLengths(profile);
  const std::size_t first = vertexCount();
  const std::size_t ring = std::size_t(segments) + 1;  // the seam vertex appears at u0 and at u1
  for (std::size_t j = 0; j < profile.size(); ++j) {
    for (int i = 0; i <= segments; ++i) {
      // i % segments: the seam's two copies get bit-identical positions (no crack).
      const double angle = 2 * kPi * (i % segments) / segments;
      const Eigen::Vector3d p(profile[j].r * std::cos(angle), profile[j].r * std::sin(angle), profile[j].z);
      addVertex(T * p, side.at(double(i) / segments, arc[j] / arc.back()));
    }
  }
  for (std::size_t j = 0; j + 1 < profile.size(); ++j) {
    for (std::size_t i = 0; i < std::size_t(segments); ++i) {
      const std::size_t b0 = first + j * ring + i, t0 = b0 + ring;
      addTriangle(b0, b0 + 1, t0 + 1);
      addTriangle(b0, t0 + 1, t0);
    }
  }
  if (bottom_cap) addCap(T, profile.front(), segments, *bottom_cap, false);
  if (top_cap) addCap(T, profile.back(), segments, *top_cap, true);
}

void MeshBuilder::addCap(const Eigen::Isometry3d& T, const LathePoint& ring, int segments, const UvRect& uv,
                         bool top) {
  const std::size_t centre = std::size_t(addVertex(T * Eigen::Vector3d(0, 0, ring.z), uv.at(0.5, 0.5)));
  for (int i = 0; i < segments; ++i) {
    const double angle = 2 * kPi * i / segments;
    const double c = std::cos(angle), s = std::sin(angle);
    // The lid is seen from outside: from above u follows +x and v +y; from below v follows -y.
    addVertex(T * Eigen::Vector3d(ring.r * c, ring.r * s, ring.z), uv.at(0.5 + 0.5 * c, 0.5 + (top ? 0.5 : -0.5) * s));
  }
  for (int i = 0; i < segments; ++i) {
    const std::size_t a = centre + 1 + std::size_t(i), b = centre + 1 + std::size_t((i + 1) % segments);
    if (top) {
      addTriangle(centre, a, b);
    } else {
      addTriangle(centre, b, a);
    }
  }
}

void MeshBuilder::translate(const Eigen::Vector3f& offset) {
  for (Eigen::Vector3f& p : mesh_.positions) p += offset;
}

CollisionPart MeshBuilder::hullPart(std::size_t first, std::size_t end) const {
  CollisionPart part;
  part.shape = CollisionPart::Shape::ConvexHull;
  part.points.assign(mesh_.positions.begin() + std::ptrdiff_t(first), mesh_.positions.begin() + std::ptrdiff_t(end));
  return part;
}

}  // namespace aom::sim
