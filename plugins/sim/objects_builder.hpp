#pragma once
// Building render meshes for the generated objects from boxes and lathe
// (revolved) shapes, each mapped onto its own region of one texture atlas.
// Internal to aom_sim_core.
#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

#include "object_model.hpp"

namespace aom::sim {

/// A rectangle in texture coordinates: u0 left, u1 right, v0 bottom, v1 top.
struct UvRect {
  float u0 = 0, v0 = 0, u1 = 1, v1 = 1;
  Eigen::Vector2f at(double s, double t) const {  ///< s, t in [0, 1] across and up the rectangle
    return {float(u0 + s * (u1 - u0)), float(v0 + t * (v1 - v0))};
  }
};

/// The texture coordinates of a pixel rectangle (x, y, width, height; row 0
/// at the top) of a width x height atlas, texel edges exactly.
UvRect uvRectOfPixels(int x, int y, int w, int h, int atlas_width, int atlas_height);

/// The faces of a box, in the order their UV regions are given.
enum BoxFace { kPlusX, kMinusX, kPlusY, kMinusY, kPlusZ, kMinusZ };

/// A box face's two in-plane directions: the image's right (a) and up (b),
/// chosen so that a x b is the outward normal and side faces stand upright.
struct FaceAxes {
  Eigen::Vector3d normal, right, up;
};
FaceAxes boxFaceAxes(BoxFace face);

/// A profile point of a lathe shape: radius and height along the axis (z).
struct LathePoint {
  double r, z;
};

/// Arc length from the first profile point to each point (the lathe's v runs along it).
std::vector<double> profileArcLengths(const std::vector<LathePoint>& profile);

/// Appends vertices and triangles. Triangles are counter-clockwise seen from
/// outside. Vertex ranges let callers turn each sub-mesh into a collision part.
class MeshBuilder {
 public:
  std::size_t vertexCount() const { return mesh_.positions.size(); }

  /// Six faces, two triangles each; the image's right/up on face k follows boxFaceAxes(k).
  void addBox(const Eigen::Isometry3d& T, const Eigen::Vector3d& half_extents, const std::array<UvRect, 6>& uv);

  /// The profile (bottom to top, every r > 0) revolved about T's z axis in
  /// `segments` steps. The side is unrolled onto `side`: u follows the angle
  /// (a seam at angle 0 where u = u0 and u = u1 meet), v the profile's arc
  /// length. Caps, when given, close the ends as fans mapped to the disc
  /// inscribed in their rectangle.
  void addLathe(const Eigen::Isometry3d& T, const std::vector<LathePoint>& profile, int segments,
                const UvRect& side, const UvRect* bottom_cap, const UvRect* top_cap);

  /// Moves every vertex (e.g. to put the origin at the centre of the bounds).
  void translate(const Eigen::Vector3f& offset);

  /// A ConvexHull collision part with the vertices [first, end).
  CollisionPart hullPart(std::size_t first, std::size_t end) const;

  RenderMesh& mesh() { return mesh_; }

 private:
  std::int32_t addVertex(const Eigen::Vector3d& p, const Eigen::Vector2f& uv);
  void addTriangle(std::size_t a, std::size_t b, std::size_t c);
  void addCap(const Eigen::Isometry3d& T, const LathePoint& ring, int segments, const UvRect& uv, bool top);

  RenderMesh mesh_;
};

}  // namespace aom::sim
