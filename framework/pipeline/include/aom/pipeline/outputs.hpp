#pragma once
// The run folder's files that come from the pipeline alone (no ground
// truth): model.ply, mesh.ply, model_loops.ply (which loop first saw each
// model point), obb.json, loops.csv (the method's Table 1),
// tasks.csv, steps.csv (every push's registration), registration_quality.csv with its pictures (Fig. 6), and the
// voxel map of every loop. Each is rewritten or appended as soon as its data
// exists, so a run that fails half way leaves everything up to that point.
#include <cstdint>
#include <string>
#include <vector>

#include <aom/types.hpp>

#include "aom/perception/quality.hpp"

#include "aom/planning/candidates.hpp"
#include "aom/planning/voxel_map.hpp"

namespace aom::pipeline {

struct LoopRecord;

struct ActionVerdict;

/// One push step: how the frame after the push registered (steps.csv).
struct StepRecord {
  int loop = 0;  ///< 0-based; written 1-based
  int push = 0;  ///< the loop's push count, as verdicts.csv's "push N"
  std::string verdict;
  bool kept = false;
  double fitness = 0, rmse_m = 0;
  int keypoint_inliers = 0;
  bool identity_guess = false;  ///< the features fell back to identity
};

class Outputs {
 public:
  explicit Outputs(std::string run_directory);
  const std::string& directory() const { return directory_; }

  /// The files written row by row (a resumed run cuts them back; checkpoint.hpp).
  static std::vector<std::string> appendedFiles();

  void writeModel(const PointCloud& model_M) const;
  void writeMesh(const TriangleMesh& mesh) const;
  /// model_loops.ply: one uchar property `loop` a vertex, in model.ply's order
  /// (perception::firstLoopLabels; `radius_m` is named in its comment).
  void writeModelLoops(const std::vector<std::uint8_t>& loop_of_point, double radius_m) const;
  void writeObb(const Obb& obb) const;
  void writeLoopRow(const LoopRecord& loop) const;
  void writeTasks(int loop, const std::vector<planning::CandidateEvaluation>& candidates) const;
  void writeVerdict(const ActionVerdict& verdict) const;
  void writeStep(const StepRecord& step) const;
  /// K = 100 mean distance and neighbours within 3 mm of the merged loop,
  /// before (chained pairwise poses) and after loop optimisation.
  struct RegistrationQuality {
    perception::QualityFigures before, after;
  };
  /// `threads`: as perception::computeQuality (0: every core).
  static RegistrationQuality registrationQuality(const std::vector<PointCloud>& before,
                                                 const std::vector<PointCloud>& after, std::size_t threads = 0);
  void writeRegistrationQuality(int loop, const RegistrationQuality& quality) const;
  void writeMap(int loop, const planning::VoxelMap& map) const;

 private:
  std::string path(const std::string& name) const;
  std::string directory_;
};

}  // namespace aom::pipeline
