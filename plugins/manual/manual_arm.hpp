#pragma once
// The manual arm's pure parts: answers, instructions in table-frame
// millimetres, and the motion a person makes for a support change. In a
// static library so that tests call them directly.
#include <string>

#include <aom/types.hpp>

namespace aom::manual {

struct Answer {
  enum class Kind { Ok, Skip, Failed, Empty, Unknown };
  Kind kind = Kind::Empty;
  std::string reason;  ///< the words after the answer ("failed it slipped" -> "it slipped")
};
/// ok | done | yes | y; skip | no | n | s; failed | fail | f [reason]; case-insensitive.
Answer parseAnswer(const std::string& line);

/// "(x, y, z) mm" with 0.1 mm.
std::string millimetres(const Eigen::Vector3d& p_W);
/// "(x, y, z)" of a unit vector, 3 decimals.
std::string direction(const Eigen::Vector3d& d);
std::string pushInstruction(const PushAction& push);
std::string supportChangeInstruction(const SupportChangeAction& action);

/// What a person does for S1S2: the least rotation that turns S2 to face the
/// table (half a turn about the closing axis when S2 faces up), about the box
/// centre, and the box put down where it stood (centre at half its new height).
Pose3 intendedSupportChange(const SupportChangeAction& action);

}  // namespace aom::manual
