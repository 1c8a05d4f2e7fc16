#pragma once
// Number and line formatting shared by the recording's formats (inside
// sdk/support/recording only): one spelling of numbers, stamps and "FILE:LINE: "
// so that every file writes and every reader reports them alike.
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <aom/errors.hpp>
#include <aom/types.hpp>

namespace aom::recording {

inline std::string number(double value, int precision = 12) {
  std::ostringstream out;
  out << std::setprecision(precision) << value;
  return out.str();
}

inline std::string stampText(double stamp) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6f", stamp);
  return text;
}

inline std::string at(const std::string& file, int line) { return file + ":" + std::to_string(line) + ": "; }

/// Rotation close to orthonormal (hand-edited files carry few digits) made exact.
inline bool nearlyRigid(const Eigen::Matrix4d& m, double tolerance, Pose3& pose, std::string& problem) {
  if (!m.allFinite()) {
    problem = "has entries that are not finite numbers";
    return false;
  }
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    problem = "last row must be 0 0 0 1";
    return false;
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > tolerance || R.determinant() < 0) {
    problem = "rotation part is not a rotation (max |R^T R - I| = " + number(off, 3) + ", det " +
              number(R.determinant(), 4) + "); write a rigid transform";
    return false;
  }
  pose = Pose3::Identity();
  pose.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  pose.translation() = m.topRightCorner<3, 1>();
  return true;
}

inline std::vector<double> rowMajor(const Pose3& pose) {
  std::vector<double> values;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) values.push_back(pose.matrix()(r, c));
  return values;
}

inline Pose3 fromRowMajor(const std::vector<double>& v) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[std::size_t(4 * r + c)];
  Pose3 pose;
  pose.matrix() = m;
  return pose;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace aom::recording
