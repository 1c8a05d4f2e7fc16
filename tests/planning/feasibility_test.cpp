// The feasibility plugins (parallel_jaw, obb_center, support_polygon) against
// analytic objects: boxes, the soup can's cylinder, an L-shaped block and a
// cone, sampled on their surfaces with outward normals, with boxes given
// exactly. Plus the inputs they must survive (empty model, flat box) and the
// cross-key configuration rules. Instances are built through the host from
// embedded configs, as a run builds them.

#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include <aom/grasp_evaluator.hpp>
#include <aom/stability_checker.hpp>

#include "aom/planning/obb.hpp"
#include "aom/perception/model.hpp"
#include "perception_support.hpp"
#include "plugin_host.hpp"

namespace aom::test {
namespace {
constexpr double kDeg = M_PI / 180.0;

std::string graspConfig(const std::string& extra = "") {
  return "grasp_evaluator: {plugin: parallel_jaw" + (extra.empty() ? "" : ", " + extra) + "}\n";
}
std::string stabilityConfig(const std::string& plugin, const std::string& extra = "") {
  return "stability_checker: {plugin: " + plugin + (extra.empty() ? "" : ", " + extra) + "}\n";
}

// ---------------------------------------------------------------- analytic objects

/// Adds point p with normal n (both in W) to the cloud.
void add(PointCloud& cloud, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  cloud.xyz.push_back(p.cast<float>());
  cloud.normals.push_back(n.normalized().cast<float>());
}

/// Grid of points on the faces of the axis-aligned box [lo, hi], outward
/// normals; points strictly inside `skip` (another part of the same object) are left out.
void sampleBoxFaces(PointCloud& cloud, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double step,
                    const std::function<bool(const Eigen::Vector3d&)>& skip = {}) {
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int nu = std::max(1, int(std::round((hi[u] - lo[u]) / step)));
      const int nv = std::max(1, int(std::round((hi[v] - lo[v]) / step)));
      for (int i = 0; i <= nu; ++i)
        for (int j = 0; j <= nv; ++j) {
          Eigen::Vector3d p, n = Eigen::Vector3d::Zero();
          p[axis] = side == 0 ? hi[axis] : lo[axis];
          n[axis] = side == 0 ? 1.0 : -1.0;
          p[u] = lo[u] + (hi[u] - lo[u]) * i / nu;
          p[v] = lo[v] + (hi[v] - lo[v]) * j / nv;
          if (!skip || !skip(p)) add(cloud, p, n);
        }
    }
}

/// An exact box of `extents` standing on the table, centred over the origin.
struct Scene {
  PointCloud model;
  Obb obb;
};

Scene boxOnTable(const Eigen::Vector3d& extents, double step = 0.005) {
  Scene s;
  const Eigen::Vector3d lo(-extents.x() / 2, -extents.y() / 2, 0.0);
  sampleBoxFaces(s.model, lo, lo + extents, step);
  s.obb.extents = extents;
  s.obb.T_W_B.translation() = Eigen::Vector3d(0, 0, extents.z() / 2);
  return s;
}

/// The generated soup can (plugins/sim/objects_generated.cpp: radius 33 mm,
/// height 102 mm) as an upright cylinder with lids, outward normals.
Scene soupCan() {
  constexpr double r = 0.033, h = 0.102;
  Scene s;
  for (int k = 0; k < 180; ++k) {
    const double a = 2 * k * kDeg;
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
    for (int j = 0; j <= 40; ++j) add(s.model, r * radial + Eigen::Vector3d(0, 0, h * j / 40), radial);
    for (int j = 1; j <= 10; ++j) {
      add(s.model, r * j / 10 * radial, -Eigen::Vector3d::UnitZ());
      add(s.model, r * j / 10 * radial + Eigen::Vector3d(0, 0, h), Eigen::Vector3d::UnitZ());
    }
  }
  s.obb.extents = {2 * r, 2 * r, h};
  s.obb.T_W_B.translation() = Eigen::Vector3d(0, 0, h / 2);
  return s;
}

/// A solid cone of base radius R and height H with its axis along W z; the
/// base at z = 0 (tip up) or, `on_tip`, the tip at z = 0 (base up).
struct Cone {
  Scene scene;
  Eigen::Vector3d centre_of_mass;  ///< a quarter of the height from the base
};

Cone cone(bool on_tip, double R = 0.05, double H = 0.15) {
  Cone c;
  const double flip = on_tip ? -1.0 : 1.0;
  const double base_z = on_tip ? H : 0.0;
  for (int k = 0; k < 180; ++k) {
    const double a = 2 * k * kDeg;
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
    // Lateral surface: radius R (1 - s) at height s H from the base; outward normal (H radial + R z) / |.|.
    for (int j = 0; j <= 60; ++j) {
      const double s = j / 60.0;
      add(c.scene.model, R * (1 - s) * radial + Eigen::Vector3d(0, 0, base_z + flip * s * H),
          H * radial + flip * R * Eigen::Vector3d::UnitZ());
    }
    for (int j = 1; j <= 20; ++j)
      add(c.scene.model, R * j / 20 * radial + Eigen::Vector3d(0, 0, base_z), -flip * Eigen::Vector3d::UnitZ());
  }
  c.scene.obb.extents = {2 * R, 2 * R, H};
  c.scene.obb.T_W_B.translation() = Eigen::Vector3d(0, 0, H / 2);
  c.centre_of_mass = Eigen::Vector3d(0, 0, base_z + flip * H / 4);
  return c;
}

/// An L-shaped block standing on the table: a foot 0.20 m long and 0.04 m
/// high along x, and a post 0.04 m thick and 0.16 m high at its +x end; 0.10 m deep.
Scene lBlock() {
  Scene s;
  const Eigen::Vector3d foot_lo(0, 0, 0), foot_hi(0.20, 0.10, 0.04);
  const Eigen::Vector3d post_lo(0.16, 0, 0), post_hi(0.20, 0.10, 0.16);
  const auto strictly_inside = [](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return [lo, hi](const Eigen::Vector3d& p) {
      return ((p - lo).array() > 1e-9).all() && ((hi - p).array() > 1e-9).all();
    };
  };
  sampleBoxFaces(s.model, foot_lo, foot_hi, 0.005, strictly_inside(post_lo, post_hi));
  sampleBoxFaces(s.model, post_lo, post_hi, 0.005, strictly_inside(foot_lo, foot_hi));
  s.obb.extents = {0.20, 0.10, 0.16};
  s.obb.T_W_B.translation() = Eigen::Vector3d(0.10, 0.05, 0.08);
  return s;
}

/// What the camera sees of a box before it is turned: the top and the -X wall.
Scene boxSeenFromMinusX(const Eigen::Vector3d& extents) {
  Scene full = boxOnTable(extents), s;
  s.obb = full.obb;
  for (std::size_t i = 0; i < full.model.size(); ++i) {
    const Eigen::Vector3f n = full.model.normals[i];
    if (n.z() > 0.5f || n.x() < -0.5f) add(s.model, full.model.xyz[i].cast<double>(), n.cast<double>());
  }
  return s;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// ---------------------------------------------------------------- parallel_jaw

TEST(ParallelJaw, RefusesABoxWiderThanTheOpeningFromEverySideNamingTheWidth) {
  PluginHost host(graspConfig());
  const Scene box = boxOnTable({0.2, 0.3, 0.1});
  for (ObbSide side : {ObbSide::PosX, ObbSide::NegX, ObbSide::PosY, ObbSide::NegY, ObbSide::PosZ}) {
    const Feasibility f = host.get<GraspEvaluator>().evaluate(box.model, box.obb, side);
    EXPECT_FALSE(f.feasible) << toString(side);
    EXPECT_EQ(f.score, 0.0);
    // ±X close across y (0.3 m); ±Y and +Z across x (0.2 m, the narrower).
    const std::string width = side == ObbSide::PosX || side == ObbSide::NegX ? "0.300" : "0.200";
    EXPECT_TRUE(contains(f.reason, width + " m across the fingers")) << f.reason;
    EXPECT_TRUE(contains(f.reason, "the gripper opens to 0.150 m")) << f.reason;
  }
}

TEST(ParallelJaw, AcceptsTheSoupCanFromTheSidesAndTheTop) {
  PluginHost host(graspConfig());
  const Scene can = soupCan();
  for (ObbSide side : {ObbSide::PosX, ObbSide::NegX, ObbSide::PosY, ObbSide::NegY, ObbSide::PosZ}) {
    const Feasibility f = host.get<GraspEvaluator>().evaluate(can.model, can.obb, side);
    EXPECT_TRUE(f.feasible) << toString(side) << ": " << f.reason;
    EXPECT_GT(f.score, 0.0);
    EXPECT_LE(f.score, 1.0);
    EXPECT_TRUE(contains(f.reason, "0.066 m across the fingers")) << f.reason;
  }
}

TEST(ParallelJaw, RefusesTheApproachFromBelowTheTable) {
  PluginHost host(graspConfig());
  const Scene can = soupCan();
  const Feasibility f = host.get<GraspEvaluator>().evaluate(can.model, can.obb, ObbSide::NegZ);
  EXPECT_FALSE(f.feasible);
  EXPECT_TRUE(contains(f.reason, "below the table")) << f.reason;
}

TEST(ParallelJaw, WithoutNormalsThePointsPresenceCounts) {
  PluginHost host(graspConfig());
  Scene can = soupCan();
  can.model.normals.clear();
  EXPECT_TRUE(host.get<GraspEvaluator>().evaluate(can.model, can.obb, ObbSide::PosX).feasible);
}

TEST(ParallelJaw, NormalsAlongTheApproachAreNoFingerContact) {
  // Every normal turned to the approach axis: no patch faces the fingers.
  PluginHost host(graspConfig());
  Scene can = soupCan();
  for (auto& n : can.model.normals) n = Eigen::Vector3f::UnitX();
  const Feasibility f = host.get<GraspEvaluator>().evaluate(can.model, can.obb, ObbSide::PosX);
  EXPECT_FALSE(f.feasible);
  EXPECT_TRUE(contains(f.reason, "finger patch on +Y: 0 points with normals within tolerance")) << f.reason;
}

TEST(ParallelJaw, APatchMissingOnOneSideIsNamed) {
  // Only the -Y half of the can was modelled: nothing for the +Y finger.
  PluginHost host(graspConfig());
  const Scene can = soupCan();
  Scene half;
  half.obb = can.obb;
  for (std::size_t i = 0; i < can.model.size(); ++i)
    if (can.model.xyz[i].y() < 0) add(half.model, can.model.xyz[i].cast<double>(), can.model.normals[i].cast<double>());
  const Feasibility f = host.get<GraspEvaluator>().evaluate(half.model, half.obb, ObbSide::PosX);
  EXPECT_FALSE(f.feasible);
  EXPECT_TRUE(contains(f.reason, "finger patch on +Y: 0 points")) << f.reason;
}

TEST(ParallelJaw, RefusesAnApproachSideWiderThanTheHand) {
  PluginHost host(graspConfig("max_approach_width: 0.08"));
  const Scene can = soupCan();  // from +X the pads run along z: 0.102 m
  const Feasibility f = host.get<GraspEvaluator>().evaluate(can.model, can.obb, ObbSide::PosX);
  EXPECT_FALSE(f.feasible);
  EXPECT_TRUE(contains(f.reason, "0.102 m wide along the pads")) << f.reason;
  EXPECT_TRUE(contains(f.reason, "max_approach_width 0.080 m")) << f.reason;
}

TEST(ParallelJaw, AWiderMarginScoresHigher) {
  PluginHost host(graspConfig());
  const Scene narrow = boxOnTable({0.05, 0.2, 0.1}), wide = boxOnTable({0.12, 0.2, 0.1});
  const Feasibility a = host.get<GraspEvaluator>().evaluate(narrow.model, narrow.obb, ObbSide::PosY);
  const Feasibility b = host.get<GraspEvaluator>().evaluate(wide.model, wide.obb, ObbSide::PosY);
  ASSERT_TRUE(a.feasible) << a.reason;
  ASSERT_TRUE(b.feasible) << b.reason;
  EXPECT_GT(a.score, b.score);
}

TEST(ParallelJaw, DegenerateInputsAreInfeasibleWithAReason) {
  PluginHost host(graspConfig());
  const Scene can = soupCan();
  Feasibility f = host.get<GraspEvaluator>().evaluate(PointCloud{}, can.obb, ObbSide::PosX);
  EXPECT_FALSE(f.feasible);
  EXPECT_TRUE(contains(f.reason, "empty")) << f.reason;
  Obb flat = can.obb;
  flat.extents.z() = 0.0;
  f = host.get<GraspEvaluator>().evaluate(can.model, flat, ObbSide::PosX);
  EXPECT_FALSE(f.feasible);
  EXPECT_TRUE(contains(f.reason, "extents")) << f.reason;
}

TEST(ParallelJaw, CrossKeyRulesAreConfigErrors) {
  try {
    PluginHost host(graspConfig("max_opening: 0.05, clearance: 0.06"));
    FAIL() << "a clearance wider than the opening was accepted";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "clearance")) << e.what();
  }
  EXPECT_THROW(PluginHost(graspConfig("max_opening: 0.05, clearance: 0.01, patch_depth: 0.03")), Error);
}

