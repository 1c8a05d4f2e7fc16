#include "physics.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <sstream>

#include <mujoco/mujoco.h>

#include <aom/errors.hpp>

#include "mjcf_compose.hpp"

namespace aom::sim {

namespace {

// MuJoCo's default error handler waits for Enter and exits; ours reports and
// aborts at once (errors mean a broken model, which validation should prevent),
// and warnings go to stderr.
void onMujocoError(const char* message) {
  std::fprintf(stderr, "MuJoCo error: %s\n", message);
  std::abort();
}
void onMujocoWarning(const char* message) { std::fprintf(stderr, "MuJoCo warning: %s\n", message); }

struct HandlersInstaller {
  HandlersInstaller() {
    mju_user_error = onMujocoError;
    mju_user_warning = onMujocoWarning;
  }
};

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << std::setprecision(9) << v.x() << ' ' << v.y() << ' ' << v.z();
  return out.str();
}
std::string quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  std::ostringstream out;
  out << std::setprecision(12) << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  return out.str();
}

double partVolume(const CollisionPart& part) {
  switch (part.shape) {
    case CollisionPart::Shape::Box: return 8.0 * part.size.x() * part.size.y() * part.size.z();
    case CollisionPart::Shape::Cylinder: return M_PI * part.size.x() * part.size.x() * 2.0 * part.size.y();
    case CollisionPart::Shape::ConvexHull: {
      Eigen::AlignedBox3f box;
      for (const auto& p : part.points) box.extend(p);
      return 0.6 * double(box.sizes().prod());  // a hull fills roughly 60 % of its box
    }
  }
  return 0.0;
}

/// The object's collision geoms; their masses add up to `mass` in proportion to volume.
std::string objectGeoms(const ObjectModel& object, double mass, double friction, std::ostringstream& assets) {
  double total = 0.0;
  for (const auto& part : object.collision) total += partVolume(part);
  if (object.collision.empty() || total <= 0.0)
    throw ConfigError("object", "'" + object.name + "' has no collision geometry with volume");
  std::ostringstream geoms;
  geoms << std::setprecision(9);
  for (std::size_t i = 0; i < object.collision.size(); ++i) {
    const CollisionPart& part = object.collision[i];
    const double part_mass = std::max(1e-4, mass * partVolume(part) / total);
    geoms << "      <geom name=\"object_" << i << "\" friction=\"" << friction << " 0.005 0.0001\" mass=\"" << part_mass
          << "\" rgba=\"0.2 0.3 0.9 1\" ";
    if (part.shape == CollisionPart::Shape::Box) {
      geoms << "type=\"box\" size=\"" << vec(part.size) << "\" pos=\"" << vec(part.T_O_P.translation()) << "\" quat=\""
            << quat(part.T_O_P.linear()) << "\"/>\n";
    } else if (part.shape == CollisionPart::Shape::Cylinder) {
      geoms << "type=\"cylinder\" size=\"" << part.size.x() << ' ' << part.size.y() << "\" pos=\""
            << vec(part.T_O_P.translation()) << "\" quat=\"" << quat(part.T_O_P.linear()) << "\"/>\n";
    } else {
      assets << "    <mesh name=\"object_hull_" << i << "\" vertex=\"";
      for (const auto& p : part.points) assets << p.x() << ' ' << p.y() << ' ' << p.z() << ' ';
      assets << "\"/>\n";
      geoms << "type=\"mesh\" mesh=\"object_hull_" << i << "\"/>\n";
    }
  }
  return geoms.str();
}

