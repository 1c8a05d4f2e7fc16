#pragma once
// Parameters shared by the coarse-to-fine ICP plugins of this library: the
// levels (voxel size, correspondence distance, iterations), the point budget,
// normal estimation, convergence and acceptance.
#include <cstdint>
#include <vector>

#include <aom/params.hpp>

#include "icp_math.hpp"

namespace aom::registration {

struct Level {
  double voxel = 0.0;         ///< metres; 0 = no downsampling
  double max_distance = 0.0;  ///< metres
  int iterations = 0;
};

struct IcpSettings {
  std::vector<Level> levels;  ///< coarse to fine
  std::size_t source_budget = 0;
  int normal_neighbours = 10;
  double rotation_tolerance = 0.0;     ///< rad
  double translation_tolerance = 0.0;  ///< m
  double update_sigma_tolerance = 0.0; ///< standard deviations; 0: off
  std::size_t min_points = 0;
  Acceptance acceptance;
};

struct LevelDefaults {
  std::vector<double> voxels;
  std::vector<double> distances;
  std::vector<std::int64_t> iterations;
  std::int64_t source_budget = 3000;
  std::int64_t normal_neighbours = 10;  ///< 0: the plugin has no such parameter
  double rotation_tolerance = 1e-5;     ///< rad
  double translation_tolerance = 1e-5;  ///< m
  double update_sigma_tolerance = 0.0;  ///< 0: off
};

/// Declares voxel_sizes, max_correspondence_distances, max_iterations,
/// source_budget, normal_neighbours (unless its default is 0), rotation_tolerance,
/// translation_tolerance, update_sigma_tolerance, min_points, min_fitness, degeneracy_threshold.
void declareIcpSettings(ParamSchema& schema, const LevelDefaults& defaults);

/// Reads them back; the three level lists must have one entry per level and
/// the voxel sizes must not grow from coarse to fine (ConfigError otherwise).
IcpSettings readIcpSettings(const Params& params);

/// Declares min_fitness and degeneracy_threshold (the adapters have no levels).
void declareAcceptance(ParamSchema& schema);
Acceptance readAcceptance(const Params& params);

}  // namespace aom::registration
