#pragma once
// Helpers shared by the integration tests: running the aom binary, temporary
// folders, reading files.
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

namespace aom::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `aom ARGS` from the source folder with AOM_PLUGIN_PATH cleared.
CommandResult runAom(const std::string& arguments);

/// `aom run` of the fast variant of the default job that the end-to-end tests
/// use (the full job is `make run`): ORB keypoints, a 6 mm voxel map, a 3 mm
/// model and advancing-front meshing. The model's voxel sets the mesher's
/// input size, most of a short run's time; 3 mm still resolves completeness at
/// 3 mm (EndToEnd.TheMilkBoxIsModelledCompletely).
inline const std::string kFastDefaultRun =
    "run configs/default.yaml --set features.plugin=orb --set pipeline.map_voxel=0.006 "
    "--set pipeline.model_voxel=0.003 --set mesher.plugin=cgal_advancing_front ";

/// A fresh, empty folder removed at destruction.
class TempFolder {
 public:
  explicit TempFolder(const std::string& tag);
  ~TempFolder();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

std::string readFile(const std::filesystem::path& path);
std::vector<std::string> lines(const std::string& text);

/// What `body` throws, as text, or "(no error)": tests check error messages.
template <class F>
std::string errorOf(F&& body) {
  try {
    body();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace aom::test