// ---------------------------------------------------------------- obb_center

TEST(ObbCenter, AcceptsABoxsBigFaces) {
  PluginHost host(stabilityConfig("obb_center"));
  const Scene box = boxOnTable({0.2, 0.3, 0.1});
  for (ObbSide side : {ObbSide::NegZ, ObbSide::PosZ}) {
    const Feasibility f = host.get<StabilityChecker>().evaluate(box.model, box.obb, side, box.obb.T_W_B.translation());
    EXPECT_TRUE(f.feasible) << toString(side) << ": " << f.reason;
    // The centre lies 0.1 m inside a 0.2 x 0.3 face: margin / (½ √0.06) = 0.816.
    EXPECT_NEAR(f.score, 0.1 / (0.5 * std::sqrt(0.06)), 0.01);
  }
}

TEST(ObbCenter, RefusesTheFacesOfAnLBlockOntoWhichTheCentreDoesNotProject) {
  PluginHost host(stabilityConfig("obb_center"));
  const Scene l = lBlock();
  const Eigen::Vector3d centre = l.obb.T_W_B.translation();
  // -X: only the foot's end (z 0..0.04 of 0.16); +Z: only the post's top (x 0.16..0.20 of 0.20).
  const std::pair<ObbSide, std::string> refused[] = {{ObbSide::NegX, "0.040"}, {ObbSide::PosZ, "0.060"}};
  for (const auto& [side, distance] : refused) {
    const Feasibility f = host.get<StabilityChecker>().evaluate(l.model, l.obb, side, centre);
    EXPECT_FALSE(f.feasible) << toString(side);
    EXPECT_TRUE(contains(f.reason, "the OBB centre projects " + distance + " m outside")) << toString(side) << ": " << f.reason;
  }
  // The post's outer face and the bottom cover the whole side.
  for (ObbSide side : {ObbSide::PosX, ObbSide::NegZ})
    EXPECT_TRUE(host.get<StabilityChecker>().evaluate(l.model, l.obb, side, centre).feasible) << toString(side);
}

