#include "sim_host.hpp"

#include <unistd.h>

#include <atomic>
#include <filesystem>

namespace aom::test {
namespace fs = std::filesystem;

SimHost::SimHost(const std::string& yaml) {
  static std::atomic<int> counter{0};
  core::ConfigRequest request;
  request.embedded_text = yaml;
  request.embedded_name = "<sim test config>";
  request.use_default_plugin_paths = false;
  request.extra_plugin_paths = {AOM_PLUGIN_DIR};
  core::Problems problems;
  const auto config = core::resolveConfig(request, registry_, problems);
  if (!problems.empty()) throw Error(problems.formatted().front());
  run_directory_ = (fs::temp_directory_path() / ("aom_sim_" + std::to_string(::getpid()) + "_" + std::to_string(counter++))).string();
  fs::create_directories(run_directory_);
  instances_ = std::make_unique<core::InstanceSet>(config, registry_, log_, run_directory_);
}

SimHost::~SimHost() {
  instances_.reset();
  std::error_code ignored;
  fs::remove_all(run_directory_, ignored);
}

World& SimHost::world() const { return *instances_->get<World>("world"); }
Camera& SimHost::camera() const { return *instances_->get<Camera>("camera"); }
Arm& SimHost::arm() const { return *instances_->get<Arm>("arm"); }

double yawOf(const Pose3& T_W_O) {
  const Eigen::Vector3d x = T_W_O.linear().col(0);
  return std::atan2(x.y(), x.x());
}

double tiltOf(const Pose3& T_W_O) {
  return std::acos(std::clamp(T_W_O.linear().col(2).z(), -1.0, 1.0));
}

}  // namespace aom::test
