// leftmost_edge: the method's push planner. Push the vertical face next to the
// object's leftmost silhouette edge in the camera image, near that edge, into
// the face, so the object turns about the table normal; carry the point with
// the object's estimated motion and choose anew only when it stops working.
//
// Choosing: side points (height band, normals not up) in the left part of the
// image -> RANSAC line on their footprint (deterministic draws) -> least-squares
// refit -> the face's ends from every point on that line -> contact edge_inset
// from the image-left end at push_height, direction = -outward normal.
// Carrying: u' = M u, v' = R v (M = history.last_motion_W, new = M old); re-chosen
// when the turn was too small, the point is unreachable or off the cloud, or it
// is no longer on the left of the object's image extent.
//
// On top of the method (a real table is not endless; measured on the milk box
// in the simulated world, tests/planning/push_planner_test.cpp):
// - In place: each left-face push also shoves the object away from the
//   camera, so within a loop it leaves the arm's reach. The planner keeps an
//   anchor (the footprint centre where the loop started); when the method's push
//   would leave the object more than max_drift from it (predicted with the last
//   push's displacement), it pushes a side of the footprint rectangle (the top
//   face shows the sides the camera cannot see) back towards the anchor, near
//   the end that turns the object the same way: the correction turns it too,
//   and with the method's push forms a couple.
// - Lever: a short left face (the box's 128 mm end) turns it little a push
//   and shoves it far; with min_lever_ratio the long side next to it is
//   pushed instead, near its end at the left face (a larger turn a push).
// - Reach: an unreachable push is replaced by the nearest reachable variant
//   (other insets and heights on the same face, then the footprint's other sides).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include <aom/arm.hpp>
#include <aom/push_planner.hpp>
#include <aom/random.hpp>

#include "push_scale.hpp"
#include "round_footprint.hpp"
#include "text.hpp"