/// The soup can laid on its side: its axis along W x, lying on the table.
Scene soupCanLying() {
  const Scene upright = soupCan();
  Scene s;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (std::size_t i = 0; i < upright.model.size(); ++i)
    add(s.model, R * (upright.model.xyz[i].cast<double>() - Eigen::Vector3d(0, 0, 0.051)) + Eigen::Vector3d(0, 0, 0.033),
        R * upright.model.normals[i].cast<double>());
  s.obb.extents = {0.102, 0.066, 0.066};
  s.obb.T_W_B.translation() = Eigen::Vector3d(0, 0, 0.033);
  return s;
}

// A can on its round side rolls when pushed: both checkers refuse that side
// (points within 3 mm of the face span sqrt(2 r 3 mm) / sqrt(2 r 12 mm) = half
// of those within 12 mm) and keep its flat ends; a box's faces are flat.
TEST(StabilityCheckers, RefuseARoundSideAndKeepTheFlatOnes) {
  for (const char* plugin : {"obb_center", "support_polygon"}) {
    PluginHost host(stabilityConfig(plugin));
    const Scene can = soupCanLying();
    const Eigen::Vector3d centre = can.obb.T_W_B.translation();
    for (ObbSide side : {ObbSide::PosY, ObbSide::NegY, ObbSide::PosZ}) {
      const Feasibility f = host.get<StabilityChecker>().evaluate(can.model, can.obb, side, centre);
      EXPECT_FALSE(f.feasible) << plugin << " " << toString(side);
      EXPECT_TRUE(contains(f.reason, "is round: ")) << plugin << " " << toString(side) << ": " << f.reason;
    }
    for (ObbSide side : {ObbSide::PosX, ObbSide::NegX})
      EXPECT_TRUE(host.get<StabilityChecker>().evaluate(can.model, can.obb, side, centre).feasible)
          << plugin << " " << toString(side) << ": an end of the can";
    const Scene box = boxOnTable({0.2, 0.3, 0.1});
    for (int k = 0; k < 6; ++k) {
      const auto side = static_cast<ObbSide>(k);
      const Feasibility f = host.get<StabilityChecker>().evaluate(box.model, box.obb, side, box.obb.T_W_B.translation());
      EXPECT_FALSE(contains(f.reason, "is round")) << plugin << " " << toString(side) << ": " << f.reason;
    }
    PluginHost off(stabilityConfig(plugin, "min_flat_share: 0"));
    EXPECT_TRUE(off.get<StabilityChecker>().evaluate(can.model, can.obb, ObbSide::PosZ, centre).feasible) << plugin;
  }
}

