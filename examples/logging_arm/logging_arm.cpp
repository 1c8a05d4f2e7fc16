// An arm for a robot the framework does not know yet. It moves nothing: it
// appends every motion it is asked for to RUN_DIR/<instance>_motions.csv and
// predicts reachability and path cost from a reach sphere around its base.
// Replace the bodies of doPush/doChangeSupport with calls to your robot's
// controller and keep the rest.
#include <fstream>
#include <iomanip>

#include <aom/arm.hpp>

namespace example {

class LoggingArm final : public aom::Arm, private aom::MotionCostModel {
 public:
  static constexpr const char* kSummary = "example: logs requested motions to a CSV; reach sphere cost model";

  static aom::ParamSchema parameters() {
    aom::ParamSchema s;
    s.reals("base_position", {0.0, -0.45, 0.0}, "m", "robot base in the table frame").elements(3);
    s.real("reach", 0.85, "m", "largest distance from the base the tool can reach").range(0.1, 3.0);
    s.real("speed", 0.25, "m/s", "tool speed used to report action durations").range(0.01, 5.0);
    return s;
  }

 protected:
  void onConfigure(const aom::Params& params, aom::Context& context) override {
    const auto& base = params.reals("base_position");
    base_ = {base[0], base[1], base[2]};
    reach_ = params.real("reach");
    speed_ = params.real("speed");
    const std::string path = context.runDirectory() + "/" + context.instanceId() + "_motions.csv";
    csv_.open(path);
    if (!csv_) throw aom::Error("cannot write " + path);
    csv_ << "action,x,y,z,dx,dy,dz,distance_m,task\n" << std::setprecision(6);
    log().info("logging motions to " + path);
  }

  aom::ActionResult doPush(const aom::PushAction& a) override {
    if (const auto estimate = estimatePush(a); !estimate.reachable) return {false, estimate.reason, 0.0, {}};
    csv_ << "push," << a.contact_W.x() << ',' << a.contact_W.y() << ',' << a.contact_W.z() << ',' << a.direction_W.x()
         << ',' << a.direction_W.y() << ',' << a.direction_W.z() << ',' << a.distance << ",\n";
    csv_.flush();
    return {true, "logged", a.distance / speed_, aom::Pose3::Identity()};
  }

  aom::ActionResult doChangeSupport(const aom::SupportChangeAction& a) override {
    const Eigen::Vector3d c = a.obb.T_W_B.translation();
    csv_ << "support_change," << c.x() << ',' << c.y() << ',' << c.z() << ",,,,," << a.task.name() << "\n";
    csv_.flush();
    return {true, "logged", estimateSupportChange(a).path_cost / speed_, aom::Pose3::Identity()};
  }

  const aom::MotionCostModel* doMotionCost() const override { return this; }

 private:
  aom::MotionEstimate estimatePush(const aom::PushAction& a) const override { return estimateAt(a.contact_W); }
  aom::MotionEstimate estimateSupportChange(const aom::SupportChangeAction& a) const override {
    aom::MotionEstimate estimate = estimateAt(a.obb.T_W_B.translation());
    estimate.path_cost *= 2.0;  // there and back, lifted
    return estimate;
  }
  aom::MotionEstimate estimateAt(const Eigen::Vector3d& target) const {
    const double distance = (target - base_).norm();
    if (distance > reach_)
      return {false, 0.0, "target is " + std::to_string(distance) + " m from the base; reach is " + std::to_string(reach_)};
    return {true, distance, ""};
  }

  Eigen::Vector3d base_ = Eigen::Vector3d::Zero();
  double reach_ = 0.85;
  double speed_ = 0.25;
  std::ofstream csv_;
};

AOM_PLUGIN(arm, LoggingArm, "logging_arm")

}  // namespace example