namespace aom::plugins {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// The q-quantile (0..1) of `values`; nth_element keeps it O(n) and exact.
double quantile(std::vector<double> values, double q) {
  const std::size_t k = std::min(values.size() - 1, std::size_t(q * double(values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
  return values[k];
}


/// What one call sees of the object: finite points, their image columns, extent and height.
struct ObjectView {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;  // empty when the cloud has none
  std::vector<double> columns;
  double left = 0.0, right = 0.0;  // robust image column extent
  double top = 0.0;                // robust height of the object above the table
  Eigen::Vector3d camera_W = Eigen::Vector3d::Zero();
};

/// The vertical face next to the left silhouette, as a line on the table.
struct Segment {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d along = Eigen::Vector2d::UnitX();   // unit, along the face
  Eigen::Vector2d normal = Eigen::Vector2d::UnitY();  // unit, outward (towards the camera)
  double left_end = 0.0, right_end = 0.0;             // positions along `along` of its image-left and other end
  std::size_t inliers = 0;
};

/// The object's footprint as a rectangle aligned with the left face: axes[0] is
/// the face's outward normal, axes[1] runs along it; from every point above the
/// table band, so the top face contributes the sides the camera does not see.
struct Footprint {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d axes[2] = {Eigen::Vector2d::UnitX(), Eigen::Vector2d::UnitY()};
  double half[2] = {0.0, 0.0};  // half extents along the axes
  double left_along = 1.0;      // +1 when the left face's image-left end lies at +axes[1], else -1
};

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

class LeftmostEdge final : public PushPlanner {
 public:
  static constexpr const char* kSummary =
      "push the face at the object's leftmost image edge, into the face; carry the point with the object's motion";

  static ParamSchema parameters() {
    ParamSchema s;
    s.real("push_height", 0.0, "m", "height of the push point above the table (lowered to half the object's "
                                    "height when above 80 % of it); 0: derived at each stance from its first view, "
                                    "below 0.8 x the footprint's narrower half / 0.7 (the highest table friction "
                                    "assumed) so that the push slides the object rather than tipping it, and at most "
                                    "half its height").range(0.0, 0.5);
    s.real("push_distance", 0.0, "m", "how far the gripper travels after contact; 0: derived at each stance, 0.4 "
                                      "of the footprint's narrower side within 15-50 mm").range(0.0, 0.3);
    s.real("edge_inset", 0.0, "m", "push point's distance from the silhouette edge along the face, so the "
                                   "paddle meets the face and not the corner; 0: derived at each stance, 0.15 of "
                                   "the footprint's narrower side within 5-20 mm").range(0.0, 0.2);
    s.real("left_fraction", 0.3, "", "a carried point stays while its image column lies within this left share "
                                     "of the object's image extent").range(0.01, 1.0);
    s.real("segment_fraction", 0.2, "", "left share of the image extent of the object's sides whose side points "
                                        "fit the face").range(0.02, 1.0);
    s.real("fit_tolerance", 0.004, "m", "largest distance of a face point from the fitted line on the table")
        .range(0.0005, 0.05);
    s.integer("ransac_iterations", 200, "", "line samples tried on the face footprint").range(10, 100000);
    s.integer("min_points", 30, "points", "fewest face points needed for a fit").range(3, 1000000);
    s.real("surface_tolerance", 0.01, "m", "a carried point farther than this from the cloud is re-chosen")
        .range(0.0005, 0.2);
    s.real("min_rotation_deg", 5.0, "deg", "a push that turned the object less than this is re-chosen")
        .range(0.0, 90.0);
    s.real("max_drift", 0.03, "m", "when the method's push would leave the object's footprint centre farther than "
                                   "this from where the loop started (predicted with the last push's displacement), "
                                   "push a side back towards the start instead, near the end that keeps the turning "
                                   "sense; 1 m turns the correction off").range(0.002, 1.0);
    s.real("min_lever_ratio", 0.6, "", "when the left-face push's lever (its line's distance from the footprint "
                                       "centre) is below this share of the longest lever of a footprint side that "
                                       "turns the object the same way and pushes it the same way, push that side "
                                       "instead: a short left face turns the object little and shoves it far; 0 keeps "
                                       "the left face always").range(0.0, 1.0);
    s.flag("try_alternatives", true, "when the chosen push is unreachable, try other insets and heights on the same "
                                     "face, then the footprint's other sides, before returning it with a warning");
    s.instance("arm", "arm", "", "arm whose motion cost model says whether a push is reachable (empty: skip)");
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context& context) override {
    given_height_ = push_height_ = params.real("push_height");
    given_distance_ = push_distance_ = params.real("push_distance");
    given_inset_ = edge_inset_ = params.real("edge_inset");
    left_fraction_ = params.real("left_fraction");
    segment_fraction_ = params.real("segment_fraction");
    fit_tolerance_ = params.real("fit_tolerance");
    iterations_ = int(params.integer("ransac_iterations"));
    min_points_ = std::size_t(params.integer("min_points"));
    surface_tolerance_ = params.real("surface_tolerance");
    min_rotation_rad_ = params.real("min_rotation_deg") * kDeg;
    max_drift_ = params.real("max_drift");
    min_lever_ratio_ = params.real("min_lever_ratio");
    try_alternatives_ = params.flag("try_alternatives");
    arm_id_ = params.text("arm");
    if (!arm_id_.empty()) arm_ = &context.instance<Arm>(arm_id_);
  }

  // What the planner carries between calls (see the members), for resume.
  void onSaveState(StateWriter& out) const override {
    out.put(carried_.has_value());
    if (carried_) out.put(carried_->contact_W), out.put(carried_->direction_W), out.put(carried_->distance);
    out.put(last_corrective_);
    for (const auto* centre : {&anchor_, &last_centre_}) {
      out.put(centre->has_value());
      if (*centre) out.put(**centre);
    }
    out.put(anchor_loop_);
    out.put(last_shift_);
    out.put(push_height_), out.put(push_distance_), out.put(edge_inset_);
    out.put(round_stance_);
  }
  void onRestoreState(StateReader& in) override {
    carried_.reset();
    if (in.read<bool>()) {
      PushAction& action = carried_.emplace();
      in.get(action.contact_W), in.get(action.direction_W), in.get(action.distance);
    }
    in.get(last_corrective_);
    for (auto* centre : {&anchor_, &last_centre_}) {
      centre->reset();
      if (in.read<bool>()) in.get(centre->emplace());
    }
    in.get(anchor_loop_);
    in.get(last_shift_);
    in.get(push_height_), in.get(push_distance_), in.get(edge_inset_);
    in.get(round_stance_);
  }

  PushPlan doPlan(const RgbdFrame& frame, const PointCloud& object_W, const PushHistory& history) override {
    // The planner carries the push it planned; history.previous stands in when this
    // instance planned nothing yet (a resumed loop). Taken out first so that a call
    // that throws leaves no stale point behind.
    if (history.step == 0) {  // a loop starts: nothing to carry over from the last one
      carried_.reset();
      last_corrective_ = false;
    }
    const std::optional<PushAction> previous = carried_ ? carried_ : history.previous;
    const bool after_correction = last_corrective_;
    carried_.reset();
    last_corrective_ = false;
    const ObjectView view = look(frame, object_W);
    const bool stance_starts = history.step == 0 || push_height_ <= 0.0;  // push_height_ > 0 once derived
    if (stance_starts) round_stance_ = looksRound(view);
    const std::optional<RoundFootprint> round = round_stance_ ? roundOf(view) : std::nullopt;
    std::optional<Segment> face;
    const Footprint footprint = round ? circleFootprint(*round) : footprintOf(view, face.emplace(fitLeftFace(frame, view)));
    if (stance_starts) scaleToStance(view, footprint);
    const std::string anchored = updateAnchor(footprint, history);
    PushPlan plan = round ? rimPushPlan(frame, view, *round)
                          : methodPush(frame, view, *face, footprint, history, previous, after_correction);
    // The drift this push would leave, assuming the object moves about as far as
    // the last push moved it (the milk box: 25-45 mm a push), along the push.
    const Eigen::Vector2d after = footprint.centre + last_shift_ * plan.action.direction_W.head<2>();
    const double drift = (footprint.centre - *anchor_).norm(), predicted = (after - *anchor_).norm();
    if (predicted > max_drift_) {
      std::optional<PushPlan> back = round ? correctRound(*round, plan, drift, predicted)
                                           : correct(view, *face, footprint, drift, predicted);
      if (back) plan = *back;
    }
    plan.reason += "; " + (anchored.empty() ? "" : anchored + ", ") + "drift " + fixed(1000 * drift, 0) + " mm, " +
                   fixed(1000 * predicted, 0) + " mm after the method's push (max_drift " +
                   fixed(1000 * max_drift_, 0) + " mm)";
    carried_ = plan.action;
    log().debug("push at " + fixed(plan.action.contact_W.x(), 3) + " " + fixed(plan.action.contact_W.y(), 3) + " " +
                fixed(plan.action.contact_W.z(), 3) + " along " + fixed(plan.action.direction_W.x(), 2) + " " +
                fixed(plan.action.direction_W.y(), 2) + ": " + plan.reason);
    return plan;
  }

 private:
  /// The push height, distance and inset for this stance: the config's, or
  /// derived from its first view (push_scale.hpp); the derived ones are reported.
  void scaleToStance(const ObjectView& view, const Footprint& footprint) {
    StanceSize size;
    size.top = view.top;
    size.half_narrow = std::min(footprint.half[0], footprint.half[1]);
    size.half_wide = std::max(footprint.half[0], footprint.half[1]);
    const PushScale scale = derivePushScale(size, given_height_, given_distance_, given_inset_);
    push_height_ = scale.height.value;
    push_distance_ = scale.distance.value;
    edge_inset_ = scale.inset.value;
    const std::pair<const char*, const PushSetting*> settings[] = {
        {"push_height", &scale.height}, {"push_distance", &scale.distance}, {"edge_inset", &scale.inset}};
    for (const auto& [key, setting] : settings)
      if (setting->derived) context().reportDerived(key, fixed(1000 * setting->value, 0) + " mm", setting->reason);
  }

  // --- a round footprint (round_footprint.hpp) -----------------------------------

  /// Whether this stance stands on a round footprint; said once per stance in derived.yaml.
  bool looksRound(const ObjectView& view) const {
    std::string why;
    const std::optional<RoundFootprint> round = fitRound(view, why);
    context().reportDerived("footprint", round ? "round" : "faces",
                            round ? round->describe() + ": pushed along a tangent inside the rim, so the finger's "
                                                        "friction turns it"
                                  : "not round: " + why + "; pushed into the face at its left edge");
    return round.has_value();
  }

  std::optional<RoundFootprint> fitRound(const ObjectView& view, std::string& why) const {
    std::vector<Eigen::Vector2d> xy, normals;
    for (const std::size_t i : sidePoints(view)) {
      xy.push_back(view.points[i].head<2>());
      if (!view.normals.empty()) normals.push_back(view.normals[i].head<2>());
    }
    RoundnessRule rule;
    rule.max_rms = fit_tolerance_;
    rule.min_points = min_points_;
    return fitRoundFootprint(xy, normals, principalHalfExtents(view), rule, why);
  }

  /// Half the 1-99 % extents of the points above the table band along their principal axes.
  static Eigen::Vector2d principalHalfExtents(const ObjectView& view) {
    std::vector<Eigen::Vector2d> xy;
    for (const auto& p : view.points)
      if (p.z() >= 0.1 * view.top) xy.push_back(p.head<2>());
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& q : xy) mean += q / double(xy.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& q : xy) scatter += (q - mean) * (q - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
    Eigen::Vector2d half;
    for (int k = 0; k < 2; ++k) {
      std::vector<double> along;
      for (const auto& q : xy) along.push_back((q - mean).dot(solver.eigenvectors().col(k)));
      half[k] = 0.5 * (quantile(along, 0.99) - quantile(along, 0.01));
    }
    return half;
  }

  /// This call's circle; when the view no longer shows one, the face push stands in.
  std::optional<RoundFootprint> roundOf(const ObjectView& view) const {
    std::string why;
    std::optional<RoundFootprint> round = fitRound(view, why);
    if (!round) log().debug("the round footprint does not fit this view (" + why + "); pushing the left face");
    return round;
  }

  static Footprint circleFootprint(const RoundFootprint& round) {
    Footprint footprint;
    footprint.centre = round.centre;
    footprint.half[0] = footprint.half[1] = round.radius;
    return footprint;
  }

  PushAction rimAction(const RimPush& push, double height) const {
    PushAction action;
    action.contact_W = {push.contact.x(), push.contact.y(), height};
    action.direction_W = {push.direction.x(), push.direction.y(), 0.0};
    action.distance = push_distance_;
    return action;
  }

  /// Turning sense of the rim push at the rim's image-left point, running away from the camera.
  double rimSense(const ObjectView& view, const RoundFootprint& round, double angle) const {
    const Eigen::Vector2d outward(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d away = round.centre + round.radius * outward - view.camera_W.head<2>();
    return cross2(outward, away) >= 0.0 ? 1.0 : -1.0;
  }

  /// The rim's point furthest left in the image at `height` (rad about the centre, 1 deg steps).
  static double leftRimAngle(const RgbdFrame& frame, const RoundFootprint& round, double height) {
    double best = 0.0, best_column = std::numeric_limits<double>::infinity();
    for (int degree = 0; degree < 360; ++degree) {
      const double a = degree * kDeg;
      const Eigen::Vector2d xy = round.centre + round.radius * Eigen::Vector2d(std::cos(a), std::sin(a));
      if (const double c = column(frame, {xy.x(), xy.y(), height}); c < best_column) best_column = c, best = a;
    }
    return best;
  }

  /// The round body's push: along the tangent at its image-left rim point, away from the camera.
  PushPlan rimPushPlan(const RgbdFrame& frame, const ObjectView& view, const RoundFootprint& round) const {
    const double height = pushHeight(view);
    const double angle = leftRimAngle(frame, round, height);
    const std::vector<RimPush> pushes = rimPushesAround(round, angle, rimSense(view, round, angle), edge_inset_);
    PushPlan plan;
    plan.rechosen = true;
    plan.action = rimAction(pushes.front(), height);
    plan.reason = "round footprint (" + round.describe() + "): along the tangent at its image-left rim, " +
                  fixed(1000 * edge_inset_, 0) + " mm inside it, away from the camera, at " + fixed(1000 * height, 0) +
                  " mm";
    if (const std::string reach = unreachable(plan.action); !reach.empty()) {
      std::vector<std::pair<std::string, PushAction>> others;
      for (std::size_t i = 1; i < pushes.size(); ++i)
        others.push_back({"the rim " + std::string(i <= 2 ? "20" : "40") + " deg round", rimAction(pushes[i], height)});
      replaceUnreachable(plan, reach, others);
    }
    return plan;
  }

  /// Back towards the anchor along a tangent that turns the body the same way,
  /// when that ends nearer the anchor and is reachable.
  std::optional<PushPlan> correctRound(const RoundFootprint& round, const PushPlan& method, double drift,
                                       double predicted) {
    const double sense = cross2(method.action.contact_W.head<2>() - round.centre, method.action.direction_W.head<2>());
    PushPlan plan;
    plan.rechosen = true;
    plan.action = rimAction(rimPushAlong(round, *anchor_ - round.centre, sense, edge_inset_), method.action.contact_W.z());
    const Eigen::Vector2d after = round.centre + last_shift_ * plan.action.direction_W.head<2>();
    if (!((after - *anchor_).norm() < predicted) || !unreachable(plan.action).empty()) return std::nullopt;
    plan.reason = "chosen anew: drift correction: the round footprint's centre is " + fixed(1000 * drift, 0) +
                  " mm from where the loop started and the rim push would leave it " + fixed(1000 * predicted, 0) +
                  " mm away, beyond max_drift = " + fixed(1000 * max_drift_, 0) +
                  " mm; along the tangent that points back towards the start";
    last_corrective_ = true;
    return plan;
  }

  /// The method's choice: the carried push while it works, else the left face anew.
  PushPlan methodPush(const RgbdFrame& frame, const ObjectView& view, const Segment& face, const Footprint& footprint,
                      const PushHistory& history, const std::optional<PushAction>& previous,
                      bool after_correction) const {
    if (!history.previous || !previous)
      return chooseAnew(view, face, footprint, "first push of the loop (no previous push in the history)");
    if (after_correction)
      return chooseAnew(view, face, footprint, "the last push corrected the drift; back to the left face");
    const PushAction carried = carry(*previous, history.last_motion_W);
    const std::string why = whyRechoose(frame, view, carried, history.last_motion_W, history.last_rotation_rad);
    if (!why.empty()) return chooseAnew(view, face, footprint, why);
    PushPlan plan;
    plan.action = carried;
    plan.reason = "carried by the last motion: " + describe(frame, view, carried, history.last_rotation_rad);
    return plan;
  }

  // --- what the frame shows ---------------------------------------------------

  ObjectView look(const RgbdFrame& frame, const PointCloud& cloud) const {
    ObjectView view;
    view.camera_W = frame.T_W_C.translation();
    const auto pixels = std::int64_t(frame.intrinsics.pixelCount());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3d p = cloud.xyz[i].cast<double>();
      if (!p.allFinite()) continue;  // NaN points carry no geometry
      view.points.push_back(p);
      if (cloud.hasNormals()) view.normals.push_back(cloud.normals[i].cast<double>());
      // The pixel the point came from when it is known and in the frame, else its projection.
      const bool known = cloud.hasPixels() && cloud.pixel[i] >= 0 && cloud.pixel[i] < pixels;
      view.columns.push_back(known ? double(cloud.pixel[i] % frame.intrinsics.width) : column(frame, p));
    }
    requireFinitePoints(view, cloud.size());
    view.left = quantile(view.columns, 0.005);  // quantiles: a few flying pixels do not move the silhouette
    view.right = quantile(view.columns, 0.995);
    std::vector<double> heights;
    for (const auto& p : view.points) heights.push_back(p.z());
    view.top = quantile(heights, 0.99);
    return view;
  }

  void requireFinitePoints(const ObjectView& view, std::size_t total) const {
    if (view.points.size() >= min_points_) return;
    throw InvalidInputError(detail::who(context()) + ": object_W has " + std::to_string(view.points.size()) +
                            " finite points of " + std::to_string(total) + "; need at least min_points = " +
                            std::to_string(min_points_) + "; pass the segmented object's points");
  }

  static double column(const RgbdFrame& frame, const Eigen::Vector3d& p_W) {
    const Eigen::Vector3d p_C = frame.T_W_C.inverse() * p_W;
    if (p_C.z() <= 1e-6) return std::numeric_limits<double>::infinity();  // behind the camera: never "left"
    return frame.intrinsics.project(p_C).x();
  }

  // --- choosing a push anew -----------------------------------------------------

  PushPlan chooseAnew(const ObjectView& view, const Segment& segment, const Footprint& footprint,
                      const std::string& why) const {
    const double height = pushHeight(view);
    PushPlan plan;
    plan.rechosen = true;
    plan.action = leftFacePush(segment, edge_inset_, height);
    const double half = 0.5 * std::abs(segment.right_end - segment.left_end);
    plan.reason = "chosen anew: " + why + "; left face fitted on " + std::to_string(segment.inliers) +
                  " points, push " + fixed(1000 * std::min(edge_inset_, half), 0) + " mm from its edge at " +
                  fixed(1000 * height, 0) + " mm";
    if (height < push_height_) plan.reason += " (push_height " + fixed(push_height_, 3) + " m is above 80 % of the "
                                              "object's height " + fixed(view.top, 3) + " m; pushing at half of it)";
    preferLongerLever(footprint, plan);
    const std::string reach = unreachable(plan.action);
    if (!reach.empty()) replaceUnreachable(plan, reach, leftFaceVariants(view, segment, footprint));
    return plan;
  }

  /// On the milk box, pushed 20 mm from its edge, the 257 mm side turns it
  /// about three times as far a push as the 128 mm side and moves it less
  /// (figures in docs/performance.md, "Push planner"). So when the left face's lever is short against another side's that turns
  /// the object the same way and pushes it the same way (away from the camera,
  /// not back at it), push that side near its end at the left face. The side
  /// need not be seen: the footprint (top face) places it.
  void preferLongerLever(const Footprint& footprint, PushPlan& plan) const {
    const double sense = turningSense(footprint, plan.action);
    const double lever = std::abs(sense);
    const Side* best = nullptr;
    const std::vector<Side> sides = sidesOf(footprint, sense, plan.action.contact_W.z());
    for (const Side& side : sides)
      if (side.action.direction_W.dot(plan.action.direction_W) >= 0.0 && (best == nullptr || side.lever > best->lever))
        best = &side;
    if (best == nullptr || lever >= min_lever_ratio_ * best->lever) return;
    plan.action = best->action;
    plan.reason += "; its lever " + fixed(1000 * lever, 0) + " mm is below min_lever_ratio = " +
                   fixed(min_lever_ratio_, 2) + " of the " + fixed(1000 * best->lever, 0) + " mm of " + best->name +
                   ", so pushing that (set min_lever_ratio to 0 to keep the left face)";
  }

  /// The method's push: into the left face, `inset` from its image-left end, at `height`.
  PushAction leftFacePush(const Segment& segment, double inset, double height) const {
    const double half = 0.5 * std::abs(segment.right_end - segment.left_end);
    const double sign = segment.right_end > segment.left_end ? 1.0 : -1.0;
    const Eigen::Vector2d xy = segment.centre + (segment.left_end + sign * std::min(inset, half)) * segment.along;
    PushAction action;
    action.contact_W = {xy.x(), xy.y(), height};
    action.direction_W = {-segment.normal.x(), -segment.normal.y(), 0.0};
    action.distance = push_distance_;
    return action;
  }

  /// Stand-ins for an unreachable left-face push, nearest first: deeper insets
  /// and other heights on the same face, then the footprint's sides that turn
  /// the object the same way, longest lever first.
  std::vector<std::pair<std::string, PushAction>> leftFaceVariants(const ObjectView& view, const Segment& segment,
                                                                   const Footprint& footprint) const {
    std::vector<std::pair<std::string, PushAction>> variants;
    const double height = pushHeight(view);
    for (const double z : {height, 0.7 * height, std::min(1.3 * height, 0.8 * view.top)})
      for (const double inset : {edge_inset_, 2 * edge_inset_, 3 * edge_inset_})
        variants.push_back({"the left face " + fixed(1000 * inset, 0) + " mm from its edge at " + fixed(1000 * z, 0) +
                                " mm", leftFacePush(segment, inset, z)});
    const double sense = turningSense(footprint, leftFacePush(segment, edge_inset_, height));
    std::vector<Side> sides = sidesOf(footprint, sense, height);
    std::stable_sort(sides.begin(), sides.end(), [](const Side& a, const Side& b) { return a.lever > b.lever; });
    for (const Side& side : sides) variants.push_back({side.name, side.action});
    return variants;
  }

  double pushHeight(const ObjectView& view) const {
    return push_height_ <= 0.8 * view.top ? push_height_ : 0.5 * view.top;
  }

  /// Points on the object's sides: not its top, not the table contact, and with
  /// cloud normals not facing up. Only these can belong to a vertical face.
  std::vector<std::size_t> sidePoints(const ObjectView& view) const {
    std::vector<std::size_t> side;
    for (std::size_t i = 0; i < view.points.size(); ++i) {
      const double z = view.points[i].z();
      if (z < 0.1 * view.top || z > 0.9 * view.top) continue;
      if (!view.normals.empty() && std::abs(view.normals[i].normalized().z()) > 0.5) continue;  // a top or slope
      side.push_back(i);
    }
    return side;
  }

  /// The side points in the left `segment_fraction` of the sides' own image extent:
  /// the sides', not the whole object's, so that a top face reaching further left
  /// (a side seen too obliquely to return depth) does not leave the band empty.
  std::vector<std::size_t> leftBand(const ObjectView& view, const std::vector<std::size_t>& side,
                                    double fraction) const {
    std::vector<double> columns;
    for (const std::size_t i : side) columns.push_back(view.columns[i]);
    const double left = quantile(columns, 0.005);
    const double limit = left + fraction * (quantile(columns, 0.995) - left);
    std::vector<std::size_t> band;
    for (const std::size_t i : side)
      if (view.columns[i] <= limit) band.push_back(i);
    return band;
  }

  /// The face in the left band; when the band holds no face (a narrow face
  /// seen head-on: the cracker box's 72 mm end fills 57 columns, its left band
  /// 14 mm, shorter than a RANSAC sample must span), the band doubles until one fits.
  Segment fitLeftFace(const RgbdFrame& frame, const ObjectView& view) const {
    const std::vector<std::size_t> side = sidePoints(view);
    if (side.size() < min_points_) return outlineFace(frame, view, side.size(), "points on the object's sides");
    std::size_t found = 0;
    for (double fraction = segment_fraction_;; fraction = std::min(1.0, 2 * fraction)) {
      const std::vector<std::size_t> band = leftBand(view, side, fraction);
      if (band.size() >= min_points_) {
        std::vector<std::size_t> inliers = ransacLine(view, band);
        Segment segment;
        for (int refit = 0; refit < 2 && inliers.size() >= min_points_; ++refit) {  // least squares, then its inliers
          segment = lineThrough(view, inliers);
          inliers = within(view, band, segment);
        }
        if (inliers.size() >= min_points_) {
          orient(frame, view, inliers, segment);
          return segment;
        }
        found = std::max(found, inliers.size());
      }
      if (fraction >= 1.0) break;
    }
    return outlineFace(frame, view, found, "points on one vertical face in any left band up to the whole width");
  }

  /// When the sides show too few points for a face (a flat object low in the
  /// image: the cracker box lying after a tip showed 25), the left face is the
  /// side of the top's outline (the points above half the height, their
  /// principal axes and 1-99 % extents) that faces the camera and lies most to
  /// the image's left.
  Segment outlineFace(const RgbdFrame& frame, const ObjectView& view, std::size_t found, const char* what) const {
    // Lower than 15 mm there is no side the fingers could push (their lowest push is 10 mm).
    if (view.top < 0.015) noFace(found, what, view);
    std::vector<Eigen::Vector2d> top;
    for (const auto& p : view.points)
      if (p.z() >= 0.5 * view.top) top.push_back(p.head<2>());
    if (top.size() < min_points_) noFace(found, what, view);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& q : top) mean += q / double(top.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& q : top) scatter += (q - mean) * (q - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
    const Eigen::Vector2d axes[2] = {solver.eigenvectors().col(0), solver.eigenvectors().col(1)};
    double lo[2], hi[2];
    for (int k = 0; k < 2; ++k) {
      std::vector<double> along;
      for (const auto& q : top) along.push_back((q - mean).dot(axes[k]));
      lo[k] = quantile(along, 0.01), hi[k] = quantile(along, 0.99);
    }
    std::optional<Segment> best;
    double best_column = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 2; ++k)
      for (const double sign : {1.0, -1.0}) {
        const int o = 1 - k;
        Segment side;
        side.normal = sign * axes[k];
        side.along = axes[o];
        side.centre = mean + (sign > 0 ? hi[k] : lo[k]) * axes[k] + 0.5 * (lo[o] + hi[o]) * axes[o];
        if (side.normal.dot(view.camera_W.head<2>() - side.centre) <= 0.0) continue;  // faces away
        const double half = 0.5 * (hi[o] - lo[o]);
        const auto at = [&](double t) {
          const Eigen::Vector2d xy = side.centre + t * side.along;
          return column(frame, Eigen::Vector3d(xy.x(), xy.y(), 0.5 * view.top));
        };
        const bool minus_is_left = at(-half) <= at(half);
        side.left_end = minus_is_left ? -half : half;
        side.right_end = -side.left_end;
        side.inliers = top.size();
        if (const double c = std::min(at(-half), at(half)); c < best_column) best_column = c, best = side;
      }
    if (!best) noFace(found, what, view);
    log().debug("no vertical face fits at the left edge (" + std::to_string(found) + " " + what +
                "); the left side of the top's outline stands in");
    return *best;
  }

  [[noreturn]] void noFace(std::size_t found, const char* what, const ObjectView& view) const {
    throw Error(detail::who(context()) + ": no vertical face at the object's left edge: " +
                std::to_string(found) + " " + what + " (columns " + fixed(view.left, 0) + " to " + fixed(view.right, 0) + ", height " +
                fixed(view.top, 3) + " m); need min_points = " + std::to_string(min_points_) +
                "; raise segment_fraction or fit_tolerance, or check the segmentation");
  }

  /// Line on the table (footprint) with the most band points within fit_tolerance;
  /// with cloud normals a point also needs a normal within 30 deg of the line's.
  std::vector<std::size_t> ransacLine(const ObjectView& view, const std::vector<std::size_t>& band) const {
    SplitMix64 random{context().seed()};  // reseeded per fit: the result does not depend on earlier calls
    std::vector<std::size_t> best, current;
    for (int it = 0; it < iterations_; ++it) {
      const Eigen::Vector2d a = view.points[band[random.below(band.size())]].head<2>();
      const Eigen::Vector2d b = view.points[band[random.below(band.size())]].head<2>();
      if ((b - a).norm() < 4.0 * fit_tolerance_) continue;  // too short to fix a direction
      Segment line;
      line.centre = a;
      line.along = (b - a).normalized();
      line.normal = {-line.along.y(), line.along.x()};
      current = within(view, band, line);
      if (current.size() > best.size()) best.swap(current);
    }
    return best;
  }

  std::vector<std::size_t> within(const ObjectView& view, const std::vector<std::size_t>& band,
                                  const Segment& line) const {
    std::vector<std::size_t> inliers;
    for (const std::size_t i : band) {
      if (std::abs((view.points[i].head<2>() - line.centre).dot(line.normal)) > fit_tolerance_) continue;
      if (!view.normals.empty()) {
        const Eigen::Vector2d n = view.normals[i].head<2>();
        if (n.norm() < 1e-6 || std::abs(n.normalized().dot(line.normal)) < std::cos(30 * kDeg)) continue;
      }
      inliers.push_back(i);
    }
    return inliers;
  }

  /// Principal direction of the inliers' footprint (total least squares).
  static Segment lineThrough(const ObjectView& view, const std::vector<std::size_t>& inliers) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const std::size_t i : inliers) mean += view.points[i].head<2>();
    mean /= double(inliers.size());
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const std::size_t i : inliers) {
      const Eigen::Vector2d d = view.points[i].head<2>() - mean;
      scatter += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
    Segment segment;
    segment.centre = mean;
    segment.along = solver.eigenvectors().col(1).normalized();
    segment.normal = solver.eigenvectors().col(0).normalized();
    segment.inliers = inliers.size();
    return segment;
  }

  /// Outward normal towards the camera (the face is seen, so it faces it), and the
  /// face's two ends along the line from every object point on it (any height:
  /// the top face's edge marks where an oblique side stops returning depth),
  /// kept contiguous from the fitted points so that another part of the object
  /// on the same line does not stretch the face.
  void orient(const RgbdFrame& frame, const ObjectView& view, const std::vector<std::size_t>& inliers,
              Segment& segment) const {
    if (segment.normal.dot(view.camera_W.head<2>() - segment.centre) < 0.0) segment.normal = -segment.normal;
    std::vector<double> along;
    for (std::size_t i = 0; i < view.points.size(); ++i) {
      const Eigen::Vector2d d = view.points[i].head<2>() - segment.centre;
      if (view.points[i].z() < 0.1 * view.top) continue;  // table noise along the line would stretch the face
      if (std::abs(d.dot(segment.normal)) <= fit_tolerance_) along.push_back(d.dot(segment.along));
    }
    std::sort(along.begin(), along.end());
    double lo = 0.0, hi = 0.0;  // the centre is the fitted points' mean, inside the run
    contiguousRun(along, lo, hi);
    double z = 0.0;
    for (const std::size_t i : inliers) z += view.points[i].z() / double(inliers.size());
    const auto at = [&](double s) {
      const Eigen::Vector2d xy = segment.centre + s * segment.along;
      return column(frame, Eigen::Vector3d(xy.x(), xy.y(), z));
    };
    const bool lo_is_left = at(lo) <= at(hi);
    segment.left_end = lo_is_left ? lo : hi;
    segment.right_end = lo_is_left ? hi : lo;
    segment.inliers = inliers.size();
  }

  /// Widens [lo, hi] from 0 over sorted positions while neighbours are closer than the gap.
  static void contiguousRun(const std::vector<double>& sorted, double& lo, double& hi) {
    constexpr double kGap = 0.015;  // m; wider than the point spacing at 1-2 m, narrower than a gap between parts
    const auto start = std::lower_bound(sorted.begin(), sorted.end(), 0.0);
    lo = hi = 0.0;
    for (auto it = start; it != sorted.end() && *it - hi < kGap; ++it) hi = *it;
    for (auto it = std::make_reverse_iterator(start); it != sorted.rend() && lo - *it < kGap; ++it) lo = *it;
  }

  // --- keeping the object in place -------------------------------------------

  /// Rectangle aligned with the left face through the points above the table
  /// band; quantiles, so that a few flying pixels do not widen it.
  Footprint footprintOf(const ObjectView& view, const Segment& face) const {
    Footprint footprint;
    footprint.axes[0] = face.normal;
    footprint.axes[1] = face.along;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (int k = 0; k < 2; ++k) {
      std::vector<double> positions;
      for (const auto& p : view.points)
        if (p.z() >= 0.1 * view.top) positions.push_back(p.head<2>().dot(footprint.axes[k]));
      const double lo = quantile(positions, 0.005), hi = quantile(positions, 0.995);
      footprint.half[k] = 0.5 * (hi - lo);
      centre += 0.5 * (lo + hi) * footprint.axes[k];
    }
    footprint.centre = centre;
    footprint.left_along = face.left_end > face.right_end ? 1.0 : -1.0;
    return footprint;
  }

  /// Sets the anchor where each loop starts (history.step 0, or a new
  /// history.loop: the object stands on a new side where the support change put
  /// it); a failed push within the loop keeps it. Says when it was set.
  std::string updateAnchor(const Footprint& footprint, const PushHistory& history) {
    std::string note;
    if (!anchor_ || history.step == 0 || history.loop != anchor_loop_) {
      note = "anchor set where loop " + std::to_string(history.loop + 1) + " starts";
      anchor_ = footprint.centre;
      anchor_loop_ = history.loop;
      last_shift_ = 0.5 * push_distance_;  // a guess until a push was measured: about what the milk box moves
    } else if (history.previous && last_centre_) {
      // How far the last push moved the object, for predicting the next one's drift.
      last_shift_ = std::min((footprint.centre - *last_centre_).norm(), push_distance_);
    }
    last_centre_ = footprint.centre;
    return note;
  }

  /// One end of one side of the footprint: push into the side, `edge_inset` from that end.
  struct Side {
    std::string name;
    PushAction action;
    double lever = 0.0;  // m, distance of the push line from the footprint centre
  };

  /// The four sides' ends whose push turns the object with `sense` (sign of the
  /// torque about the table normal): with t = z x m along a side of outward
  /// normal m, the end at +t turns it positively.
  std::vector<Side> sidesOf(const Footprint& footprint, double sense, double height) const {
    const bool image_left = footprint.left_along > 0.0;  // is the side at +axes[1] the one at the image-left end?
    const std::string at_left = "the side at the left face's image-left end", at_other = "the side at its other end";
    const std::string names[4] = {"the left face's side", "the side opposite the left face",
                                  image_left ? at_left : at_other, image_left ? at_other : at_left};
    std::vector<Side> sides;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d m = (k % 2 == 0 ? 1.0 : -1.0) * footprint.axes[k / 2];
      const Eigen::Vector2d t(-m.y(), m.x());
      const double offset = footprint.half[k / 2], span = footprint.half[1 - k / 2];
      const double along = std::max(0.0, span - edge_inset_);
      const Eigen::Vector2d xy = footprint.centre + offset * m + (sense >= 0.0 ? 1.0 : -1.0) * along * t;
      Side side;
      side.name = names[k] + " of the footprint, " + fixed(1000 * std::min(edge_inset_, span), 0) +
                  " mm from its end";
      side.action.contact_W = {xy.x(), xy.y(), height};
      side.action.direction_W = {-m.x(), -m.y(), 0.0};
      side.action.distance = push_distance_;
      side.lever = along;
      sides.push_back(side);
    }
    return sides;
  }

