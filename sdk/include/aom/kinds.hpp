#pragma once
// Every plugin kind's interface, for hosts and tests that handle them all.
#include "arm.hpp"
#include "camera.hpp"
#include "features.hpp"
#include "grasp_evaluator.hpp"
#include "loop_optimizer.hpp"
#include "mesher.hpp"
#include "push_planner.hpp"
#include "registration.hpp"
#include "segmenter.hpp"
#include "stability_checker.hpp"
#include "task_scorer.hpp"
#include "world.hpp"

namespace aom {
/// The kind names, in the order `aom plugins` lists them.
inline const char* const kAllKinds[] = {"world",          "camera",          "arm",
                                        "segmenter",      "features",        "registration",
                                        "loop_optimizer", "push_planner",    "grasp_evaluator",
                                        "stability_checker", "task_scorer",  "mesher"};
}  // namespace aom
