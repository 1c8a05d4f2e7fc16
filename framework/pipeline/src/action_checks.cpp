#include "action_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <aom/text.hpp>

#include "aom/perception/inter_loop.hpp"
#include "aom/perception/model.hpp"

namespace aom::pipeline::checks {
namespace {

constexpr double kDeg = M_PI / 180.0;

double yawDeg(const Pose3& motion) {
  const Eigen::Matrix3d& R = motion.linear();
  return std::atan2(R(1, 0) - R(0, 1), R(0, 0) + R(1, 1)) / kDeg;
}

double tiltDeg(const Pose3& motion) {
  const double cos_tilt = std::clamp((motion.linear() * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0);
  return std::acos(cos_tilt) / kDeg;
}

}  // namespace

namespace {

/// The height below which the share `q` of the points lies.
double heightQuantile(const PointCloud& cloud, double q) {
  if (cloud.empty()) return 0.0;
  std::vector<float> z;
  z.reserve(cloud.size());
  for (const auto& p : cloud.xyz) z.push_back(p.z());
  const std::size_t k = std::min(z.size() - 1, std::size_t(q * double(z.size())));
  std::nth_element(z.begin(), z.begin() + std::ptrdiff_t(k), z.end());
  return z[k];
}

}  // namespace

double highestPoint(const PointCloud& cloud) { return heightQuantile(cloud, 0.998); }

double topHeight(const PointCloud& object_W) { return heightQuantile(object_W, 0.98); }

ActionVerdict judgePush(const Settings& s, const PushAction& push, const ActionResult& arm, const Segmentation& before,
                        const Segmentation& after, const RegistrationResult& registration, bool registered) {
  ActionVerdict v;
  v.arm = arm.message;
  v.fitness = registration.fitness;
  v.height_change_mm = (topHeight(after.object_W) - topHeight(before.object_W)) * 1e3;
  const Pose3 motion_W = registration.T_target_source.inverse();
  if (registered) v.tilt_deg = tiltDeg(motion_W), v.yaw_deg = yawDeg(motion_W);
  if (!arm.success) {
    v.verdict = "arm failed";
    v.note = arm.message;
    return v;
  }
  if (std::abs(v.height_change_mm) > s.tip_max_height_change * 1e3) {
    v.verdict = "tipped";
    v.note = "tipped: the top of the segmented object " + std::string(v.height_change_mm > 0 ? "rose" : "fell") + " by " +
             fixed(std::abs(v.height_change_mm), 1) + " mm (pipeline.tip_max_height_change " +
             fixed(s.tip_max_height_change * 1e3, 1) + " mm)";
    return v;
  }
  if (!registered) {
    v.verdict = "not registered";
    return v;
  }
  if (v.tilt_deg > s.tip_max_tilt_deg) {
    v.verdict = "tipped";
    v.note = "tipped: the registered motion turns the table normal by " + fixed(v.tilt_deg, 1) +
             " deg (pipeline.tip_max_tilt_deg " + fixed(s.tip_max_tilt_deg, 1) + ")";
    return v;
  }
  v.verdict = "ok";
  // A push turns the object the way its lever about the centroid points; the
  // other way is worth a note (a corner caught, a slide), not a failure.
  const double lever = (push.contact_W - before.centroid_W).cross(push.direction_W).z();
  if (std::abs(v.yaw_deg) > 1.0 && lever * v.yaw_deg < 0) v.note = "turned against the push's lever";
  return v;
}

ObbSide sideDown(const Obb& obb, const Pose3& motion_W) {
  ObbSide best = ObbSide::NegZ;
  double lowest = 2.0;
  for (int i = 0; i < 6; ++i) {
    const auto side = static_cast<ObbSide>(i);
    const double z = (motion_W.linear() * obb.T_W_B.linear() * sideNormal(side)).z();
    if (z < lowest) lowest = z, best = side;
  }
  return best;
}

double freeSpaceConflict(const PointCloud& model_M, const Pose3& T_W_M, const RgbdFrame& frame, double margin) {
  const Pose3 T_C_M = frame.T_W_C.inverse() * T_W_M;
  const Intrinsics& K = frame.intrinsics;
  std::size_t seen = 0, conflicts = 0;
  for (const auto& p : model_M.xyz) {
    const Eigen::Vector3d p_C = T_C_M * p.cast<double>();
    if (p_C.z() <= 0.0) continue;
    const Eigen::Vector2d uv = K.project(p_C);
    const int u = int(std::lround(uv.x())), v = int(std::lround(uv.y()));
    if (u < 0 || v < 0 || u >= K.width || v >= K.height) continue;
    const float depth = frame.depthAt(u, v);
    if (!std::isfinite(depth)) continue;
    ++seen;
    if (p_C.z() < double(depth) - margin) ++conflicts;
  }
  return seen == 0 ? 1.0 : double(conflicts) / double(seen);
}

namespace {

/// One explanation of the first view after a support change.
struct StancePose {
  Pose3 T_M_L = Pose3::Identity();  ///< the model in the new loop's frame (the table frame now)
  double fitness = 0.0, conflict = 1.0, gap = 0.0;
  double height_error = 0.0;  ///< the model's top so placed minus the view's top
  ObbSide down = ObbSide::NegZ;
  /// Fits, and fills no more than a little space the camera sees through.
  bool plausible(const Settings& s) const { return fitness >= s.stance_min_fitness && conflict <= s.stance_max_conflict; }
};

}  // namespace

Stance recogniseStance(const Settings& s, Registration& registration, const PointCloud& model_M, const Pose3& T_W_M_before,
                       const Obb& obb_before, const SupportTask& task, const ActionResult& arm, const RgbdFrame& frame,
                       const PointCloud& view_W) {
  // The registered pose as it is: putting it onto the table by the model's
  // lowest points (as the inter-loop step does with a whole loop) moved a
  // flipped one-loop can model 4-7 mm too low (its recessed lid).
  const double view_top = highestPoint(view_W);
  const auto explain = [&](const RegistrationResult& r) {
    StancePose pose;
    pose.gap = perception::supportHeightAboveTable(model_M, r.T_target_source);
    pose.T_M_L = r.T_target_source;
    pose.fitness = r.fitness;
    pose.conflict = freeSpaceConflict(model_M, pose.T_M_L.inverse(), frame);
    pose.height_error = highestPoint(perception::transformed(model_M, pose.T_M_L.inverse())) - view_top;
    pose.down = sideDown(obb_before, pose.T_M_L.inverse() * T_W_M_before.inverse());
    return pose;
  };
  // The view's points are in the table frame now, which is the new loop's frame L.
  const Pose3 prior_T_M_L = (arm.intended_motion_W * T_W_M_before).inverse();
  const StancePose intended = explain(registration.align(view_W, model_M, prior_T_M_L));
  StancePose chosen = intended;
  bool took_global = false;
  std::string weighed;
  if (!intended.plausible(s)) {
    // The arm's motion stands whenever it explains the view: a single view
    // fits a wrong stance nearly as well as the right one, and no one figure
    // tells them apart (seen on the milk box and the cans: a flipped can's
    // upside-down twin fits its new bottom better than the truth does; a
    // flipped one-loop box, its sides' lowest band never seen, fits the truth
    // worse than a wrong twin; figures in docs/performance.md, "The camera's
    // stance check"). Only when it does not is the global
    // registration's best fit asked which stance the object is in.
    perception::InterLoopOptions options;
    options.min_fitness = 2.0;  // never "fits": the global step runs and returns its best fitness
    const StancePose global = explain(perception::registerLoop(view_W, model_M, prior_T_M_L, registration, options).registration);
    took_global = global.plausible(s);
    if (took_global) chosen = global;
    const StancePose& other = took_global ? intended : global;
    weighed = std::string("; against ") + (took_global ? "ICP from the intended motion" : "the global registration") + ": " +
              toString(other.down) + " down, fitness " + fixed(other.fitness, 2) + ", " + fixed(100 * other.conflict, 1) +
              " % seen through, top " + fixed(other.height_error * 1e3, 1) + " mm off";
  }
  Stance stance;
  ActionVerdict& v = stance.verdict;
  v.action = "support change " + task.name();
  v.arm = arm.message;
  v.fitness = chosen.fitness;
  stance.recognised = chosen.plausible(s);
  stance.as_intended = stance.recognised && !took_global;
  stance.motion_W = chosen.T_M_L.inverse() * T_W_M_before.inverse();
  stance.down = chosen.down;
  const std::string how = std::string(took_global ? "global registration" : "ICP from the intended motion") +
                          ", fitness " + fixed(chosen.fitness, 2) + ", " + fixed(100 * chosen.conflict, 1) +
                          " % of the model where the camera sees through, its top " + fixed(chosen.height_error * 1e3, 1) +
                          " mm off the view's, its support face " + fixed(chosen.gap * 1e3, 1) + " mm off the table" +
                          weighed;
  if (!stance.recognised) {
    v.verdict = "unrecognised";
    v.note = "the camera does not recognise the stance after the change (best: " + how +
             "; needs fitness >= pipeline.stance_min_fitness " + fixed(s.stance_min_fitness, 2) +
             " and at most pipeline.stance_max_conflict " + fixed(100 * s.stance_max_conflict, 0) + " % seen through)";
  } else if (stance.down == sideDown(obb_before, Pose3::Identity())) {
    v.verdict = "same side down";
    v.note = std::string("the object still stands on ") + toString(stance.down) + " (" + how + ")";
  } else if (stance.down != task.support) {
    v.verdict = "landed on another side";
    v.note = std::string(toString(stance.down)) + " is down, not " + toString(task.support) + " (" + how +
             "); going on from " + toString(stance.down);
  } else {
    v.verdict = "ok";
    v.note = std::string(toString(stance.down)) + " is down as asked (" + how + ")";
  }
  return stance;
}

}  // namespace aom::pipeline::checks
