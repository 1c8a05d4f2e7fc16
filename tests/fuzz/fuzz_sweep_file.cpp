// Sweep files (aom sweep): loadSweepFile, then each cell's config resolved as
// `aom sweep` validates them. The input is sweep.yaml; the folder also holds
// base.yaml (a config with no instances) for the variants to name.
#include <aom/errors.hpp>

#include "aom/sweep/sweep_file.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aom;
  const auto& dir = fuzz::scratch("sweep");
  static const bool base_written = [&] {
    fuzz::write(dir / "base.yaml", "seed: 3\npipeline:\n  max_loops: 1\n");
    return true;
  }();
  (void)base_written;
  const std::string path = fuzz::write(dir / "sweep.yaml", {reinterpret_cast<const char*>(data), size});
  try {
    core::Problems problems;
    const sweep::SweepSpec spec = sweep::loadSweepFile(path, problems);
    if (problems.empty() && spec.variants.size() * spec.objects.size() <= 64) {  // aom sweep's own cost, not the reader's
      core::PluginRegistry registry;
      sweep::validateCellConfigs(spec, {}, registry, problems);
    }
  } catch (const Error&) {
  }
  return 0;
}
