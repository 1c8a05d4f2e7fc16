#include "robot_controller.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <sstream>
#include <random>

#include <mujoco/mujoco.h>

#include <aom/errors.hpp>

namespace aom::sim {

namespace {

std::string namesOf(const mjModel* m, mjtObj type, int count, const std::function<bool(int)>& keep) {
  std::string names;
  for (int i = 0; i < count; ++i) {
    const char* name = mj_id2name(m, type, i);
    if (name == nullptr || !keep(i)) continue;
    if (!names.empty()) names += ", ";
    names += name;
  }
  return names.empty() ? "(none)" : names;
}

Pose3 frameOf(const mjtNum* pos, const mjtNum* mat) {
  Pose3 T = Pose3::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = mat[3 * r + c];
  T.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  return T;
}

/// Position and orientation error (world frame) from `now` to `target`.
Eigen::Matrix<double, 6, 1> poseError(const Pose3& now, const Pose3& target) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - now.translation();
  const Eigen::AngleAxisd turn(target.linear() * now.linear().transpose());
  e.tail<3>() = turn.angle() * turn.axis();
  return e;
}

std::string number(double value) {
  std::ostringstream out;
  out << std::setprecision(3) << value;
  return out.str();
}

}  // namespace

struct RobotController::Scratch {
  mjData* data = nullptr;
  ~Scratch() {
    if (data) mj_deleteData(data);
  }
};

RobotController::RobotController(Physics& physics, const RobotControllerConfig& config)
    : physics_(physics), config_(config), scratch_(std::make_unique<Scratch>()) {
  const mjModel* m = physics.mujocoModel();
  const auto is_hinge = [m](int j) { return m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE; };
  if (config.joints.empty())
    throw ConfigError("joints", "no arm joints found; name them (joints) or give their common prefix (joint_prefix); "
                                "the model's hinge and slide joints: " + namesOf(m, mjOBJ_JOINT, m->njnt, is_hinge));
  const int n = int(config.joints.size());
  lower_.resize(n), upper_.resize(n);
  for (int i = 0; i < n; ++i) {
    const int id = mj_name2id(m, mjOBJ_JOINT, config.joints[i].c_str());
    if (id < 0 || !is_hinge(id))
      throw ConfigError("joints", "'" + config.joints[i] + "' is not a hinge or slide joint of the model; its joints: " +
                                      namesOf(m, mjOBJ_JOINT, m->njnt, is_hinge));
    joint_ids_.push_back(id);
    qpos_adr_.push_back(m->jnt_qposadr[id]);
    dof_adr_.push_back(m->jnt_dofadr[id]);
    lower_[i] = m->jnt_limited[id] ? m->jnt_range[2 * id] : -2 * M_PI;
    upper_[i] = m->jnt_limited[id] ? m->jnt_range[2 * id + 1] : 2 * M_PI;
    int actuator = -1;
    for (int a = 0; a < m->nu && actuator < 0; ++a)
      if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == id) actuator = a;
    // A position servo: force = kp (ctrl - q), i.e. bias -kp q.
    if (actuator < 0 || m->actuator_biasprm[mjNBIAS * actuator + 1] >= 0.0)
      throw ConfigError("joints", "joint '" + config.joints[i] + "' has no position actuator in the model; add one "
                                  "(<position joint=.../>) or let mjcf_arm add it (add_actuators: true)");
    actuators_.push_back(actuator);
  }
  if (!config.tool_site.empty()) {
    site_ = mj_name2id(m, mjOBJ_SITE, config.tool_site.c_str());
    if (site_ < 0)
      throw ConfigError("tool_site", "'" + config.tool_site + "' is not a site of the model; its sites: " +
                                         namesOf(m, mjOBJ_SITE, m->nsite, [](int) { return true; }));
    body_ = m->site_bodyid[site_];
  } else {
    body_ = mj_name2id(m, mjOBJ_BODY, config.tool_body.c_str());
    if (body_ < 0)
      throw ConfigError("tool_body", "'" + config.tool_body + "' is not a body of the model; give tool_site or tool_body");
  }
  for (const auto& name : config.gripper_actuators) {
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
    if (a < 0 || m->actuator_trntype[a] != mjTRN_JOINT)
      throw ConfigError("gripper_actuators", "'" + name + "' is not a joint actuator of the model; its actuators: " +
                                                 namesOf(m, mjOBJ_ACTUATOR, m->nu, [](int) { return true; }));
    gripper_actuators_.push_back(a);
  }
  weights_ = Joints::Ones(n);
  if (!config.joint_weights.empty()) {
    if (int(config.joint_weights.size()) != n)
      throw ConfigError("joint_weights", "has " + std::to_string(config.joint_weights.size()) + " weights for " +
                                             std::to_string(n) + " joints; give one per joint or none");
    weights_ = Eigen::Map<const Joints>(config.joint_weights.data(), n);
  } else if (n > 1) {
    // Proximal joints swing more of the arm: 2.0 at the base down to 0.5 at the wrist, as for the WAM.
    for (int i = 0; i < n; ++i) weights_[i] = 2.0 - 1.5 * i / (n - 1);
  }
  scratch_->data = mj_makeData(m);
}

