#pragma once
// Kind "features": keypoints and matches between two frames inside the object
// masks, lifted to 3-D with depth, and a robust rigid fit: the initial guess
// for registration.
#include <utility>
#include <vector>

#include "kind_checks.hpp"
#include "plugin.hpp"
#include "types.hpp"

namespace aom {

struct InitialGuess {
  /// Maps table-frame points of the current frame's object onto the previous
  /// frame's object (the object's motion between the frames, inverted).
  Pose3 T_previous_current = Pose3::Identity();
  int keypoints_previous = 0;
  int keypoints_current = 0;
  int matches = 0;
  int inliers = 0;
  /// True when too few inliers were found and the guess is identity.
  bool fallback = true;
  /// Inlier 3-D pairs (previous, current), table frame.
  std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> inlier_pairs;
};

class Features : public Plugin {
 public:
  static constexpr const char* kKind = "features";
  const char* kind() const final { return kKind; }

  InitialGuess estimate(const RgbdFrame& previous, const ImageMask& previous_mask, const RgbdFrame& current,
                        const ImageMask& current_mask) {
    detail::checkFrame(previous, context(), false);
    detail::checkFrame(current, context(), false);
    InitialGuess guess =
        timed("estimate", [&] { return doEstimate(previous, previous_mask, current, current_mask); });
    detail::requireResult(isRigid(guess.T_previous_current, 1e-4), context(), "T_previous_current is not rigid");
    detail::requireResult(!guess.fallback || guess.T_previous_current.isApprox(Pose3::Identity()), context(),
                          "a fallback guess must be identity");
    return guess;
  }

 protected:
  virtual InitialGuess doEstimate(const RgbdFrame& previous, const ImageMask& previous_mask,
                                  const RgbdFrame& current, const ImageMask& current_mask) = 0;
};

namespace kinds { using features = Features; }

}  // namespace aom
