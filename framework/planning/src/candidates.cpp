// Candidate support changes: simulated views through the voxel map and the
// factors of Θ. See candidates.hpp.
#include "aom/planning/candidates.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <aom/errors.hpp>

namespace aom::planning {
namespace {

constexpr ObbSide kPX = ObbSide::PosX, kNX = ObbSide::NegX, kPY = ObbSide::PosY, kNY = ObbSide::NegY,
                  kPZ = ObbSide::PosZ, kNZ = ObbSide::NegZ;

int axisOf(ObbSide side) { return static_cast<int>(side) / 2; }

// A pinhole camera whose pixels cover `spacing` metres at `distance`, wide
// enough for a sphere of `radius` there.
Intrinsics virtualIntrinsics(double distance, double radius, double spacing) {
  Intrinsics k;
  k.fx = k.fy = distance / spacing;
  const double half_angle = std::asin(std::min(0.99, radius / distance));
  const int half = int(std::ceil(k.fx * std::tan(half_angle))) + 1;
  k.width = k.height = 2 * half;
  k.cx = k.cy = half - 0.5;
  return k;
}

Feasibility pushability(const Obb& obb, ObbSide support, const CandidateSettings& settings) {
  const int axis = axisOf(support);
  const double width = std::min(obb.extents[(axis + 1) % 3], obb.extents[(axis + 2) % 3]);
  const std::string side = toString(support);
  if (width < settings.min_push_width)
    return {false, 0.0,
            "the footprint on " + side + " is " + std::to_string(width) + " m wide; pushing needs at least " +
                std::to_string(settings.min_push_width) + " m (min_push_width)"};
  const double ratio = obb.extents[axis] / width;
  if (ratio > std::max(settings.max_height_ratio, settings.proven_height_ratio))
    return {false, 0.0,
            "standing on " + side + " it is " + std::to_string(ratio) + " times as tall as its footprint is narrow; "
                "pushes would tip it over above max_height_ratio = " + std::to_string(settings.max_height_ratio) +
                (settings.proven_height_ratio > 0
                     ? " (and it is taller than the " + std::to_string(settings.proven_height_ratio) +
                           " of the stance it was pushed round on)"
                     : "")};
  // Taller than the limit but no taller than the stance just pushed round: feasible, scored down so
  // that a stance within the limit wins when there is one (the sugar box lying on its 50 mm edge,
  // ratio 2.0, narrowly outscored lying flat and then turned far less in more pushes; figures in
  // docs/performance.md, "Single runs").
  if (ratio > settings.max_height_ratio)
    return {true, settings.max_height_ratio / ratio,
            "standing on " + side + " it is " + std::to_string(ratio) + " times as tall as its footprint is narrow, " +
                "above max_height_ratio = " + std::to_string(settings.max_height_ratio) +
                "; accepted, scored down: it was pushed round standing at " +
                std::to_string(settings.proven_height_ratio)};
  return {true, 1.0, ""};
}

void requireScene(const PlanningScene& scene, const PlanningPlugins& plugins) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InvalidInputError("evaluateCandidates: " + what);
  };
  require(scene.model_W != nullptr && !scene.model_W->empty(), "the model is empty; nothing to plan from");
  require(scene.map != nullptr, "no voxel map; build one over the model's OBB first");
  require(scene.obb.extents.allFinite() && (scene.obb.extents.array() > 0).all(), "the OBB needs positive extents");
  require(plugins.grasp_evaluator && plugins.stability_checker && plugins.task_scorer,
          "a grasp_evaluator, a stability_checker and a task_scorer are all needed");
  require(std::isfinite(scene.quality) && scene.quality >= 0 && scene.quality <= 1,
          "quality must lie in [0, 1]; got " + std::to_string(scene.quality));
}

}  // namespace

const std::vector<SupportTask>& candidateTasks() {
  static const std::vector<SupportTask> tasks = {
      {kPX, kNX}, {kPX, kPZ}, {kNX, kPX}, {kNX, kPZ}, {kPY, kNY}, {kPY, kPZ}, {kNY, kPY}, {kNY, kPZ}, {kPZ, kPX},
      {kPZ, kNX}, {kPZ, kPY}, {kPZ, kNY}, {kPX, kPX}, {kNX, kNX}, {kPY, kPY}, {kNY, kNY}, {kPZ, kPZ},
      {kPX, kNX, true}, {kNX, kPX, true}, {kPY, kNY, true}, {kNY, kPY, true}};
  return tasks;
}

