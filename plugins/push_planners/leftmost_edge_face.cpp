// leftmost_edge: what the frame shows of the object, and the left face it pushes
// when it chooses anew (RANSAC line, refit, the face's ends).
#include "leftmost_edge.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include <aom/random.hpp>
#include <aom/text.hpp>


namespace aom::push_planners {

ObjectView LeftmostEdge::look(const RgbdFrame& frame, const PointCloud& cloud) const {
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

void LeftmostEdge::requireFinitePoints(const ObjectView& view, std::size_t total) const {
  if (view.points.size() >= min_points_) return;
  throw InvalidInputError(detail::who(context()) + ": object_W has " + std::to_string(view.points.size()) +
                          " finite points of " + std::to_string(total) + "; need at least min_points = " +
                          std::to_string(min_points_) + "; pass the segmented object's points");
}

double LeftmostEdge::column(const RgbdFrame& frame, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_C = frame.T_W_C.inverse() * p_W;
  if (p_C.z() <= 1e-6) return std::numeric_limits<double>::infinity();  // behind the camera: never "left"
  return frame.intrinsics.project(p_C).x();
}

PushPlan LeftmostEdge::chooseAnew(const ObjectView& view, const Segment& segment, const Footprint& footprint,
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

void LeftmostEdge::preferLongerLever(const Footprint& footprint, PushPlan& plan) const {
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

PushAction LeftmostEdge::leftFacePush(const Segment& segment, double inset, double height) const {
  const double half = 0.5 * std::abs(segment.right_end - segment.left_end);
  const double sign = segment.right_end > segment.left_end ? 1.0 : -1.0;
  const Eigen::Vector2d xy = segment.centre + (segment.left_end + sign * std::min(inset, half)) * segment.along;
  PushAction action;
  action.contact_W = {xy.x(), xy.y(), height};
  action.direction_W = {-segment.normal.x(), -segment.normal.y(), 0.0};
  action.distance = push_distance_;
  return action;
}

std::vector<std::pair<std::string, PushAction>> LeftmostEdge::leftFaceVariants(const ObjectView& view, const Segment& segment,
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

double LeftmostEdge::pushHeight(const ObjectView& view) const {
  return push_height_ <= 0.8 * view.top ? push_height_ : 0.5 * view.top;
}

std::vector<std::size_t> LeftmostEdge::sidePoints(const ObjectView& view) const {
  std::vector<std::size_t> side;
  for (std::size_t i = 0; i < view.points.size(); ++i) {
    const double z = view.points[i].z();
    if (z < 0.1 * view.top || z > 0.9 * view.top) continue;
    if (!view.normals.empty() && std::abs(view.normals[i].normalized().z()) > 0.5) continue;  // a top or slope
    side.push_back(i);
  }
  return side;
}

std::vector<std::size_t> LeftmostEdge::leftBand(const ObjectView& view, const std::vector<std::size_t>& side,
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

Segment LeftmostEdge::fitLeftFace(const RgbdFrame& frame, const ObjectView& view) const {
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

Segment LeftmostEdge::outlineFace(const RgbdFrame& frame, const ObjectView& view, std::size_t found, const char* what) const {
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

void LeftmostEdge::noFace(std::size_t found, const char* what, const ObjectView& view) const {
  throw Error(detail::who(context()) + ": no vertical face at the object's left edge: " +
              std::to_string(found) + " " + what + " (columns " + fixed(view.left, 0) + " to " + fixed(view.right, 0) + ", height " +
              fixed(view.top, 3) + " m); need min_points = " + std::to_string(min_points_) +
              "; raise segment_fraction or fit_tolerance, or check the segmentation");
}

std::vector<std::size_t> LeftmostEdge::ransacLine(const ObjectView& view, const std::vector<std::size_t>& band) const {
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

std::vector<std::size_t> LeftmostEdge::within(const ObjectView& view, const std::vector<std::size_t>& band,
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

Segment LeftmostEdge::lineThrough(const ObjectView& view, const std::vector<std::size_t>& inliers) {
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

void LeftmostEdge::orient(const RgbdFrame& frame, const ObjectView& view, const std::vector<std::size_t>& inliers,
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

void LeftmostEdge::contiguousRun(const std::vector<double>& sorted, double& lo, double& hi) {
  constexpr double kGap = 0.015;  // m; wider than the point spacing at 1-2 m, narrower than a gap between parts
  const auto start = std::lower_bound(sorted.begin(), sorted.end(), 0.0);
  lo = hi = 0.0;
  for (auto it = start; it != sorted.end() && *it - hi < kGap; ++it) hi = *it;
  for (auto it = std::make_reverse_iterator(start); it != sorted.rend() && lo - *it < kGap; ++it) lo = *it;
}

}  // namespace aom::push_planners
