// TUM lists (rgb.txt, depth.txt, associations.txt) and trajectories (groundtruth.txt).
#include "aom/recording/recording.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <tuple>

#include <aom/errors.hpp>

#include "format_text.hpp"

namespace aom::recording {

namespace {

/// Non-comment lines split into fields, with their line numbers.
std::vector<std::pair<int, std::vector<std::string>>> dataLines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read '" + path + "'");
  std::vector<std::pair<int, std::vector<std::string>>> lines;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    std::vector<std::string> items;
    for (std::string item; fields >> item;) items.push_back(item);
    lines.push_back({number, std::move(items)});
  }
  return lines;
}

double parseNumber(const std::string& text, const std::string& path, int line, const char* what) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value)) return value;
  } catch (const std::exception&) {
  }
  throw Error(at(path, line) + what + " '" + text + "' is not a number");
}

}  // namespace

std::vector<StampedFile> readFileList(const std::string& path) {
  std::vector<StampedFile> files;
  for (const auto& [line, fields] : dataLines(path)) {
    if (fields.size() != 2) throw Error(at(path, line) + "expected 'timestamp file'; got " + std::to_string(fields.size()) + " fields");
    files.push_back({parseNumber(fields[0], path, line, "timestamp"), fields[1]});
  }
  return files;
}

std::vector<FramePair> readAssociations(const std::string& path) {
  std::vector<FramePair> pairs;
  for (const auto& [line, fields] : dataLines(path)) {
    if (fields.size() != 4)
      throw Error(at(path, line) + "expected 'timestamp rgb_file timestamp depth_file'; got " +
                  std::to_string(fields.size()) + " fields");
    FramePair pair;
    pair.rgb = {parseNumber(fields[0], path, line, "timestamp"), fields[1]};
    pair.depth = {parseNumber(fields[2], path, line, "timestamp"), fields[3]};
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

std::vector<FramePair> associate(const std::vector<StampedFile>& rgb, const std::vector<StampedFile>& depth,
                                 double max_difference) {
  // associate.py: every pair within max_difference, closest first, each file once.
  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  std::vector<std::size_t> order(depth.size());
  for (std::size_t j = 0; j < depth.size(); ++j) order[j] = j;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth[a].stamp < depth[b].stamp; });
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    auto lo = std::lower_bound(order.begin(), order.end(), rgb[i].stamp - max_difference,
                               [&](std::size_t j, double t) { return depth[j].stamp < t; });
    for (auto it = lo; it != order.end() && depth[*it].stamp <= rgb[i].stamp + max_difference; ++it)
      candidates.emplace_back(std::abs(depth[*it].stamp - rgb[i].stamp), i, *it);
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<bool> rgb_used(rgb.size(), false), depth_used(depth.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  for (const auto& [difference, i, j] : candidates) {
    (void)difference;
    if (rgb_used[i] || depth_used[j]) continue;
    rgb_used[i] = depth_used[j] = true;
    matches.push_back({i, j});
  }
  std::sort(matches.begin(), matches.end());
  std::vector<FramePair> pairs;
  for (const auto& [i, j] : matches) pairs.push_back({rgb[i], depth[j]});
  return pairs;
}

std::vector<StampedPose> readTrajectory(const std::string& path) {
  std::vector<StampedPose> poses;
  for (const auto& [line, fields] : dataLines(path)) {
    if (fields.size() != 8)
      throw Error(at(path, line) + "expected 'timestamp tx ty tz qx qy qz qw'; got " + std::to_string(fields.size()) +
                  " fields");
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = parseNumber(fields[std::size_t(i)], path, line, "value");
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw Error(at(path, line) + "the quaternion (qx qy qz qw) has norm " + number(q.norm(), 6) + "; it must be 1");
    StampedPose pose;
    pose.stamp = v[0];
    pose.pose.linear() = q.normalized().toRotationMatrix();
    pose.pose.translation() << v[1], v[2], v[3];
    poses.push_back(pose);
  }
  return poses;
}

std::string trajectoryLine(double stamp, const Pose3& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d t = pose.translation();
  std::ostringstream out;
  out << stampText(stamp) << std::setprecision(9) << ' ' << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << q.x() << ' '
      << q.y() << ' ' << q.z() << ' ' << q.w();
  return out.str();
}

}  // namespace aom::recording
