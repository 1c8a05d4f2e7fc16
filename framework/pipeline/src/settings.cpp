// Typed pipeline settings from the validated `pipeline:` section, and the
// plugins of the run's slots.
#include <aom/errors.hpp>

#include "aom/core/instances.hpp"
#include "aom/core/pipeline_settings.hpp"
#include "aom/pipeline/pipeline.hpp"

namespace aom::pipeline {

Settings settingsFrom(const Params& p) {
  Settings s;
  static_cast<core::PipelineSettings&>(s) = core::pipelineSettings(p);
  s.map.voxel = s.map_voxel;
  s.map.margin = s.map_margin;
  s.map.max_bytes = s.map_max_mb << 20;
  s.map.carve_margin = s.map_carve_margin;
  s.candidates.expected_push_deg = s.expected_push_deg;
  s.candidates.min_push_width = s.min_push_width;
  s.candidates.max_height_ratio = s.max_height_ratio;
  s.candidates.tip_friction = s.tip_friction;
  s.termination.min_ocplane_voxels = s.min_ocplane_voxels;
  s.termination.complete_ocplane_fraction = s.complete_ocplane_fraction;
  s.termination.max_loops = s.max_loops;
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
  slot(p.grasp_evaluator);
  slot(p.stability_checker);
  slot(p.task_scorer);
  slot(p.mesher, false);
  if (!missing.empty())
    throw Error("the modelling pipeline needs an instance in each of the slots " + missing +
                "; add them to the config (configs/default.yaml shows one of each)");
  return p;
}

}  // namespace aom::pipeline