  static double turningSense(const Footprint& footprint, const PushAction& push) {
    return cross2(push.contact_W.head<2>() - footprint.centre, push.direction_W.head<2>());
  }

  /// The method's push would leave the object beyond max_drift: push a side
  /// that pushes back towards the anchor at all, at the end that keeps the
  /// method's turning sense, so the correction turns the object too. Among
  /// those, the sides with a lever within 80 % of the longest (a short side
  /// turns the milk box 3.5 deg and shoves it 45 mm, overshooting), the one
  /// aimed best; unreachable ones are skipped.
  std::optional<PushPlan> correct(const ObjectView& view, const Segment& face, const Footprint& footprint,
                                  double drift, double predicted) {
    const double height = pushHeight(view);
    const double sense = turningSense(footprint, leftFacePush(face, edge_inset_, height));
    const Eigen::Vector2d back = (*anchor_ - footprint.centre).normalized();
    const auto aim = [&](const Side& side) { return side.action.direction_W.head<2>().dot(back); };
    std::vector<Side> sides = sidesOf(footprint, sense, height);
    double longest = 0.0;
    for (const Side& side : sides)
      if (aim(side) > 0.0) longest = std::max(longest, side.lever);
    const auto rank = [&](const Side& side) { return (aim(side) > 0.0) + (side.lever >= 0.8 * longest); };
    std::stable_sort(sides.begin(), sides.end(), [&](const Side& a, const Side& b) {
      return rank(a) != rank(b) ? rank(a) > rank(b) : aim(a) > aim(b);
    });
    PushPlan plan;
    plan.rechosen = true;
    plan.action = sides.front().action;
    plan.reason = "chosen anew: drift correction: the footprint centre is " + fixed(1000 * drift, 0) +
                  " mm from where the loop started and the method's push would leave it " + fixed(1000 * predicted, 0) +
                  " mm away, beyond max_drift = " + fixed(1000 * max_drift_, 0) +
                  " mm (raise it to push back less often); pushing " + sides.front().name + ", back towards the start";
    const std::string reach = unreachable(plan.action);
    if (!reach.empty()) {
      std::vector<std::pair<std::string, PushAction>> others;
      for (std::size_t i = 1; i < sides.size(); ++i)
        if (aim(sides[i]) > 0.0) others.push_back({sides[i].name, sides[i].action});
      replaceUnreachable(plan, reach, others);
    }
    // Only when it would end nearer the start than the method's push (not so
    // when the object is at the start and every push moves it beyond max_drift).
    const Eigen::Vector2d after = footprint.centre + last_shift_ * plan.action.direction_W.head<2>();
    if (!((after - *anchor_).norm() < predicted) || !unreachable(plan.action).empty()) return std::nullopt;
    last_corrective_ = true;
    return plan;
  }

