#pragma once
// The registration quality figures of the method's Fig. 6, for any cloud:
// per point, the mean distance to its K nearest neighbours and the number of
// neighbours within a radius; histograms before and after loop optimisation,
// as CSV and as an SVG picture.
#include <string>
#include <vector>

#include <aom/types.hpp>

namespace aom::perception {

struct QualityFigures {
  std::vector<double> mean_knn_distance;  ///< per queried point, metres
  std::vector<int> neighbours_within;     ///< per queried point, excluding itself
  int k = 100;
  double radius = 0.003;
};

/// K-nearest mean distance and neighbours within `radius` of every
/// `query_stride`-th point of `cloud`, its neighbours sought among all of
/// `cloud` (a stride samples the same distribution with fewer searches).
/// `threads` bounds the threads the searches use (0: every core).
QualityFigures computeQuality(const PointCloud& cloud, int k = 100, double radius = 0.003,
                              std::size_t query_stride = 1, std::size_t threads = 0);

struct Histogram {
  double lo = 0.0, hi = 1.0;
  std::vector<std::size_t> counts;
  double binWidth() const { return (hi - lo) / double(counts.size()); }
  /// Mean of the values as binned (bin centres weighted by counts).
  double mean() const;
};

/// Values outside [lo, hi) go to the first or last bin.
Histogram histogram(const std::vector<double>& values, double lo, double hi, int bins);

/// One row per bin: bin_start, bin_end, before, after.
void writeHistogramCsv(const std::string& path, const Histogram& before, const Histogram& after);

/// Both histograms as bars in one picture with axes and a legend.
void writeHistogramSvg(const std::string& path, const Histogram& before, const Histogram& after, const std::string& title,
                       const std::string& x_label);

}  // namespace aom::perception
