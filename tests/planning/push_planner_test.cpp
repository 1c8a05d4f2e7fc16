// The leftmost_edge push planner against the simulated milk box's ground truth
// (128 x 257 x 119 mm, pose T_W_O at its centre): where it pushes, that the
// push turns the box, how the point is carried by the object's motion and when
// it is chosen anew. Ground truth checks results only; the planner never sees it.
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include <aom/arm.hpp>
#include <aom/camera.hpp>
#include <aom/push_planner.hpp>
#include <aom/segmenter.hpp>
#include <aom/world.hpp>

#include "aom/core/config.hpp"
#include "aom/core/ground_truth_access.hpp"
#include "aom/core/instances.hpp"
#include "perception_support.hpp"
#include "sim_host.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

constexpr double kHalfX = 0.064, kHalfY = 0.1285, kHalfZ = 0.0595;  // half the milk box's size
constexpr double kDeg = M_PI / 180.0;

/// Any instances (push_planner, world, camera, arm, segmenter) built through the host from `yaml`.
class Host {
 public:
  explicit Host(const std::string& yaml) {
    static std::atomic<int> counter{0};
    core::ConfigRequest request;
    request.embedded_text = yaml;
    request.embedded_name = "<push planner test config>";
    request.use_default_plugin_paths = false;
    request.extra_plugin_paths = {AOM_PLUGIN_DIR};
    core::Problems problems;
    const auto config = core::resolveConfig(request, registry_, problems);
    if (!problems.empty()) throw Error(problems.formatted().front());
    run_directory_ = (fs::temp_directory_path() /
                      ("aom_push_planner_" + std::to_string(::getpid()) + "_" + std::to_string(counter++)))
                         .string();
    fs::create_directories(run_directory_);
    instances_ = std::make_unique<core::InstanceSet>(config, registry_, log_, run_directory_);
  }
  ~Host() {
    instances_.reset();
    std::error_code ignored;
    fs::remove_all(run_directory_, ignored);
  }
  template <class Kind>
  Kind& get(const std::string& id = Kind::kKind) const {
    Kind* instance = instances_->get<Kind>(id);
    if (instance == nullptr) throw Error(std::string("the test config has no ") + Kind::kKind + " '" + id + "'");
    return *instance;
  }
  PushPlanner& planner() const { return get<PushPlanner>(); }
  const std::string& runDirectory() const { return run_directory_; }
  Pose3 objectPose() const { return GroundTruthAccess::of(get<World>())->objectPose(); }

 private:
  std::string run_directory_;
  core::PluginRegistry registry_;
  core::RunLog log_{LogLevel::Warn};
  std::unique_ptr<core::InstanceSet> instances_;
};

// The method's rule alone: min_lever_ratio 0 keeps the left face even when it
// is the box's short side (the default then pushes a long side; tested below).
// The method's push scale (60 mm high, 50 mm far, 20 mm from the edge) as given values.
const std::string kPlanner =
    "push_planner: {plugin: leftmost_edge, min_lever_ratio: 0, push_height: 0.06, push_distance: 0.05, "
    "edge_inset: 0.02}\n";

/// plan() with a plugin's exception turned into a std::runtime_error: the
/// plugin's own exception object dies with its library when the host unwinds.
PushPlan planWith(const Host& host, const RgbdFrame& frame, const PointCloud& cloud, const PushHistory& history) {
  try {
    return host.planner().plan(frame, cloud, history);
  } catch (const std::exception& e) {
    throw std::runtime_error(e.what());
  }
}

/// Milk box frames with Kinect noise, rendered once per yaw for the whole run.
const TruthFrame& milkBoxAt(double yaw_deg) {
  static std::map<double, TruthFrame> frames;
  auto it = frames.find(yaw_deg);
  if (it == frames.end()) it = frames.emplace(yaw_deg, frameAtYaw(yaw_deg)).first;
  return it->second;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

double cross2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double columnOf(const RgbdFrame& frame, const Eigen::Vector3d& p_W) {
  return frame.intrinsics.project(frame.T_W_C.inverse() * p_W).x();
}

/// Share of the box's true image extent (its eight corners projected) left of `column`.
double leftShare(const TruthFrame& f, double column) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner(i & 1 ? kHalfX : -kHalfX, i & 2 ? kHalfY : -kHalfY, i & 4 ? kHalfZ : -kHalfZ);
    const double c = columnOf(f.frame, f.T_W_O * corner);
    lo = std::min(lo, c), hi = std::max(hi, c);
  }
  return (column - lo) / (hi - lo);
}

