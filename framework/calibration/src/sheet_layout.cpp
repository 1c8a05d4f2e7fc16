// The sheet layout file (configs/boards/landmark_sheets.yaml) and where its
// sheets' corners lie on the table.
#include "aom/calibration/sheets.hpp"

#include <map>

#include <aom/errors.hpp>

#include "yaml_file.hpp"

namespace aom::calibration {
namespace {

const std::map<std::string, Eigen::Vector2d>& paperSizes() {
  static const std::map<std::string, Eigen::Vector2d> sizes{
      {"A3", {0.297, 0.420}}, {"A4", {0.210, 0.297}}, {"A5", {0.148, 0.210}}, {"letter", {0.2159, 0.2794}}};
  return sizes;
}

Sheet readSheet(const YAML::Node& node, const std::string& path, std::size_t index) {
  const std::string key = "sheets[" + std::to_string(index + 1) + "]";
  if (!node.IsMap())
    throw Error(at(path, node.Mark()) + key + ": expected {centre: [x, y], yaw_deg: A, size: A4}");
  for (const auto& entry : node) {
    const std::string name = entry.first.as<std::string>();
    if (name != "centre" && name != "yaw_deg" && name != "size")
      throw Error(at(path, entry.first.Mark()) + key + "." + name + ": unknown key (a sheet has centre, yaw_deg, size)");
  }
  Sheet sheet;
  sheet.name = "sheet " + std::to_string(index + 1) + " (" + path + ":" + std::to_string(node.Mark().line + 1) + ")";
  const auto pair = [&](const YAML::Node& value, const std::string& what) {
    try {
      if (value.IsSequence() && value.size() == 2) return Eigen::Vector2d(value[0].as<double>(), value[1].as<double>());
    } catch (const YAML::Exception&) {
    }
    throw Error(at(path, value.Mark()) + key + "." + what + ": expected two numbers in metres like [0.21, 0.297]");
  };
  if (!node["centre"]) throw Error(at(path, node.Mark()) + key + ".centre: missing: the sheet's centre [x, y] on the table, m");
  sheet.centre = pair(node["centre"], "centre");
  if (const YAML::Node yaw = node["yaw_deg"]) {
    try {
      sheet.yaw_deg = yaw.as<double>();
    } catch (const YAML::Exception&) {
      throw Error(at(path, yaw.Mark()) + key + ".yaw_deg: expected a number of degrees; got '" + yaw.Scalar() + "'");
    }
  }
  if (const YAML::Node size = node["size"]) {
    const auto named = size.IsScalar() ? paperSizes().find(size.Scalar()) : paperSizes().end();
    sheet.size = named != paperSizes().end() ? named->second : size.IsScalar() ? Eigen::Vector2d(-1, -1) : pair(size, "size");
    if (!(sheet.size.minCoeff() >= 0.05 && sheet.size.maxCoeff() <= 1.5))
      throw Error(at(path, size.Mark()) + key + ".size: A3, A4, A5, letter or [w, l] in metres, each in [0.05, 1.5]; got " +
                  (size.IsScalar() ? "'" + size.Scalar() + "'" : "[" + std::to_string(sheet.size.x()) + ", " +
                                                                     std::to_string(sheet.size.y()) + "]"));
  }
  return sheet;
}

}  // namespace

SheetLayout readSheetLayout(const std::string& path) {
  YAML::Node root = loadYamlFile(path, "sheet layout file", "configs/boards/landmark_sheets.yaml");
  if (!root.IsMap()) throw Error(path + ": expected a map (height, sheets); configs/boards/landmark_sheets.yaml is an example");
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (key != "height" && key != "sheets")
      throw Error(at(path, entry.first.Mark()) + key + ": unknown key (a sheet layout holds height, sheets)");
  }
  SheetLayout layout;
  layout.source = "sheet layout " + path;
  if (const YAML::Node height = root["height"]) {
    try {
      layout.height = height.as<double>();
    } catch (const YAML::Exception&) {
      layout.height = -1;
    }
    if (!(layout.height >= 0 && layout.height <= 0.05))
      throw Error(at(path, height.Mark()) + "height: the sheets' surface above the table top in metres, in [0, 0.05] "
                  "(paper: 0.0001); got '" + height.Scalar() + "'");
  }
  const YAML::Node sheets = root["sheets"];
  if (!sheets || !sheets.IsSequence() || sheets.size() < 2)
    throw Error((sheets ? at(path, sheets.Mark()) : path + ": ") +
                "sheets: a list of at least two sheets ({centre: [x, y], yaw_deg: A, size: A4}); one rectangle alone "
                "fits the camera in two poses half a turn apart");
  for (std::size_t i = 0; i < sheets.size(); ++i) layout.sheets.push_back(readSheet(sheets[i], path, i));
  return layout;
}

std::array<Eigen::Vector3d, 4> sheetCorners(const Sheet& sheet, double height) {
  return rectangleCorners(sheet.centre, sheet.yaw_deg, sheet.size, height);
}

}  // namespace aom::calibration
