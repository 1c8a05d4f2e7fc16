#pragma once
// Kind "mesher" (optional): a watertight mesh from the final model points.
#include <string>

#include "kind_checks.hpp"
#include "plugin.hpp"
#include "types.hpp"

namespace aom {

class Mesher : public Plugin {
 public:
  static constexpr const char* kKind = "mesher";
  const char* kind() const final { return kKind; }

  TriangleMesh reconstruct(const PointCloud& points) {
    detail::checkCloud(points, context(), "points");
    detail::requireInput(!points.empty(), context(), "cannot mesh an empty cloud");
    TriangleMesh mesh = timed("reconstruct", [&] { return doReconstruct(points); });
    const auto n = static_cast<std::int32_t>(mesh.vertices.size());
    for (const auto& face : mesh.faces)
      for (const std::int32_t index : face)
        detail::requireResult(index >= 0 && index < n, context(),
                              "face index " + std::to_string(index) + " outside [0, " + std::to_string(n) + ")");
    detail::requireResult(mesh.colors.empty() || mesh.colors.size() == mesh.vertices.size(), context(),
                          "colors must be empty or one per vertex");
    return mesh;
  }

 protected:
  virtual TriangleMesh doReconstruct(const PointCloud& points) = 0;
};

namespace kinds { using mesher = Mesher; }

}  // namespace aom
