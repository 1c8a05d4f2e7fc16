#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "aom/core/config_tree.hpp"

using namespace aom::core;
namespace fs = std::filesystem;

namespace {

class TempFolder {
 public:
  TempFolder() : path_(fs::temp_directory_path() / ("aom_config_tree_" + std::to_string(::getpid()) + "_" +
                                                    ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::create_directories(path_);
  }
  ~TempFolder() { fs::remove_all(path_); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path file = path_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream(file) << text;
    return file.string();
  }

 private:
  fs::path path_;
};

}  // namespace

TEST(ConfigTree, RemembersTheLineOfEveryKeyAndValue) {
  Problems problems;
  const ConfigNode root = loadConfigText("# comment\nseed: 3\ncamera:\n  plugin: x\n  width: 10\n", "t.yaml", problems);
  ASSERT_TRUE(problems.empty());
  EXPECT_EQ(root.keyLocation("seed")->line, 2);
  const ConfigNode* camera = root.find("camera");
  ASSERT_NE(camera, nullptr);
  EXPECT_EQ(camera->keyLocation("width")->line, 5);
  EXPECT_EQ(camera->find("width")->location().line, 5);
  EXPECT_EQ(camera->find("width")->value(), "10");
}

TEST(ConfigTree, ExtendsMergesChildOverParentAndKeepsEachValuesFile) {
  TempFolder folder;
  folder.write("base/base.yaml", "seed: 1\ncamera:\n  plugin: cam\n  width: 100\n  height: 80\narm: {plugin: a}\n");
  const std::string child = folder.write("child.yaml", "extends: base/base.yaml\ncamera:\n  width: 200\nseed: 5\n");
  Problems problems;
  const ConfigNode root = loadConfigFile(child, problems);
  ASSERT_TRUE(problems.empty()) << problems.formatted().front();
  EXPECT_EQ(root.find("seed")->value(), "5");
  const ConfigNode* camera = root.find("camera");
  EXPECT_EQ(camera->find("plugin")->value(), "cam");
  EXPECT_EQ(camera->find("width")->value(), "200");
  EXPECT_EQ(camera->find("height")->value(), "80");
  EXPECT_EQ(camera->find("width")->location().file, child);
  EXPECT_NE(camera->find("height")->location().file.find("base.yaml"), std::string::npos);
  EXPECT_EQ(root.find("extends"), nullptr);
}

TEST(ConfigTree, ChangingAnInstancesPluginDropsTheParentsParameters) {
  Problems problems;
  ConfigNode parent = loadConfigText("registration: {plugin: a, max_iterations: 40}\n", "p", problems);
  const ConfigNode child = loadConfigText("registration: {plugin: b}\n", "c", problems);
  mergeInto(parent, child);
  const ConfigNode* registration = parent.find("registration");
  EXPECT_EQ(registration->find("plugin")->value(), "b");
  EXPECT_EQ(registration->find("max_iterations"), nullptr);
}

TEST(ConfigTree, SetOverridesCreateOrReplaceDottedKeysWithYamlValues) {
  Problems problems;
  ConfigNode root = loadConfigText("camera: {plugin: cam, width: 100}\n", "t", problems);
  applyOverrides(root, {"camera.width=320", "camera.offsets=[1, 2]", "arm.plugin=logging_arm", "broken"}, problems);
  EXPECT_EQ(root.find("camera")->find("width")->value(), "320");
  EXPECT_EQ(root.find("camera")->find("width")->location().file, "--set camera.width=320");
  EXPECT_EQ(root.find("camera")->find("offsets")->items().size(), 2u);
  EXPECT_EQ(root.find("arm")->find("plugin")->value(), "logging_arm");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems.formatted()[0],
            "--set broken: expected KEY=VALUE with a dotted key, e.g. --set registration.max_iterations=20");
}

TEST(ConfigTree, ExpandsEnvironmentVariablesWithDefaults) {
  ::setenv("AOM_TEST_DATA", "/data", 1);
  ::unsetenv("AOM_TEST_MISSING");
  Problems problems;
  ConfigNode root = loadConfigText(
      "a: ${AOM_TEST_DATA}/ycb\nb: ${AOM_TEST_MISSING:-../shared}\nc: $${AOM_TEST_DATA}\nd: ${AOM_TEST_MISSING}\n", "t",
      problems);
  expandEnvironment(root, problems);
  EXPECT_EQ(root.find("a")->value(), "/data/ycb");
  EXPECT_EQ(root.find("b")->value(), "../shared");
  EXPECT_EQ(root.find("c")->value(), "${AOM_TEST_DATA}");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems.formatted()[0],
            "t:4: d: environment variable AOM_TEST_MISSING is not set; set it or write ${AOM_TEST_MISSING:-default}");
}

TEST(ConfigTree, ExtendsCycleIsReportedNotFollowedForever) {
  TempFolder folder;
  const std::string a = folder.write("a.yaml", "extends: b.yaml\n");
  folder.write("b.yaml", "extends: a.yaml\n");
  Problems problems;
  loadConfigFile(a, problems);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems.formatted()[0].find("extends chains form a cycle"), std::string::npos);
}

TEST(ConfigTree, WritesBackYamlThatReadsTheSame) {
  Problems problems;
  const ConfigNode root = loadConfigText("seed: 3\ncamera: {plugin: cam, list: [1, 2]}\n", "t", problems);
  const ConfigNode again = loadConfigText(toYaml(root), "t2", problems);
  ASSERT_TRUE(problems.empty());
  EXPECT_EQ(again.find("seed")->value(), "3");
  EXPECT_EQ(again.find("camera")->find("list")->items()[1].value(), "2");
}
