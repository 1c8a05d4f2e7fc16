// PLY meshes of the simulated objects (sim::loadMeshObject on a .ply: vertex
// colours, faces; ASCII or binary). The collision part is then the hull of
// its vertices (no *_coacd_*.stl beside it).
#include <aom/errors.hpp>

#include "fuzz_support.hpp"
#include "object_model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aom;
  const std::string path =
      fuzz::write(fuzz::scratch("mesh_ply") / "object.ply", {reinterpret_cast<const char*>(data), size});
  try {
    (void)sim::loadMeshObject(path);
  } catch (const Error&) {
  }
  return 0;
}
