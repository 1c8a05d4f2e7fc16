// The sweep's statistics against values computed by hand: mean and sample
// standard deviation, type-7 quantiles, the bootstrap interval (a constant
// sample gives that constant; a large sample gives about mean +- 1.96 se),
// and Wilcoxon signed-rank p-values from the exact null distribution.
#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "aom/sweep/statistics.hpp"

namespace aom::sweep {
namespace {

TEST(SweepStatistics, MeanAndSampleStandardDeviation) {
  const std::vector<double> v{2, 4, 4, 4, 5, 5, 7, 9};
  EXPECT_DOUBLE_EQ(mean(v), 5.0);
  EXPECT_DOUBLE_EQ(standardDeviation(v), std::sqrt(32.0 / 7.0));  // sum of squares 32, n - 1 = 7
  EXPECT_TRUE(std::isnan(standardDeviation({3.0})));
  EXPECT_TRUE(std::isnan(mean({})));
}

TEST(SweepStatistics, QuantilesInterpolateLinearly) {
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.25), 1.75);  // h = 3 * 0.25 = 0.75 between 1 and 2
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(median({5, 1, 3}), 3.0);
  EXPECT_DOUBLE_EQ(median({1, 2, 3, 10}), 2.5);
}

TEST(SweepStatistics, BootstrapOfAConstantSampleIsThatConstant) {
  const Interval ci = bootstrapMeanInterval({0.1, 0.1, 0.1, 0.1, 0.1}, {});
  EXPECT_EQ(ci.low, 0.1);  // exactly, not within an ulp
  EXPECT_EQ(ci.high, 0.1);
  const Interval one = bootstrapMeanInterval({42.5}, {});
  EXPECT_EQ(one.low, 42.5);
  EXPECT_EQ(one.high, 42.5);
  EXPECT_TRUE(std::isnan(bootstrapMeanInterval({}, {}).low));
}

TEST(SweepStatistics, BootstrapIsReproducibleAndCoversAboutTwoStandardErrors) {
  std::vector<double> v(100);
  std::iota(v.begin(), v.end(), 1.0);  // mean 50.5, population sd 28.87, se 2.887
  BootstrapSettings settings;
  settings.seed = 7;
  const Interval a = bootstrapMeanInterval(v, settings);
  const Interval b = bootstrapMeanInterval(v, settings);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  EXPECT_LT(a.low, 50.5);
  EXPECT_GT(a.high, 50.5);
  const double half_width = (a.high - a.low) / 2;
  EXPECT_NEAR(half_width, 1.96 * 28.866 / 10, 0.4);  // Monte Carlo error of 10000 resamples is far smaller
  settings.seed = 8;
  const Interval c = bootstrapMeanInterval(v, settings);
  EXPECT_NE(a.low, c.low);  // another seed, another (similar) interval
  EXPECT_NEAR(a.low, c.low, 0.5);
}

TEST(SweepStatistics, RowSeedsDependOnTheRowNameOnly) {
  EXPECT_EQ(rowSeed(1, "summary/orb/all/fscore_3mm"), rowSeed(1, "summary/orb/all/fscore_3mm"));
  EXPECT_NE(rowSeed(1, "summary/orb/all/fscore_3mm"), rowSeed(1, "summary/asift/all/fscore_3mm"));
  EXPECT_NE(rowSeed(1, "x"), rowSeed(2, "x"));
}

TEST(SweepStatistics, WilcoxonAllPositiveIsTheSmallestExactP) {
  // n = 5, every sign +: W+ = 15 is reached by 1 of 32 sign assignments, two-sided 2/32.
  const WilcoxonResult r = wilcoxonSignedRank({1, 2, 3, 4, 5});
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.n_nonzero, 5u);
  EXPECT_DOUBLE_EQ(r.w_plus, 15);
  EXPECT_DOUBLE_EQ(r.p_value, 2.0 / 32);
  // The same with the signs flipped, and with zero differences, which are dropped.
  EXPECT_DOUBLE_EQ(wilcoxonSignedRank({-1, -2, -3, -4, -5}).p_value, 2.0 / 32);
  const WilcoxonResult zeros = wilcoxonSignedRank({0, 1, 0, 2, 3, 4, 5});
  EXPECT_EQ(zeros.n_nonzero, 5u);
  EXPECT_DOUBLE_EQ(zeros.p_value, 2.0 / 32);
}

TEST(SweepStatistics, WilcoxonMatchesTheExactTable) {
  // n = 6, one negative of rank 1: W- = 1; P(W- <= 1) = |{}, {1}| / 64.
  EXPECT_DOUBLE_EQ(wilcoxonSignedRank({-1, 2, 3, 4, 5, 6}).p_value, 4.0 / 64);
  // n = 10, negatives of ranks 1, 2, 5 (W- = 8, the 5 % critical value): 25 of 1024
  // subsets of 1..10 sum to 8 or less, so p = 50 / 1024.
  const WilcoxonResult r = wilcoxonSignedRank({-1, -2, 3, 4, -5, 6, 7, 8, 9, 10});
  EXPECT_DOUBLE_EQ(r.w_plus, 47);
  EXPECT_DOUBLE_EQ(r.p_value, 50.0 / 1024);
  // n = 20, all positive: 2 / 2^20.
  std::vector<double> twenty(20);
  std::iota(twenty.begin(), twenty.end(), 1.0);
  EXPECT_DOUBLE_EQ(wilcoxonSignedRank(twenty).p_value, 2.0 / 1048576);
}

TEST(SweepStatistics, WilcoxonWithTiesUsesMidRanksExactly) {
  // |d| = 1, 1, 2, 3: mid-ranks 1.5, 1.5, 3, 4; W+ = 1.5 + 3 + 4 = 8.5. Doubled ranks
  // {3, 3, 6, 8}: the 16 subset sums reaching 17 or more are 17, 17, 20, so p = 2 * 3/16.
  const WilcoxonResult r = wilcoxonSignedRank({1, -1, 2, 3});
  EXPECT_DOUBLE_EQ(r.w_plus, 8.5);
  EXPECT_DOUBLE_EQ(r.p_value, 0.375);
  // Perfectly balanced: W+ at the centre of its distribution, p = 1.
  EXPECT_DOUBLE_EQ(wilcoxonSignedRank({1, -1, 2, -2}).p_value, 1.0);
  EXPECT_DOUBLE_EQ(wilcoxonSignedRank({0, 0}).p_value, 1.0);
}

TEST(SweepStatistics, WilcoxonNormalApproximationAgreesWithTheExactTestForLargerSamples) {
  std::vector<double> d;
  for (int i = 1; i <= 40; ++i) d.push_back((i % 3 == 0 ? -1.0 : 1.0) * (i + 0.5 * (i % 7)));
  const WilcoxonResult exact = wilcoxonSignedRank(d);
  const WilcoxonResult normal = wilcoxonSignedRank(d, 0);
  EXPECT_TRUE(exact.exact);
  EXPECT_FALSE(normal.exact);
  EXPECT_NEAR(normal.p_value, exact.p_value, 0.005) << exact.p_value;
}

}  // namespace
}  // namespace aom::sweep