  /// Replaces an unreachable plan's push with the first reachable alternative;
  /// when none is (or try_alternatives is off), keeps it and says so.
  void replaceUnreachable(PushPlan& plan, const std::string& reach,
                          const std::vector<std::pair<std::string, PushAction>>& alternatives) const {
    if (try_alternatives_)
      for (const auto& [name, action] : alternatives)
        if (unreachable(action).empty()) {
          plan.action = action;
          plan.reason += "; " + reach + ", so pushing " + name + " instead (reachable)";
          return;
        }
    plan.reason += "; warning: " + reach + (try_alternatives_ ? " and none of " + std::to_string(alternatives.size()) +
                                                                    " alternatives is reachable; move the object "
                                                                    "or the arm's base"
                                                              : " (try_alternatives is off)");
  }

  // --- carrying the last push -------------------------------------------------

  /// The last push moved with the object: u' = M u, v' = R v kept on the table.
  static PushAction carry(const PushAction& previous, const Pose3& motion_W) {
    PushAction carried = previous;
    carried.contact_W = motion_W * previous.contact_W;
    Eigen::Vector3d v = motion_W.linear() * previous.direction_W;
    v.z() = 0.0;  // pushes run along the table even if the estimate tilts a little
    carried.direction_W = v.norm() > 1e-6 ? v.normalized() : previous.direction_W;
    return carried;
  }

