#pragma once
// Evaluation of a run folder against the simulation's truth: the model
// (model.ply, model frame = frame 0 of loop 1) against the true mesh placed by
// the true pose of that frame, and every kept frame's estimated pose
// (poses.csv) against the truth (truth_poses.csv). Used at the end of `aom
// run` and by `aom eval RUN_DIR`.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <aom/types.hpp>

namespace aom::app {

struct FramePose {
  int loop = 0, frame = 0;
  Pose3 pose = Pose3::Identity();
};

/// Appends rows `loop,frame,r00..r22,tx,ty,tz` (header when the file is new).
void appendPoses(const std::string& path, const std::vector<FramePose>& poses);
/// Throws Error naming the file and line when it cannot be read.
std::vector<FramePose> readPoses(const std::string& path);

/// accuracy_mm, accuracy_p95_mm, chamfer_mm, completeness/precision/fscore at
/// 2, 3, 5 mm, frame_errors, frame_rotation_deg_median, frame_translation_mm_median.
nlohmann::json evaluateAgainstTruth(const std::string& run_folder, const TriangleMesh& mesh_O);

/// `aom eval RUN_DIR`: rebuilds the run's world from its config.yaml for the
/// true mesh, evaluates, merges the figures into metrics.json and prints them.
int evalCommand(const std::string& run_folder);

}  // namespace aom::app
