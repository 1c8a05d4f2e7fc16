// parallel_jaw: a two-finger (parallel-jaw) grasp through an OBB side S1.
//
// The fingers close along a horizontal box axis across the approach: y for
// ±X, x for ±Y, the narrower of x and y for ±Z. The grasp needs
//  - the object's width along that axis to fit the opening minus a clearance,
//  - its extent along the remaining axis (the approach side's other edge) to
//    fit the hand (`max_approach_width`),
//  - on each of the two sides of the closing axis a patch of model points
//    within `patch_depth` of the side, and, when the cloud has normals, with
//    normals within `normal_tolerance_deg` of ±the closing axis; without
//    normals the points' presence alone counts (normals are not estimated:
//    every point in the band counts as contact surface),
//  - the two patches to face each other: the overlap of their rectangles in
//    the side plane is the area the fingers pinch, at least `min_patch_area`.
// Score = mean of the width margin (free opening / usable opening) and the
// pinched overlap relative to the side's face area.
#include <algorithm>
#include <cmath>
#include <limits>

#include <aom/box_frame/box_frame.hpp>
#include <aom/grasp_evaluator.hpp>
#include <aom/text.hpp>

namespace aom::grasp_evaluators {
namespace {

using namespace box_frame;

/// Axis-aligned rectangle of 2-D points, for the overlap of two patches.
struct Rect {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  void add(const Eigen::Vector2d& p) { lo = lo.cwiseMin(p), hi = hi.cwiseMax(p); }
  double overlap(const Rect& other) const {
    const Eigen::Vector2d size = hi.cwiseMin(other.hi) - lo.cwiseMax(other.lo);
    return size.minCoeff() > 0 ? size.x() * size.y() : 0.0;
  }
};

struct Patch {
  std::size_t points = 0;
  double area = 0.0;  ///< convex hull in the side plane
  Rect rect;
};

class ParallelJaw final : public GraspEvaluator {
 public:
  static constexpr const char* kSummary =
      "two-finger grasp through S1: width within the opening, two facing patches on the closing sides";

  static ParamSchema parameters() {
    ParamSchema s;
    s.real("max_opening", 0.15, "m", "widest finger opening (the Barrett hand opens to 0.15 m)").range(0.01, 1.0);
    s.real("clearance", 0.01, "m", "free space kept between the open fingers and the object").range(0.0, 0.2);
    s.real("max_approach_width", 0.30, "m",
           "widest the approach side may be along the finger pads (across approach and closing axes)")
        .range(0.01, 2.0);
    s.real("patch_depth", 0.01, "m", "depth of the band next to each closing side whose points are finger contacts")
        .range(0.001, 0.1);
    s.real("normal_tolerance_deg", 30.0, "deg",
           "contact normals must lie within this angle of ±the closing axis (ignored when the cloud has no normals)")
        .range(0.0, 90.0);
    s.integer("min_patch_points", 10, "", "fewest model points on each finger's patch").range(1, 1000000);
    s.real("min_patch_area", 0.0004, "m^2",
           "smallest area of each patch, and of the part of them that faces each other")
        .range(0.0, 1.0);
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context&) override {
    max_opening_ = params.real("max_opening");
    clearance_ = params.real("clearance");
    max_approach_width_ = params.real("max_approach_width");
    patch_depth_ = params.real("patch_depth");
    cos_tolerance_ = std::cos(params.real("normal_tolerance_deg") * M_PI / 180.0);
    min_points_ = std::size_t(params.integer("min_patch_points"));
    min_area_ = params.real("min_patch_area");
    if (clearance_ >= max_opening_)
      throw ConfigError("clearance", fixed(clearance_, 3) + " m leaves no opening of max_opening " + fixed(max_opening_, 3) +
                                         " m; the clearance must be smaller than the opening");
    if (2 * patch_depth_ >= max_opening_ - clearance_)
      throw ConfigError("patch_depth", "the two bands of " + fixed(patch_depth_, 3) + " m overlap for objects that fit the " +
                                           fixed(max_opening_ - clearance_, 3) +
                                           " m usable opening; use a patch_depth below half of it");
  }