RobotController::~RobotController() = default;

Joints RobotController::current() const {
  const mjData* d = physics_.mujocoData();
  Joints q(jointCount());
  for (int i = 0; i < jointCount(); ++i) q[i] = d->qpos[qpos_adr_[i]];
  return q;
}

Pose3 RobotController::toolPose(const Joints& q) const {
  const mjModel* m = physics_.mujocoModel();
  mjData* s = scratch_->data;
  mju_copy(s->qpos, physics_.mujocoData()->qpos, m->nq);
  for (int i = 0; i < jointCount(); ++i) s->qpos[qpos_adr_[i]] = q[i];
  mj_kinematics(m, s);
  const Pose3 frame = site_ >= 0 ? frameOf(s->site_xpos + 3 * site_, s->site_xmat + 9 * site_)
                                 : frameOf(s->xpos + 3 * body_, s->xmat + 9 * body_);
  return frame * config_.T_frame_tool;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> RobotController::toolJacobian(const Eigen::Vector3d& point_W) const {
  const mjModel* m = physics_.mujocoModel();
  mjData* s = scratch_->data;
  mj_comPos(m, s);  // after toolPose's mj_kinematics: mj_jac needs the com-based dofs
  std::vector<mjtNum> jacp(3 * m->nv), jacr(3 * m->nv);
  mj_jac(m, s, jacp.data(), jacr.data(), point_W.data(), body_);
  Jacobian J(6, jointCount());
  for (int i = 0; i < jointCount(); ++i)
    for (int r = 0; r < 3; ++r) J(r, i) = jacp[r * m->nv + dof_adr_[i]], J(3 + r, i) = jacr[r * m->nv + dof_adr_[i]];
  return J;
}

// Damped least squares, plus a pull towards mid-range in the null space.
// Joints at a limit that the step would push further are taken out and the
// step solved again with the others (an active set), so the rest of the arm
// makes up for them instead of the clamp stalling the search.
Joints RobotController::limitAwareStep(Jacobian J, const Eigen::Matrix<double, 6, 1>& error, const Joints& q) const {
  const int n = jointCount();
  const Eigen::Matrix<double, 6, 6> lambda2 = 1e-4 * Eigen::Matrix<double, 6, 6>::Identity();
  const Joints centre = 0.1 * (0.5 * (lower_ + upper_) - q).cwiseQuotient(upper_ - lower_);
  Joints dq;
  for (int pass = 0; pass < n; ++pass) {
    const Eigen::MatrixXd J_pinv = J.transpose() * (J * J.transpose() + lambda2).inverse();
    dq = J_pinv * error + (Eigen::MatrixXd::Identity(n, n) - J_pinv * J) * centre;
    bool blocked = false;
    for (int i = 0; i < n; ++i)
      if (J.col(i).squaredNorm() > 0.0 && ((q[i] <= lower_[i] + 1e-9 && dq[i] < 0) || (q[i] >= upper_[i] - 1e-9 && dq[i] > 0)))
        J.col(i).setZero(), blocked = true;
    if (!blocked) break;
  }
  const double largest = dq.cwiseAbs().maxCoeff();
  return largest > 0.3 ? Joints(dq * (0.3 / largest)) : dq;  // small steps: the Jacobian is local
}

std::optional<Joints> RobotController::solve(const Pose3& T_W_G, const Joints& seed) const {
  const int n = jointCount();
  const Joints mid = 0.5 * (lower_ + upper_), range = upper_ - lower_;
  std::mt19937 restarts(12345);  // deterministic restarts: the same request gets the same answer
  std::uniform_real_distribution<double> unit(-0.4, 0.4);
  for (int attempt = 0; attempt <= config_.ik_restarts; ++attempt) {
    Joints q = attempt == 0 ? seed : Joints(mid + range.cwiseProduct(Joints::NullaryExpr(n, [&] { return unit(restarts); })));
    q = q.cwiseMax(lower_).cwiseMin(upper_);
    for (int it = 0; it < config_.ik_iterations; ++it) {
      const Pose3 now = toolPose(q);
      const Eigen::Matrix<double, 6, 1> e = poseError(now, T_W_G);
      if (e.head<3>().norm() < config_.position_tolerance && e.tail<3>().norm() < config_.angle_tolerance) return q;
      q = (q + limitAwareStep(toolJacobian(now.translation()), e, q)).cwiseMax(lower_).cwiseMin(upper_);
    }
  }
  return std::nullopt;
}

std::string RobotController::tableContact(const Joints& q) const {
  const mjModel* m = physics_.mujocoModel();
  mjData* s = scratch_->data;
  mju_copy(s->qpos, physics_.mujocoData()->qpos, m->nq);
  for (int i = 0; i < jointCount(); ++i) s->qpos[qpos_adr_[i]] = q[i];
  mj_kinematics(m, s);
  mj_comPos(m, s);
  mj_collision(m, s);
  const int table = physics_.tableGeom(), root = physics_.robotRootBody();
  for (int c = 0; c < s->ncon; ++c) {
    const mjContact& contact = s->contact[c];
    if (contact.geom1 != table && contact.geom2 != table) continue;
    const int other = contact.geom1 == table ? contact.geom2 : contact.geom1;
    const int body = m->geom_bodyid[other];
    // Links welded to the world (the base standing on the table) do not count.
    if (m->body_rootid[body] != root || m->body_weldid[body] == 0 || contact.dist >= -config_.table_penetration) continue;
    const char* name = mj_id2name(m, mjOBJ_BODY, body);
    return name ? name : "body " + std::to_string(body);
  }
  return "";
}

double RobotController::weightedDistance(const Joints& a, const Joints& b) const {
  return weights_.cwiseProduct(b - a).norm();
}

/// Why the path cannot go from `q` to the sample `next` (nullopt: no IK solution), or "".
std::string RobotController::sampleProblem(const Joints& q, const std::optional<Joints>& next, const char* waypoint,
                                           bool on_the_way, bool dense) const {
  const std::string where = std::string(on_the_way ? "on the way to '" : "at '") + waypoint + "'";
  if (!next)
    return "unreachable: IK finds no joint solution " + where + " within the tolerances (" +
           number(config_.position_tolerance * 1000) + " mm, " + number(config_.angle_tolerance * 180 / M_PI) +
           " deg) inside the joint limits";
  if (const std::string link = tableContact(*next); !link.empty())
    return "unreachable: the arm would hit the table " + where + " (" + link + ")";
  if (int joint = 0; dense && (*next - q).cwiseAbs().maxCoeff(&joint) > 0.5)
    return "unreachable: joint " + config_.joints[joint] + " would jump from " + number(q[joint]) + " to " +
           number((*next)[joint]) + " rad (a joint limit or singularity) " + where;
  return "";
}

JointPlan RobotController::plan(const std::vector<Waypoint>& waypoints, const Joints& start, double speed,
                                double angular_speed, bool dense) const {
  JointPlan result;
  Joints q = start;
  Pose3 from = toolPose(start);
  for (const Waypoint& w : waypoints) {
    const double distance = (w.T_W_G.translation() - from.translation()).norm();
    const Eigen::Quaterniond q0(from.linear()), q1(w.T_W_G.linear());
    const double angle = q0.angularDistance(q1);
    // Straight-line samples every 1 cm / 3 deg for execution; the waypoint alone for estimates.
    const int samples = dense ? std::max(1, int(std::ceil(std::max(distance / 0.01, angle / 0.05)))) : 1;
    JointSegment segment;
    segment.name = w.name;
    double joint_travel = 0.0;
    for (int k = 1; k <= samples; ++k) {
      const double t = double(k) / samples;
      const Pose3 target = makePose(q0.slerp(t, q1).toRotationMatrix(),
                                    from.translation() + t * (w.T_W_G.translation() - from.translation()));
      const std::optional<Joints> next = solve(target, q);
      if (std::string problem = sampleProblem(q, next, w.name, k < samples, dense); !problem.empty()) {
        result.reason = problem;
        return result;
      }
      joint_travel += (*next - q).cwiseAbs().maxCoeff();
      result.cost += weightedDistance(q, *next);
      q = *next;
      segment.points.push_back(q);
    }
    segment.duration = std::max({distance / (speed * w.speed_scale), angle / angular_speed,
                                 joint_travel / config_.joint_speed, 0.01});
    result.segments.push_back(std::move(segment));
    from = w.T_W_G;
  }
  result.reachable = true;
  return result;
}

void RobotController::stepHolding(MotionReport& report, const Joints* velocity) {
  const mjModel* m = physics_.mujocoModel();
  mjData* d = physics_.mujocoData();
  // Gravity compensation, as the real arm's controller does, and the joint
  // damping fed forward at the reference speed: the servos only correct errors.
  for (int j = 0; j < jointCount(); ++j) {
    const int dof = dof_adr_[j];
    d->qfrc_applied[dof] = d->qfrc_bias[dof] + (velocity ? m->dof_damping[dof] * (*velocity)[j] : 0.0);
  }
  physics_.step(report);
}

MotionReport RobotController::execute(const JointSegment& segment) {
  MotionReport report;
  const mjModel* m = physics_.mujocoModel();
  mjData* d = physics_.mujocoData();
  const Joints start = current();
  const double dt = m->opt.timestep;
  const int steps = std::max(1, int(std::ceil(segment.duration / dt)));
  const int last = int(segment.points.size());
  for (int k = 1; k <= steps; ++k) {
    // Position along the dense points, linearly in time.
    const double x = double(k) / steps * last;
    const int i = std::min(int(x), last - 1);
    const Joints& a = i == 0 ? start : segment.points[i - 1];
    const Joints& b = segment.points[i];
    const Joints target = a + (x - i) * (b - a);
    for (int j = 0; j < jointCount(); ++j) {
      const int act = actuators_[j];
      double ctrl = target[j];
      if (m->actuator_ctrllimited[act]) ctrl = std::clamp(ctrl, m->actuator_ctrlrange[2 * act], m->actuator_ctrlrange[2 * act + 1]);
      d->ctrl[act] = ctrl;
    }
    const Joints velocity = (b - a) * (double(last) / (steps * dt));
    stepHolding(report, &velocity);
  }
  const MotionReport settle = hold(0.2);
  report.touched_object |= settle.touched_object;
  report.unstable |= settle.unstable;
  return report;
}

MotionReport RobotController::hold(double seconds) {
  MotionReport report;
  const int steps = int(std::lround(seconds / physics_.mujocoModel()->opt.timestep));
  for (int i = 0; i < steps; ++i) stepHolding(report);
  return report;
}

void RobotController::setConfiguration(const Joints& q) {
  const mjModel* m = physics_.mujocoModel();
  mjData* d = physics_.mujocoData();
  for (int i = 0; i < jointCount(); ++i) {
    d->qpos[qpos_adr_[i]] = q[i];
    d->qvel[dof_adr_[i]] = 0.0;
    d->ctrl[actuators_[i]] = q[i];
  }
  mj_forward(m, d);
  for (const int dof : dof_adr_) d->qfrc_applied[dof] = d->qfrc_bias[dof];
}

/// The control range of a gripper actuator, or its joint's range when the control is unlimited.
static std::pair<double, double> gripperRange(const mjModel* m, int a) {
  if (m->actuator_ctrllimited[a]) return {m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1]};
  const int joint = m->actuator_trnid[2 * a];
  return {m->jnt_range[2 * joint], m->jnt_range[2 * joint + 1]};
}

MotionReport RobotController::setOpening(double opening, double seconds) {
  const mjModel* m = physics_.mujocoModel();
  mjData* d = physics_.mujocoData();
  const double share = std::clamp(opening / config_.max_opening, 0.0, 1.0);
  for (const int a : gripper_actuators_) {
    const auto [lo, hi] = gripperRange(m, a);
    d->ctrl[a] = lo + share * (hi - lo);
  }
  return hold(seconds);
}

double RobotController::opening() const {
  if (gripper_actuators_.empty()) return 0.0;
  const mjModel* m = physics_.mujocoModel();
  const mjData* d = physics_.mujocoData();
  double share = 0.0;
  for (const int a : gripper_actuators_) {
    const int joint = m->actuator_trnid[2 * a];
    const auto [lo, hi] = gripperRange(m, a);
    share += (d->qpos[m->jnt_qposadr[joint]] - lo) / std::max(hi - lo, 1e-9);
  }
  return config_.max_opening * share / double(gripper_actuators_.size());
}

}  // namespace aom::sim
