#pragma once
// The `pipeline:` section of a config: settings of the modelling loops that
// belong to no plugin. Declared like a plugin's parameters, so the host
// validates them with the same rules and messages and `aom plugins pipeline`
// prints the table.
#include <cstdint>
#include <map>
#include <string>

#include <aom/params.hpp>

namespace aom::core {

/// The `pipeline:` section, typed: one member per key of the same name.
/// Defaults, units, ranges and descriptions are declared once, beside the
/// key, in pipeline_settings.cpp, which builds both pipelineSchema() and
/// these values from that one list; the members are zero-initialised, with
/// no defaults of their own (defaultPipelineSettings() has them).
struct PipelineSettings {
  // Inner loop: one rotation of the object on its current support.
  double loop_degrees = 0;
  int max_pushes_per_loop = 0;
  int camera_retries = 0;  ///< captures in a row that may fail with a DeviceError
  int max_failed_pushes = 0;
  double min_step_fitness = 0;
  // The camera's check of every push and support change.
  double tip_max_tilt_deg = 0;
  double tip_max_height_change = 0;
  double stance_min_fitness = 0;
  double stance_max_conflict = 0;
  bool planar_motion = false;
  int non_neighbour_stride = 0;
  // Model.
  double model_voxel = 0;
  double model_smoothing_radius = 0;
  double model_smoothing_max_normal_deg = 0;
  std::string model_merge_outlier_filter;  ///< "global" (removeStatisticalOutliers) or "local" (removeLocalOutliers)
  double inter_loop_min_fitness = 0;
  bool inter_loop_table_contact = false;
  double inter_loop_table_tolerance = 0;
  // Planning.
  std::string obb_method;
  double map_voxel = 0;
  double map_margin = 0;
  double map_carve_margin = 0;
  std::int64_t map_max_mb = 0;
  double expected_push_deg = 0;
  double min_push_width = 0;
  double max_height_ratio = 0;
  double tip_friction = 0;
  // Termination.
  std::int64_t min_ocplane_voxels = 0;
  double complete_ocplane_fraction = 0;
  int max_loops = 0;
  int max_support_change_attempts = 0;
};

/// Every key of the `pipeline:` section with its default, unit and range.
const ParamSchema& pipelineSchema();

/// The validated section (defaults filled in) as typed settings.
PipelineSettings pipelineSettings(const Params& pipeline);

/// The schema's defaults as typed settings.
PipelineSettings defaultPipelineSettings();

/// The watchdog's limits, pipeline.plugin_timeout_s.KIND (seconds; 0: not watched), by kind.
std::map<std::string, double> pluginTimeouts(const Params& pipeline);

}  // namespace aom::core
