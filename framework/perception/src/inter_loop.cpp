#include "aom/perception/inter_loop.hpp"

#include <algorithm>

#include <Eigen/Eigenvalues>
#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/registration/sample_consensus_prerejective.h>
#include <pcl/search/kdtree.h>

namespace aom::perception {

namespace {

using Cloud = pcl::PointCloud<pcl::PointNormal>;
using Features = pcl::PointCloud<pcl::FPFHSignature33>;

Cloud::Ptr downsampled(const PointCloud& cloud, double voxel, double normal_radius) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr points(new pcl::PointCloud<pcl::PointXYZ>), sparse(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : cloud.xyz) points->push_back({p.x(), p.y(), p.z()});
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(points);
  grid.setLeafSize(float(voxel), float(voxel), float(voxel));
  grid.filter(*sparse);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::PointNormal> normals;
  normals.setInputCloud(sparse);
  normals.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  normals.setRadiusSearch(normal_radius);
  // Orient normals away from the cloud's centre: these are closed-ish object models.
  Eigen::Vector4f centre;
  pcl::compute3DCentroid(*sparse, centre);
  Cloud::Ptr out(new Cloud);
  normals.compute(*out);
  for (std::size_t i = 0; i < out->size(); ++i) {
    (*out)[i].getVector3fMap() = (*sparse)[i].getVector3fMap();
    Eigen::Vector3f n = (*out)[i].getNormalVector3fMap();
    if (!n.allFinite()) n = Eigen::Vector3f::UnitZ();
    if (n.dot((*sparse)[i].getVector3fMap() - centre.head<3>()) < 0) n = -n;
    (*out)[i].getNormalVector3fMap() = n;
  }
  return out;
}

Features::Ptr fpfh(const Cloud::Ptr& cloud, double radius) {
  pcl::FPFHEstimation<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> estimation;
  estimation.setInputCloud(cloud);
  estimation.setInputNormals(cloud);
  estimation.setSearchMethod(pcl::search::KdTree<pcl::PointNormal>::Ptr(new pcl::search::KdTree<pcl::PointNormal>));
  estimation.setRadiusSearch(radius);
  Features::Ptr features(new Features);
  estimation.compute(*features);
  return features;
}

std::optional<Pose3> globalAttempt(const Cloud::Ptr& s, const Features::Ptr& fs, const Cloud::Ptr& t,
                                   const Features::Ptr& ft, const InterLoopOptions& o, unsigned seed) {
  pcl::SampleConsensusPrerejective<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> align;
  align.setInputSource(s);
  align.setSourceFeatures(fs);
  align.setInputTarget(t);
  align.setTargetFeatures(ft);
  align.setMaximumIterations(o.ransac_iterations);
  align.setNumberOfSamples(3);
  align.setCorrespondenceRandomness(5);
  align.setSimilarityThreshold(0.9f);
  align.setMaxCorrespondenceDistance(float(o.inlier_distance));
  align.setInlierFraction(0.25f);
  std::srand(seed);  // PCL's sample consensus draws with rand(): seed it for repeatable runs
  Cloud aligned;
  align.align(aligned);
  if (!align.hasConverged()) return std::nullopt;
  Pose3 T = Pose3::Identity();
  T.matrix() = align.getFinalTransformation().cast<double>();
  return T;
}

/// FPFH + SampleConsensusPrerejective: candidates for T_target_source
/// without a prior, one per attempt (different seeds).
std::vector<Pose3> globalCandidates(const PointCloud& source, const PointCloud& target, const InterLoopOptions& o) {
  const Cloud::Ptr s = downsampled(source, o.voxel, o.normal_radius), t = downsampled(target, o.voxel, o.normal_radius);
  if (s->size() < 10 || t->size() < 10) return {};
  const Features::Ptr fs = fpfh(s, o.feature_radius), ft = fpfh(t, o.feature_radius);
  std::vector<Pose3> candidates;
  for (int attempt = 0; attempt < o.global_attempts; ++attempt)
    if (auto T = globalAttempt(s, fs, t, ft, o, o.seed + unsigned(attempt))) candidates.push_back(*T);
  return candidates;
}

/// A candidate and its half-turn twins about the model's principal axes
/// through its centroid. A box's global solutions come in such twins that fit
/// alike; which one RANSAC finds depends on its draws (and on the PCL build),
/// so every twin is offered and the prior chooses (registerLoop).
std::vector<Pose3> withSymmetricTwins(const std::vector<Pose3>& candidates, const PointCloud& model) {
  if (model.empty()) return candidates;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : model.xyz) centroid += p.cast<double>();
  centroid /= double(model.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : model.xyz) covariance += (p.cast<double>() - centroid) * (p.cast<double>() - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(covariance);
  std::vector<Pose3> all;
  for (const Pose3& T : candidates) {
    all.push_back(T);
    for (int axis = 0; axis < 3; ++axis) {
      Pose3 half_turn = Pose3::Identity();
      half_turn.linear() = Eigen::AngleAxisd(M_PI, axes.eigenvectors().col(axis)).toRotationMatrix();
      half_turn.translation() = centroid - half_turn.linear() * centroid;
      all.push_back(half_turn * T);
    }
  }
  return all;
}

}  // namespace