namespace {
/// The box's extent along the table normal.
double verticalExtent(const Obb& obb) {
  double height = 0.0;
  for (int i = 0; i < 3; ++i) height += std::abs(obb.T_W_B.linear()(2, i)) * obb.extents[i];
  return height;
}
}  // namespace

Pose3 tipMotion(const Obb& obb, const SupportTask& task) {
  const Eigen::Matrix3d R = obb.T_W_B.linear();
  const Eigen::Vector3d n2 = R * sideNormal(task.support);
  const Eigen::Vector3d dir = Eigen::Vector3d(n2.x(), n2.y(), 0.0).normalized();
  const double height = verticalExtent(obb);
  Eigen::Vector3d pivot = obb.T_W_B.translation() + dir * (0.5 * obb.extents[axisOf(task.support)]);
  pivot.z() -= 0.5 * height;
  Pose3 turn = Pose3::Identity();
  turn.linear() = Eigen::AngleAxisd(M_PI / 2, dir.cross(-Eigen::Vector3d::UnitZ()).normalized()).toRotationMatrix();
  turn.translation() = pivot - turn.linear() * pivot;
  return turn;
}

namespace {

/// Why the box, moved by `motion`, would leave the middle of the camera's
/// image (a tenth of its height from each edge: a tipped object slides on
/// after it lands; the cracker box tipped towards the camera ended at the
/// image's lower edge, its sides out of view); "" when every corner stays in.
std::string outOfView(const Obb& obb, const Pose3& motion, const Pose3& T_W_camera, const Intrinsics& intrinsics) {
  const Pose3 T_C_W = T_W_camera.inverse();
  const double kMargin = 0.1 * intrinsics.height;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner_B(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
    const Eigen::Vector3d p_C = T_C_W * (motion * (obb.T_W_B * corner_B.cwiseProduct(obb.extents)));
    const Eigen::Vector2d px = p_C.z() > 1e-6 ? intrinsics.project(p_C) : Eigen::Vector2d(-1e9, -1e9);
    if (px.x() < kMargin || px.y() < kMargin || px.x() > intrinsics.width - kMargin ||
        px.y() > intrinsics.height - kMargin)
      return "landed, a corner of its box would lie at pixel (" + std::to_string(int(std::lround(px.x()))) + ", " +
             std::to_string(int(std::lround(px.y()))) + "), outside the middle of the camera's " +
             std::to_string(intrinsics.width) + " x " + std::to_string(intrinsics.height) + " image";
  }
  return "";
}

}  // namespace

Feasibility tipFeasibility(const PlanningScene& scene, const SupportTask& task, const Eigen::Vector3d& centre_of_mass_W,
                           const CandidateSettings& settings) {
  const PointCloud& model_W = *scene.model_W;
  const Obb& obb = scene.obb;
  const Eigen::Matrix3d R = obb.T_W_B.linear();
  const Eigen::Vector3d n1 = R * sideNormal(task.approach), n2 = R * sideNormal(task.support);
  const std::string S1 = toString(task.approach), S2 = toString(task.support);
  if (std::abs(n2.z()) > 0.2 || n1.dot(n2) > -0.99)
    return {false, 0.0, "a tip needs " + S2 + " to be a vertical side opposite " + S1};
  const double height = verticalExtent(obb);
  const Eigen::Vector3d centre = obb.T_W_B.translation();
  const double bottom = centre.z() - 0.5 * height, push_z = bottom + SupportTask::kTipPushHeight * height;
  const double half = 0.5 * obb.extents[axisOf(task.support)];
  const double lever = half - (centre_of_mass_W - centre).dot(n2);  // centre of mass to the edge it tips over
  const double needed = lever / (push_z - bottom);
  if (needed >= settings.tip_friction)
    return {false, 0.0, "tipping onto " + S2 + " needs a table friction above " + std::to_string(needed) +
                            " (centre of mass " + std::to_string(lever) + " m from the edge, pushed at " +
                            std::to_string(push_z - bottom) + " m): below it the object slides; tip_friction assumes " +
                            std::to_string(settings.tip_friction)};
  // The finger needs surface on S1 at the push height.
  std::size_t contact = 0;
  const Eigen::Vector3d face = centre + n1 * (0.5 * obb.extents[axisOf(task.approach)]);
  for (const auto& p : model_W.xyz)
    if (std::abs((p.cast<double>() - face).dot(n1)) < 0.01 && std::abs(double(p.z()) - push_z) < 0.02) ++contact;
  if (contact < 10)
    return {false, 0.0, "no surface seen on " + S1 + " at the tip's push height " + std::to_string(push_z) + " m (" +
                            std::to_string(contact) + " points within 10 mm of the side and 20 mm of that height)"};
  if (const std::string out = outOfView(obb, tipMotion(obb, task), scene.T_W_camera, scene.intrinsics); !out.empty())
    return {false, 0.0, "tipping onto " + S2 + ": " + out};
  return {true, 1.0 - needed / settings.tip_friction,
          "tips with a table friction above " + std::to_string(needed) + " (tip_friction " +
              std::to_string(settings.tip_friction) + ")"};
}

