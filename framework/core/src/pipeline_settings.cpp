#include "aom/core/pipeline_settings.hpp"


namespace aom::core {
namespace {

/// The watchdog's default limit of each kind: far above what the call takes
/// on this machine, so that only a call that will not return reaches it.
struct KindTimeout {
  const char* kind;
  double seconds;
  const char* why;
};
constexpr KindTimeout kDefaultTimeouts[] = {
    {"world", 120, "a simulated world's step"},
    {"camera", 60, "one capture (a simulated frame takes ~0.1 s)"},
    {"arm", 600, "one push or support change (a real arm's, or a person's with the manual arm: set 0 to wait "
                 "as long as it takes)"},
    {"segmenter", 60, "one segmentation"},
    {"features", 120, "one keypoint guess (ASIFT ~0.5 s a frame)"},
    {"registration", 120, "one registration"},
    {"loop_optimizer", 300, "one loop's optimisation"},
    {"push_planner", 60, "one push plan"},
    {"grasp_evaluator", 60, "one grasp check"},
    {"stability_checker", 60, "one stability check"},
    {"task_scorer", 60, "one task score"},
    {"mesher", 900, "the final meshing (the meshers keep their own max_seconds budget, well below this)"},
};

void declareTimeouts(ParamSchema& s) {
  for (const KindTimeout& t : kDefaultTimeouts)
    s.real(std::string("plugin_timeout_s.") + t.kind, t.seconds, "s",
           std::string("watchdog: a call of the ") + t.kind + " plugin longer than this stops the run with the "
               "partial model and a checkpoint to resume (" + t.why + "; 0: not watched)")
        .range(0.0, 86400.0);
}

}  // namespace

std::map<std::string, double> pluginTimeouts(const Params& pipeline) {
  std::map<std::string, double> limits;
  for (const KindTimeout& t : kDefaultTimeouts) {
    const std::string key = std::string("plugin_timeout_s.") + t.kind;
    limits[t.kind] = pipeline.has(key) ? pipeline.real(key) : t.seconds;
  }
  return limits;
}

const ParamSchema& pipelineSchema() {
  static const ParamSchema schema = [] {
    ParamSchema s;
    // Inner loop: one rotation of the object on its current support.
    s.real("loop_degrees", 360.0, "deg", "accumulated rotation about the table normal that closes a loop").range(90, 720);
    s.integer("max_pushes_per_loop", 60, "", "pushes after which a loop is closed whatever it turned").range(2, 1000);
    s.integer("camera_retries", 5, "", "captures in a row that may fail with a device error (a dropped frame) "
              "before the run stops with what it has")
        .range(1, 100);
    s.integer("max_failed_pushes", 3, "", "consecutive failed pushes or registrations before the loop ends early")
        .range(1, 100);
    s.real("min_step_fitness", 0.3, "", "registration fitness below which a step is re-captured and re-planned")
        .range(0.0, 1.0);
    // The camera's check of every push (the arm reports only what it felt).
    s.real("tip_max_tilt_deg", 10.0, "deg",
           "a push whose registered motion turns the table normal further than this tipped the object (a push turns "
           "it about the normal; registration errors stay below a degree)")
        .range(0.5, 90.0);
    s.real("tip_max_height_change", 0.004, "m",
           "... or that moves the top of the segmented object (its 98th height percentile) by more than this; over "
           "a thousand points it moves far less than one pixel's depth noise while the object only turns")
        .range(0.001, 0.5);
    // The camera's check of every support change.
    s.real("stance_min_fitness", 0.4, "",
           "the first view after a support change must register to the model with at least this fitness for its "
           "stance to count as recognised (part of the view is the newly shown side, which the model lacks)")
        .range(0.0, 1.0);
    s.real("stance_max_conflict", 0.25, "",
           "... and may put at most this share of the model where the camera sees through (a model point more "
           "than 1 cm in front of the measured depth)")
        .range(0.0, 1.0);
    s.flag("planar_motion", true,
           "a push slides the object on the face it stands on: after the loop optimiser each frame's pose in its "
           "loop is projected onto a turn about the table normal and a shift along the table (depth noise on a "
           "small object otherwise tilts frames by a degree or two); a push that tips the object is caught before");
    s.integer("non_neighbour_stride", 3, "", "every n-th frame also gets an edge to the frame two ahead").range(1, 100);
    // Model.
    s.real("model_voxel", 0.002, "m", "voxel of the fused model (model.ply)").range(0.0005, 0.05);
    s.real("model_smoothing_radius", 0.006, "m",
           "moving-least-squares radius for the final model (pulls the fused noise shell onto the surface; 0: off)")
        .range(0.0, 0.05);
    s.real("model_smoothing_max_normal_deg", 180.0, "deg",
           "final smoothing: fit each point's plane only to the neighbours whose normal is within this angle of its "
           "own (keeps edges sharp; 180: all neighbours)")
        .range(0.0, 180.0);
    s.choice("model_merge_outlier_filter", "global", {"global", "local"},
             "outlier removal after a loop is merged into the model: global = a point's mean distance to its 20 "
             "nearest against the whole model's (thins out a face that only the new loop saw, sparsely, e.g. at a "
             "grazing angle); local = against its neighbours' own (drops isolated points, keeps such faces). Each "
             "loop's own fused frames are always filtered globally");
    s.real("inter_loop_min_fitness", 0.6, "", "ICP fitness below which inter-loop registration goes global")
        .range(0.0, 1.0);
    s.flag("inter_loop_table_contact", true,
           "after inter-loop registration, put the model's support face on the table if it stands off it (the "
           "object rests there; ICP leaves the slide along a can's axis free)");
    s.real("inter_loop_table_tolerance", 0.0015, "m",
           "... only when the support face stands further than this above or below the table (depth noise)")
        .range(0.0, 0.05);
    // Planning.
    s.choice("obb_method", "upright", {"upright", "full_3d"}, "OBB of the model: z along the table normal, or CGAL 3-D");
    s.real("map_voxel", 0.003, "m", "voxel of the five-state map").range(0.0005, 0.05);
    s.real("map_margin", 0.015, "m", "map margin around the OBB on every side").range(0.0, 0.5);
    s.real("map_carve_margin", 0.003, "m",
           "voxels this close in front of a measured point are not carved (depth noise would carve false holes)")
        .range(0.0, 0.05);
    s.integer("map_max_mb", 512, "MB", "refuse voxel maps larger than this").range(1, 65536);
    s.real("expected_push_deg", 15.0, "deg",
           "rotation per push assumed for the simulated views when no loop has measured it yet")
        .range(1.0, 90.0);
    s.real("min_push_width", 0.04, "m", "pushability: narrower footprint side on the new support").range(0.0, 1.0);
    s.real("max_height_ratio", 1.5, "",
           "pushability: height over the narrower footprint side on the new support; taller stances tip when pushed")
        .range(0.1, 100.0);
    s.real("tip_friction", 0.3, "",
           "tips (a push near the top that turns the object onto the opposite side): the table friction they rely "
           "on; a tip whose centre of mass lies farther from its edge than this times the push height would slide "
           "the object instead, and is infeasible")
        .range(0.01, 2.0);
    s.integer("min_ocplane_voxels", 30, "", "the model is complete when fewer unseen-surface voxels remain").atLeast(0);
    s.real("complete_ocplane_fraction", 0.001, "",
           "... or when the unseen-surface voxels are at most this share of the map's voxels")
        .range(0.0, 1.0);
    s.integer("max_loops", 4, "", "rotation loops at most, the first included").range(1, 50);
    s.integer("max_support_change_attempts", 3, "", "next-best tasks tried when a support change fails").range(1, 21);
    declareTimeouts(s);  // plugin_timeout_s.KIND: a map in the config, `pipeline: {plugin_timeout_s: {arm: 120}}`
    return s;
  }();
  return schema;
}

}  // namespace aom::core
