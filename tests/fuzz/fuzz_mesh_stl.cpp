// Collision STLs of the simulated objects (`*_coacd_*.stl` beside the mesh,
// read by sim::loadMeshObject; binary or ASCII). The input is
// object_coacd_0.stl; object.ply beside it is a valid coloured cube.
#include <aom/errors.hpp>

#include "fuzz_support.hpp"
#include "object_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aom;
  const auto& dir = fuzz::scratch("mesh_stl");
  static const std::string mesh = fuzz::write(dir / "object.ply",
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 12\n"
      "property list uchar int vertex_indices\nend_header\n"
      "0 0 0 255 0 0\n0.1 0 0 255 0 0\n0.1 0.1 0 255 0 0\n0 0.1 0 255 0 0\n"
      "0 0 0.1 0 255 0\n0.1 0 0.1 0 255 0\n0.1 0.1 0.1 0 255 0\n0 0.1 0.1 0 255 0\n"
      "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n");
  fuzz::write(dir / "object_coacd_0.stl", {reinterpret_cast<const char*>(data), size});
  try {
    (void)sim::loadMeshObject(mesh);
  } catch (const Error&) {
  }
  return 0;
}
