// The manual arm's words and motions, pure functions (manual_arm.hpp).
#include <cmath>
#include <cstdio>
#include <sstream>

#include "manual_arm.hpp"

namespace aom::manual {

std::string millimetres(const Eigen::Vector3d& p_W) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.1f, %.1f, %.1f) mm", p_W.x() * 1e3, p_W.y() * 1e3, p_W.z() * 1e3);
  return text;
}

std::string direction(const Eigen::Vector3d& d) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", d.x() + 0.0, d.y() + 0.0, d.z() + 0.0);
  return text;
}

Answer parseAnswer(const std::string& line) {
  std::istringstream words(line);
  std::string word;
  words >> word;
  for (char& c : word) c = char(std::tolower(static_cast<unsigned char>(c)));
  std::string rest;
  std::getline(words, rest);
  const auto start = rest.find_first_not_of(" \t");
  rest = start == std::string::npos ? "" : rest.substr(start);
  while (!rest.empty() && (rest.back() == '\r' || rest.back() == ' ')) rest.pop_back();
  Answer answer;
  answer.reason = rest;
  if (word == "ok" || word == "done" || word == "yes" || word == "y") answer.kind = Answer::Kind::Ok;
  else if (word == "skip" || word == "no" || word == "n" || word == "s") answer.kind = Answer::Kind::Skip;
  else if (word == "failed" || word == "fail" || word == "f") answer.kind = Answer::Kind::Failed;
  else answer.kind = word.empty() ? Answer::Kind::Empty : Answer::Kind::Unknown;
  return answer;
}

std::string pushInstruction(const PushAction& push) {
  const double heading = std::atan2(push.direction_W.y(), push.direction_W.x()) * 180 / M_PI;
  char tail[160];
  std::snprintf(tail, sizeof tail, " (heading %.1f deg from +x towards +y) by %.1f mm, level with the table",
                heading + 0.0, push.distance * 1e3);
  return "push: put the pusher against the object at " + millimetres(push.contact_W) +
         " (table frame), then push along " + direction(push.direction_W) + tail;
}

std::string supportChangeInstruction(const SupportChangeAction& action) {
  const Obb& obb = action.obb;
  const Eigen::Matrix3d R = obb.T_W_B.linear();
  const Eigen::Vector3d c = obb.T_W_B.translation();
  const auto faceCentre = [&](ObbSide side) {
    const int axis = static_cast<int>(side) / 2;
    return Eigen::Vector3d(c + R * (sideNormal(side) * obb.extents[axis] / 2));
  };
  const double yaw = std::atan2(R(1, 0), R(0, 0)) * 180 / M_PI;
  char box[200];
  std::snprintf(box, sizeof box, "%.0f x %.0f x %.0f mm, yaw %.1f deg", obb.extents.x() * 1e3, obb.extents.y() * 1e3,
                obb.extents.z() * 1e3, yaw + 0.0);
  const ObbSide a = action.task.approach, s = action.task.support;
  if (action.task.tip)
    return "support change " + action.task.name() + ": the object's box is centred at " + millimetres(c) + ", " + box +
           "; push its " + toString(a) + " side (the face centred at " + millimetres(faceCentre(a)) + ", facing " +
           direction(R * sideNormal(a)) + ", green in the picture) near its top until the object tips over onto its " +
           toString(s) + " side (red in the picture)";
  return "support change " + action.task.name() + ": the object's box is centred at " + millimetres(c) + ", " + box +
         "; grasp it from its " + toString(a) + " side (the face centred at " + millimetres(faceCentre(a)) +
         ", facing " + direction(R * sideNormal(a)) + ", green in the picture), turn it over so that its " +
         toString(s) + " side (centred at " + millimetres(faceCentre(s)) + ", now facing " +
         direction(R * sideNormal(s)) + ", red in the picture) faces the table, and put it down where it stood";
}

Pose3 intendedSupportChange(const SupportChangeAction& action) {
  const Obb& obb = action.obb;
  const Eigen::Matrix3d R = obb.T_W_B.linear();
  const Eigen::Vector3d c = obb.T_W_B.translation();
  const Eigen::Vector3d down = R * sideNormal(action.task.support), target = -Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d turn;
  if (down.dot(target) < -0.999) {
    // The side faces up: half a turn about the closing axis, the narrower box axis across the
    // approach direction that lies in the table plane.
    const int approach_axis = static_cast<int>(action.task.approach) / 2;
    int best = -1;
    for (int axis = 0; axis < 3; ++axis) {
      if (axis == approach_axis || std::abs(R.col(axis).z()) > 0.5) continue;
      if (best < 0 || obb.extents[axis] < obb.extents[best]) best = axis;
    }
    const Eigen::Vector3d closing = best >= 0 ? Eigen::Vector3d(R.col(best)) : Eigen::Vector3d::UnitX();
    turn = Eigen::AngleAxisd(M_PI, closing.normalized()).toRotationMatrix();
  } else {
    turn = Eigen::Quaterniond::FromTwoVectors(down, target).toRotationMatrix();
  }
  const int support_axis = static_cast<int>(action.task.support) / 2;
  const Eigen::Vector3d placed(c.x(), c.y(), obb.extents[support_axis] / 2);
  Pose3 motion = Pose3::Identity();
  motion.linear() = turn;
  motion.translation() = placed - turn * c;
  return motion;
}

}  // namespace aom::manual