int closingAxis(const SupportTask& task, const Eigen::Vector3d& extents) {
  int closing = -1;
  for (const int axis : {0, 1})
    if (axis != axisOf(task.approach) && axis != axisOf(task.support) &&
        (closing < 0 || extents[axis] < extents[closing]))
      closing = axis;
  return closing;
}

Eigen::Matrix3d supportChangeRotation(const SupportTask& task, const Eigen::Vector3d& extents) {
  const int closing = closingAxis(task, extents);
  if (closing < 0) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d axis = Eigen::Vector3d::Unit(closing);
  const Eigen::Vector3d from = sideNormal(task.support), to = -Eigen::Vector3d::UnitZ();
  const double angle = std::atan2(axis.dot(from.cross(to)), from.dot(to));
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

SimulatedLoop simulatedLoop(const PlanningScene& scene, const SupportTask& task, const CandidateSettings& settings) {
  const VoxelMap& map = *scene.map;
  // Scene frame S after the change: table at z = 0, box centre above the origin.
  const Eigen::Matrix3d R = supportChangeRotation(task, scene.obb.extents);
  const double height = std::abs((R * scene.obb.extents).z());
  Pose3 T_S_B = Pose3::Identity();
  T_S_B.linear() = R;
  T_S_B.translation() = Eigen::Vector3d(0, 0, height / 2);
  const Pose3 T_S_G = T_S_B * scene.obb.T_W_B.inverse() * map.T_W_G();

  // The real camera's distance and elevation from the box centre now.
  const Eigen::Vector3d offset = scene.T_W_camera.translation() - scene.obb.T_W_B.translation();
  const double distance = offset.norm();
  const double elevation = std::asin(std::clamp(offset.z() / std::max(distance, 1e-9), -1.0, 1.0));
  const double radius = 0.5 * scene.obb.extents.norm();
  if (distance <= radius)
    throw InvalidInputError("simulatedLoop: the camera is " + std::to_string(distance) +
                            " m from the box centre, inside the box's bounding sphere (" + std::to_string(radius) + " m)");
  const Intrinsics intrinsics = virtualIntrinsics(distance, radius, map.voxelSize() / settings.rays_per_voxel);

  SimulatedLoop loop;
  const int views = std::max(1, int(std::lround(360.0 / settings.expected_push_deg)));
  const Eigen::Vector3d centre_S(0, 0, height / 2);
  const Pose3 T_G_S = T_S_G.inverse();
  for (int k = 0; k < views; ++k) {
    const double azimuth = 2 * M_PI * k / views;
    const Eigen::Vector3d eye = centre_S + distance * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                                      std::cos(elevation) * std::sin(azimuth),
                                                                      std::sin(elevation));
    loop.views.push_back({T_G_S * lookAt(eye, centre_S), intrinsics});
  }
  // Table z_S >= 0 is free space: n = row z of R_S_G, d = t_S_G.z.
  loop.table_plane_G << T_S_G.linear().row(2).transpose(), T_S_G.translation().z();
  return loop;
}

