#include "aom/sweep/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace aom::sweep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Index in [0, n) from one 64-bit draw: the same on every standard library,
/// unlike std::uniform_int_distribution. The modulo bias is below n / 2^64.
std::size_t drawIndex(std::mt19937_64& rng, std::size_t n) { return static_cast<std::size_t>(rng() % n); }

bool allEqual(const std::vector<double>& values) {
  return std::adjacent_find(values.begin(), values.end(), std::not_equal_to<>()) == values.end();
}

/// Doubled mid-ranks of |d| (integers: a tie over ranks i..j gets i + j).
std::vector<long> doubledMidRanks(const std::vector<double>& magnitudes, double& tie_correction) {
  std::vector<std::size_t> order(magnitudes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return magnitudes[a] < magnitudes[b]; });
  std::vector<long> ranks(magnitudes.size());
  tie_correction = 0;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && magnitudes[order[j + 1]] == magnitudes[order[i]]) ++j;
    const double t = double(j - i + 1);
    tie_correction += t * t * t - t;
    for (std::size_t k = i; k <= j; ++k) ranks[order[k]] = long(i + 1) + long(j + 1);
    i = j + 1;
  }
  return ranks;
}

/// P(T = t) for T = sum of the doubled ranks that get a plus sign, each sign
/// +/- with probability 1/2 independently (the null hypothesis).
std::vector<double> exactNullDistribution(const std::vector<long>& doubled_ranks) {
  const long total = std::accumulate(doubled_ranks.begin(), doubled_ranks.end(), 0L);
  std::vector<double> p(std::size_t(total) + 1, 0.0);
  p[0] = 1.0;
  long reach = 0;
  for (const long r : doubled_ranks) {
    reach += r;
    for (long t = reach; t >= 0; --t) p[std::size_t(t)] = 0.5 * (p[std::size_t(t)] + (t >= r ? p[std::size_t(t - r)] : 0.0));
  }
  return p;
}

}  // namespace

double mean(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  return std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
}

double standardDeviation(const std::vector<double>& values) {
  if (values.size() < 2) return kNaN;
  const double m = mean(values);
  double sum = 0;
  for (const double v : values) sum += (v - m) * (v - m);
  return std::sqrt(sum / double(values.size() - 1));
}

double median(std::vector<double> values) { return quantile(std::move(values), 0.5); }

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double h = (double(values.size()) - 1) * std::clamp(q, 0.0, 1.0);
  const auto below = static_cast<std::size_t>(std::floor(h));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (h - double(below)) * (values[above] - values[below]);
}

Interval bootstrapMeanInterval(const std::vector<double>& values, const BootstrapSettings& settings) {
  if (values.empty()) return {kNaN, kNaN};
  // Every resample of a constant sample has that mean; summing n copies and
  // dividing would round it by an ulp, so it is answered exactly.
  if (allEqual(values)) return {values.front(), values.front()};
  std::mt19937_64 rng(settings.seed);
  std::vector<double> means(std::size_t(std::max(1, settings.samples)));
  for (double& m : means) {
    double sum = 0;
    for (std::size_t i = 0; i < values.size(); ++i) sum += values[drawIndex(rng, values.size())];
    m = sum / double(values.size());
  }
  const double tail = (1.0 - settings.level) / 2;
  std::sort(means.begin(), means.end());
  return {quantile(means, tail), quantile(means, 1.0 - tail)};
}

std::uint64_t rowSeed(std::uint64_t base, const std::string& row_name) {
  std::uint64_t hash = 14695981039346656037ull ^ base;  // FNV-1a, fixed across platforms
  for (const unsigned char c : row_name) hash = (hash ^ c) * 1099511628211ull;
  return hash;
}

WilcoxonResult wilcoxonSignedRank(const std::vector<double>& differences, std::size_t exact_limit) {
  WilcoxonResult result;
  std::vector<double> magnitudes;
  std::vector<bool> positive;
  for (const double d : differences)
    if (d != 0 && !std::isnan(d)) {
      magnitudes.push_back(std::abs(d));
      positive.push_back(d > 0);
    }
  result.n_nonzero = magnitudes.size();
  if (magnitudes.empty()) return result;  // nothing differs: p = 1
  double tie_correction = 0;
  const std::vector<long> ranks = doubledMidRanks(magnitudes, tie_correction);
  long t_plus = 0;
  for (std::size_t i = 0; i < ranks.size(); ++i)
    if (positive[i]) t_plus += ranks[i];
  result.w_plus = double(t_plus) / 2;

  const double n = double(magnitudes.size());
  if (magnitudes.size() <= exact_limit) {
    const std::vector<double> p = exactNullDistribution(ranks);
    double lower = 0, upper = 0;
    for (std::size_t t = 0; t < p.size(); ++t) {
      if (long(t) <= t_plus) lower += p[t];
      if (long(t) >= t_plus) upper += p[t];
    }
    result.p_value = std::min(1.0, 2 * std::min(lower, upper));
    return result;
  }
  result.exact = false;
  const double mu = n * (n + 1) / 4;
  const double variance = n * (n + 1) * (2 * n + 1) / 24 - tie_correction / 48;
  const double z = std::max(0.0, std::abs(result.w_plus - mu) - 0.5) / std::sqrt(variance);
  result.p_value = std::min(1.0, std::erfc(z / std::sqrt(2.0)));
  return result;
}

}  // namespace aom::sweep
