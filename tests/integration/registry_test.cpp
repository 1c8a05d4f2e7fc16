// The plugin registry against real and deliberately broken libraries.
#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include <aom/kinds.hpp>

#include "aom/core/config.hpp"
#include "aom/core/instances.hpp"
#include "aom/core/plugin_registry.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace aom;
using core::PluginRegistry;

namespace {

const fs::path kFixtures = fs::path(AOM_PLUGIN_DIR) / "libaom_fixtures.so";

fs::path broken(const std::string& name) {
  return fs::path(AOM_BROKEN_PLUGIN_DIR) / name / ("libbroken_" + name + ".so");
}

std::string onlyProblem(const PluginRegistry& registry) {
  EXPECT_EQ(registry.problems().size(), 1u);
  return registry.problems().empty() ? "" : registry.problems().front().message;
}

bool loadedInProcess(const fs::path& library) {
  void* handle = ::dlopen(library.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (handle != nullptr) ::dlclose(handle);
  return handle != nullptr;
}

TEST(Registry, ReadsEveryDescriptorOfALibraryExportingSeveralPlugins) {
  PluginRegistry registry;
  registry.loadLibrary(kFixtures);
  EXPECT_TRUE(registry.problems().empty());
  ASSERT_EQ(registry.plugins().size(), 12u);  // one per kind
  for (const char* kind : kAllKinds) {
    const auto of_kind = registry.ofKind(kind);
    ASSERT_EQ(of_kind.size(), 1u) << kind;
    EXPECT_EQ(of_kind.front()->name, std::string("fixture_") + kind);
    EXPECT_EQ(of_kind.front()->library, kFixtures);
    EXPECT_FALSE(of_kind.front()->summary.empty());
  }
  const auto* camera = registry.find("fixture_camera");
  ASSERT_NE(camera, nullptr);
  const ParamSpec* width = camera->schema.find("width");
  ASSERT_NE(width, nullptr);
  EXPECT_EQ(width->type, ParamType::Int);
  EXPECT_EQ(width->unit, "px");
  EXPECT_EQ(*width->min_value, 16);
  EXPECT_EQ(std::get<std::int64_t>(*width->default_value), 160);
}

TEST(Registry, RefusesALibraryBuiltAgainstAnotherAbiNamingFileAndBothVersions) {
  PluginRegistry registry;
  registry.loadLibrary(broken("abi_mismatch"));
  EXPECT_TRUE(registry.plugins().empty());
  EXPECT_EQ(onlyProblem(registry), "refused: built against aom SDK ABI 999, but this host has ABI " +
                                       std::to_string(AOM_SDK_ABI_VERSION) + "; rebuild the plugin against this SDK");
  EXPECT_EQ(registry.problems().front().library, broken("abi_mismatch"));
}

TEST(Registry, RefusesALibraryWithoutDescriptor) {
  PluginRegistry registry;
  registry.loadLibrary(broken("no_descriptor"));
  EXPECT_TRUE(registry.plugins().empty());
  EXPECT_EQ(onlyProblem(registry),
            "is not an aom plugin: it exports no aom_plugin_table (a plugin source needs an AOM_PLUGIN line)");
}

TEST(Registry, RefusesAFileThatIsNotALibrary) {
  PluginRegistry registry;
  registry.loadLibrary(fs::path(AOM_BROKEN_PLUGIN_DIR) / "not_a_library" / "libnot_a_library.so");
  EXPECT_TRUE(registry.plugins().empty());
  const std::string problem = onlyProblem(registry);
  EXPECT_EQ(problem.rfind("cannot be loaded: ", 0), 0u) << problem;
}

TEST(Registry, RefusesALibraryWithAnUndefinedSymbolAtLoadTime) {
  PluginRegistry registry;
  registry.loadLibrary(broken("missing_symbol"));
  EXPECT_TRUE(registry.plugins().empty());
  const std::string problem = onlyProblem(registry);
  EXPECT_NE(problem.find("cannot be loaded"), std::string::npos) << problem;
  EXPECT_NE(problem.find("aom_test_function_that_no_library_defines"), std::string::npos) << problem;
}

TEST(Registry, RefusesAPluginWhoseSchemaBreaksItsOwnRules) {
  PluginRegistry registry;
  registry.loadLibrary(broken("bad_schema"));
  EXPECT_TRUE(registry.plugins().empty());
  EXPECT_EQ(onlyProblem(registry),
            "plugin 'sloppy_scorer' refused: its parameter schema is invalid: default of 'threshold' breaks its own "
            "rule: 2 is out of range [0, 1]");
}

TEST(Registry, RefusesAPipelinePluginThatAsksForAWorld) {
  PluginRegistry registry;
  registry.loadLibrary(broken("peeking_segmenter"));
  EXPECT_TRUE(registry.plugins().empty());
  EXPECT_EQ(onlyProblem(registry),
            "plugin 'peeking_segmenter' refused: a segmenter plugin may not refer to a world ('world'): ground truth "
            "is for evaluation only");
}

TEST(Registry, ReportsTwoPluginsOfOneNameWithBothPathsAndConfigsNamingItAreRefused) {
  PluginRegistry registry;
  registry.scan({{AOM_PLUGIN_DIR, "build"}, {broken("duplicate_name").parent_path(), "test"}});
  const auto both = registry.findAll("fixture_task_scorer");
  ASSERT_EQ(both.size(), 2u);
  const std::string problem = onlyProblem(registry);
  EXPECT_NE(problem.find(kFixtures.string()), std::string::npos) << problem;
  EXPECT_EQ(registry.problems().front().library, broken("duplicate_name"));

  test::TempFolder folder("duplicate");
  std::ofstream(folder.path() / "c.yaml") << "task_scorer: {plugin: fixture_task_scorer}\n";
  core::ConfigRequest request;
  request.path = (folder.path() / "c.yaml").string();
  request.use_default_plugin_paths = false;
  request.extra_plugin_paths = {AOM_PLUGIN_DIR, broken("duplicate_name").parent_path().string()};
  PluginRegistry fresh;
  core::Problems problems;
  core::resolveConfig(request, fresh, problems);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems.formatted()[0], request.path + ":1: task_scorer.plugin: plugin 'fixture_task_scorer' is exported by " +
                                         kFixtures.string() + " and " + broken("duplicate_name").string() +
                                         "; remove or rename one of them");
}

TEST(Registry, LoadsEachFileOnceWhenFoldersRepeat) {
  PluginRegistry registry;
  registry.scan({{AOM_PLUGIN_DIR, "a"}, {AOM_PLUGIN_DIR, "b"}});
  EXPECT_EQ(registry.findAll("fixture_camera").size(), 1u);
  EXPECT_TRUE(registry.problems().empty());
}

TEST(Registry, APluginKeepsItsLibraryLoadedUntilTheLastObjectDies) {
  const fs::path library = broken("configure_throws");
  ASSERT_FALSE(loadedInProcess(library));
  std::shared_ptr<Plugin> plugin;
  {
    PluginRegistry registry;
    registry.loadLibrary(library);
    ASSERT_NE(registry.find("picky_scorer"), nullptr);
    plugin = registry.create(*registry.find("picky_scorer"));
  }  // the registry, and its handle, are gone
  EXPECT_TRUE(loadedInProcess(library));
  EXPECT_STREQ(plugin->kind(), "task_scorer");  // code of the library still runs
  plugin.reset();
  EXPECT_FALSE(loadedInProcess(library));
}

TEST(Instances, AConfigureThatThrowsNamesTheInstanceThePluginAndItsMessage) {
  test::TempFolder folder("configure_throws");
  std::ofstream(folder.path() / "c.yaml") << "seed: 1\ntask_scorer:\n  plugin: picky_scorer\n";
  core::ConfigRequest request;
  request.path = (folder.path() / "c.yaml").string();
  request.use_default_plugin_paths = false;
  request.extra_plugin_paths = {broken("configure_throws").parent_path().string()};
  PluginRegistry registry;
  core::Problems problems;
  const auto config = core::resolveConfig(request, registry, problems);
  ASSERT_TRUE(problems.empty()) << problems.formatted().front();
  core::RunLog log(LogLevel::Error);
  try {
    core::InstanceSet instances(config, registry, log, folder.path().string());
    FAIL() << "configure should have thrown";
  } catch (const core::InstanceError& e) {
    EXPECT_EQ(e.id(), "task_scorer");
    EXPECT_EQ(e.location().line, 2);
    EXPECT_EQ(std::string(e.what()), "instance 'task_scorer' (plugin picky_scorer from " + broken("configure_throws").string() +
                                         "): configure failed: high: must exceed low (0.500000); raise high or lower low");
  }
}

TEST(Instances, AreConfiguredInDependencyOrderAndFindEachOther) {
  test::TempFolder folder("instances");
  // The camera is written first but refers to the world.
  std::ofstream(folder.path() / "c.yaml")
      << "camera: {plugin: fixture_camera, world: scene, width: 32, height: 24, focal_length: 26.25}\n"
         "scene: {plugin: fixture_world, box_extents: [0.1, 0.1, 0.1]}\n";
  core::ConfigRequest request;
  request.path = (folder.path() / "c.yaml").string();
  request.use_default_plugin_paths = false;
  request.extra_plugin_paths = {AOM_PLUGIN_DIR};
  PluginRegistry registry;
  core::Problems problems;
  const auto config = core::resolveConfig(request, registry, problems);
  ASSERT_TRUE(problems.empty()) << problems.formatted().front();
  core::RunLog log(LogLevel::Error);
  core::InstanceSet instances(config, registry, log, folder.path().string());
  EXPECT_EQ(instances.ids(), (std::vector<std::string>{"scene", "camera"}));
  Camera* camera = instances.get<Camera>("camera");
  ASSERT_NE(camera, nullptr);
  EXPECT_EQ(instances.get<Camera>("scene"), nullptr);  // wrong kind
  const RgbdFrame frame = camera->capture();
  EXPECT_EQ(frame.rgb.size(), 32u * 24u * 3u);
  // The capture was timed through the instance's context.
  EXPECT_EQ(instances.timings().entries.at({"camera", "capture"}).calls, 1u);
}

}  // namespace
