#pragma once
// What the simulated world knows about an object: a textured render mesh for
// the camera, convex collision parts for the physics, and a default mass.
// Generated objects (milk_box_blue, soup_can, spray_bottle, cereal_box) and
// meshes from files (OBJ + MTL + PNG, PLY with vertex colours) both end up here.
//
// Object frame O: the frame the mesh is written in. For generated objects the
// origin is the centre of the bounding box and z points up in the resting pose.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <aom/types.hpp>

namespace aom::sim {

/// An RGB image. Row 0 is the top of the image; texture coordinate v = 0 is
/// the bottom row (the OBJ convention), u = 0 the left column.
struct Texture {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3

  bool empty() const { return width == 0 || height == 0; }
  /// Bilinear sample; u and v wrap around (repeat), as OBJ viewers do.
  Rgb sample(double u, double v) const;
};

/// Triangles with optional per-vertex UVs (into `ObjectModel::texture`) or
/// per-vertex colours. Vertices are not shared across UV seams: a position
/// that has two UVs appears twice.
struct RenderMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector2f> uvs;  ///< empty, or one per position
  std::vector<Rgb> colors;           ///< empty, or one per position
  std::vector<std::array<std::int32_t, 3>> faces;
};

/// One convex piece of the collision geometry, in the object frame.
struct CollisionPart {
  enum class Shape { Box, Cylinder, ConvexHull };
  Shape shape = Shape::ConvexHull;
  Pose3 T_O_P = Pose3::Identity();  ///< pose of the part in the object frame (Box, Cylinder)
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< Box: half extents; Cylinder: (radius, half height, 0)
  std::vector<Eigen::Vector3f> points;             ///< ConvexHull: points in O (the hull is computed by MuJoCo)
};

struct ObjectModel {
  std::string name;    ///< "milk_box_blue", or the mesh file's stem
  std::string source;  ///< "generated" or the file path
  RenderMesh mesh;
  Texture texture;     ///< empty when the mesh has vertex colours
  std::vector<CollisionPart> collision;
  double default_mass_kg = 0.3;

  /// Axis-aligned bounds of the render mesh in O.
  Eigen::AlignedBox3f bounds() const;
};

/// The names generateObject() knows, for messages and schema choices.
const std::vector<std::string>& generatedObjectNames();

/// Builds a generated object. Deterministic: the same name gives the same
/// mesh and texture, bit for bit. Throws aom::ConfigError("object", ...) for
/// an unknown name, listing the known ones.
ObjectModel generateObject(const std::string& name);

/// Loads a textured OBJ (+ MTL + texture image) or a PLY with vertex colours.
/// Collision: every `*_coacd_*.stl` file beside the mesh, one convex part each;
/// without them, one convex hull of all vertices. Throws
/// aom::ConfigError("object", ...) naming the file and what is wrong (missing,
/// unreadable, no faces, texture missing) with the fix.
ObjectModel loadMeshObject(const std::string& path);

}  // namespace aom::sim
