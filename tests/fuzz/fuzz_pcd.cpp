// Organised PCD clouds (aom import, aom segment): scene::readOrganisedPcd,
// which reads through PCL's PCDReader.
#include <aom/errors.hpp>

#include "aom/scene/frame_sources.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aom;
  const std::string path = fuzz::write(fuzz::scratch("pcd") / "frame.pcd", {reinterpret_cast<const char*>(data), size});
  try {
    const scene::OrganisedCloud cloud = scene::readOrganisedPcd(path);
    const scene::IntrinsicsFit fit = scene::fitIntrinsics(cloud);  // what aom import does next
    (void)scene::frameFromCloud(cloud, fit.K);
  } catch (const Error&) {
  }
  return 0;
}