/// A vertical side face of the box: outward normal and half-extent in the body frame.
struct Face {
  Eigen::Vector3d normal_O;
  double offset;     // distance of the face from the centre
  double half_span;  // half its length along the table
};
const Face kFaces[4] = {{Eigen::Vector3d::UnitX(), kHalfX, kHalfY}, {-Eigen::Vector3d::UnitX(), kHalfX, kHalfY},
                        {Eigen::Vector3d::UnitY(), kHalfY, kHalfX}, {-Eigen::Vector3d::UnitY(), kHalfY, kHalfX}};

/// The side face nearest a body-frame point, and the point's distance from its plane.
const Face& nearestFace(const Eigen::Vector3d& p_O, double* distance) {
  const Face* best = &kFaces[0];
  *distance = std::numeric_limits<double>::infinity();
  for (const Face& face : kFaces) {
    const double d = std::abs(p_O.dot(face.normal_O) - face.offset);
    if (d < *distance) *distance = d, best = &face;
  }
  return *best;
}

/// True when the camera sees the face: its centre's line of sight meets it at
/// less than 80 deg of incidence (the Kinect returns nothing beyond 78 deg).
bool seen(const TruthFrame& f, const Face& face) {
  const Eigen::Vector3d centre_W = f.T_W_O * (face.offset * face.normal_O);
  const Eigen::Vector3d to_camera = (f.frame.T_W_C.translation() - centre_W).normalized();
  return (f.T_W_O.linear() * face.normal_O).dot(to_camera) > std::cos(80 * kDeg);
}

/// The seen side face with the leftmost vertical edge in the image: the face
/// next to the object's left silhouette.
const Face& leftFace(const TruthFrame& f) {
  const Face* best = nullptr;
  double best_column = std::numeric_limits<double>::infinity();
  for (const Face& face : kFaces) {
    if (!seen(f, face)) continue;
    const Eigen::Vector3d along_O = Eigen::Vector3d::UnitZ().cross(face.normal_O);
    for (const double end : {-1.0, 1.0}) {
      const Eigen::Vector3d edge_O = face.offset * face.normal_O + end * face.half_span * along_O;
      const double column = columnOf(f.frame, f.T_W_O * edge_O);
      if (column < best_column) best_column = column, best = &face;
    }
  }
  return *best;
}

/// The push lies on the visible face next to the leftmost silhouette edge, pushes into it, at the left.
void expectOnTheLeftFace(const TruthFrame& f, const PushPlan& plan, double yaw_deg) {
  SCOPED_TRACE("yaw " + std::to_string(yaw_deg) + " deg: " + plan.reason);
  const Eigen::Vector3d p_O = f.T_W_O.inverse() * plan.action.contact_W;
  double distance = 0.0;
  const Face& face = nearestFace(p_O, &distance);
  EXPECT_LT(distance, 0.003) << "m from the true face plane";
  const Eigen::Vector3d along_O = Eigen::Vector3d::UnitZ().cross(face.normal_O);
  EXPECT_LT(std::abs(p_O.dot(along_O)), face.half_span) << "within the face";
  const double left_end = columnOf(f.frame, f.T_W_O * (face.half_span * along_O)) <
                                  columnOf(f.frame, f.T_W_O * (-face.half_span * along_O))
                              ? face.half_span
                              : -face.half_span;
  const double from_edge = std::abs(left_end - p_O.dot(along_O));
  EXPECT_GT(from_edge, 0.005) << "m from the face's left edge: the paddle meets the face, not the corner";
  EXPECT_LT(from_edge, 0.025) << "m from the face's left edge (edge_inset 0.02 m)";
  EXPECT_EQ(&face, &leftFace(f)) << "the seen face next to the left silhouette, outward normal "
                                  << face.normal_O.transpose() << " in the box frame";
  const Eigen::Vector3d normal_W = f.T_W_O.linear() * face.normal_O;
  EXPECT_GT(-plan.action.direction_W.dot(normal_W), std::cos(5 * kDeg)) << "pushes into the face";
  EXPECT_NEAR(plan.action.direction_W.z(), 0.0, 1e-12);
  EXPECT_NEAR(plan.action.contact_W.z(), 0.06, 1e-9) << "push_height";
  EXPECT_LT(leftShare(f, columnOf(f.frame, plan.action.contact_W)), 0.3) << "in the left part of the object's image";
  EXPECT_TRUE(plan.rechosen);
}

TEST(LeftmostEdge, PushesTheFaceAtTheLeftSilhouetteEdgeOfTheMilkBox) {
  for (const double yaw : {-60.0, -25.0, 0.0, 30.0, 60.0, 90.0}) {
    Host host(kPlanner);
    const TruthFrame& f = milkBoxAt(yaw);
    const PushPlan plan = planWith(host, f.frame, f.object_W, PushHistory{});
    expectOnTheLeftFace(f, plan, yaw);
    std::cout << "[ push ] yaw " << yaw << " deg: " << plan.action.contact_W.transpose() << " along "
              << plan.action.direction_W.transpose() << "\n";
  }
}

