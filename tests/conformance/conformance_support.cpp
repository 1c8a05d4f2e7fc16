#include "conformance_support.hpp"
#include "../support/shared_data.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace aom::conformance {
namespace fs = std::filesystem;

namespace {

std::vector<core::SearchPath> searchPaths() {
  std::vector<core::SearchPath> paths = core::PluginRegistry::environmentSearchPaths();
  paths.push_back({AOM_PLUGIN_DIR, "this build"});
  return paths;
}

std::string configFor(const core::PluginEntry& entry) {
  const fs::path file = fs::path(AOM_SOURCE_DIR) / "tests" / "conformance" / "configs" / (entry.name + ".yaml");
  if (fs::exists(file)) {
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  return entry.kind + ": {plugin: " + entry.name + "}\n";
}

}  // namespace

std::string missingSharedData(const std::string& plugin) {
  const fs::path file = fs::path(AOM_SOURCE_DIR) / "tests" / "conformance" / "configs" / (plugin + ".yaml");
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().find("AOM_SHARED_DATA") == std::string::npos) return "";
  const fs::path shared = test::sharedDataFolder();
  if (fs::is_directory(shared)) return "";
  return "../shared/data absent (" + shared.string() + "), which " + file.filename().string() +
         " needs: set AOM_SHARED_DATA to run this test";
}

std::vector<std::string> pluginsOfKind(const std::string& kind) {
  core::PluginRegistry registry;
  registry.scan(searchPaths());
  std::vector<std::string> names;
  for (const auto& entry : registry.plugins())
    if (kind.empty() || entry.kind == kind) names.push_back(entry.name);
  return names;
}

Host::Host(const std::string& plugin) {
  registry_.scan(searchPaths());
  entry_ = registry_.find(plugin);
  if (entry_ == nullptr) throw Error("plugin '" + plugin + "' not found");
  core::ConfigRequest request;
  request.embedded_text = configFor(*entry_);
  request.embedded_name = "<conformance config of " + plugin + ">";
  request.use_default_plugin_paths = false;
  for (const auto& path : searchPaths()) request.extra_plugin_paths.push_back(path.folder.string());
  core::Problems problems;
  const auto config = core::resolveConfig(request, registry_, problems);
  if (!problems.empty()) throw Error("conformance config of " + plugin + ": " + problems.formatted().front());
  run_directory_ = (fs::temp_directory_path() / ("aom_conformance_" + plugin + "_" + std::to_string(::getpid()))).string();
  fs::create_directories(run_directory_);
  instances_ = std::make_unique<core::InstanceSet>(config, registry_, log_, run_directory_);
}

Host::~Host() {
  instances_.reset();
  std::error_code ignored;
  fs::remove_all(run_directory_, ignored);
}

const ReferenceScene& referenceScene() {
  static const ReferenceScene scene = [] {
    ReferenceScene s;
    Host host("fixture_camera");  // its conformance config adds the box world
    s.frame = host.get<Camera>().capture();
    const Intrinsics& K = s.frame.intrinsics;
    s.mask = {K.width, K.height, std::vector<std::uint8_t>(K.pixelCount(), 0)};
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        const float depth = s.frame.depthAt(u, v);
        if (!std::isfinite(depth)) continue;
        const Eigen::Vector3d p = s.frame.T_W_C * K.backProject(u, v, depth);
        if (p.z() < 1e-3) continue;  // the table
        const std::int32_t pixel = v * K.width + u;
        s.mask.data[std::size_t(pixel)] = 1;
        s.object_W.xyz.push_back(p.cast<float>());
        s.object_W.rgb.push_back({s.frame.rgb[3 * pixel], s.frame.rgb[3 * pixel + 1], s.frame.rgb[3 * pixel + 2]});
        s.object_W.pixel.push_back(pixel);
      }
    s.obb.extents = {0.128, 0.257, 0.119};
    s.obb.T_W_B.translation() = Eigen::Vector3d(0, 0, 0.119 / 2);
    return s;
  }();
  return scene;
}

}  // namespace aom::conformance