std::string gripperBody(const GripperConfig& g, const Pose3& park) {
  const double half_open = g.max_opening / 2.0;
  const double palm_half_z = 0.015;
  std::ostringstream body;
  body << std::setprecision(9);
  // G: origin between the finger tips, +z from the palm towards the tips, y the closing axis.
  body << "    <body name=\"gripper\" pos=\"" << vec(park.translation()) << "\" quat=\"" << quat(park.linear()) << "\">\n"
       << "      <freejoint name=\"gripper_free\"/>\n"
       << "      <geom name=\"palm\" type=\"box\" mass=\"0.3\" size=\"" << g.finger_width / 2 + 0.01 << ' '
       << half_open + g.finger_thickness + 0.005 << ' ' << palm_half_z << "\" pos=\"0 0 "
       << -(g.finger_length + palm_half_z) << "\" rgba=\"0.3 0.3 0.3 1\"/>\n";
  for (const int side : {+1, -1}) {
    const std::string name = side > 0 ? "finger_left" : "finger_right";
    body << "      <body name=\"" << name << "\">\n"
         << "        <joint name=\"" << name << "\" type=\"slide\" axis=\"0 " << side << " 0\" limited=\"true\" range=\"0 " << half_open
         << "\" damping=\"5\"/>\n"
         << "        <geom name=\"" << name << "\" type=\"box\" mass=\"0.05\" condim=\"4\" friction=\"" << g.friction
         << " 0.02 0.001\" size=\"" << g.finger_width / 2 << ' ' << g.finger_thickness / 2 << ' ' << g.finger_length / 2
         << "\" pos=\"0 " << side * g.finger_thickness / 2 << ' ' << -g.finger_length / 2
         << "\" rgba=\"0.15 0.15 0.15 1\"/>\n"
         << "      </body>\n";
  }
  body << "    </body>\n";
  return body.str();
}

}  // namespace

struct Physics::Impl {
  std::string xml;
  mjModel* model = nullptr;
  mjData* data = nullptr;
  int object_body = -1, gripper_body = -1, mocap_body = -1, table_geom = -1, robot_root = -1;
  int finger_left_joint = -1, finger_right_joint = -1;
  int finger_left_actuator = -1, finger_right_actuator = -1;
  std::vector<int> gripper_geoms;

  ~Impl() {
    if (data) mj_deleteData(data);
    if (model) mj_deleteModel(model);
  }

  void load() {
    mjVFS vfs;
    mj_defaultVFS(&vfs);
    const char* name = "aom_world.xml";
    if (mj_makeEmptyFileVFS(&vfs, name, int(xml.size())) != 0) throw Error("MuJoCo: cannot create the in-memory model file");
    const int file = mj_findFileVFS(&vfs, name);
    std::memcpy(vfs.filedata[file], xml.data(), xml.size());
    char error[1024] = "";
    model = mj_loadXML(name, &vfs, error, sizeof error);
    mj_deleteVFS(&vfs);
    if (model == nullptr) throw Error(std::string("MuJoCo refused the generated world model: ") + error);
    data = mj_makeData(model);
    object_body = mj_name2id(model, mjOBJ_BODY, "object");
    table_geom = mj_name2id(model, mjOBJ_GEOM, "table");
    robot_root = mj_name2id(model, mjOBJ_BODY, "aom_robot_base");
    if (robot_root >= 0) return;  // no floating gripper
    gripper_body = mj_name2id(model, mjOBJ_BODY, "gripper");
    mocap_body = model->body_mocapid[mj_name2id(model, mjOBJ_BODY, "gripper_target")];
    finger_left_joint = model->jnt_qposadr[mj_name2id(model, mjOBJ_JOINT, "finger_left")];
    finger_right_joint = model->jnt_qposadr[mj_name2id(model, mjOBJ_JOINT, "finger_right")];
    finger_left_actuator = mj_name2id(model, mjOBJ_ACTUATOR, "finger_left");
    finger_right_actuator = mj_name2id(model, mjOBJ_ACTUATOR, "finger_right");
    for (const char* geom : {"palm", "finger_left", "finger_right"}) gripper_geoms.push_back(mj_name2id(model, mjOBJ_GEOM, geom));
  }

  bool isGripperBody(int body) const {
    if (robot_root >= 0) return model->body_rootid[body] == robot_root;
    return body == gripper_body || model->body_parentid[body] == gripper_body;
  }

  void step(MotionReport& report) {
    mj_step(model, data);
    for (int i = 0; i < data->ncon; ++i) {
      const int b1 = model->geom_bodyid[data->contact[i].geom1], b2 = model->geom_bodyid[data->contact[i].geom2];
      if ((b1 == object_body && isGripperBody(b2)) || (b2 == object_body && isGripperBody(b1))) {
        report.touched_object = true;
        report.highest_contact = std::max(report.highest_contact, double(data->contact[i].pos[2]));
      }
    }
    if (data->warning[mjWARN_BADQACC].number > 0) report.unstable = true;
  }

  Pose3 bodyPose(int body) const {
    Pose3 pose = Pose3::Identity();
    const mjtNum* q = data->xquat + 4 * body;
    pose.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(data->xpos[3 * body], data->xpos[3 * body + 1], data->xpos[3 * body + 2]);
    return pose;
  }

