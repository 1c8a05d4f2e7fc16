#pragma once
// Frames of the simulated milk box with their ground truth, for perception
// tests and benchmarks. Ground truth here is for checking results only.
#include <string>
#include <vector>

#include <aom/types.hpp>

namespace aom::test {

struct TruthFrame {
  RgbdFrame frame;
  Pose3 T_W_O = Pose3::Identity();  ///< true object pose when the frame was taken
  ImageMask mask;                   ///< object pixels (from depth: above the table, near the object)
  PointCloud object_W;              ///< object points in the table frame, with colours and pixel indices
};

/// One frame of `object` (a generated name) standing at `yaw_deg` about the
/// table normal, seen by the default Kinect camera. `noise`: "kinect_v1" or "none".
TruthFrame frameAtYaw(double yaw_deg, const std::string& noise = "kinect_v1", const std::string& object = "milk_box_blue",
                      std::uint64_t seed = 1);

/// A rotation loop: frames of the object after each of `pushes` pushes that
/// turn it about the table normal (pushes chosen from ground truth, allowed in
/// perception tests until the push planner exists).
std::vector<TruthFrame> rotationLoop(int pushes, const std::string& noise = "kinect_v1", std::uint64_t seed = 1);

/// Object pixels and points of a frame: valid depth, above the table by
/// `min_height`, within `radius` of the table-frame point `centre`.
void extractObject(TruthFrame& frame, const Eigen::Vector3d& centre, double radius = 0.25, double min_height = 0.004);

/// Rotation angle (deg) and translation (m) of the error between two transforms.
double rotationErrorDeg(const Pose3& estimate, const Pose3& truth);
double translationError(const Pose3& estimate, const Pose3& truth);

}  // namespace aom::test
