#pragma once
// Builds the simulated world, camera and arm through the host, exactly as a
// run does, from a few lines of config.
#include <memory>
#include <string>

#include <aom/arm.hpp>
#include <aom/camera.hpp>
#include <aom/world.hpp>

#include "aom/core/config.hpp"
#include "aom/core/ground_truth_access.hpp"
#include "aom/core/instances.hpp"

namespace aom::test {

class SimHost {
 public:
  /// `yaml` holds the instances; ids world, camera and arm are looked up.
  explicit SimHost(const std::string& yaml);
  ~SimHost();
  World& world() const;
  Camera& camera() const;
  Arm& arm() const;
  /// Ground truth, allowed in the world's own tests only.
  const GroundTruth& truth() const { return *GroundTruthAccess::of(world()); }
  core::InstanceSet& instances() const { return *instances_; }
  const std::string& runDirectory() const { return run_directory_; }

 private:
  std::string run_directory_;
  core::PluginRegistry registry_;
  core::RunLog log_{LogLevel::Warn};
  std::unique_ptr<core::InstanceSet> instances_;
};

/// Rotation of the object about the table normal, radians, from its pose.
double yawOf(const Pose3& T_W_O);
/// Angle between the object's z axis and the table normal, radians.
double tiltOf(const Pose3& T_W_O);

}  // namespace aom::test
