#pragma once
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
//
// The class is declared here and defined in four files, one a part of the
// method: leftmost_edge.cpp (parameters, state, one call's plan),
// leftmost_edge_round.cpp (a round footprint), leftmost_edge_face.cpp (the left
// face from the frame) and leftmost_edge_anchor.cpp (keeping the object in
// place, carrying the last push). Library-internal.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <aom/arm.hpp>
#include <aom/push_planner.hpp>

#include "round_footprint.hpp"

namespace aom::push_planners {

constexpr double kDeg = M_PI / 180.0;

/// The q-quantile (0..1) of `values`; nth_element keeps it O(n) and exact.
double quantile(std::vector<double> values, double q);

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

inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

class LeftmostEdge final : public PushPlanner {
 public:
  static constexpr const char* kSummary =
      "push the face at the object's leftmost image edge, into the face; carry the point with the object's motion";

  static ParamSchema parameters();

 protected:
  void onConfigure(const Params& params, Context& context) override;

  // What the planner carries between calls (see the members), for resume.
  void onSaveState(StateWriter& out) const override;
  void onRestoreState(StateReader& in) override;

  PushPlan doPlan(const RgbdFrame& frame, const PointCloud& object_W, const PushHistory& history) override;

 private:
  /// The push height, distance and inset for this stance: the config's, or
  /// derived from its first view (push_scale.hpp); the derived ones are reported.
  void scaleToStance(const ObjectView& view, const Footprint& footprint);

  // --- a round footprint (round_footprint.hpp) -----------------------------------

  /// Whether this stance stands on a round footprint; said once per stance in derived.yaml.
  bool looksRound(const ObjectView& view) const;

  std::optional<RoundFootprint> fitRound(const ObjectView& view, std::string& why) const;

  /// Half the 1-99 % extents of the points above the table band along their principal axes.
  static Eigen::Vector2d principalHalfExtents(const ObjectView& view);

  /// This call's circle; when the view no longer shows one, the face push stands in.
  std::optional<RoundFootprint> roundOf(const ObjectView& view) const;

  static Footprint circleFootprint(const RoundFootprint& round);

  PushAction rimAction(const RimPush& push, double height) const;

  /// Turning sense of the rim push at the rim's image-left point, running away from the camera.
  double rimSense(const ObjectView& view, const RoundFootprint& round, double angle) const;

  /// The rim's point furthest left in the image at `height` (rad about the centre, 1 deg steps).
  static double leftRimAngle(const RgbdFrame& frame, const RoundFootprint& round, double height);

  /// The round body's push: along the tangent at its image-left rim point, away from the camera.
  PushPlan rimPushPlan(const RgbdFrame& frame, const ObjectView& view, const RoundFootprint& round) const;

  /// Back towards the anchor along a tangent that turns the body the same way,
  /// when that ends nearer the anchor and is reachable.
  std::optional<PushPlan> correctRound(const RoundFootprint& round, const PushPlan& method, double drift,
                                       double predicted);

  /// The method's choice: the carried push while it works, else the left face anew.
  PushPlan methodPush(const RgbdFrame& frame, const ObjectView& view, const Segment& face, const Footprint& footprint,
                      const PushHistory& history, const std::optional<PushAction>& previous,
                      bool after_correction) const;

  // --- what the frame shows ---------------------------------------------------

  ObjectView look(const RgbdFrame& frame, const PointCloud& cloud) const;

  void requireFinitePoints(const ObjectView& view, std::size_t total) const;

  static double column(const RgbdFrame& frame, const Eigen::Vector3d& p_W);

  // --- choosing a push anew -----------------------------------------------------

  PushPlan chooseAnew(const ObjectView& view, const Segment& segment, const Footprint& footprint,
                      const std::string& why) const;

  /// On the milk box, pushed 20 mm from its edge, the 257 mm side turns it
  /// about three times as far a push as the 128 mm side and moves it less
  /// (figures in docs/performance.md, "Push planner"). So when the left face's lever is short against another side's that turns
  /// the object the same way and pushes it the same way (away from the camera,
  /// not back at it), push that side near its end at the left face. The side
  /// need not be seen: the footprint (top face) places it.
  void preferLongerLever(const Footprint& footprint, PushPlan& plan) const;

  /// The method's push: into the left face, `inset` from its image-left end, at `height`.
  PushAction leftFacePush(const Segment& segment, double inset, double height) const;

  /// Stand-ins for an unreachable left-face push, nearest first: deeper insets
  /// and other heights on the same face, then the footprint's sides that turn
  /// the object the same way, longest lever first.
  std::vector<std::pair<std::string, PushAction>> leftFaceVariants(const ObjectView& view, const Segment& segment,
                                                                   const Footprint& footprint) const;

  double pushHeight(const ObjectView& view) const;

  /// Points on the object's sides: not its top, not the table contact, and with
  /// cloud normals not facing up. Only these can belong to a vertical face.
  std::vector<std::size_t> sidePoints(const ObjectView& view) const;