  /// Empty when the carried push still works; else every broken rule, in the order (c), (a), (b).
  /// The push it was carried from must have been moved by a usable motion first.
  std::string whyRechoose(const RgbdFrame& frame, const ObjectView& view, const PushAction& carried,
                          const Pose3& motion_W, double rotation) const {
    if (!isRigid(motion_W, 1e-4) || !std::isfinite(rotation))
      return "the last motion is not a finite rigid transform with a finite rotation; the registration that "
             "estimated it failed, so the point cannot be carried";
    std::vector<std::string> reasons;
    if (std::abs(rotation) < min_rotation_rad_)
      reasons.push_back("rotation below min_rotation_deg: the last push turned the object " +
                        fixed(rotation / kDeg, 2) + " deg, less than " + fixed(min_rotation_rad_ / kDeg, 2) +
                        " deg (lower min_rotation_deg to keep a point that turns the object slowly)");
    const std::string reach = unreachable(carried);
    if (!reach.empty()) reasons.push_back(reach);
    const double gap = surfaceGap(view, carried.contact_W);
    if (gap > surface_tolerance_)
      reasons.push_back("off the surface: the carried point is " + fixed(1000 * gap, 1) +
                        " mm from the nearest object point, beyond surface_tolerance = " +
                        fixed(1000 * surface_tolerance_, 1) + " mm (raise it if the motion estimate is coarse)");
    const double share = leftShare(frame, view, carried.contact_W);
    if (!(share <= left_fraction_))
      reasons.push_back("not on the left: the carried point's image column lies at " + fixed(share, 2) +
                        " of the object's extent (columns " + fixed(view.left, 0) + " to " + fixed(view.right, 0) +
                        "), beyond left_fraction = " + fixed(left_fraction_, 2));
    std::string joined;
    for (const auto& reason : reasons) joined += (joined.empty() ? "" : "; ") + reason;
    return joined;
  }