  void setMocap(const Pose3& pose) {
    const Eigen::Quaterniond q(pose.linear());
    for (int c = 0; c < 3; ++c) data->mocap_pos[3 * mocap_body + c] = pose.translation()[c];
    data->mocap_quat[4 * mocap_body + 0] = q.w();
    data->mocap_quat[4 * mocap_body + 1] = q.x();
    data->mocap_quat[4 * mocap_body + 2] = q.y();
    data->mocap_quat[4 * mocap_body + 3] = q.z();
  }
  Pose3 mocap() const {
    Pose3 pose = Pose3::Identity();
    const mjtNum* q = data->mocap_quat + 4 * mocap_body;
    pose.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(data->mocap_pos[3 * mocap_body], data->mocap_pos[3 * mocap_body + 1],
                                         data->mocap_pos[3 * mocap_body + 2]);
    return pose;
  }
};

Physics::Physics(const PhysicsConfig& config, const ObjectModel& object) : impl_(std::make_unique<Impl>()), config_(config) {
  static const HandlersInstaller handlers;
  std::mt19937_64 rng(config.seed);
  std::uniform_real_distribution<double> jitter(1.0 - config.friction_jitter, 1.0 + config.friction_jitter);
  const double table_friction = config.table_friction * (config.friction_jitter > 0 ? jitter(rng) : 1.0);
  const double object_friction = config.object_friction * (config.friction_jitter > 0 ? jitter(rng) : 1.0);

  const Eigen::AlignedBox3f bounds = object.bounds();
  Pose3 start = Pose3(Eigen::AngleAxisd(config.object_start.z(), Eigen::Vector3d::UnitZ()));
  // Rest the lowest point 2 mm above the table; settle() lets it drop.
  start.translation() = Eigen::Vector3d(config.object_start.x(), config.object_start.y(), 0.002 - bounds.min().z());

  std::ostringstream assets, xml;
  const std::string object_geoms = objectGeoms(object, config.object_mass, object_friction, assets);
  const bool robot = !config.robot.mjcf_path.empty();
  const RobotMjcf robot_mjcf = robot ? flattenRobotMjcf(config.robot.mjcf_path) : RobotMjcf{};
  xml << std::setprecision(9) << "<mujoco model=\"aom_world\">\n";
  // The robot's compiler settings (angle unit, asset folders) rule its part;
  // the world's own part writes no angles.
  if (robot) xml << robot_mjcf.sections << "  <size njmax=\"3000\" nconmax=\"800\"/>\n";
  else xml << "  <compiler angle=\"radian\"/>\n";
  xml << "  <option timestep=\"" << config.timestep << "\" cone=\"elliptic\" impratio=\"10\" noslip_iterations=\"3\">\n"
      << "    <flag multiccd=\"enable\"/>\n  </option>\n"
      << "  <asset>\n" << assets.str() << "  </asset>\n"
      << "  <worldbody>\n"
      << "    <geom name=\"table\" type=\"box\" size=\"" << config.table_size.x() / 2 << ' ' << config.table_size.y() / 2
      << " 0.02\" pos=\"0 0 -0.02\" friction=\"" << table_friction << " 0.005 0.0001\"/>\n"
      << "    <body name=\"object\" pos=\"" << vec(start.translation()) << "\" quat=\"" << quat(start.linear()) << "\">\n"
      << "      <freejoint name=\"object_free\"/>\n"
      << object_geoms << "    </body>\n";
  if (robot) {
    xml << "    <body name=\"aom_robot_base\" pos=\"" << vec(config.robot.T_W_base.translation()) << "\" quat=\""
        << quat(config.robot.T_W_base.linear()) << "\">\n" << robot_mjcf.bodies << "    </body>\n  </worldbody>\n";
    std::vector<std::string> unactuated;
    for (const auto& joint : config.robot.actuated_joints)
      if (std::find(robot_mjcf.actuated_joints.begin(), robot_mjcf.actuated_joints.end(), joint) ==
          robot_mjcf.actuated_joints.end())
        unactuated.push_back(joint);
    xml << positionActuators(unactuated, config.robot.actuator_kp) << "</mujoco>\n";
  } else {
    xml << "    <body name=\"gripper_target\" mocap=\"true\" pos=\"" << vec(config.gripper_park.translation())
        << "\" quat=\"" << quat(config.gripper_park.linear()) << "\"/>\n"
        << gripperBody(config.gripper, config.gripper_park) << "  </worldbody>\n"
        << "  <contact><exclude body1=\"finger_left\" body2=\"finger_right\"/></contact>\n"
        << "  <equality><weld body1=\"gripper_target\" body2=\"gripper\" solref=\"0.01 1\"/></equality>\n"
        << "  <actuator>\n";
    for (const char* finger : {"finger_left", "finger_right"})
      xml << "    <position name=\"" << finger << "\" joint=\"" << finger << "\" kp=\"800\" ctrllimited=\"true\" ctrlrange=\"0 "
          << config.gripper.max_opening / 2 << "\" forcelimited=\"true\" forcerange=\"" << -config.gripper.force_limit << ' '
          << config.gripper.force_limit << "\"/>\n";
    xml << "  </actuator>\n</mujoco>\n";
  }
  impl_->xml = xml.str();
  impl_->load();
  mj_forward(impl_->model, impl_->data);
}