TEST(LeftmostEdge, PushesALongSideNearTheLeftFaceWhenTheLeftFaceIsShort) {
  int short_left = 0;
  for (const double yaw : {-60.0, -25.0, 0.0, 30.0, 60.0, 90.0}) {
    const TruthFrame& f = milkBoxAt(yaw);
    Host method(kPlanner), host("push_planner: {plugin: leftmost_edge, push_height: 0.06, push_distance: 0.05, "
                                "edge_inset: 0.02}\n");
    const PushPlan left = planWith(method, f.frame, f.object_W, PushHistory{});
    const PushPlan plan = planWith(host, f.frame, f.object_W, PushHistory{});
    SCOPED_TRACE("yaw " + std::to_string(yaw) + " deg: " + plan.reason);
    double distance = 0.0;
    const Eigen::Vector3d p_O = f.T_W_O.inverse() * plan.action.contact_W;
    const Face& face = nearestFace(p_O, &distance);
    if (&leftFace(f) == &face && face.half_span == kHalfY) {  // a long left face: the method's push, unchanged
      EXPECT_EQ(plan.action.contact_W, left.action.contact_W);
      continue;
    }
    ++short_left;
    EXPECT_EQ(face.half_span, kHalfY) << "a long side (257 mm) instead of the short left face";
    EXPECT_LT(distance, 0.006) << "m from the true face plane (placed by the footprint)";
    EXPECT_GT(-plan.action.direction_W.dot(f.T_W_O.linear() * face.normal_O), std::cos(5 * kDeg)) << "into it";
    EXPECT_NEAR(std::abs(p_O.dot(Eigen::Vector3d::UnitZ().cross(face.normal_O))), kHalfY - 0.02, 0.01)
        << "m along the side: edge_inset from its end";
    const Eigen::Vector2d centre = f.T_W_O.translation().head<2>();
    const auto torque = [&](const PushAction& a) {
      const Eigen::Vector2d r = a.contact_W.head<2>() - centre;
      return r.x() * a.direction_W.y() - r.y() * a.direction_W.x();
    };
    EXPECT_GT(torque(plan.action) * torque(left.action), 0.0) << "turns the box the same way as the method's push";
  }
  EXPECT_GT(short_left, 0) << "no view had the short face at the left";
}

TEST(LeftmostEdge, UsesTheSegmentersNormalsAndGivesTheSameAnswerTwice) {
  const TruthFrame& f = milkBoxAt(-25.0);
  Host host(kPlanner + "segmenter: {plugin: table_cluster}\n");
  const Segmentation seg = host.get<Segmenter>().segment(f.frame, {});
  ASSERT_TRUE(seg.found) << seg.reason;
  ASSERT_TRUE(seg.object_W.hasNormals());
  TruthFrame with_normals = f;
  with_normals.object_W = seg.object_W;
  const PushPlan plan = planWith(host, f.frame, seg.object_W, PushHistory{});
  expectOnTheLeftFace(with_normals, plan, -25.0);
  Host again(kPlanner);
  const PushPlan repeat = planWith(again, f.frame, seg.object_W, PushHistory{});
  EXPECT_EQ(repeat.action.contact_W, plan.action.contact_W) << "deterministic";
  EXPECT_EQ(repeat.action.direction_W, plan.action.direction_W);
}

/// What the planner is told after a push that moved the object by `motion_W`.
PushHistory historyOf(const PushPlan& last, const Pose3& motion_W, double rotation_rad) {
  PushHistory history;
  history.previous = last.action;
  history.last_motion_W = motion_W;
  history.last_rotation_rad = rotation_rad;
  history.step = 1;  // a push was made in this loop
  return history;
}

TruthFrame captureTruth(const Host& host) {
  TruthFrame f;
  f.frame = host.get<Camera>().capture();
  f.T_W_O = host.objectPose();
  extractObject(f, f.T_W_O.translation());
  return f;
}