InterLoopResult registerLoop(const PointCloud& loop_model, const PointCloud& model, const Pose3& prior, Registration& icp,
                             const InterLoopOptions& options) {
  InterLoopResult result;
  result.registration = icp.align(loop_model, model, prior);
  if (result.registration.fitness >= options.min_fitness) {
    result.succeeded = true;
    return result;
  }
  // Symmetric objects (a box!) give several global solutions that fit equally
  // well; the arm's prior, though off, tells them apart: among the refined
  // candidates that fit, keep the one nearest the prior.
  result.used_global = true;
  double best_angle = INFINITY;
  for (const Pose3& candidate : withSymmetricTwins(globalCandidates(loop_model, model, options), model)) {
    const RegistrationResult refined = icp.align(loop_model, model, candidate);
    const double angle = Eigen::AngleAxisd(refined.T_target_source.linear() * prior.linear().transpose()).angle();
    const bool fits = refined.fitness >= options.min_fitness;
    if ((fits && angle < best_angle) || (!result.succeeded && refined.fitness > result.registration.fitness)) {
      result.registration = refined;
      result.succeeded = fits;
      if (fits) best_angle = angle;
    }
  }
  return result;
}

double supportHeightAboveTable(const PointCloud& model, const Pose3& T_M_L, double band) {
  if (model.empty()) return 0.0;
  const Pose3 T_L_M = T_M_L.inverse();
  std::vector<double> heights;
  heights.reserve(model.size());
  for (const auto& p : model.xyz) heights.push_back((T_L_M * p.cast<double>()).z());
  std::sort(heights.begin(), heights.end());
  const double lowest = heights[std::size_t(0.005 * double(heights.size() - 1))];
  const auto end = std::upper_bound(heights.begin(), heights.end(), lowest + band);
  const auto begin = std::lower_bound(heights.begin(), heights.end(), lowest);
  return *(begin + (end - begin) / 2);
}

Pose3 levelledOnTable(const Pose3& T_M_L, double height_above_table) {
  Pose3 down = Pose3::Identity();
  down.translation().z() = -height_above_table;  // in the loop frame: T_L_M' = down * T_L_M
  return (down * T_M_L.inverse()).inverse();
}

Pose3 planarMotion(const Pose3& T, const Eigen::Vector3d& pivot) {
  const Eigen::Matrix3d& R = T.linear();
  const double yaw = std::atan2(R(1, 0) - R(0, 1), R(0, 0) + R(1, 1));
  Pose3 planar = Pose3::Identity();
  planar.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Vector3d moved = T * pivot;
  moved.z() = pivot.z();
  planar.translation() = moved - planar.linear() * pivot;
  return planar;
}

}  // namespace aom::perception