std::vector<CandidateEvaluation> evaluateCandidates(const PlanningScene& scene, const PlanningPlugins& plugins,
                                                    const CandidateSettings& settings) {
  requireScene(scene, plugins);
  const VoxelCounts counts = scene.map->counts();
  const Eigen::Vector3d centre_of_mass = scene.map->solidCentroid();
  // A grasp depends on the approach side only and a stance on the support
  // side only: 6 + 6 plugin calls instead of 17 + 17.
  std::map<ObbSide, Feasibility> grasps, stances;
  const auto graspThrough = [&](ObbSide side) {
    auto it = grasps.find(side);
    if (it == grasps.end()) it = grasps.emplace(side, plugins.grasp_evaluator->evaluate(*scene.model_W, scene.obb, side)).first;
    return it->second;
  };
  const auto standOn = [&](ObbSide side) {
    auto it = stances.find(side);
    if (it == stances.end())
      it = stances.emplace(side, plugins.stability_checker->evaluate(*scene.model_W, scene.obb, side, centre_of_mass)).first;
    return it->second;
  };
  // Two changes that leave the box in orientations differing only by a turn
  // about the table normal that is a multiple of the view step see exactly the
  // same set of rays (view k of one is view k + m of the other): their hits
  // are shared. The 17 tasks need 6 ray casts instead of 17 (timed by
  // aom-bench-planning, evaluateCandidates).
  struct CastOrientation {
    Eigen::Matrix3d R;
    ViewHits hits;
  };
  std::vector<CastOrientation> cast;
  const int view_count = std::max(1, int(std::lround(360.0 / settings.expected_push_deg)));
  const auto hitsFor = [&](const SupportTask& task, const SimulatedLoop& loop) {
    const Eigen::Matrix3d R = supportChangeRotation(task, scene.obb.extents);
    for (const CastOrientation& c : cast) {
      const Eigen::Matrix3d delta = R * c.R.transpose();
      if (std::abs(delta(2, 2) - 1.0) > 1e-9) continue;
      const double steps = std::atan2(delta(1, 0), delta(0, 0)) / (2 * M_PI / view_count);
      if (std::abs(steps - std::round(steps)) < 1e-6) return c.hits;
    }
    cast.push_back({R, castViews(*scene.map, loop.views, loop.table_plane_G)});
    return cast.back().hits;
  };
  std::vector<CandidateEvaluation> result;
  for (const SupportTask& task : candidateTasks()) {
    CandidateEvaluation c;
    TaskFactors& f = c.factors;
    f.task = task;
    const SimulatedLoop loop = simulatedLoop(scene, task, settings);
    c.views = int(loop.views.size());
    c.hits = hitsFor(task, loop);
    f.overlap_voxels = c.hits.occupied;
    f.new_surface_voxels = c.hits.ocplane;
    f.occupied_voxels_total = counts.occupied;
    f.ocplane_voxels_total = counts.ocplane;
    f.quality = scene.quality;
    f.grasp = task.tip ? tipFeasibility(scene, task, centre_of_mass, settings)
                       : graspThrough(task.approach);
    f.stability = standOn(task.support);
    f.pushability = pushability(scene.obb, task.support, settings);
    f.motion = plugins.motion ? plugins.motion->estimateSupportChange({task, scene.obb})
                              : MotionEstimate{true, 0.0, "no motion cost model: counted as reachable"};
    c.theta = plugins.task_scorer->score(f);
    result.push_back(std::move(c));
  }
  return result;
}

std::vector<std::size_t> attemptOrder(const std::vector<CandidateEvaluation>& candidates) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (candidates[i].theta > 0) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const bool tip_a = candidates[a].factors.task.tip, tip_b = candidates[b].factors.task.tip;
    return tip_a != tip_b ? tip_b : candidates[a].theta > candidates[b].theta;
  });
  return order;
}

int bestCandidate(const std::vector<CandidateEvaluation>& candidates) {
  const std::vector<std::size_t> order = attemptOrder(candidates);
  return order.empty() ? -1 : int(order.front());
}

bool isComplete(const VoxelCounts& counts, const TerminationSettings& settings) {
  return counts.ocplane < settings.min_ocplane_voxels ||
         double(counts.ocplane) <= settings.complete_ocplane_fraction * double(counts.total());
}

TerminationDecision decideTermination(const std::vector<CandidateEvaluation>& candidates, const VoxelCounts& counts,
                                      int loops_done, const TerminationSettings& settings) {
  if (isComplete(counts, settings)) {
    const double share = double(counts.ocplane) / double(std::max<std::int64_t>(1, counts.total()));
    return {true, "the model is complete: " + std::to_string(counts.ocplane) + " ocplane voxels left (" +
                      std::to_string(100 * share) + " % of the map), fewer than " +
                      std::to_string(settings.min_ocplane_voxels) + " (min_ocplane_voxels) or at most " +
                      std::to_string(100 * settings.complete_ocplane_fraction) + " % (complete_ocplane_fraction)"};
  }
  if (loops_done >= settings.max_loops)
    return {true, "the loop limit is reached: " + std::to_string(loops_done) + " loops (max_loops)"};
  if (bestCandidate(candidates) < 0) {
    const double seen = double(counts.occupied) / double(std::max<std::int64_t>(1, counts.occupied + counts.ocplane));
    return {true, "no candidate support change is valid: every Θ is 0 (" + std::to_string(counts.ocplane) +
                      " ocplane voxels stay unseen; the model holds " + std::to_string(int(std::lround(100 * seen))) +
                      " % of the surface the voxel map bounds): " + whyNoCandidate(candidates)};
  }
  return {false, ""};
}

