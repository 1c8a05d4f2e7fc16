#pragma once
// Model building from registered clouds: into the model frame, voxel-grid
// fusion (averaging position, colour and normal), statistical outlier
// removal. PCL stays in the .cpp files.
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
PointCloud smoothSurface(const PointCloud& cloud, double radius, int polynomial_order = 1);

/// Drops points whose mean distance to their `neighbours` nearest exceeds the
/// global mean by `std_ratio` standard deviations.
PointCloud removeStatisticalOutliers(const PointCloud& cloud, int neighbours = 20, double std_ratio = 2.0);

}  // namespace aom::perception
