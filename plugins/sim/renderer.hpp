#pragma once
// CPU ray casting of the simulated scene with Embree 3: each mesh lives in
// its own Embree scene and is instanced into the top-level scene, so moving
// the object or the gripper only updates a transform, not a BVH.
#include <limits>
#include <memory>
#include <vector>

#include "object_model.hpp"

namespace aom::sim {

class Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Adds a mesh given in its own frame. Colour comes from the texture at the
  /// hit UV when the mesh has UVs and a texture, else from its vertex colours,
  /// else `color`. Returns its handle; its pose starts at identity.
  int add(const RenderMesh& mesh, std::shared_ptr<const Texture> texture, Rgb color);
  void setPose(int handle, const Pose3& T_W_M);
  /// Rebuilds the top level after poses changed; call before casting.
  void commit();

  struct Hit {
    double t = std::numeric_limits<double>::infinity();  ///< distance along the unit ray
    Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  ///< unit, facing the ray's origin
    Rgb albedo;
    int handle = -1;
    bool valid() const { return handle >= 0; }
  };
  /// First hit along a ray; `direction` must be unit length.
  Hit cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;

  /// Sixteen coherent rays from one origin (a 4 x 4 pixel tile) in one Embree
  /// packet: several times faster than sixteen single rays on AVX-512
  /// (aom-bench-world). Unit directions;
  /// `count` (<= 16) rays are used.
  static constexpr int kPacket = 16;
  void castPacket(const Eigen::Vector3d& origin, const Eigen::Vector3f* directions, int count, Hit* hits) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aom::sim