Physics::~Physics() = default;

void Physics::settle(double max_seconds) {
  MotionReport report;
  const int max_steps = int(max_seconds / config_.timestep);
  // At rest: slower than 0.5 mm/s for 0.5 s of simulated time.
  const int calm_steps = int(0.5 / config_.timestep);
  int calm = 0;
  for (int i = 0; i < max_steps && calm < calm_steps; ++i) {
    impl_->step(report);
    calm = objectSpeed() < 5e-4 ? calm + 1 : 0;
  }
}

void Physics::advance(double seconds) {
  MotionReport report;
  const int steps = int(std::lround(seconds / config_.timestep));
  for (int i = 0; i < steps; ++i) impl_->step(report);
}

double Physics::time() const { return impl_->data->time; }

// mjData is an info header (sizes, time, solver statistics) followed by one
// buffer that every array points into; the stack is scratch space. Header and
// buffer are what mj_copyData copies, derived quantities included, so the
// next step starts from exactly the state an uninterrupted run had.
void Physics::saveState(StateWriter& out) const {
  const mjData* d = impl_->data;
  out.reserve(out.size() + 16 + offsetof(mjData, buffer) + std::size_t(d->nbuffer));
  out.put(std::uint64_t(offsetof(mjData, buffer)));
  out.put(std::uint64_t(d->nbuffer));
  out.putBytes(d, offsetof(mjData, buffer));
  out.putBytes(d->buffer, std::size_t(d->nbuffer));
}

void Physics::restoreState(StateReader& in) {
  mjData* d = impl_->data;
  const auto header = in.read<std::uint64_t>();
  const auto buffer = in.read<std::uint64_t>();
  if (header != offsetof(mjData, buffer) || buffer != std::uint64_t(d->nbuffer))
    throw Error("the saved physics state is for another world model (" + std::to_string(buffer) + " bytes, this one has " +
                std::to_string(d->nbuffer) + "); resume with the run's own config.yaml");
  const int nstack = d->nstack, nbuffer = d->nbuffer;
  in.getBytes(d, header);
  d->nstack = nstack, d->nbuffer = nbuffer, d->pstack = 0;
  in.getBytes(d->buffer, std::size_t(nbuffer));
}
Pose3 Physics::objectPose() const { return impl_->bodyPose(impl_->object_body); }

double Physics::objectSpeed() const {
  const int dof = impl_->model->jnt_dofadr[impl_->model->body_jntadr[impl_->object_body]];
  const Eigen::Map<const Eigen::Matrix<mjtNum, 6, 1>> v(impl_->data->qvel + dof);
  return v.head<3>().norm() + 0.1 * v.tail<3>().norm();
}

double Physics::heldLoad() const {
  const mjModel* m = impl_->model;
  mjData* d = impl_->data;
  double load = 0.0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    const bool on1 = impl_->isGripperBody(b1), on2 = impl_->isGripperBody(b2);
    if (on1 == on2 || b1 == 0 || b2 == 0) continue;  // within the hand, or the robot's base on the world
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    // The contact frame's rows are in the world frame; f acts on geom2 along the normal.
    double fz = 0.0;
    for (int k = 0; k < 3; ++k) fz += c.frame[3 * k + 2] * f[k];
    load += on2 ? fz : -fz;
  }
  return std::abs(load);
}

