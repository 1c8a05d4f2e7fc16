#pragma once
// Kind "registration": pairwise rigid alignment of a source cloud onto a
// target cloud from an initial guess.
#include <vector>

#include "kind_checks.hpp"
#include "plugin.hpp"
#include "types.hpp"

namespace aom {

/// A matched point pair of the final iteration (a "virtual mate").
struct Correspondence {
  std::int32_t source = 0;
  std::int32_t target = 0;
  float weight = 1.0f;
};

struct RegistrationResult {
  Pose3 T_target_source = Pose3::Identity();  ///< maps source points onto the target
  double fitness = 0.0;      ///< fraction of source points with a correspondence, [0, 1]
  double inlier_rmse = 0.0;  ///< metres, over the correspondences
  bool converged = false;
  int iterations = 0;
  /// 6x6 information matrix of the pose (rotation first, then translation).
  Matrix6d information = Matrix6d::Zero();
  std::vector<Correspondence> correspondences;
};

class Registration : public Plugin {
 public:
  static constexpr const char* kKind = "registration";
  const char* kind() const final { return kKind; }

  RegistrationResult align(const PointCloud& source, const PointCloud& target, const Pose3& guess) {
    detail::checkCloud(source, context(), "source");
    detail::checkCloud(target, context(), "target");
    detail::requireInput(!source.empty() && !target.empty(), context(), "source and target must not be empty");
    detail::requireInput(isRigid(guess, 1e-4), context(), "the initial guess must be a rigid transform");
    RegistrationResult result = timed("align", [&] { return doAlign(source, target, guess); });
    detail::requireResult(isRigid(result.T_target_source, 1e-4), context(), "T_target_source is not rigid");
    detail::requireResult(result.fitness >= 0.0 && result.fitness <= 1.0, context(),
                          "fitness must be in [0, 1]; got " + std::to_string(result.fitness));
    detail::requireResult(result.information.allFinite() &&
                              (result.information - result.information.transpose()).cwiseAbs().maxCoeff() <=
                                  1e-6 * (1.0 + result.information.cwiseAbs().maxCoeff()),
                          context(), "the information matrix must be finite and symmetric");
    for (const auto& c : result.correspondences)
      detail::requireResult(c.source >= 0 && std::size_t(c.source) < source.size() && c.target >= 0 &&
                                std::size_t(c.target) < target.size(),
                            context(), "a correspondence indexes outside the clouds");
    return result;
  }

 protected:
  virtual RegistrationResult doAlign(const PointCloud& source, const PointCloud& target, const Pose3& guess) = 0;
};

namespace kinds { using registration = Registration; }

}  // namespace aom