  std::string describe(const RgbdFrame& frame, const ObjectView& view, const PushAction& carried,
                       double rotation) const {
    return "turned " + fixed(rotation / kDeg, 2) + " deg, " + fixed(1000 * surfaceGap(view, carried.contact_W), 1) +
           " mm from the surface, at " + fixed(leftShare(frame, view, carried.contact_W), 2) +
           " of the image extent from the left" + (arm_ && arm_->motionCost() ? ", reachable" : "");
  }

  /// Empty when reachable or when no arm or cost model is configured.
  std::string unreachable(const PushAction& action) const {
    const MotionCostModel* cost = arm_ ? arm_->motionCost() : nullptr;
    if (cost == nullptr) return "";
    const MotionEstimate estimate = cost->estimatePush(action);
    if (estimate.reachable) return "";
    return "unreachable: arm '" + arm_id_ + "' cannot carry out the push (" + estimate.reason + ")";
  }

  static double surfaceGap(const ObjectView& view, const Eigen::Vector3d& p) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& q : view.points) best = std::min(best, (q - p).squaredNorm());
    return std::sqrt(best);
  }

  static double leftShare(const RgbdFrame& frame, const ObjectView& view, const Eigen::Vector3d& p) {
    const double width = std::max(view.right - view.left, 1.0);
    return (column(frame, p) - view.left) / width;
  }

  double given_height_ = 0.0, given_distance_ = 0.0, given_inset_ = 0.0;  // the config's; 0: derived
  double push_height_ = 0.0, push_distance_ = 0.0, edge_inset_ = 0.0;    // this stance's (scaleToStance)
  double left_fraction_ = 0.3;
  double segment_fraction_ = 0.2, fit_tolerance_ = 0.004, surface_tolerance_ = 0.01, min_rotation_rad_ = 5 * kDeg;
  double max_drift_ = 0.03, min_lever_ratio_ = 0.6;
  bool try_alternatives_ = true;
  int iterations_ = 200;
  std::size_t min_points_ = 30;
  std::string arm_id_;
  const Arm* arm_ = nullptr;
  std::optional<PushAction> carried_;  // the push planned last, carried by the next call's motion
  bool last_corrective_ = false;       // the push planned last corrected the drift: the next one is chosen anew
  bool round_stance_ = false;          // this stance's footprint is round (looksRound at its first view)
  std::optional<Eigen::Vector2d> anchor_;       // footprint centre where the loop started
  std::optional<Eigen::Vector2d> last_centre_;  // footprint centre at the last call
  int anchor_loop_ = 0;                         // history.loop the anchor belongs to
  double last_shift_ = 0.025;  // m the last push moved the footprint centre; before any, half of push_distance
};

}  // namespace

AOM_PLUGIN(push_planner, LeftmostEdge, "leftmost_edge")

}  // namespace aom::plugins
