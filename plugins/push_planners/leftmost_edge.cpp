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
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include <aom/arm.hpp>
#include <aom/push_planner.hpp>

namespace aom::plugins {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

/// The q-quantile (0..1) of `values`; nth_element keeps it O(n) and exact.
double quantile(std::vector<double> values, double q) {
  const std::size_t k = std::min(values.size() - 1, std::size_t(q * double(values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
  return values[k];
}

/// Deterministic draws for RANSAC (splitmix64): same seed, same samples on every platform.
struct SplitMix {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return std::size_t(next() % n); }
};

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

class LeftmostEdge final : public PushPlanner {
 public:
  static constexpr const char* kSummary =
      "push the face at the object's leftmost image edge, into the face; carry the point with the object's motion";

  static ParamSchema parameters() {
    ParamSchema s;
    s.real("push_height", 0.06, "m", "height of the push point above the table (lowered to half the object's "
                                     "height when above 80 % of it)").range(0.005, 0.5);
    s.real("push_distance", 0.05, "m", "how far the gripper travels after contact").range(0.001, 0.3);
    s.real("edge_inset", 0.02, "m", "push point's distance from the silhouette edge along the face, so the "
                                    "paddle meets the face and not the corner").range(0.0, 0.2);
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
    s.instance("arm", "arm", "", "arm whose motion cost model says whether a push is reachable (empty: skip)");
    return s;
  }

 protected:
  void onConfigure(const Params& params, Context& context) override {
    push_height_ = params.real("push_height");
    push_distance_ = params.real("push_distance");
    edge_inset_ = params.real("edge_inset");
    left_fraction_ = params.real("left_fraction");
    segment_fraction_ = params.real("segment_fraction");
    fit_tolerance_ = params.real("fit_tolerance");
    iterations_ = int(params.integer("ransac_iterations"));
    min_points_ = std::size_t(params.integer("min_points"));
    surface_tolerance_ = params.real("surface_tolerance");
    min_rotation_rad_ = params.real("min_rotation_deg") * kDeg;
    arm_id_ = params.text("arm");
    if (!arm_id_.empty()) arm_ = &context.instance<Arm>(arm_id_);
  }

  PushPlan doPlan(const RgbdFrame& frame, const PointCloud& object_W, const PushHistory& history) override {
    // The planner carries the push it planned; history.previous stands in when this
    // instance planned nothing yet (a resumed loop). Taken out first so that a call
    // that throws leaves no stale point behind.
    const std::optional<PushAction> previous = carried_ ? carried_ : history.previous;
    carried_.reset();
    const ObjectView view = look(frame, object_W);
    PushPlan plan;
    if (!history.previous || !previous) {
      plan = chooseAnew(frame, view, "first push of the loop (no previous push in the history)");
    } else {
      const PushAction carried = carry(*previous, history.last_motion_W);
      const std::string why = whyRechoose(frame, view, carried, history.last_motion_W, history.last_rotation_rad);
      if (why.empty()) {
        plan.action = carried;
        plan.reason = "carried by the last motion: " + describe(frame, view, carried, history.last_rotation_rad);
      } else {
        plan = chooseAnew(frame, view, why);
      }
    }
    carried_ = plan.action;
    return plan;
  }

 private:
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

  PushPlan chooseAnew(const RgbdFrame& frame, const ObjectView& view, const std::string& why) const {
    const Segment segment = fitLeftFace(frame, view);
    const double height = pushHeight(view);
    const double half = 0.5 * std::abs(segment.right_end - segment.left_end);
    const double sign = segment.right_end > segment.left_end ? 1.0 : -1.0;
    const double s = segment.left_end + sign * std::min(edge_inset_, half);
    const Eigen::Vector2d xy = segment.centre + s * segment.along;
    PushPlan plan;
    plan.rechosen = true;
    plan.action.contact_W = {xy.x(), xy.y(), height};
    plan.action.direction_W = {-segment.normal.x(), -segment.normal.y(), 0.0};
    plan.action.distance = push_distance_;
    plan.reason = "chosen anew: " + why + "; left face fitted on " + std::to_string(segment.inliers) +
                  " points, push " + fixed(1000 * std::min(edge_inset_, half), 0) + " mm from its edge at " +
                  fixed(1000 * height, 0) + " mm";
    if (height < push_height_) plan.reason += " (push_height " + fixed(push_height_, 3) + " m is above 80 % of the "
                                              "object's height " + fixed(view.top, 3) + " m; pushing at half of it)";
    const std::string reach = unreachable(plan.action);
    if (!reach.empty()) plan.reason += "; warning: " + reach;
    return plan;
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
  std::vector<std::size_t> leftBand(const ObjectView& view, const std::vector<std::size_t>& side) const {
    std::vector<double> columns;
    for (const std::size_t i : side) columns.push_back(view.columns[i]);
    const double left = quantile(columns, 0.005);
    const double limit = left + segment_fraction_ * (quantile(columns, 0.995) - left);
    std::vector<std::size_t> band;
    for (const std::size_t i : side)
      if (view.columns[i] <= limit) band.push_back(i);
    return band;
  }

  Segment fitLeftFace(const RgbdFrame& frame, const ObjectView& view) const {
    const std::vector<std::size_t> side = sidePoints(view);
    if (side.size() < min_points_) noFace(side.size(), "points on the object's sides", view);
    const std::vector<std::size_t> band = leftBand(view, side);
    if (band.size() < min_points_) noFace(band.size(), "side points in the left band", view);
    std::vector<std::size_t> inliers = ransacLine(view, band);
    Segment segment;
    for (int refit = 0; refit < 2; ++refit) {  // least squares on the consensus, then its own inliers
      if (inliers.size() < min_points_) noFace(inliers.size(), "points on one vertical face", view);
      segment = lineThrough(view, inliers);
      inliers = within(view, band, segment);
    }
    orient(frame, view, inliers, segment);
    return segment;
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
    SplitMix random{context().seed()};  // reseeded per fit: the result does not depend on earlier calls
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

  double push_height_ = 0.06, push_distance_ = 0.05, edge_inset_ = 0.02, left_fraction_ = 0.3;
  double segment_fraction_ = 0.2, fit_tolerance_ = 0.004, surface_tolerance_ = 0.01, min_rotation_rad_ = 5 * kDeg;
  int iterations_ = 200;
  std::size_t min_points_ = 30;
  std::string arm_id_;
  const Arm* arm_ = nullptr;
  std::optional<PushAction> carried_;  // the push planned last, carried by the next call's motion
};

}  // namespace

AOM_PLUGIN(push_planner, LeftmostEdge, "leftmost_edge")

}  // namespace aom::plugins