TEST(LeftmostEdge, PlannedPushesTurnTheBoxAndTheCarriedPointStaysOnTheSameBodyPoint) {
  Host host("world: {plugin: mujoco_world, paper_sheets: 0}\narm: {plugin: sim_arm}\n"
            "camera: {plugin: sim_kinect_v1}\npush_planner: {plugin: leftmost_edge, arm: arm, max_drift: 1.0, "
            "push_height: 0.06, push_distance: 0.05, edge_inset: 0.02}\n");
  TruthFrame before = captureTruth(host);
  PushPlan plan = planWith(host, before.frame, before.object_W, PushHistory{});
  expectOnTheLeftFace(before, plan, yawOf(before.T_W_O) / kDeg);
  const Eigen::Vector3d body_point = before.T_W_O.inverse() * plan.action.contact_W;
  double total = 0.0;
  for (int push = 1; push <= 3; ++push) {
    SCOPED_TRACE("push " + std::to_string(push));
    const ActionResult pushed = host.get<Arm>().push(plan.action);
    ASSERT_TRUE(pushed.success) << pushed.message;
    const TruthFrame after = captureTruth(host);
    const double turned = std::remainder(yawOf(after.T_W_O) - yawOf(before.T_W_O), 2 * M_PI);
    EXPECT_GT(std::abs(turned), 5 * kDeg) << "turned " << turned / kDeg << " deg";
    EXPECT_LT(tiltOf(after.T_W_O), 3 * kDeg);
    total += turned;

    const Pose3 motion = after.T_W_O * before.T_W_O.inverse();  // the true motion of the push
    plan = planWith(host, after.frame, after.object_W, historyOf(plan, motion, turned));
    EXPECT_FALSE(plan.rechosen) << plan.reason;
    EXPECT_LT((after.T_W_O.inverse() * plan.action.contact_W - body_point).norm(), 0.001)
        << "m between the carried point and the first one, in the box frame";
    EXPECT_NEAR(plan.action.direction_W.z(), 0.0, 1e-12);
    std::cout << "[ push ] " << push << ": turned " << turned / kDeg << " deg; " << plan.reason << "\n";
    before = after;
  }
  EXPECT_GT(std::abs(total), 25 * kDeg) << "three pushes at the same body point keep turning the box";
}

/// One rotation loop of the milk box as the pipeline runs it, but with the
/// history from the true motion: capture, segment (table_cluster), plan, push
/// (sim arm), until the box has turned 360 deg or `max_pushes` were made.
struct LoopFigures {
  double turned_deg = 0.0;  // signed sum of the true yaw steps
  int pushes = 0, unreachable = 0, failed = 0, rechosen = 0;
  double max_drift = 0.0;  // m, largest distance of the box centre from its start, on the table
};

LoopFigures runLoop(const Host& host, int max_pushes) {
  LoopFigures figures;
  TruthFrame before = captureTruth(host);
  const Eigen::Vector2d start = before.T_W_O.translation().head<2>();
  Segmenter& segmenter = host.get<Segmenter>();
  Segmentation seg = segmenter.segment(before.frame, {});
  PushHistory history;
  const MotionCostModel* cost = host.get<Arm>().motionCost();
  while (std::abs(figures.turned_deg) < 360.0 && figures.pushes < max_pushes) {
    if (!seg.found)
      throw Error("the segmenter lost the box after " + std::to_string(figures.pushes) + " pushes: " + seg.reason);
    history.step = figures.pushes;  // as the pipeline numbers them (loop stays 0)
    const PushPlan plan = planWith(host, before.frame, seg.object_W, history);
    figures.rechosen += plan.rechosen;
    const MotionEstimate reach = cost->estimatePush(plan.action);
    if (!reach.reachable) ++figures.unreachable, std::cout << "[ loop ] unreachable: " << plan.reason << "\n";
    const ActionResult pushed = host.get<Arm>().push(plan.action);
    ++figures.pushes;
    const TruthFrame after = captureTruth(host);
    const double turned = std::remainder(yawOf(after.T_W_O) - yawOf(before.T_W_O), 2 * M_PI);
    const double drift = (after.T_W_O.translation().head<2>() - start).norm();
    figures.max_drift = std::max(figures.max_drift, drift);
    std::cout << "[ loop ] push " << figures.pushes << ": turned " << turned / kDeg << " deg, drift "
              << 1000 * drift << " mm; " << plan.reason << "\n";
    if (!pushed.success) {  // as the pipeline does: no history after a failed push
      ++figures.failed, history = {};
      std::cout << "[ loop ] push failed: " << pushed.message << "\n";
    } else {
      figures.turned_deg += turned / kDeg;
      history = historyOf(plan, after.T_W_O * before.T_W_O.inverse(), turned);
    }
    seg = segmenter.segment(after.frame, {seg.centroid_W});
    before = after;
  }
  return figures;
}