TEST(ObbCenter, RefusesATinyPatch) {
  PluginHost host(stabilityConfig("obb_center"));
  const Cone c = cone(false);  // the tip: a patch of radius ≈ 1.7 mm
  const Feasibility f = host.get<StabilityChecker>().evaluate(c.scene.model, c.scene.obb, ObbSide::PosZ, c.centre_of_mass);
  EXPECT_FALSE(f.feasible);
  EXPECT_TRUE(contains(f.reason, "at least 0.00100 m^2")) << f.reason;
}

TEST(ObbCenter, TheHiddenSideTheBoxStandsOnCountsByItsFootprint) {
  const Scene seen = boxSeenFromMinusX({0.128, 0.257, 0.119});
  const Eigen::Vector3d centre = seen.obb.T_W_B.translation();
  PluginHost footprint(stabilityConfig("obb_center"));
  const Feasibility f = footprint.get<StabilityChecker>().evaluate(seen.model, seen.obb, ObbSide::NegZ, centre);
  EXPECT_TRUE(f.feasible) << f.reason;
  EXPECT_TRUE(contains(f.reason, "stands on the table now")) << f.reason;
  PluginHost refuse(stabilityConfig("obb_center", "hidden_support: refuse"));
  EXPECT_FALSE(refuse.get<StabilityChecker>().evaluate(seen.model, seen.obb, ObbSide::NegZ, centre).feasible);
}

