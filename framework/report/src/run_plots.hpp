#pragma once
// The run report's plots, each from what the folder records; a plot whose
// data the folder lacks says which file would hold it.
#include <string>
#include <vector>

#include "run_folder.hpp"

namespace aom::report {

/// One push step of the run: the registration of the frame after it.
struct PushStep {
  int loop = 0, push = 0;
  bool kept = false;
  std::string verdict;
  double fitness = 0, inliers = 0;  ///< NaN when not recorded
};
/// From steps.csv; folders written before it: the pushes of verdicts.csv
/// (fitness only).
std::vector<PushStep> pushSteps(const RunFolder& run);

/// Ocplane and occupied voxels per loop (loops.csv).
std::string voxelPlots(const RunFolder& run);
/// Each kept frame's rotation and translation error against the truth over
/// the frame index, with the loops' starts (metrics.json frame_errors).
std::string poseErrorPlots(const RunFolder& run);
/// Registration fitness and keypoint inliers of every push step, dropped
/// frames as crosses (steps.csv; older folders: fitness from verdicts.csv).
std::string registrationPlots(const RunFolder& run);
/// The method's Fig. 6 per loop: before and after loop optimisation
/// (registration_quality.csv).
std::string qualityHistograms(const RunFolder& run);
/// Θ of every candidate of every loop with its factors (tasks.csv).
std::string thetaPlots(const RunFolder& run);

}  // namespace aom::report