TEST(LeftmostEdge, TurnsTheMilkBoxAFullLoopInPlace) {
  Host host("seed: 7\nworld: {plugin: mujoco_world}\narm: {plugin: sim_arm}\ncamera: {plugin: sim_kinect_v1}\n"
            "segmenter: {plugin: table_cluster}\npush_planner: {plugin: leftmost_edge, arm: arm}\n");
  const LoopFigures loop = runLoop(host, 45);
  std::cout << "[ loop ] turned " << loop.turned_deg << " deg in " << loop.pushes << " pushes (" << loop.rechosen
            << " chosen anew), " << loop.unreachable << " unreachable, " << loop.failed << " failed, drift up to "
            << 1000 * loop.max_drift << " mm\n";
  EXPECT_GE(std::abs(loop.turned_deg), 360.0) << "within 45 pushes";
  EXPECT_EQ(loop.unreachable, 0);
  EXPECT_EQ(loop.failed, 0);
  EXPECT_LE(loop.max_drift, 0.05) << "m from where the box started";
}

// The generated soup can (radius 33 mm) stands upright: the planner finds its
// footprint round, says so in derived.yaml, and pushes along a tangent inside
// the rim (a push at the normal runs through the axis and hardly turns it).
TEST(LeftmostEdge, PushesARoundBodyAlongATangentInsideItsRim) {
  Host host("seed: 7\nworld: {plugin: mujoco_world, object: soup_can}\ncamera: {plugin: sim_kinect_v1}\n"
            "segmenter: {plugin: table_cluster}\npush_planner: {plugin: leftmost_edge}\n");
  const TruthFrame f = captureTruth(host);
  const Segmentation seg = host.get<Segmenter>().segment(f.frame, {});
  ASSERT_TRUE(seg.found) << seg.reason;
  const PushPlan plan = planWith(host, f.frame, seg.object_W, PushHistory{});
  SCOPED_TRACE(plan.reason);
  const Eigen::Vector2d axis = f.T_W_O.translation().head<2>();
  const Eigen::Vector2d contact = plan.action.contact_W.head<2>(), direction = plan.action.direction_W.head<2>();
  // The line of the push passes inside the rim, edge_inset from it, not through the axis.
  const double offset = std::abs(cross2d(contact - axis, direction));
  EXPECT_GT(offset, 0.033 - 0.025) << "m from the axis";
  EXPECT_LT(offset, 0.033 - 0.004) << "m from the axis";
  EXPECT_NEAR((contact - axis).norm(), 0.033, 0.004) << "the push starts at the rim";
  EXPECT_NE(plan.reason.find("round footprint"), std::string::npos);
  const std::string derived = readText(fs::path(host.runDirectory()) / "derived.yaml");
  EXPECT_NE(derived.find("push_planner.footprint:\n  value: round"), std::string::npos) << derived;
}

TEST(LeftmostEdge, FindsTheMilkBoxsFootprintNotRound) {
  Host host("push_planner: {plugin: leftmost_edge}\n");
  const TruthFrame& f = milkBoxAt(20.0);
  const PushPlan plan = planWith(host, f.frame, f.object_W, PushHistory{});
  EXPECT_EQ(plan.reason.find("round footprint"), std::string::npos) << plan.reason;
  const std::string derived = readText(fs::path(host.runDirectory()) / "derived.yaml");
  EXPECT_NE(derived.find("push_planner.footprint:\n  value: faces"), std::string::npos) << derived;
}

TEST(LeftmostEdge, LowersAPushHeightAboveTheObjectToHalfItsHeight) {
  Host host("push_planner: {plugin: leftmost_edge, push_height: 0.2}\n");
  const TruthFrame& f = milkBoxAt(0.0);
  const PushPlan plan = planWith(host, f.frame, f.object_W, PushHistory{});
  EXPECT_NEAR(plan.action.contact_W.z(), kHalfZ, 0.003) << "half the 119 mm box";
  EXPECT_NE(plan.reason.find("push_height 0.200 m is above 80 % of the object's height"), std::string::npos)
      << plan.reason;
}

// The box stands on its 128 x 257 mm face, 119 mm tall: 0.8 x 64 mm / 0.7 is
// above half its height, which the push keeps to; 0.4 of 128 mm is above the
// 50 mm cap; 0.15 of it is 19 mm.
TEST(LeftmostEdge, DerivesThePushScaleFromTheFootprintAndWritesItToDerivedYaml) {
  Host host("push_planner: {plugin: leftmost_edge}\n");
  const TruthFrame& f = milkBoxAt(0.0);
  const PushPlan plan = planWith(host, f.frame, f.object_W, PushHistory{});
  EXPECT_NEAR(plan.action.contact_W.z(), kHalfZ, 0.002) << plan.reason;
  EXPECT_NEAR(plan.action.distance, 0.05, 1e-12);
  const std::string derived = readText(fs::path(host.runDirectory()) / "derived.yaml");
  EXPECT_NE(derived.find("push_planner.push_height:"), std::string::npos) << derived;
  EXPECT_NE(derived.find("value: 50 mm"), std::string::npos) << derived;
  EXPECT_NE(derived.find("push_planner.edge_inset:"), std::string::npos) << derived;
  EXPECT_NE(derived.find("value: 19 mm"), std::string::npos) << derived;
  EXPECT_NE(derived.find("half its height"), std::string::npos) << derived;
}

