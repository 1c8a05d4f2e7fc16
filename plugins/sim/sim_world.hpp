#pragma once
// What the simulated devices of this library (sim_kinect_v1, sim_arm) reach
// inside mujoco_world. Library-internal: the SDK's World interface does not
// carry it, and the host never hands a world to pipeline plugins.
#include <functional>
#include <memory>
#include <vector>

#include <aom/arm.hpp>

#include "object_model.hpp"
#include "physics.hpp"

namespace aom::sim {

/// A static, textured, drawn-only part of the scene (table, floor, paper sheets).
struct Decor {
  RenderMesh mesh;  ///< in the table frame
  std::shared_ptr<const Texture> texture;
  Rgb color;
};

class SimWorld {
 public:
  virtual ~SimWorld() = default;
  virtual Physics& physics() = 0;
  virtual const ObjectModel& object() const = 0;
  virtual std::shared_ptr<const Texture> objectTexture() const = 0;
  virtual const std::vector<Decor>& decor() const = 0;
  /// Rebuilds the physics with `robot` in place of the floating gripper
  /// (mjcf_arm, while it is configured, before any action), runs `prepare`
  /// on it (the arm's home pose) and settles the object again. Once per world.
  virtual void attachRobot(const RobotConfig& robot, const std::function<void(Physics&)>& prepare) = 0;
  /// The arms call this after every push and support change they carried
  /// out: the world's test disturbances (`test_disturbance`) act here.
  virtual void afterArmAction(bool support_change) = 0;
  /// An outside agent moves the object (ObjectDisturbance, which the arms
  /// offer through WorldDisturbance): the world places it and lets it settle.
  virtual void nudgeObject(const Eigen::Vector2d& shift_W, double yaw_rad) = 0;
  virtual void tipObject(double axis_angle_rad, double direction) = 0;
  virtual void dropObject(double height, double tumble_rad, double axis_angle_rad) = 0;
};

/// The arms' ObjectDisturbance: forwarded to their world, which alone holds
/// the object's pose (the arms' sources never name it).
class WorldDisturbance final : public ObjectDisturbance {
 public:
  void attach(SimWorld& world) { world_ = &world; }
  void nudgeObject(const Eigen::Vector2d& shift_W, double yaw_rad) override { world_->nudgeObject(shift_W, yaw_rad); }
  void tipObject(double axis_angle_rad, double direction) override { world_->tipObject(axis_angle_rad, direction); }
  void dropObject(double height, double tumble_rad, double axis_angle_rad) override {
    world_->dropObject(height, tumble_rad, axis_angle_rad);
  }

 private:
  SimWorld* world_ = nullptr;
};

/// The SimWorld behind a world instance, or a ConfigError naming `key`.
SimWorld& simWorldOf(class World& world, const std::string& key, const std::string& id);

}  // namespace aom::sim
