// The top-level `record:` key: a bool read like `seed`, inherited through
// `extends:`, overridable with --set, and written back by toYaml so that the
// run folder's config.yaml records again when re-run or resumed.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "aom/core/config.hpp"

using namespace aom::core;
namespace fs = std::filesystem;

namespace {

class RecordKey : public ::testing::Test {
 protected:
  RecordKey()
      : folder_(fs::temp_directory_path() /
                ("aom_config_record_" + std::to_string(::getpid()) + "_" +
                 ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::create_directories(folder_);
  }
  ~RecordKey() override { fs::remove_all(folder_); }

  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(folder_ / name) << text;
    return (folder_ / name).string();
  }

  /// No plugins are needed: these configs hold settings only.
  ResolvedConfig resolve(const std::string& path, std::vector<std::string> overrides, Problems& problems) const {
    ConfigRequest request;
    request.path = path;
    request.overrides = std::move(overrides);
    request.use_default_plugin_paths = false;
    PluginRegistry registry;
    return resolveConfig(request, registry, problems);
  }

  fs::path folder_;
};

TEST_F(RecordKey, IsOffUnlessTheConfigAsks) {
  Problems problems;
  EXPECT_FALSE(resolve(write("none.yaml", "seed: 3\n"), {}, problems).record);
  EXPECT_TRUE(resolve(write("on.yaml", "record: true\n"), {}, problems).record);
  EXPECT_FALSE(resolve(write("off.yaml", "record: false\n"), {}, problems).record);
  EXPECT_TRUE(problems.empty()) << problems.formatted().front();
}

TEST_F(RecordKey, IsInheritedThroughExtendsAndOverriddenByTheChildAndBySet) {
  write("parent.yaml", "record: true\nseed: 2\n");
  Problems problems;
  EXPECT_TRUE(resolve(write("child.yaml", "extends: parent.yaml\nseed: 4\n"), {}, problems).record);
  EXPECT_FALSE(resolve(write("child_off.yaml", "extends: parent.yaml\nrecord: false\n"), {}, problems).record);
  EXPECT_TRUE(resolve(write("plain.yaml", "seed: 1\n"), {"record=true"}, problems).record);
  EXPECT_FALSE(resolve(folder_ / "child.yaml", {"record=false"}, problems).record);
  EXPECT_TRUE(problems.empty()) << problems.formatted().front();
}

TEST_F(RecordKey, IsWrittenIntoTheResolvedConfigAndReadBackFromIt) {
  Problems problems;
  const ResolvedConfig config = resolve(write("on.yaml", "record: true\n"), {}, problems);
  ASSERT_TRUE(problems.empty()) << problems.formatted().front();
  const std::string yaml = config.toYaml();
  EXPECT_NE(yaml.find("\nrecord: true\n"), std::string::npos) << yaml;
  EXPECT_TRUE(resolve(write("resolved.yaml", yaml), {}, problems).record);
  EXPECT_TRUE(problems.empty()) << problems.formatted().front();
  EXPECT_NE(resolve(write("default.yaml", "seed: 1\n"), {}, problems).toYaml().find("\nrecord: false\n"),
            std::string::npos);
}

TEST_F(RecordKey, ANonBoolValueIsAProblemAtItsLineNamingTheFix) {
  Problems problems;
  const std::string path = write("bad.yaml", "seed: 1\nrecord: 1\n");
  (void)resolve(path, {}, problems);
  ASSERT_EQ(problems.formatted().size(), 1u);
  EXPECT_EQ(problems.formatted().front(),
            path + ":2: record: expected true or false, got '1'; write record: true to keep every frame and arm action "
                   "in the run folder (as aom run --record), or record: false");
}

TEST(ReservedTopLevelKeys, IncludeRecord) {
  const auto& keys = reservedTopLevelKeys();
  EXPECT_NE(std::find(keys.begin(), keys.end(), "record"), keys.end());
}

}  // namespace