TEST(LeftmostEdge, KeepsAGivenPushHeightAndDerivesOnlyTheRest) {
  Host host("push_planner: {plugin: leftmost_edge, push_height: 0.04}\n");
  const TruthFrame& f = milkBoxAt(0.0);
  const PushPlan plan = planWith(host, f.frame, f.object_W, PushHistory{});
  EXPECT_NEAR(plan.action.contact_W.z(), 0.04, 1e-9);
  const std::string derived = readText(fs::path(host.runDirectory()) / "derived.yaml");
  EXPECT_EQ(derived.find("push_height"), std::string::npos) << derived;
  EXPECT_NE(derived.find("push_planner.push_distance:"), std::string::npos) << derived;
}

TEST(LeftmostEdge, CarriedByAKnownRotationTheTruePointIsKept) {
  Host host(kPlanner);
  const TruthFrame& old_frame = milkBoxAt(0.0);
  const TruthFrame& new_frame = milkBoxAt(-12.0);
  const PushPlan first = planWith(host, old_frame.frame, old_frame.object_W, PushHistory{});
  const Pose3 motion = new_frame.T_W_O * old_frame.T_W_O.inverse();
  const double rotation = yawOf(new_frame.T_W_O) - yawOf(old_frame.T_W_O);
  const PushPlan carried = planWith(host, new_frame.frame, new_frame.object_W, historyOf(first, motion, rotation));
  EXPECT_FALSE(carried.rechosen) << carried.reason;
  EXPECT_LT((new_frame.T_W_O.inverse() * carried.action.contact_W - old_frame.T_W_O.inverse() * first.action.contact_W)
                .norm(),
            0.001);
  const Eigen::Vector3d v_O_old = old_frame.T_W_O.linear().transpose() * first.action.direction_W;
  const Eigen::Vector3d v_O_new = new_frame.T_W_O.linear().transpose() * carried.action.direction_W;
  EXPECT_GT(v_O_old.dot(v_O_new), std::cos(1 * kDeg)) << "the direction turns with the box";
}

TEST(LeftmostEdge, RechoosesWhenTheLastPushTurnedTheObjectTooLittle) {
  Host host(kPlanner);
  const TruthFrame& f = milkBoxAt(0.0);
  const PushPlan first = planWith(host, f.frame, f.object_W, PushHistory{});
  const PushPlan again = planWith(host, f.frame, f.object_W, historyOf(first, Pose3::Identity(), 1 * kDeg));
  EXPECT_TRUE(again.rechosen);
  EXPECT_NE(again.reason.find("rotation below min_rotation_deg"), std::string::npos) << again.reason;
  EXPECT_NE(again.reason.find("1.00 deg"), std::string::npos) << "names the value: " << again.reason;
  EXPECT_EQ(again.reason.find("not on the left"), std::string::npos) << again.reason;
  EXPECT_EQ(again.action.contact_W, first.action.contact_W) << "the same frame gives the same choice";
}

TEST(LeftmostEdge, RechoosesWhenTheCarriedPointHasMovedOffTheLeft) {
  // Turned +60 deg, the old left end of the long face lies near the middle of the image extent.
  Host host(kPlanner);
  const TruthFrame& old_frame = milkBoxAt(0.0);
  const TruthFrame& new_frame = milkBoxAt(60.0);
  const PushPlan first = planWith(host, old_frame.frame, old_frame.object_W, PushHistory{});
  const Pose3 motion = new_frame.T_W_O * old_frame.T_W_O.inverse();
  const PushPlan next = planWith(host, new_frame.frame, new_frame.object_W, historyOf(first, motion, 60 * kDeg));
  EXPECT_TRUE(next.rechosen);
  EXPECT_NE(next.reason.find("not on the left"), std::string::npos) << next.reason;
  EXPECT_EQ(next.reason.find("off the surface"), std::string::npos) << "the carried point is still on the box: "
                                                                    << next.reason;
  expectOnTheLeftFace(new_frame, next, 60.0);
}

TEST(LeftmostEdge, RechoosesWhenTheCarriedPointIsOffTheSurface) {
  Host host(kPlanner);
  const TruthFrame& f = milkBoxAt(0.0);
  const PushPlan first = planWith(host, f.frame, f.object_W, PushHistory{});
  Pose3 wrong = Pose3::Identity();  // a bad motion estimate: 8 cm into the box
  wrong.translation() = first.action.direction_W * 0.08;
  const PushPlan next = planWith(host, f.frame, f.object_W, historyOf(first, wrong, 20 * kDeg));
  EXPECT_TRUE(next.rechosen);
  EXPECT_NE(next.reason.find("off the surface"), std::string::npos) << next.reason;
  EXPECT_NE(next.reason.find("surface_tolerance = 10.0 mm"), std::string::npos) << next.reason;
}

