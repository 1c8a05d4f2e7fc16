#pragma once
// Where the tests find ../shared/data (YCB meshes, robot models, regression
// inputs): $AOM_SHARED_DATA, else ../shared/data beside the source folder. An
// empty variable counts as unset, as ${AOM_SHARED_DATA:-...} in the configs.
#include <cstdlib>
#include <filesystem>

namespace aom::test {

inline std::filesystem::path sharedDataFolder() {
  const char* env = std::getenv("AOM_SHARED_DATA");
  if (env != nullptr && *env != '\0') return env;
  return std::filesystem::path(AOM_SOURCE_DIR) / ".." / "shared" / "data";
}

}  // namespace aom::test