// ---------------------------------------------------------------- support_polygon

TEST(SupportPolygon, AcceptsAConeOnItsBaseAndRefusesItOnItsTip) {
  PluginHost host(stabilityConfig("support_polygon"));
  const Cone c = cone(false);
  const Feasibility base = host.get<StabilityChecker>().evaluate(c.scene.model, c.scene.obb, ObbSide::NegZ, c.centre_of_mass);
  EXPECT_TRUE(base.feasible) << base.reason;
  EXPECT_TRUE(contains(base.reason, "the centre of mass 0.050 m inside")) << base.reason;  // the base radius
  EXPECT_EQ(base.score, 1.0);
  const Feasibility tip = host.get<StabilityChecker>().evaluate(c.scene.model, c.scene.obb, ObbSide::PosZ, c.centre_of_mass);
  EXPECT_FALSE(tip.feasible);
  EXPECT_EQ(tip.score, 0.0);
  EXPECT_TRUE(contains(tip.reason, "it must lie at least 0.005 m inside (min_margin)")) << tip.reason;
}

TEST(SupportPolygon, RefusesAConeStandingOnItsTipOnTheTable) {
  // The tip is seen where it touches the table: the footprint rule does not apply.
  PluginHost host(stabilityConfig("support_polygon"));
  const Cone c = cone(true);
  const Feasibility f = host.get<StabilityChecker>().evaluate(c.scene.model, c.scene.obb, ObbSide::NegZ, c.centre_of_mass);
  EXPECT_FALSE(f.feasible);
  EXPECT_TRUE(contains(f.reason, "points within contact_band 0.005 m of -Z")) << f.reason;
}