TEST(LeftmostEdge, RechoosesWhenTheMotionEstimateIsNotRigid) {
  Host host(kPlanner);
  const TruthFrame& f = milkBoxAt(0.0);
  const PushPlan first = planWith(host, f.frame, f.object_W, PushHistory{});
  Pose3 broken = Pose3::Identity();  // a failed registration: NaN in the motion
  broken.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const PushPlan next = planWith(host, f.frame, f.object_W, historyOf(first, broken, 20 * kDeg));
  EXPECT_TRUE(next.rechosen);
  EXPECT_NE(next.reason.find("not a finite rigid transform"), std::string::npos) << next.reason;
  EXPECT_TRUE(next.action.contact_W.allFinite());
}

TEST(LeftmostEdge, RechoosesWhenTheArmCannotReachTheCarriedPoint) {
  Host host("world: {plugin: mujoco_world, paper_sheets: 0}\narm: {plugin: sim_arm}\n"
            "camera: {plugin: sim_kinect_v1}\npush_planner: {plugin: leftmost_edge, arm: arm}\n");
  TruthFrame f;
  f.frame = host.get<Camera>().capture();
  f.T_W_O = host.objectPose();
  extractObject(f, f.T_W_O.translation());
  const PushPlan first = planWith(host, f.frame, f.object_W, PushHistory{});
  EXPECT_EQ(first.reason.find("unreachable"), std::string::npos) << first.reason;
  Pose3 far = Pose3::Identity();  // a motion estimate that throws the point 3 m beyond the arm
  far.translation() = Eigen::Vector3d(-3.0, 0.0, 0.0);
  const PushPlan next = planWith(host, f.frame, f.object_W, historyOf(first, far, 20 * kDeg));
  EXPECT_TRUE(next.rechosen);
  EXPECT_NE(next.reason.find("unreachable: arm 'arm'"), std::string::npos) << next.reason;
}

/// The cloud moved by `offset` on the table, its pixels dropped (columns then come from projection).
PointCloud shifted(const PointCloud& cloud, const Eigen::Vector3d& offset) {
  PointCloud moved = cloud;
  for (auto& p : moved.xyz) p += offset.cast<float>();
  moved.pixel.clear();
  return moved;
}

TEST(LeftmostEdge, PushesTheObjectBackWhenThePushWouldLeaveItBeyondMaxDrift) {
  Host host("push_planner: {plugin: leftmost_edge}\n");
  const TruthFrame& f = milkBoxAt(0.0);
  const PushPlan first = planWith(host, f.frame, f.object_W, PushHistory{});
  EXPECT_NE(first.reason.find("anchor set where loop 1 starts"), std::string::npos) << first.reason;
  // The push moved the box 40 mm away from the camera without turning it (a
  // made-up motion, to isolate the drift rule).
  Pose3 motion = Pose3::Identity();
  motion.translation() = Eigen::Vector3d(0.04, 0.0, 0.0);
  const PointCloud moved = shifted(f.object_W, motion.translation());
  const PushPlan next = planWith(host, f.frame, moved, historyOf(first, motion, 10 * kDeg));
  SCOPED_TRACE(next.reason);
  EXPECT_TRUE(next.rechosen);
  EXPECT_NE(next.reason.find("drift correction"), std::string::npos);
  EXPECT_NE(next.reason.find("beyond max_drift = 30 mm"), std::string::npos) << "names the value and the rule";
  EXPECT_LT(next.action.direction_W.x(), -std::cos(30 * kDeg)) << "back towards the camera, where the box started";
  EXPECT_GT(next.action.contact_W.x(), f.T_W_O.translation().x() + 0.04 + kHalfX - 0.006)
      << "on the side facing away from the start (the far side, placed by the footprint)";
  const Eigen::Vector2d centre = f.T_W_O.translation().head<2>();
  const Eigen::Vector2d r = next.action.contact_W.head<2>() - (centre + Eigen::Vector2d(0.04, 0));
  const Eigen::Vector2d r0 = first.action.contact_W.head<2>() - centre;
  const auto torque = [](const Eigen::Vector2d& a, const Eigen::Vector3d& d) { return a.x() * d.y() - a.y() * d.x(); };
  EXPECT_GT(torque(r, next.action.direction_W) * torque(r0, first.action.direction_W), 0.0)
      << "the correction turns the box the same way as the method's push";
  const PushPlan after = planWith(host, f.frame, f.object_W, historyOf(next, motion.inverse(), 10 * kDeg));
  EXPECT_NE(after.reason.find("the last push corrected the drift; back to the left face"), std::string::npos)
      << after.reason;
  Host off("push_planner: {plugin: leftmost_edge, max_drift: 1.0}\n");
  planWith(off, f.frame, f.object_W, PushHistory{});
  EXPECT_EQ(planWith(off, f.frame, moved, historyOf(first, motion, 10 * kDeg)).reason.find("drift correction"),
            std::string::npos)
      << "max_drift 1 m turns the correction off";
}