std::string whyNoCandidate(const std::vector<CandidateEvaluation>& candidates) {
  // Each candidate counts once, under the first factor that fails it, in the order Θ multiplies them.
  const char* const names[] = {"the grasp", "the tip", "the stance", "pushability", "the arm's reach",
                               "the scorer (overlap or new surface)"};
  int count[6] = {0, 0, 0, 0, 0, 0};
  std::string example[6];
  for (const CandidateEvaluation& c : candidates) {
    const TaskFactors& f = c.factors;
    const int k = !f.grasp.feasible ? (f.task.tip ? 1 : 0)
                  : !f.stability.feasible ? 2
                  : !f.pushability.feasible ? 3
                  : !f.motion.reachable ? 4
                                        : 5;
    const std::string& reason = k == 0 || k == 1 ? f.grasp.reason
                                : k == 2         ? f.stability.reason
                                : k == 3         ? f.pushability.reason
                                                 : f.motion.reason;
    if (count[k]++ == 0) example[k] = f.task.name() + ": " + (k == 5 ? std::string("Θ 0") : reason.substr(0, reason.find(';')));
  }
  std::string text = "of the " + std::to_string(candidates.size()) + " candidates";
  for (int k = 0; k < 6; ++k)
    if (count[k] > 0) text += ", " + std::to_string(count[k]) + " fail " + names[k] + " (" + example[k] + ")";
  return text + "; tasks.csv has every reason";
}

void writeTasksCsvHeader(std::ostream& out) {
  out << "loop,task,views,overlap_voxels,new_surface_voxels,occupied_total,ocplane_total,quality,grasp_feasible,"
         "grasp_score,stability_feasible,stability_score,pushability_feasible,pushability_score,reachable,path_cost,"
         "theta,notes\n";
}

void writeTasksCsvRows(std::ostream& out, int loop, const std::vector<CandidateEvaluation>& candidates) {
  const auto quoted = [](std::string text) {
    std::replace(text.begin(), text.end(), '"', '\'');
    return "\"" + text + "\"";
  };
  const auto precision = out.precision(6);
  for (const CandidateEvaluation& c : candidates) {
    const TaskFactors& f = c.factors;
    std::string notes;
    for (const std::string* reason : {&f.grasp.reason, &f.stability.reason, &f.pushability.reason, &f.motion.reason})
      if (!reason->empty()) notes += (notes.empty() ? "" : "; ") + *reason;
    const bool feasible = f.grasp.feasible && f.stability.feasible && f.pushability.feasible && f.motion.reachable;
    if (feasible && c.theta <= 0.0) {
      const double seen = double(f.overlap_voxels + f.new_surface_voxels);
      notes += std::string(notes.empty() ? "" : "; ") + "feasible, but the scorer gives 0: " +
               (f.new_surface_voxels == 0 ? std::string("its views show no new surface")
                                          : "its views overlap the model in " +
                                                std::to_string(seen > 0 ? int(std::lround(100.0 * double(f.overlap_voxels) / seen)) : 0) +
                                                " % of what they see (the scorer's min_overlap)");
    }
    out << loop << ',' << f.task.name() << ',' << c.views << ',' << f.overlap_voxels << ',' << f.new_surface_voxels << ','
        << f.occupied_voxels_total << ',' << f.ocplane_voxels_total << ',' << f.quality << ',' << f.grasp.feasible << ','
        << f.grasp.score << ',' << f.stability.feasible << ',' << f.stability.score << ',' << f.pushability.feasible
        << ',' << f.pushability.score << ',' << f.motion.reachable << ',' << f.motion.path_cost << ',' << c.theta << ','
        << quoted(notes) << '\n';
  }
  out.precision(precision);
}

}  // namespace aom::planning
