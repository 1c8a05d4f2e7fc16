#pragma once
// The statistics of a sweep: mean, standard deviation, percentile bootstrap
// confidence intervals with a fixed seed, and the Wilcoxon signed-rank test
// for paired differences. Everything is deterministic: the same values and
// seed give the same interval on every machine (mt19937_64 is specified by
// the standard; the index draw below does not use the implementation-defined
// std::uniform_int_distribution).
#include <cstdint>
#include <string>
#include <vector>

namespace aom::sweep {

double mean(const std::vector<double>& values);
/// Sample standard deviation (n - 1 in the denominator); NaN for fewer than 2 values.
double standardDeviation(const std::vector<double>& values);
double median(std::vector<double> values);
/// Quantile with linear interpolation between order statistics (R's type 7), q in [0, 1].
double quantile(std::vector<double> values, double q);

struct Interval {
  double low = 0;
  double high = 0;
};

struct BootstrapSettings {
  int samples = 10000;      ///< resamples
  std::uint64_t seed = 1;   ///< fixed: reruns give the same interval
  double level = 0.95;
};

/// Percentile bootstrap interval of the mean. A constant sample gives that
/// constant; one value gives [value, value]; no values gives NaN bounds.
Interval bootstrapMeanInterval(const std::vector<double>& values, const BootstrapSettings& settings);

/// A seed for one table row from the sweep's seed and the row's name, so that
/// each row's interval depends on neither the row order nor the other rows.
std::uint64_t rowSeed(std::uint64_t base, const std::string& row_name);

struct WilcoxonResult {
  std::size_t n_nonzero = 0;  ///< pairs left after dropping zero differences
  double w_plus = 0;          ///< sum of the (mid)ranks of the positive differences
  double p_value = 1;         ///< two-sided
  bool exact = true;          ///< exact null distribution (else normal approximation)
};

/// Two-sided Wilcoxon signed-rank test of the differences against zero.
/// Zero differences are dropped (Wilcoxon's convention, R's and SciPy's
/// default); ties get mid-ranks. Up to `exact_limit` non-zero differences the
/// p-value comes from the exact permutation distribution of W+ (all 2^n sign
/// assignments, counted by dynamic programming, exact with ties too); above
/// it, the normal approximation with tie and continuity corrections.
WilcoxonResult wilcoxonSignedRank(const std::vector<double>& differences, std::size_t exact_limit = 200);

}  // namespace aom::sweep