TEST(LeftmostEdge, KeepsTheAnchorAfterAFailedPushAndSetsItAnewWithEachLoop) {
  Host host("push_planner: {plugin: leftmost_edge}\n");
  const TruthFrame& f = milkBoxAt(0.0);
  planWith(host, f.frame, f.object_W, PushHistory{});
  PushHistory failed;  // what the pipeline passes after a failed push: no previous push, step 3 of loop 1
  failed.step = 3;
  const PushPlan kept = planWith(host, f.frame, shifted(f.object_W, {0.05, 0, 0}), failed);
  EXPECT_NE(kept.reason.find("drift correction"), std::string::npos) << "the anchor stays: " << kept.reason;
  PushHistory next_loop;  // loop 2 starts where the support change put the object
  next_loop.loop = 1;
  const PushPlan moved = planWith(host, f.frame, shifted(f.object_W, {0.05, 0.1, 0}), next_loop);
  EXPECT_NE(moved.reason.find("anchor set where loop 2 starts"), std::string::npos) << moved.reason;
  EXPECT_EQ(moved.reason.find("drift correction"), std::string::npos) << moved.reason;
}

TEST(LeftmostEdge, ReplacesAnUnreachablePushWithAReachableOne) {
  // From 0.8 m the WAM cannot reach over the box to the camera side (the
  // method's push), but it reaches the side facing it.
  const std::string scene = "world: {plugin: mujoco_world, paper_sheets: 0}\ncamera: {plugin: sim_kinect_v1}\n"
                            "arm: {plugin: sim_arm, base_position: [0.8, 0, 0.3]}\n";
  Host host(scene + "push_planner: {plugin: leftmost_edge, arm: arm}\n");
  const TruthFrame f = captureTruth(host);
  const PushPlan plan = planWith(host, f.frame, f.object_W, PushHistory{});
  SCOPED_TRACE(plan.reason);
  EXPECT_NE(plan.reason.find("unreachable: arm 'arm' cannot carry out the push"), std::string::npos);
  EXPECT_NE(plan.reason.find("instead (reachable)"), std::string::npos);
  EXPECT_TRUE(host.get<Arm>().motionCost()->estimatePush(plan.action).reachable);
  EXPECT_LT(plan.action.direction_W.x(), -std::cos(30 * kDeg)) << "the side facing the arm, pushed away from it";
  Host off(scene + "push_planner: {plugin: leftmost_edge, arm: arm, try_alternatives: false}\n");
  const PushPlan kept = planWith(off, f.frame, f.object_W, PushHistory{});
  EXPECT_NE(kept.reason.find("warning: unreachable"), std::string::npos) << kept.reason;
  EXPECT_NE(kept.reason.find("(try_alternatives is off)"), std::string::npos) << kept.reason;
  EXPECT_FALSE(off.get<Arm>().motionCost()->estimatePush(kept.action).reachable);
}

TEST(LeftmostEdge, RefusesEmptyAndNaNOnlyCloudsWithNamedErrors) {
  Host host(kPlanner);
  const TruthFrame& f = milkBoxAt(0.0);
  EXPECT_THROW(host.planner().plan(f.frame, PointCloud{}, PushHistory{}), InvalidInputError);
  PointCloud nan_only;
  nan_only.xyz.assign(500, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  nan_only.pixel.assign(500, 0);
  try {
    host.planner().plan(f.frame, nan_only, PushHistory{});
    ADD_FAILURE() << "a NaN-only cloud was accepted";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("0 finite points of 500"), std::string::npos) << e.what();
  }
}

TEST(LeftmostEdge, SaysWhenTheObjectHasNoVerticalFace) {
  Host host(kPlanner);
  const TruthFrame& f = milkBoxAt(0.0);
  PointCloud flat;  // a sheet lying on the table: points but no side to push
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) flat.xyz.emplace_back(-0.1f + 0.005f * i, -0.1f + 0.005f * j, 0.002f);
  try {
    host.planner().plan(f.frame, flat, PushHistory{});
    ADD_FAILURE() << "a flat cloud gave a push";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no vertical face"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aom::test
