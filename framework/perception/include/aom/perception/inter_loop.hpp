#pragma once
// Registering one rotation loop's partial model to the model so far: ICP from
// the motion the arm was asked for; when ICP's fitness stays low, a global
// registration (PCL FPFH + SampleConsensusPrerejective) refined by ICP.
#include <aom/registration.hpp>

namespace aom::perception {

struct InterLoopOptions {
  double min_fitness = 0.6;        ///< below this, the ICP result is not trusted
  double voxel = 0.004;            ///< downsampling for the global step, metres
  double feature_radius = 0.025;   ///< FPFH radius, metres
  double normal_radius = 0.01;     ///< normals for FPFH, metres
  int ransac_iterations = 20000;
  int global_attempts = 4;          ///< global candidates, refined and compared with the prior
  double inlier_distance = 0.006;  ///< metres
  unsigned seed = 1;
};

struct InterLoopResult {
  RegistrationResult registration;  ///< the final refinement
  bool used_global = false;         ///< the fallback ran
  bool succeeded = false;           ///< final fitness >= min_fitness
};

/// `loop_model`: the new loop's model (source); `model`: the model so far
/// (target); `prior`: T_model_loop from the arm's intended motion.
InterLoopResult registerLoop(const PointCloud& loop_model, const PointCloud& model, const Pose3& prior,
                             Registration& icp, const InterLoopOptions& options = {});

/// Where the model's support face stands above the table (z = 0 of the loop
/// frame) once the model is put into the new loop's frame by `T_M_L`: the
/// median height of the model's points in the lowest `band` (from the 0.5 %
/// quantile up, so stray points below do not count). 0 when registration put
/// the model on the table as the object stands.
double supportHeightAboveTable(const PointCloud& model, const Pose3& T_M_L, double band = 0.002);

/// `T_M_L` moved along the table normal so that the model's support face
/// lies on the table (supportHeightAboveTable becomes 0). Why: the object
/// rests on the table in every loop, but when the loops overlap only on a
/// round side (a can put on its top), ICP leaves the slide along the axis
/// free and stopped 6-7 mm off; the table fixes it.
Pose3 levelledOnTable(const Pose3& T_M_L, double height_above_table);

/// The motion nearest `T` (a motion in table coordinates, z = the table
/// normal) that keeps an object on the face it stands on: a turn about the
/// table normal and a shift along the table. The turn is T's about the normal
/// (the rotation about z nearest T's in Frobenius norm); `pivot` (the object's
/// centroid) lands where T puts it along the table and keeps its height.
Pose3 planarMotion(const Pose3& T, const Eigen::Vector3d& pivot);

}  // namespace aom::perception