TEST(SupportPolygon, ACentreOfMassOutsideTheContactsTips) {
  PluginHost host(stabilityConfig("support_polygon"));
  const Scene box = boxOnTable({0.2, 0.3, 0.1});
  const Feasibility f = host.get<StabilityChecker>().evaluate(box.model, box.obb, ObbSide::NegZ, Eigen::Vector3d(0.13, 0, 0.05));
  EXPECT_FALSE(f.feasible);
  EXPECT_TRUE(contains(f.reason, "the centre of mass projects 0.030 m outside")) << f.reason;
  const Feasibility edge = host.get<StabilityChecker>().evaluate(box.model, box.obb, ObbSide::NegZ, Eigen::Vector3d(0.098, 0, 0.05));
  EXPECT_FALSE(edge.feasible) << "2 mm inside is less than min_margin 5 mm";
}

TEST(SupportPolygon, ScoreGrowsWithTheMargin) {
  PluginHost host(stabilityConfig("support_polygon"));
  const Scene box = boxOnTable({0.2, 0.3, 0.1});
  const Feasibility centre = host.get<StabilityChecker>().evaluate(box.model, box.obb, ObbSide::NegZ, Eigen::Vector3d(0, 0, 0.05));
  const Feasibility off = host.get<StabilityChecker>().evaluate(box.model, box.obb, ObbSide::NegZ, Eigen::Vector3d(0.06, 0, 0.05));
  ASSERT_TRUE(centre.feasible && off.feasible) << centre.reason << " / " << off.reason;
  EXPECT_NEAR(off.score, 0.04 / (0.5 * std::sqrt(0.06)), 0.01);
  EXPECT_GT(centre.score, off.score);
}

