#include <gtest/gtest.h>

#include "aom/core/diagnostics.hpp"

using namespace aom::core;

TEST(DidYouMean, SuggestsTheClosestPlausibleCandidate) {
  const std::vector<std::string> keys{"max_iterations", "max_distance", "use_color"};
  EXPECT_EQ(closestMatch("max_iteratoins", keys), "max_iterations");  // transposition
  EXPECT_EQ(closestMatch("max_distanc", keys), "max_distance");       // deletion
  EXPECT_EQ(closestMatch("use_colour", keys), "use_color");           // insertion
  EXPECT_EQ(closestMatch("completely_different", keys), "");
  EXPECT_EQ(didYouMean("seeed", {"seed", "run"}), "; did you mean 'seed'?");
  EXPECT_EQ(didYouMean("zzz", {"seed", "run"}), "");
}

TEST(Problems, AreFormattedAsFileLineKeyMessageAndSortedByPosition) {
  Problems problems;
  problems.add({"b.yaml", 3}, "camera.width", "too small");
  problems.add({"a.yaml", 9}, "", "syntax");
  problems.add({"b.yaml", 1}, "seed", "negative");
  problems.add({"--set x=1", 0}, "x", "unknown");
  const auto lines = problems.formatted();
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "--set x=1: x: unknown");
  EXPECT_EQ(lines[1], "a.yaml:9: syntax");
  EXPECT_EQ(lines[2], "b.yaml:1: seed: negative");
  EXPECT_EQ(lines[3], "b.yaml:3: camera.width: too small");
  EXPECT_TRUE(problems.has({"b.yaml", 3}, "camera.width"));
  EXPECT_FALSE(problems.has({"b.yaml", 4}, "camera.width"));
}

TEST(Articles, FollowTheFirstLetter) {
  EXPECT_EQ(withArticle("arm"), "an arm");
  EXPECT_EQ(withArticle("camera"), "a camera");
}