  /// The side points in the left `segment_fraction` of the sides' own image extent:
  /// the sides', not the whole object's, so that a top face reaching further left
  /// (a side seen too obliquely to return depth) does not leave the band empty.
  std::vector<std::size_t> leftBand(const ObjectView& view, const std::vector<std::size_t>& side,
                                    double fraction) const;

  /// The face in the left band; when the band holds no face (a narrow face
  /// seen head-on: the cracker box's 72 mm end fills 57 columns, its left band
  /// 14 mm, shorter than a RANSAC sample must span), the band doubles until one fits.
  Segment fitLeftFace(const RgbdFrame& frame, const ObjectView& view) const;

  /// When the sides show too few points for a face (a flat object low in the
  /// image: the cracker box lying after a tip showed 25), the left face is the
  /// side of the top's outline (the points above half the height, their
  /// principal axes and 1-99 % extents) that faces the camera and lies most to
  /// the image's left.
  Segment outlineFace(const RgbdFrame& frame, const ObjectView& view, std::size_t found, const char* what) const;

  [[noreturn]] void noFace(std::size_t found, const char* what, const ObjectView& view) const;

  /// Line on the table (footprint) with the most band points within fit_tolerance;
  /// with cloud normals a point also needs a normal within 30 deg of the line's.
  std::vector<std::size_t> ransacLine(const ObjectView& view, const std::vector<std::size_t>& band) const;

  std::vector<std::size_t> within(const ObjectView& view, const std::vector<std::size_t>& band,
                                  const Segment& line) const;

  /// Principal direction of the inliers' footprint (total least squares).
  static Segment lineThrough(const ObjectView& view, const std::vector<std::size_t>& inliers);

  /// Outward normal towards the camera (the face is seen, so it faces it), and the
  /// face's two ends along the line from every object point on it (any height:
  /// the top face's edge marks where an oblique side stops returning depth),
  /// kept contiguous from the fitted points so that another part of the object
  /// on the same line does not stretch the face.
  void orient(const RgbdFrame& frame, const ObjectView& view, const std::vector<std::size_t>& inliers,
              Segment& segment) const;

  /// Widens [lo, hi] from 0 over sorted positions while neighbours are closer than the gap.
  static void contiguousRun(const std::vector<double>& sorted, double& lo, double& hi);

  // --- keeping the object in place -------------------------------------------

  /// Rectangle aligned with the left face through the points above the table
  /// band; quantiles, so that a few flying pixels do not widen it.
  Footprint footprintOf(const ObjectView& view, const Segment& face) const;

  /// Sets the anchor where each loop starts (history.step 0, or a new
  /// history.loop: the object stands on a new side where the support change put
  /// it); a failed push within the loop keeps it. Says when it was set.
  std::string updateAnchor(const Footprint& footprint, const PushHistory& history);

  /// One end of one side of the footprint: push into the side, `edge_inset` from that end.
  struct Side {
    std::string name;
    PushAction action;
    double lever = 0.0;  // m, distance of the push line from the footprint centre
  };

  /// The four sides' ends whose push turns the object with `sense` (sign of the
  /// torque about the table normal): with t = z x m along a side of outward
  /// normal m, the end at +t turns it positively.
  std::vector<Side> sidesOf(const Footprint& footprint, double sense, double height) const;

  static double turningSense(const Footprint& footprint, const PushAction& push);

  /// The method's push would leave the object beyond max_drift: push a side
  /// that pushes back towards the anchor at all, at the end that keeps the
  /// method's turning sense, so the correction turns the object too. Among
  /// those, the sides with a lever within 80 % of the longest (a short side
  /// turns the milk box 3.5 deg and shoves it 45 mm, overshooting), the one
  /// aimed best; unreachable ones are skipped.
  std::optional<PushPlan> correct(const ObjectView& view, const Segment& face, const Footprint& footprint,
                                  double drift, double predicted);

  /// Replaces an unreachable plan's push with the first reachable alternative;
  /// when none is (or try_alternatives is off), keeps it and says so.
  void replaceUnreachable(PushPlan& plan, const std::string& reach,
                          const std::vector<std::pair<std::string, PushAction>>& alternatives) const;

  // --- carrying the last push -------------------------------------------------

  /// The last push moved with the object: u' = M u, v' = R v kept on the table.
  static PushAction carry(const PushAction& previous, const Pose3& motion_W);

  /// Empty when the carried push still works; else every broken rule, in the order (c), (a), (b).
  /// The push it was carried from must have been moved by a usable motion first.
  std::string whyRechoose(const RgbdFrame& frame, const ObjectView& view, const PushAction& carried,
                          const Pose3& motion_W, double rotation) const;

  std::string describe(const RgbdFrame& frame, const ObjectView& view, const PushAction& carried,
                       double rotation) const;

  /// Empty when reachable or when no arm or cost model is configured.
  std::string unreachable(const PushAction& action) const;

  static double surfaceGap(const ObjectView& view, const Eigen::Vector3d& p);

  static double leftShare(const RgbdFrame& frame, const ObjectView& view, const Eigen::Vector3d& p);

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

}  // namespace aom::push_planners