void Physics::placeObject(const Pose3& T_W_O) {
  const mjModel* m = impl_->model;
  mjData* d = impl_->data;
  const int joint = m->body_jntadr[impl_->object_body];
  mjtNum* q = d->qpos + m->jnt_qposadr[joint];
  const Eigen::Quaterniond r(T_W_O.linear());
  for (int k = 0; k < 3; ++k) q[k] = T_W_O.translation()[k];
  q[3] = r.w(), q[4] = r.x(), q[5] = r.y(), q[6] = r.z();
  for (int k = 0; k < 6; ++k) d->qvel[m->jnt_dofadr[joint] + k] = 0.0;
  mj_forward(m, d);
}

namespace {
void requireGripper(const Physics& physics, const char* what) {
  if (physics.hasRobot())
    throw Error(std::string("Physics::") + what + ": this world has a robot instead of the floating gripper; drive it "
                                                  "through the robot controller");
}
}  // namespace

Pose3 Physics::gripperPose() const {
  requireGripper(*this, "gripperPose");
  return impl_->bodyPose(impl_->gripper_body);
}

double Physics::fingerOpening() const {
  requireGripper(*this, "fingerOpening");
  return impl_->data->qpos[impl_->finger_left_joint] + impl_->data->qpos[impl_->finger_right_joint];
}

std::vector<GripperPart> Physics::gripperParts() const {
  std::vector<GripperPart> parts;
  if (hasRobot()) return parts;  // the camera does not draw the robot (see docs/architecture.md)
  for (const int geom : impl_->gripper_geoms) {
    GripperPart part;
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = impl_->data->geom_xmat[9 * geom + 3 * r + c];
    part.T_W_P.linear() = R;
    part.T_W_P.translation() = Eigen::Vector3d(impl_->data->geom_xpos + 3 * geom);
    part.half_extents = Eigen::Vector3d(impl_->model->geom_size + 3 * geom);
    parts.push_back(part);
  }
  return parts;
}

MotionReport Physics::moveGripper(const Pose3& target, double speed, double angular_speed) {
  requireGripper(*this, "moveGripper");
  MotionReport report;
  const Pose3 start = impl_->mocap();
  const double distance = (target.translation() - start.translation()).norm();
  const Eigen::Quaterniond q0(start.linear()), q1(target.linear());
  const double angle = q0.angularDistance(q1);
  const double duration = std::max({distance / speed, angle / angular_speed, config_.timestep});
  const int steps = int(std::ceil(duration / config_.timestep));
  for (int i = 1; i <= steps; ++i) {
    const double s = double(i) / steps;
    Pose3 pose = Pose3::Identity();
    pose.linear() = q0.slerp(s, q1).toRotationMatrix();
    pose.translation() = start.translation() + s * (target.translation() - start.translation());
    impl_->setMocap(pose);
    impl_->step(report);
  }
  for (int i = 0; i < int(0.15 / config_.timestep); ++i) impl_->step(report);  // let the weld catch up
  return report;
}

MotionReport Physics::setOpening(double opening, double seconds) {
  requireGripper(*this, "setOpening");
  MotionReport report;
  const double half = std::clamp(opening / 2.0, 0.0, config_.gripper.max_opening / 2.0);
  impl_->data->ctrl[impl_->finger_left_actuator] = half;
  impl_->data->ctrl[impl_->finger_right_actuator] = half;
  for (int i = 0; i < int(seconds / config_.timestep); ++i) impl_->step(report);
  return report;
}

void Physics::parkGripper() {
  requireGripper(*this, "parkGripper");
  impl_->setMocap(config_.gripper_park);
  const int free_adr = impl_->model->jnt_qposadr[impl_->model->body_jntadr[impl_->gripper_body]];
  const Eigen::Quaterniond q(config_.gripper_park.linear());
  mjtNum* qpos = impl_->data->qpos + free_adr;
  for (int c = 0; c < 3; ++c) qpos[c] = config_.gripper_park.translation()[c];
  qpos[3] = q.w(), qpos[4] = q.x(), qpos[5] = q.y(), qpos[6] = q.z();
  const int dof = impl_->model->jnt_dofadr[impl_->model->body_jntadr[impl_->gripper_body]];
  for (int c = 0; c < 6; ++c) impl_->data->qvel[dof + c] = 0.0;
  mj_forward(impl_->model, impl_->data);
}

std::string Physics::modelXml() const { return impl_->xml; }

void Physics::step(MotionReport& report) { impl_->step(report); }
const mjModel* Physics::mujocoModel() const { return impl_->model; }
mjData* Physics::mujocoData() { return impl_->data; }
int Physics::tableGeom() const { return impl_->table_geom; }
int Physics::robotRootBody() const { return impl_->robot_root; }

}  // namespace aom::sim