  Feasibility doEvaluate(const PointCloud& model_W, const Obb& obb, ObbSide approach) override {
    if (auto why = unusableInput(model_W, obb)) return {false, 0.0, "cannot judge the grasp: " + *why};
    const Eigen::Vector3d approach_W = obb.T_W_B.linear() * sideNormal(approach);
    if (approach_W.z() < -0.7)
      return {false, 0.0, std::string("the hand would approach ") + toString(approach) +
                              " from below the table top (side normal z " + fixed(approach_W.z(), 3) +
                              "); approach through a side or the top"};
    const int a = axisOf(approach);
    const int c = a == 0 ? 1 : a == 1 ? 0 : (obb.extents.x() <= obb.extents.y() ? 0 : 1);
    const int t = 3 - a - c;
    const BoxCloud cloud = toBoxFrame(model_W, obb);
    double lo_c = std::numeric_limits<double>::infinity(), hi_c = -lo_c, lo_t = lo_c, hi_t = hi_c;
    for (const auto& p : cloud.points)
      lo_c = std::min(lo_c, p[c]), hi_c = std::max(hi_c, p[c]), lo_t = std::min(lo_t, p[t]), hi_t = std::max(hi_t, p[t]);
    const double width = hi_c - lo_c, usable = max_opening_ - clearance_;
    const char* axis_name[] = {"x", "y", "z"};
    if (width > usable)
      return {false, 0.0, fixed(width, 3) + " m across the fingers (box " + axis_name[c] + "); the gripper opens to " +
                              fixed(max_opening_, 3) + " m less " + fixed(clearance_, 3) + " m clearance"};
    if (hi_t - lo_t > max_approach_width_)
      return {false, 0.0, std::string(toString(approach)) + " is " + fixed(hi_t - lo_t, 3) + " m wide along the pads (box " +
                              axis_name[t] + "); the hand holds at most max_approach_width " +
                              fixed(max_approach_width_, 3) + " m"};
    return judgePatches(cloud, obb, c, width, usable);
  }

 private:
  Patch patchOn(const BoxCloud& cloud, const Obb& obb, ObbSide side) const {
    std::vector<std::size_t> indices;
    std::vector<Eigen::Vector2d> near = pointsNearSide(cloud, obb, side, patch_depth_, &indices);
    const Eigen::Vector3d axis = sideNormal(side);
    Patch patch;
    std::vector<Eigen::Vector2d> kept;
    for (std::size_t k = 0; k < near.size(); ++k) {
      // |cos|: normals of a fused model may point either way along the closing axis.
      if (cloud.hasNormals() && std::abs(cloud.normals[indices[k]].dot(axis)) < cos_tolerance_) continue;
      kept.push_back(near[k]);
      patch.rect.add(near[k]);
    }
    patch.points = kept.size();
    patch.area = convexHull(kept).area;
    return patch;
  }

  Feasibility judgePatches(const BoxCloud& cloud, const Obb& obb, int c, double width, double usable) const {
    const auto pos = static_cast<ObbSide>(2 * c), neg = static_cast<ObbSide>(2 * c + 1);
    const Patch patches[2] = {patchOn(cloud, obb, pos), patchOn(cloud, obb, neg)};
    const std::string contact = cloud.hasNormals() ? " with normals within tolerance" : "";
    for (int k = 0; k < 2; ++k) {
      const char* name = toString(k == 0 ? pos : neg);
      if (patches[k].points < min_points_ || patches[k].area < min_area_)
        return {false, 0.0, std::string("finger patch on ") + name + ": " + std::to_string(patches[k].points) +
                                " points" + contact + " within " + fixed(patch_depth_, 3) + " m covering " +
                                fixed(patches[k].area, 5) + " m^2; a finger needs min_patch_points " +
                                std::to_string(min_points_) + " and min_patch_area " + fixed(min_area_, 5) +
                                " m^2 (model that side, or grasp through another)"};
    }
    const double pinched = patches[0].rect.overlap(patches[1].rect);
    if (pinched < min_area_)
      return {false, 0.0, std::string("the patches on ") + toString(pos) + " and " + toString(neg) + " face each other over " +
                              fixed(pinched, 5) + " m^2; the fingers need min_patch_area " + fixed(min_area_, 5) +
                              " m^2 opposite each other"};
    const auto [u, v] = planeAxes(c);
    const double face = obb.extents[u] * obb.extents[v];
    const double score = 0.5 * ((usable - width) / usable + std::min(1.0, pinched / face));
    return {true, std::clamp(score, 0.0, 1.0),
            fixed(width, 3) + " m across the fingers of " + fixed(usable, 3) + " m usable; " + fixed(pinched, 5) + " m^2 pinched"};
  }

  double max_opening_ = 0.15, clearance_ = 0.01, max_approach_width_ = 0.3, patch_depth_ = 0.01;
  double cos_tolerance_ = std::cos(M_PI / 6), min_area_ = 0.0004;
  std::size_t min_points_ = 10;
};

}  // namespace

AOM_PLUGIN(grasp_evaluator, ParallelJaw, "parallel_jaw")

}  // namespace aom::grasp_evaluators
