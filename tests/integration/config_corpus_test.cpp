// The corpus of bad configs under tests/configs/bad: each file lists, in
// trailing `# expect:` lines, exactly the problems validation must report.
// Checked twice: through the library (exact set of lines) and through
// `aom validate` (exit status 2, every line on stderr).
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "aom/core/config.hpp"
#include "test_support.hpp"
#include "../support/shared_data.hpp"

namespace fs = std::filesystem;
using namespace aom;

namespace {

const char* const kCorpus = "tests/configs/bad";

std::vector<std::string> corpusFiles(const char* folder) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(fs::path(AOM_SOURCE_DIR) / folder))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().filename().string());
  std::sort(files.begin(), files.end());
  return files;
}

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

std::vector<std::string> expectedLines(const std::string& file) {
  const std::string absolute_dir = (fs::path(AOM_SOURCE_DIR) / kCorpus).string();
  std::vector<std::string> expected;
  for (const auto& line : test::lines(test::readFile(fs::path(AOM_SOURCE_DIR) / kCorpus / file))) {
    const std::string tag = "# expect: ";
    if (line.rfind(tag, 0) != 0) continue;
    expected.push_back(replaceAll(replaceAll(line.substr(tag.size()), "{absdir}", absolute_dir), "{dir}", kCorpus));
  }
  return expected;
}

core::ConfigRequest requestFor(const std::string& path) {
  core::ConfigRequest request;
  request.path = path;
  request.use_default_plugin_paths = false;  // only this build's plugins, whatever the environment says
  request.extra_plugin_paths = {AOM_PLUGIN_DIR};
  return request;
}

class BadConfig : public ::testing::TestWithParam<std::string> {};

TEST_P(BadConfig, ReportsExactlyTheExpectedProblems) {
  const std::vector<std::string> expected = expectedLines(GetParam());
  ASSERT_FALSE(expected.empty()) << GetParam() << " has no '# expect:' line";
  const fs::path previous = fs::current_path();
  fs::current_path(AOM_SOURCE_DIR);  // messages name the file as given: relative to the source folder
  core::PluginRegistry registry;
  core::Problems problems;
  core::resolveConfig(requestFor(std::string(kCorpus) + "/" + GetParam()), registry, problems);
  fs::current_path(previous);
  EXPECT_EQ(problems.formatted(), expected);
}

TEST_P(BadConfig, AomValidateExitsTwoAndPrintsEveryExpectedLine) {
  const auto result = test::runAom("validate " + std::string(kCorpus) + "/" + GetParam());
  EXPECT_EQ(result.exit_code, 2) << result.err;
  for (const auto& line : expectedLines(GetParam())) EXPECT_NE(result.err.find(line + "\n"), std::string::npos) << line;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadConfig, ::testing::ValuesIn(corpusFiles("tests/configs/bad")),
                         [](const auto& info) { return fs::path(info.param).stem().string(); });

TEST(BadConfigCorpus, HasAtLeastTwentyFiveCases) { EXPECT_GE(corpusFiles("tests/configs/bad").size(), 25u); }

class GoodConfig : public ::testing::TestWithParam<std::string> {};

TEST_P(GoodConfig, ValidatesWithExitZero) {
  const auto result = test::runAom("validate tests/configs/good/" + GetParam());
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find(": valid ("), std::string::npos) << result.out;
}

INSTANTIATE_TEST_SUITE_P(Corpus, GoodConfig, ::testing::ValuesIn(corpusFiles("tests/configs/good")),
                         [](const auto& info) { return fs::path(info.param).stem().string(); });

// Every shipped config (configs/*.yaml: the default, its variants, one per object) validates.
class ShippedConfig : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedConfig, ValidatesWithExitZero) {
  const auto result = test::runAom("validate configs/" + GetParam());
  // A config whose files live in ../shared/data (a robot model) cannot validate without it.
  const fs::path shared = test::sharedDataFolder();
  if (result.exit_code != 0 && !fs::is_directory(shared) && (result.err.find("shared/data") != std::string::npos || result.err.find(shared.string()) != std::string::npos))
    GTEST_SKIP() << "../shared/data absent (" << shared.string() << "), which configs/" << GetParam()
                 << " needs: set AOM_SHARED_DATA to run this test (" << result.err << ")";
  EXPECT_EQ(result.exit_code, 0) << result.err;
}

INSTANTIATE_TEST_SUITE_P(Configs, ShippedConfig, ::testing::ValuesIn(corpusFiles("configs")),
                         [](const auto& info) { return fs::path(info.param).stem().string(); });

// An object config (one that names world.object, besides the default job)
// describes the world only: the object, its mass, friction and start pose.
// What depends on the object is derived at run time, never set per object.
class ObjectConfig : public ::testing::TestWithParam<std::string> {};

YAML::Node shippedConfig(const std::string& name) {
  return YAML::LoadFile((fs::path(AOM_SOURCE_DIR) / "configs" / name).string());
}

/// configs/*.yaml that name world.object, besides the default job.
std::vector<std::string> objectConfigs() {
  std::vector<std::string> names;
  for (const std::string& name : corpusFiles("configs")) {
    const YAML::Node config = shippedConfig(name);
    if (name != "default.yaml" && config["world"] && config["world"]["object"]) names.push_back(name);
  }
  return names;
}

TEST(ObjectConfigs, AreFound) { EXPECT_GE(objectConfigs().size(), 6u); }

TEST_P(ObjectConfig, DescribesTheWorldOnly) {
  const YAML::Node config = shippedConfig(GetParam());
  for (const auto& entry : config) {
    const std::string key = entry.first.as<std::string>();
    EXPECT_TRUE(key == "extends" || key == "run" || key == "world" || key == "seed")
        << GetParam() << " sets '" << key << "': an object config holds no algorithm setting";
  }
  for (const auto& entry : config["world"]) {
    const std::string key = entry.first.as<std::string>();
    EXPECT_TRUE(key == "object" || key == "mass" || key == "object_friction" || key == "table_friction" ||
                key == "object_start")
        << GetParam() << " sets world." << key << ": an object config describes only the object and its start";
  }
}

INSTANTIATE_TEST_SUITE_P(Configs, ObjectConfig, ::testing::ValuesIn(objectConfigs()),
                         [](const auto& info) { return fs::path(info.param).stem().string(); });

TEST(DefaultConfig, ValidatesAndFillsEveryDefault) {
  const auto result = test::runAom("validate configs/default.yaml");
  EXPECT_EQ(result.exit_code, 0) << result.err;
  core::PluginRegistry registry;
  core::Problems problems;
  const auto config = core::resolveConfig(requestFor(std::string(AOM_SOURCE_DIR) + "/configs/default.yaml"), registry, problems);
  ASSERT_TRUE(problems.empty());
  const auto* camera = config.find("camera");
  ASSERT_NE(camera, nullptr);
  EXPECT_EQ(camera->params.integer("width"), 640);      // schema default
  EXPECT_EQ(camera->params.real("fx"), 525.0);          // schema default
  EXPECT_EQ(camera->params.text("world"), "world");     // from the file
  EXPECT_EQ(config.seed, 7u);
  // The world is constructed before the camera that refers to it.
  const auto position = [&](const std::string& id) {
    return std::find_if(config.instances.begin(), config.instances.end(), [&](const auto& i) { return i.id == id; }) -
           config.instances.begin();
  };
  EXPECT_LT(position("world"), position("camera"));
}

}  // namespace
