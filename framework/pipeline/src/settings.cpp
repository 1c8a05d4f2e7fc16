// Typed pipeline settings from the validated `pipeline:` section, and the
// plugins of the run's slots.
#include <aom/errors.hpp>

#include "aom/core/instances.hpp"
#include "aom/pipeline/pipeline.hpp"

namespace aom::pipeline {

Settings settingsFrom(const Params& p) {
  Settings s;
  s.loop_degrees = p.real("loop_degrees");
  s.max_pushes_per_loop = int(p.integer("max_pushes_per_loop"));
  s.max_failed_pushes = int(p.integer("max_failed_pushes"));
  s.camera_retries = int(p.integer("camera_retries"));
  s.min_step_fitness = p.real("min_step_fitness");
  s.tip_max_tilt_deg = p.real("tip_max_tilt_deg");
  s.tip_max_height_change = p.real("tip_max_height_change");
  s.stance_min_fitness = p.real("stance_min_fitness");
  s.stance_max_conflict = p.real("stance_max_conflict");
  s.planar_motion = p.flag("planar_motion");
  s.non_neighbour_stride = int(p.integer("non_neighbour_stride"));
  s.model_voxel = p.real("model_voxel");
  s.model_smoothing_radius = p.real("model_smoothing_radius");
  s.model_smoothing_max_normal_deg = p.real("model_smoothing_max_normal_deg");
  s.model_merge_outlier_filter = p.text("model_merge_outlier_filter");
  s.inter_loop_min_fitness = p.real("inter_loop_min_fitness");
  s.inter_loop_table_contact = p.flag("inter_loop_table_contact");
  s.inter_loop_table_tolerance = p.real("inter_loop_table_tolerance");
  s.obb_method = p.text("obb_method");
  s.map.voxel = p.real("map_voxel");
  s.map.margin = p.real("map_margin");
  s.map.max_bytes = p.integer("map_max_mb") << 20;
  s.map.carve_margin = p.real("map_carve_margin");
  s.expected_push_deg = p.real("expected_push_deg");
  s.candidates.expected_push_deg = s.expected_push_deg;
  s.candidates.min_push_width = p.real("min_push_width");
  s.candidates.max_height_ratio = p.real("max_height_ratio");
  s.candidates.tip_friction = p.real("tip_friction");
  s.termination.min_ocplane_voxels = p.integer("min_ocplane_voxels");
  s.termination.complete_ocplane_fraction = p.real("complete_ocplane_fraction");
  s.termination.max_loops = int(p.integer("max_loops"));
  s.max_support_change_attempts = int(p.integer("max_support_change_attempts"));
  return s;
}

Plugins pluginsFrom(const core::InstanceSet& instances) {
  Plugins p;
  std::string missing;
  const auto slot = [&](auto*& into, bool required = true) {
    using Kind = std::remove_pointer_t<std::remove_reference_t<decltype(into)>>;
    into = instances.get<Kind>(Kind::kKind);
    if (into == nullptr && required) missing += std::string(missing.empty() ? "" : ", ") + Kind::kKind;
  };
  slot(p.camera);
  slot(p.arm);
  slot(p.segmenter);
  slot(p.features);
  slot(p.registration);
  slot(p.loop_optimizer);
  slot(p.push_planner);
  slot(p.grasp);
  slot(p.stability);
  slot(p.scorer);
  slot(p.mesher, false);
  if (!missing.empty())
    throw Error("the modelling pipeline needs an instance in each of the slots " + missing +
                "; add them to the config (configs/default.yaml shows one of each)");
  return p;
}

}  // namespace aom::pipeline
