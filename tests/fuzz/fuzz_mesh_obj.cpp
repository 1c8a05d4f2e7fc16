// OBJ meshes of the simulated objects (sim::loadMeshObject, `object: mesh:...`):
// the .obj, then after a line "#--mtl--" its material library textured.mtl.
// The folder holds a valid 4 x 4 texture.png for map_Kd to name.
#include <aom/errors.hpp>

#include "fuzz_support.hpp"
#include "object_model.hpp"
#include "objects_image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aom;
  const auto& dir = fuzz::scratch("mesh_obj");
  static const bool texture_written = [&] {
    sim::Texture texture;
    texture.width = texture.height = 4;
    texture.rgb.assign(4 * 4 * 3, 200);
    return sim::writeTextureImage(texture, (dir / "texture.png").string());
  }();
  (void)texture_written;
  const auto parts = fuzz::split(data, size, "\n#--mtl--\n");
  const std::string path = fuzz::write(dir / "textured.obj", parts[0]);
  fuzz::write(dir / "textured.mtl", parts.size() > 1 ? parts[1] : std::string_view());
  try {
    (void)sim::loadMeshObject(path);
  } catch (const Error&) {
  }
  return 0;
}
