// pcl_icp and pcl_gicp: thin adapters over PCL's IterativeClosestPoint
// (point to point) and GeneralizedIterativeClosestPoint, parameters passed
// through. The only translation unit of this library that includes PCL
// (its registration headers are slow to compile). PCL reports a pose and a
// converged flag; correspondences, fitness, RMSE and the information matrix
// come from the same evaluation as the other plugins (icp_math), so a loop
// optimiser sees every plugin alike.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>

#include <aom/registration.hpp>

#include "cloud_ops.hpp"
#include "icp_math.hpp"
#include "kdtree.hpp"
#include "levels.hpp"

namespace aom::registration {
namespace {

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

PclCloud::Ptr toPcl(const WorkCloud& cloud) {
  PclCloud::Ptr out(new PclCloud);
  out->reserve(cloud.size());
  for (const auto& p : cloud.xyz) out->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return out;
}

/// Exposes the iteration count PCL keeps protected.
template <class Base>
class Counted : public Base {
 public:
  int iterationsDone() const { return this->nr_iterations_; }
};

/// Settings both adapters share.
struct AdapterSettings {
  int max_iterations = 50;
  double max_distance = 0.05;
  double transformation_epsilon = 0.0;
  double euclidean_fitness_epsilon = 0.0;
  double voxel = 0.0;
  std::size_t min_points = 10;
  int normal_neighbours = 10;
  Acceptance acceptance;
};

void declareAdapterSettings(ParamSchema& s, double transformation_epsilon, const std::string& epsilon_meaning) {
  s.integer("max_iterations", 50, "", "ICP iterations at most (setMaximumIterations)").range(1, 10000);
  s.real("max_correspondence_distance", 0.05, "m", "pairs farther apart are ignored (setMaxCorrespondenceDistance)")
      .range(1e-4, 10.0);
  s.real("transformation_epsilon", transformation_epsilon, epsilon_meaning == "m" ? "m" : "m^2",
         "convergence: " + epsilon_meaning + " (setTransformationEpsilon)")
      .range(0.0, 1.0);
  s.real("euclidean_fitness_epsilon", 1e-12, "m^2",
         "convergence: change of the mean squared pair distance between iterations (setEuclideanFitnessEpsilon)")
      .range(0.0, 1.0);
  s.real("voxel_size", 0.0, "m", "voxel downsampling of both clouds before PCL sees them (0 = off)").range(0.0, 0.2);
  s.integer("min_points", 10, "points",
            "fewer finite points than this in either cloud (after downsampling): PCL is not called, converged = false")
      .range(3, 1000000);
  s.integer("normal_neighbours", 10, "points", "k for the target normals of the information matrix").range(3, 64);
  declareAcceptance(s);
}

AdapterSettings readAdapterSettings(const Params& p) {
  AdapterSettings a;
  a.max_iterations = int(p.integer("max_iterations"));
  a.max_distance = p.real("max_correspondence_distance");
  a.transformation_epsilon = p.real("transformation_epsilon");
  a.euclidean_fitness_epsilon = p.real("euclidean_fitness_epsilon");
  a.voxel = p.real("voxel_size");
  a.min_points = std::size_t(p.integer("min_points"));
  a.normal_neighbours = int(p.integer("normal_neighbours"));
  a.acceptance = readAcceptance(p);
  return a;
}

/// Runs a configured PCL registration from `guess`, then evaluates its pose.
template <class Method>
RegistrationResult runPcl(Method& method, const PointCloud& source_in, const PointCloud& target_in, const Pose3& guess,
                          const AdapterSettings& a, std::size_t extra_min_points) {
  const WorkCloud source = voxelDownsample(sanitize(source_in), float(a.voxel));
  WorkCloud target = voxelDownsample(sanitize(target_in), float(a.voxel));
  const std::size_t needed = std::max(a.min_points, extra_min_points);
  if (source.size() < needed || target.size() < needed) return notAligned(guess);
  method.setMaximumIterations(a.max_iterations);
  method.setMaxCorrespondenceDistance(a.max_distance);
  method.setTransformationEpsilon(a.transformation_epsilon);
  method.setEuclideanFitnessEpsilon(a.euclidean_fitness_epsilon);
  method.setInputSource(toPcl(source));
  method.setInputTarget(toPcl(target));
  PclCloud aligned;
  method.align(aligned, guess.matrix().cast<float>());
  Pose3 T = Pose3::Identity();
  T.matrix() = method.getFinalTransformation().template cast<double>();
  if (!T.matrix().allFinite()) return notAligned(guess);
  T = orthonormalized(T);
  const KdTree tree(target.xyz);
  return guarded(evaluateAlignment(source, target, tree, T, a.max_distance, a.normal_neighbours, method.hasConverged(),
                                   method.iterationsDone(), a.acceptance),
                 guess);
}

class PclIcp final : public Registration {
 public:
  static constexpr const char* kSummary = "PCL IterativeClosestPoint (point to point), parameters passed through";

  static ParamSchema parameters() {
    ParamSchema s;
    declareAdapterSettings(s, 1e-10, "squared translation change between iterations");
    return s;
  }

 protected:
  void onConfigure(const Params& p, Context&) override { settings_ = readAdapterSettings(p); }

  RegistrationResult doAlign(const PointCloud& source, const PointCloud& target, const Pose3& guess) override {
    Counted<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>> icp;
    return runPcl(icp, source, target, guess, settings_, 0);
  }

 private:
  AdapterSettings settings_;
};

class PclGicp final : public Registration {
 public:
  static constexpr const char* kSummary = "PCL GeneralizedIterativeClosestPoint (plane to plane), parameters passed through";

  static ParamSchema parameters() {
    ParamSchema s;
    declareAdapterSettings(s, 5e-4, "m");
    s.real("rotation_epsilon", 2e-3, "rad", "convergence: rotation change between iterations (setRotationEpsilon)")
        .range(0.0, 1.0);
    s.integer("correspondence_randomness", 20, "points",
              "k nearest neighbours of each point's covariance (setCorrespondenceRandomness)")
        .range(3, 200);
    s.integer("maximum_optimizer_iterations", 20, "", "BFGS iterations per ICP iteration (setMaximumOptimizerIterations)")
        .range(1, 1000);
    return s;
  }

 protected:
  void onConfigure(const Params& p, Context&) override {
    settings_ = readAdapterSettings(p);
    rotation_epsilon_ = p.real("rotation_epsilon");
    k_ = int(p.integer("correspondence_randomness"));
    optimizer_iterations_ = int(p.integer("maximum_optimizer_iterations"));
  }

  RegistrationResult doAlign(const PointCloud& source, const PointCloud& target, const Pose3& guess) override {
    Counted<pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>> gicp;
    gicp.setRotationEpsilon(rotation_epsilon_);
    gicp.setCorrespondenceRandomness(k_);
    gicp.setMaximumOptimizerIterations(optimizer_iterations_);
    // Covariances need k neighbours per point: fewer points than that is not a cloud GICP can use.
    return runPcl(gicp, source, target, guess, settings_, std::size_t(k_) + 1);
  }

 private:
  AdapterSettings settings_;
  double rotation_epsilon_ = 2e-3;
  int k_ = 20;
  int optimizer_iterations_ = 20;
};

}  // namespace

AOM_PLUGIN(registration, PclIcp, "pcl_icp")
AOM_PLUGIN(registration, PclGicp, "pcl_gicp")

}  // namespace aom::registration
