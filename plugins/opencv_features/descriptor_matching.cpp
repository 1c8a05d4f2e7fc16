#include "descriptor_matching.hpp"

#include <cmath>
#include <string>

#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>

#include <aom/errors.hpp>

namespace aom::opencv_features {

namespace {

/// OpenCV's FLANN builds its randomised kd-trees from cv::theRNG(), the
/// calling thread's generator. This guard seeds it for one build and puts the
/// caller's state back afterwards, so matching is reproducible and nobody
/// else's random stream changes.
class SeededOpenCvRng {
 public:
  explicit SeededOpenCvRng(std::uint64_t seed) : saved_(cv::theRNG()) { cv::theRNG() = cv::RNG(seed); }
  ~SeededOpenCvRng() { cv::theRNG() = saved_; }
  SeededOpenCvRng(const SeededOpenCvRng&) = delete;
  SeededOpenCvRng& operator=(const SeededOpenCvRng&) = delete;

 private:
  cv::RNG saved_;
};

/// Float descriptors: FLANN's randomised kd-trees, built once on `train`, then
/// searched for the query rows in parallel (cv::parallel_for_). Each query's
/// search only reads the trees, so the result is the one cv::FlannBasedMatcher
/// gives (same trees, same checks), whatever the split: on the milk box frames
/// (about 4.5 k ASIFT keypoints each) matching on one thread takes about as
/// long as detection.
std::vector<std::vector<cv::DMatch>> flannNearest(const cv::Mat& query, const cv::Mat& train, int k,
                                                  const MatchingOptions& options) {
  cv::flann::Index index;
  {
    const SeededOpenCvRng seeded(options.seed);
    index.build(train, cv::flann::KDTreeIndexParams(4));
  }
  const cv::flann::SearchParams search(options.flann_checks);
  std::vector<std::vector<cv::DMatch>> result(std::size_t(query.rows));
  cv::parallel_for_(cv::Range(0, query.rows), [&](const cv::Range& rows) {
    cv::Mat indices, squared;
    index.knnSearch(query.rowRange(rows.start, rows.end), indices, squared, k, search);
    for (int r = 0; r < indices.rows; ++r) {
      std::vector<cv::DMatch>& matches = result[std::size_t(rows.start + r)];
      for (int j = 0; j < k; ++j)
        if (const int i = indices.at<int>(r, j); i >= 0)
          matches.emplace_back(rows.start + r, i, 0, std::sqrt(squared.at<float>(r, j)));
    }
  });
  return result;
}

std::vector<std::vector<cv::DMatch>> nearest(const cv::Mat& query, const cv::Mat& train, int k,
                                             const MatchingOptions& options) {
  if (query.type() == CV_32F) return flannNearest(query, train, k, options);
  if (query.type() != CV_8U)
    throw Error("descriptor matching: descriptor type " + std::to_string(query.type()) +
                " is neither float (CV_32F, FLANN) nor binary (CV_8U, Hamming); use a detector with one of those");
  std::vector<std::vector<cv::DMatch>> result;
  cv::BFMatcher::create(cv::NORM_HAMMING)->knnMatch(query, train, result, k);
  return result;
}

/// For each train row, the query row it is closest to (-1 if none).
std::vector<int> bestQueryOfEachTrain(const cv::Mat& query, const cv::Mat& train, const MatchingOptions& options) {
  std::vector<int> best(std::size_t(train.rows), -1);
  // The reverse search: here queryIdx indexes `train` and trainIdx `query`.
  for (const auto& candidates : nearest(train, query, 1, options))
    if (!candidates.empty()) best[std::size_t(candidates[0].queryIdx)] = candidates[0].trainIdx;
  return best;
}

}  // namespace

std::vector<cv::DMatch> matchDescriptors(const cv::Mat& query, const cv::Mat& train, const MatchingOptions& options) {
  std::vector<cv::DMatch> kept;
  // The ratio test needs a second neighbour on the train side.
  if (query.rows < 1 || train.rows < 2) return kept;
  if (query.type() != train.type())
    throw Error("descriptor matching: the two frames' descriptors have different types (" +
                std::to_string(query.type()) + ", " + std::to_string(train.type()) +
                "); describe both frames with the same detector");
  const std::vector<int> reverse =
      options.cross_check ? bestQueryOfEachTrain(query, train, options) : std::vector<int>();
  for (const auto& candidates : nearest(query, train, 2, options)) {
    if (candidates.size() < 2 || !(candidates[0].distance < options.ratio * candidates[1].distance)) continue;
    const cv::DMatch& best = candidates[0];
    if (options.cross_check && reverse[std::size_t(best.trainIdx)] != best.queryIdx) continue;
    kept.push_back(best);
  }
  return kept;
}

}  // namespace aom::opencv_features
