// The PLY readers of the framework, each on the same bytes: point clouds
// (evaluation::readPlyCloud: model.ply, ground truth), the report's readPly
// (points with a scalar property, meshes for the viewer) and the recording's
// object_mesh.ply (recording::readMeshPly).
#include <aom/errors.hpp>

#include "aom/evaluation/metrics.hpp"
#include "aom/recording/recording.hpp"
#include "fuzz_support.hpp"
#include "ply_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aom;
  const std::string path = fuzz::write(fuzz::scratch("ply_cloud") / "cloud.ply", {reinterpret_cast<const char*>(data), size});
  try {
    (void)evaluation::readPlyCloud(path);
  } catch (const Error&) {
  }
  try {
    (void)report::readPly(path, "distance_mm");
  } catch (const Error&) {
  }
  try {
    (void)recording::readMeshPly(path);
  } catch (const Error&) {
  }
  return 0;
}
