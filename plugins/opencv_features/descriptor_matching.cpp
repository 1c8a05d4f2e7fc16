#include "descriptor_matching.hpp"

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

cv::Ptr<cv::DescriptorMatcher> makeMatcher(int descriptor_type, const MatchingOptions& options) {
  if (descriptor_type == CV_32F)
    return cv::makePtr<cv::FlannBasedMatcher>(cv::makePtr<cv::flann::KDTreeIndexParams>(4),
                                              cv::makePtr<cv::flann::SearchParams>(options.flann_checks));
  if (descriptor_type == CV_8U) return cv::BFMatcher::create(cv::NORM_HAMMING);
  throw Error("descriptor matching: descriptor type " + std::to_string(descriptor_type) +
              " is neither float (CV_32F, FLANN) nor binary (CV_8U, Hamming); use a detector with one of those");
}

std::vector<std::vector<cv::DMatch>> nearest(const cv::Mat& query, const cv::Mat& train, int k,
                                             const MatchingOptions& options) {
  std::vector<std::vector<cv::DMatch>> result;
  const SeededOpenCvRng seeded(options.seed);
  makeMatcher(query.type(), options)->knnMatch(query, train, result, k);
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
