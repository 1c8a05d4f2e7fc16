#include <gtest/gtest.h>

#include "aom/core/param_check.hpp"
#include "aom/core/plugin_registry.hpp"

using namespace aom;
using namespace aom::core;

namespace {
ConfigNode parse(const std::string& yaml) {
  Problems problems;
  const ConfigNode root = loadConfigText("v: " + yaml + "\n", "t", problems);
  return *root.find("v");
}
}  // namespace

TEST(ParamCheck, TypesScalarsStrictly) {
  ParamSchema schema;
  const ParamSpec& count = schema.integer("count", 1, "", "n");
  const ParamSpec& ratio = schema.real("ratio", 0.5, "", "r");
  const ParamSpec& on = schema.flag("on", true, "b");
  std::string error;
  EXPECT_EQ(std::get<std::int64_t>(*toParamValue(count, parse("42"), error)), 42);
  EXPECT_FALSE(toParamValue(count, parse("4.2"), error));
  EXPECT_EQ(error, "expected an integer, got '4.2'");
  EXPECT_DOUBLE_EQ(std::get<double>(*toParamValue(ratio, parse("3"), error)), 3.0);  // ints are reals
  EXPECT_FALSE(toParamValue(ratio, parse("nan"), error));
  EXPECT_FALSE(toParamValue(on, parse("yes"), error));
  EXPECT_TRUE(std::get<bool>(*toParamValue(on, parse("true"), error)));
  EXPECT_FALSE(toParamValue(count, parse("[1]"), error));
  EXPECT_EQ(error, "expected an integer, got a list");
}

TEST(ParamCheck, ChecksRangesChoicesAndLengths) {
  ParamSchema schema;
  const ParamSpec& width = schema.integer("width", 640, "px", "w").range(16, 4096);
  const ParamSpec& noise = schema.choice("noise", "none", {"none", "kinect_v1"}, "n");
  const ParamSpec& size = schema.reals("size", {1, 1, 1}, "m", "s").atLeast(0).elements(3);
  EXPECT_EQ(checkValueRules(width, std::int64_t(640)), "");
  EXPECT_EQ(checkValueRules(width, std::int64_t(8)), "8 is out of range [16, 4096] px");
  EXPECT_EQ(checkValueRules(noise, std::string("kinect_v2")),
            "'kinect_v2' is not one of: none, kinect_v1; did you mean 'kinect_v1'?");
  EXPECT_EQ(checkValueRules(size, std::vector<double>{1, 2}), "expected 3 elements, got 2");
  EXPECT_EQ(checkValueRules(size, std::vector<double>{1, -2, 3}), "element 1: -2 is out of range >= 0 m");
  EXPECT_EQ(describeRule(size), ">= 0 m, 3 elements");
}

TEST(SchemaProblems, CatchPluginAuthorsMistakes) {
  ParamSchema ok;
  ok.real("ratio", 0.5, "", "r").range(0, 1);
  ok.path("file", "", "an optional file").mustExist();
  EXPECT_TRUE(schemaProblems(ok).empty());

  ParamSchema bad;
  bad.real("ratio", 2.0, "", "r").range(0, 1);
  bad.integer("ratio", 1, "", "again");
  bad.real("Upper", 0.0, "", "case");
  bad.real("empty", 0.5, "", "range").range(1, 0);
  bad.choice("mode", "c", {"a", "b"}, "default not a choice");
  const auto problems = schemaProblems(bad);
  ASSERT_EQ(problems.size(), 5u);
  EXPECT_EQ(problems[0], "default of 'ratio' breaks its own rule: 2 is out of range [0, 1]");
  EXPECT_EQ(problems[1], "key 'ratio' is declared twice");
  EXPECT_EQ(problems[2], "key 'Upper' must be lower_snake_case");
  EXPECT_EQ(problems[3], "key 'empty' has an empty range");
  EXPECT_EQ(problems[4], "default of 'mode' breaks its own rule: 'c' is not one of: a, b");
}
