#pragma once
// The conformance suites run against every plugin of a kind that the registry
// finds: this build's plugins plus whatever AOM_PLUGIN_PATH adds, so a
// researcher checks an out-of-tree plugin with
//   AOM_PLUGIN_PATH=/my/plugins build/bin/aom_conformance_tests
// A plugin with required parameters provides a config in
// tests/conformance/configs/<plugin>.yaml whose instance id is the kind.
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <aom/kinds.hpp>

#include "aom/core/config.hpp"
#include "aom/core/instances.hpp"

namespace aom::conformance {

/// Names of every plugin of `kind` found ("" kind: all plugins).
std::vector<std::string> pluginsOfKind(const std::string& kind);

/// Why the plugin's conformance config cannot be used here: it names
/// ../shared/data (a robot model, a mesh) and that folder is absent; "" when it can.
std::string missingSharedData(const std::string& plugin);

/// The base of every suite over plugins: skips, with the reason, a plugin
/// whose conformance config needs ../shared/data when it is absent.
class PluginSuite : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (const std::string why = missingSharedData(GetParam()); !why.empty()) GTEST_SKIP() << why;
  }
};

/// A host with one instance of the plugin under test (id = its kind) and
/// whatever its conformance config adds.
class Host {
 public:
  explicit Host(const std::string& plugin);
  ~Host();
  template <class Kind>
  Kind& get() {
    Kind* instance = instances_->get<Kind>(Kind::kKind);
    if (instance == nullptr) throw Error(std::string("no ") + Kind::kKind + " instance in the conformance config");
    return *instance;
  }
  const core::PluginEntry& entry() const { return *entry_; }
  /// The instance under test (id = its kind).
  Plugin& plugin() const { return *instances_->find(entry_->kind); }

 private:
  std::string run_directory_;
  core::PluginRegistry registry_;
  core::RunLog log_{LogLevel::Warn};
  std::unique_ptr<core::InstanceSet> instances_;
  const core::PluginEntry* entry_ = nullptr;
};

/// A frame of a 128 x 257 x 119 mm box on the table, rendered exactly by the
/// fixture camera, and the box's points (table frame) with colours and pixels.
struct ReferenceScene {
  RgbdFrame frame;
  ImageMask mask;
  PointCloud object_W;
  Obb obb;
};
const ReferenceScene& referenceScene();

/// Test names are the plugin names.
inline std::string nameOf(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

}  // namespace aom::conformance
