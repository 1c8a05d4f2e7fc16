#pragma once
// The camera's verdicts on the arm's actions. An arm reports only what its own
// sensors felt (contact, grip, reach); whether a push turned the object on
// its support, and which side a support change put down, is decided here
// from the frames captured after the action, never from ground truth.
#include <string>

#include <aom/registration.hpp>
#include <aom/segmenter.hpp>
#include <aom/types.hpp>

#include "aom/pipeline/pipeline.hpp"

namespace aom::pipeline::checks {

/// The 98th height percentile of the segmented points: the object's top,
/// robust to the few depth-edge points that stand above it.
double topHeight(const PointCloud& object_W);

/// The highest of the points bar the top 0.2 % (stray depth-edge points).
double highestPoint(const PointCloud& cloud);

/// After a push: the arm's report, then the change of the object's top (the
/// height check needs no registration), then the registered motion's tilt of
/// the table normal. `registered`: the step's registration is trusted.
ActionVerdict judgePush(const Settings& settings, const PushAction& push, const ActionResult& arm,
                        const Segmentation& before, const Segmentation& after, const RegistrationResult& registration,
                        bool registered);

/// The OBB side whose normal points most nearly down after `motion_W`.
ObbSide sideDown(const Obb& obb, const Pose3& motion_W);

/// After a support change the arm reports as done: what the camera makes of
/// the first view.
struct Stance {
  bool recognised = false;    ///< the view registers to the model
  bool as_intended = false;   ///< ... by ICP from the arm's intended motion
  Pose3 motion_W = Pose3::Identity();  ///< the object's motion by the change, as registered
  ObbSide down = ObbSide::NegZ;        ///< the side the camera sees down
  ActionVerdict verdict;
};

/// The share of the model's points (in the table frame by `T_W_M`) that
/// `frame` sees through: they project onto a pixel whose depth lies more than
/// `margin` behind them. The model cannot be where the camera sees empty space.
double freeSpaceConflict(const PointCloud& model_M, const Pose3& T_W_M, const RgbdFrame& frame, double margin = 0.01);

/// Registers `view` (the first frame after the change, segmented) to
/// `model_M` with the model at `T_W_M_before` moved by the arm's intended
/// motion (ICP, then the inter-loop global fallback), keeping only poses that
/// rest the model on the table and fill no space the camera sees through,
/// and names the side down.
Stance recogniseStance(const Settings& settings, Registration& registration, const PointCloud& model_M,
                       const Pose3& T_W_M_before, const Obb& obb_before, const SupportTask& task,
                       const ActionResult& arm, const RgbdFrame& frame, const PointCloud& view_W);

}  // namespace aom::pipeline::checks
