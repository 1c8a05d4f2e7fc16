#pragma once
// Model building from registered clouds: into the model frame, voxel-grid
// fusion (averaging position, colour and normal), statistical outlier
// removal. PCL stays in the .cpp files.
#include <cstdint>
#include <vector>

#include <aom/types.hpp>

namespace aom::perception {

/// Points (and normals) mapped by T.
PointCloud transformed(const PointCloud& cloud, const Pose3& T);

/// One point per occupied voxel of edge `voxel` (m): the mean position, mean
/// colour and re-normalised mean normal of the points that fall in it.
PointCloud fuseVoxelGrid(const std::vector<PointCloud>& clouds, double voxel);

/// First-order moving least squares: every point projected onto the plane
/// fitted to its Gaussian-weighted neighbours within `radius` (m), normals
/// from that plane (oriented like the input's), colours kept. Fused depth noise forms a shell a few millimetres thick; this
/// pulls it onto the surface. radius <= 0 returns the cloud unchanged.
/// max_normal_deg < 180 (and a cloud with normals): a neighbour whose normal
/// turns more than that from the point's own does not count, so the faces on
/// either side of an edge are fitted apart and the edge is not rounded off.
PointCloud smoothSurface(const PointCloud& cloud, double radius, int polynomial_order = 1, double max_normal_deg = 180.0);

/// Drops points whose mean distance to their `neighbours` nearest exceeds the
/// global mean by `std_ratio` standard deviations.
PointCloud removeStatisticalOutliers(const PointCloud& cloud, int neighbours = 20, double std_ratio = 2.0);

/// Density-normalised statistical outlier removal: each point's mean distance
/// to its `neighbours` nearest is divided by the median of the same figure over
/// those neighbours, and points whose ratio exceeds the global mean ratio by
/// `std_ratio` standard deviations are dropped. An isolated point stands far
/// from neighbours that stand close to theirs (ratio well above 1); a surface
/// that is only sampled more sparsely (seen in fewer frames, or at a grazing
/// angle) has ratios near 1 and is kept, where removeStatisticalOutliers
/// compares every point with the whole cloud's spacing and thins it out.
/// Channels of the kept points are copied unchanged.
PointCloud removeLocalOutliers(const PointCloud& cloud, int neighbours = 20, double std_ratio = 2.0);

/// For each point of `model`, the first of `loops` (counted from 1) with a
/// point within `radius` (m) of it: which loop's frames first saw that part of
/// the surface (model_loops.ply). 0 when no loop has a point that close; a loop
/// after the 255th counts as the 255th. Deterministic (each label is its own
/// point's); throws InvalidInputError unless radius > 0.
std::vector<std::uint8_t> firstLoopLabels(const std::vector<Eigen::Vector3f>& model,
                                          const std::vector<std::vector<Eigen::Vector3f>>& loops, double radius);

}  // namespace aom::perception