TEST(StabilityCheckers, DegenerateInputsAreInfeasibleWithAReason) {
  for (const char* plugin : {"obb_center", "support_polygon"}) {
    PluginHost host(stabilityConfig(plugin));
    const Scene box = boxOnTable({0.2, 0.3, 0.1});
    Feasibility f = host.get<StabilityChecker>().evaluate(PointCloud{}, box.obb, ObbSide::NegZ, Eigen::Vector3d::Zero());
    EXPECT_FALSE(f.feasible) << plugin;
    EXPECT_TRUE(contains(f.reason, "empty")) << plugin << ": " << f.reason;
    PointCloud nan_only;
    nan_only.xyz.assign(10, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
    f = host.get<StabilityChecker>().evaluate(nan_only, box.obb, ObbSide::NegZ, Eigen::Vector3d::Zero());
    EXPECT_FALSE(f.feasible) << plugin;
    EXPECT_TRUE(contains(f.reason, "finite")) << plugin << ": " << f.reason;
  }
}

TEST(StabilityCheckers, TableToleranceBelowTheBandIsAConfigError) {
  EXPECT_THROW(PluginHost(stabilityConfig("support_polygon", "contact_band: 0.02, table_tolerance: 0.01")), Error);
  EXPECT_THROW(PluginHost(stabilityConfig("obb_center", "flat_tolerance: 0.02, table_tolerance: 0.01")), Error);
  EXPECT_NO_THROW(PluginHost(stabilityConfig("obb_center", "flat_tolerance: 0.02, hidden_support: refuse")));
}

// ---------------------------------------------------------------- a simulated view

// One Kinect view of the milk box (128 x 257 x 119 mm) at 30° yaw: a partial
// model without normals, its bottom hidden by the table, as the pipeline's
// first evaluation sees it.
TEST(SimulatedView, TheMilkBoxsFirstViewIsJudgedLikeTheBox) {
  TruthFrame view = frameAtYaw(30.0, "kinect_v1", "milk_box_blue");
  // Kinect noise lifts table points above the default 4 mm: crop at 10 mm, as
  // a segmenter with a margin for this noise would.
  extractObject(view, view.T_W_O.translation(), 0.25, 0.010);
  // Mixed pixels at depth edges float behind the box; the pipeline removes them so.
  view.object_W = perception::removeStatisticalOutliers(view.object_W);
  ASSERT_GT(view.object_W.size(), 1000u);
  const Obb obb = planning::computeObb(view.object_W);
  const Eigen::Vector3d x_W = obb.T_W_B.linear().col(0), true_x = view.T_W_O.linear().col(0);
  EXPECT_LT(std::acos(std::min(1.0, std::abs(x_W.dot(true_x)))) / kDeg, 2.0);
  EXPECT_NEAR(obb.extents.x(), 0.128, 0.008);
  EXPECT_NEAR(obb.extents.y(), 0.257, 0.008);
  EXPECT_NEAR(obb.extents.z(), 0.119 - 0.010, 0.005);  // cropped at 10 mm
  EXPECT_LT((obb.T_W_B.translation().head<2>() - view.T_W_O.translation().head<2>()).norm(), 0.005);


  // The fingers close across x (0.128 m) from ±Y and the top; across y (0.257 m) from ±X they cannot.
  PluginHost grasp(graspConfig());
  for (ObbSide side : {ObbSide::PosY, ObbSide::NegY, ObbSide::PosZ}) {
    const Feasibility f = grasp.get<GraspEvaluator>().evaluate(view.object_W, obb, side);
    EXPECT_TRUE(f.feasible) << toString(side) << ": " << f.reason;
  }
  for (ObbSide side : {ObbSide::PosX, ObbSide::NegX}) {
    const Feasibility f = grasp.get<GraspEvaluator>().evaluate(view.object_W, obb, side);
    EXPECT_FALSE(f.feasible);
    EXPECT_TRUE(contains(f.reason, "m across the fingers (box y)")) << f.reason;
  }
  // It stands on its hidden bottom now and on its seen top; a side whose face was not
  // seen (only a few stray points near it) is refused, not guessed.
  for (const char* plugin : {"obb_center", "support_polygon"}) {
    PluginHost host(stabilityConfig(plugin));
    const Eigen::Vector3d centre = obb.T_W_B.translation();
    const Feasibility bottom = host.get<StabilityChecker>().evaluate(view.object_W, obb, ObbSide::NegZ, centre);
    EXPECT_TRUE(bottom.feasible) << plugin << ": " << bottom.reason;
    EXPECT_TRUE(contains(bottom.reason, "stands on the table now")) << bottom.reason;
    EXPECT_TRUE(host.get<StabilityChecker>().evaluate(view.object_W, obb, ObbSide::PosZ, centre).feasible) << plugin;
    const Feasibility unseen = host.get<StabilityChecker>().evaluate(view.object_W, obb, ObbSide::PosX, centre);
    EXPECT_FALSE(unseen.feasible) << plugin << ": " << unseen.reason;
  }
}

}  // namespace
}  // namespace aom::test
