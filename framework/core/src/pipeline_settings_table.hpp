#pragma once
// The one list of the `pipeline:` section's settings (pipeline_settings.cpp
// builds the schema and the typed settings from it; the settings test walks
// it to check that the two agree).
#include "aom/core/pipeline_settings.hpp"

namespace aom::core {

/// Every setting of the `pipeline:` section, once: key, member, default,
/// unit, range and description. `Declare` either adds it to the schema
/// (Declaring) or reads it into the typed settings (Filling), so the two
/// cannot disagree.
template <class Declare>
void declareSettings(Declare& d) {
  using S = PipelineSettings;
  // Inner loop: one rotation of the object on its current support.
  d.real("loop_degrees", &S::loop_degrees, 360.0, "deg", "accumulated rotation about the table normal that closes a loop").range(90, 720);
  d.integer("max_pushes_per_loop", &S::max_pushes_per_loop, 60, "", "pushes after which a loop is closed whatever it turned").range(2, 1000);
  d.integer("camera_retries", &S::camera_retries, 5, "", "captures in a row that may fail with a device error (a dropped frame) "
            "before the run stops with what it has")
      .range(1, 100);
  d.integer("max_failed_pushes", &S::max_failed_pushes, 3, "", "consecutive failed pushes or registrations before the loop ends early")
      .range(1, 100);
  d.real("min_step_fitness", &S::min_step_fitness, 0.3, "", "registration fitness below which a step is re-captured and re-planned")
      .range(0.0, 1.0);
  // The camera's check of every push (the arm reports only what it felt).
  d.real("tip_max_tilt_deg", &S::tip_max_tilt_deg, 10.0, "deg",
         "a push whose registered motion turns the table normal further than this tipped the object (a push turns "
         "it about the normal; registration errors stay below a degree)")
      .range(0.5, 90.0);
  d.real("tip_max_height_change", &S::tip_max_height_change, 0.004, "m",
         "... or that moves the top of the segmented object (its 98th height percentile) by more than this; over "
         "a thousand points it moves far less than one pixel's depth noise while the object only turns")
      .range(0.001, 0.5);
  // The camera's check of every support change.
  d.real("stance_min_fitness", &S::stance_min_fitness, 0.4, "",
         "the first view after a support change must register to the model with at least this fitness for its "
         "stance to count as recognised (part of the view is the newly shown side, which the model lacks)")
      .range(0.0, 1.0);
  d.real("stance_max_conflict", &S::stance_max_conflict, 0.25, "",
         "... and may put at most this share of the model where the camera sees through (a model point more "
         "than 1 cm in front of the measured depth)")
      .range(0.0, 1.0);
  d.flag("planar_motion", &S::planar_motion, false,
         "a push slides the object on the face it stands on: after the loop optimiser each frame's pose in its "
         "loop is projected onto a turn about the table normal and a shift along the table (depth noise on a "
         "small object otherwise tilts frames by a degree or two); a push that tips the object is caught before");
  d.integer("non_neighbour_stride", &S::non_neighbour_stride, 3, "", "every n-th frame also gets an edge to the frame two ahead").range(1, 100);
  // Model.
  d.real("model_voxel", &S::model_voxel, 0.002, "m", "voxel of the fused model (model.ply)").range(0.0005, 0.05);
  d.real("model_smoothing_radius", &S::model_smoothing_radius, 0.006, "m",
         "moving-least-squares radius for the final model (pulls the fused noise shell onto the surface; 0: off)")
      .range(0.0, 0.05);
  d.real("model_smoothing_max_normal_deg", &S::model_smoothing_max_normal_deg, 180.0, "deg",
         "final smoothing: fit each point's plane only to the neighbours whose normal is within this angle of its "
         "own (keeps edges sharp; 180: all neighbours)")
      .range(0.0, 180.0);
  d.choice("model_merge_outlier_filter", &S::model_merge_outlier_filter, "global", {"global", "local"},
           "outlier removal after a loop is merged into the model: global = a point's mean distance to its 20 "
           "nearest against the whole model's (thins out a face that only the new loop saw, sparsely, e.g. at a "
           "grazing angle); local = against its neighbours' own (drops isolated points, keeps such faces). Each "
           "loop's own fused frames are always filtered globally");
  d.real("inter_loop_min_fitness", &S::inter_loop_min_fitness, 0.6, "", "ICP fitness below which inter-loop registration goes global")
      .range(0.0, 1.0);
  d.flag("inter_loop_table_contact", &S::inter_loop_table_contact, true,
         "after inter-loop registration, put the model's support face on the table if it stands off it (the "
         "object rests there; ICP leaves the slide along a can's axis free)");
  d.real("inter_loop_table_tolerance", &S::inter_loop_table_tolerance, 0.0015, "m",
         "... only when the support face stands further than this above or below the table (depth noise)")
      .range(0.0, 0.05);
  // Planning.
  d.choice("obb_method", &S::obb_method, "upright", {"upright", "full_3d"}, "OBB of the model: z along the table normal, or CGAL 3-D");
  d.real("map_voxel", &S::map_voxel, 0.003, "m", "voxel of the five-state map").range(0.0005, 0.05);
  d.real("map_margin", &S::map_margin, 0.015, "m", "map margin around the OBB on every side").range(0.0, 0.5);
  d.real("map_carve_margin", &S::map_carve_margin, 0.003, "m",
         "voxels this close in front of a measured point are not carved (depth noise would carve false holes)")
      .range(0.0, 0.05);
  d.integer("map_max_mb", &S::map_max_mb, 512, "MB", "refuse voxel maps larger than this").range(1, 65536);
  d.real("expected_push_deg", &S::expected_push_deg, 15.0, "deg",
         "rotation per push assumed for the simulated views when no loop has measured it yet")
      .range(1.0, 90.0);
  d.real("min_push_width", &S::min_push_width, 0.04, "m", "pushability: narrower footprint side on the new support").range(0.0, 1.0);
  d.real("max_height_ratio", &S::max_height_ratio, 1.5, "",
         "pushability: height over the narrower footprint side on the new support; taller stances tip when pushed")
      .range(0.1, 100.0);
  d.real("tip_friction", &S::tip_friction, 0.3, "",
         "tips (a push near the top that turns the object onto the opposite side): the table friction they rely "
         "on; a tip whose centre of mass lies farther from its edge than this times the push height would slide "
         "the object instead, and is infeasible")
      .range(0.01, 2.0);
  d.integer("min_ocplane_voxels", &S::min_ocplane_voxels, 30, "", "the model is complete when fewer unseen-surface voxels remain").atLeast(0);
  d.real("complete_ocplane_fraction", &S::complete_ocplane_fraction, 0.001, "",
         "... or when the unseen-surface voxels are at most this share of the map's voxels")
      .range(0.0, 1.0);
  d.integer("max_loops", &S::max_loops, 4, "", "rotation loops at most, the first included").range(1, 50);
  d.integer("max_support_change_attempts", &S::max_support_change_attempts, 3, "", "next-best tasks tried when a support change fails").range(1, 21);
}

}  // namespace aom::core
