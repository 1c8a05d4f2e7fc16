#include "mjcf_compose.hpp"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <aom/errors.hpp>

namespace aom::sim {

namespace fs = std::filesystem;
namespace pt = boost::property_tree;

namespace {

const char* const kAttributes = "<xmlattr>";

pt::ptree readXml(const fs::path& file) {
  pt::ptree tree;
  try {
    pt::read_xml(file.string(), tree, pt::xml_parser::trim_whitespace | pt::xml_parser::no_comments);
  } catch (const pt::xml_parser_error& e) {
    throw ConfigError("model", "cannot read the MJCF file " + file.string() + ": " + e.message() +
                                   " (line " + std::to_string(e.line()) + "); give a readable MuJoCo XML model");
  }
  return tree;
}

std::string attribute(const pt::ptree& node, const std::string& name) {
  return node.get<std::string>(std::string(kAttributes) + "." + name, "");
}

/// Replaces every <include file=.../> by the children of the included
/// <mujocoinclude>; MuJoCo 2.2 resolves the file against the main model's folder.
void expandIncludes(pt::ptree& node, const fs::path& model_dir, int depth) {
  if (depth > 20) throw ConfigError("model", "MJCF <include>s nest deeper than 20 levels; is there a cycle?");
  for (auto it = node.begin(); it != node.end();) {
    if (it->first != "include") {
      expandIncludes(it->second, model_dir, depth);
      ++it;
      continue;
    }
    const fs::path file = model_dir / attribute(it->second, "file");
    if (!fs::exists(file))
      throw ConfigError("model", "the MJCF file includes " + file.string() + ", which does not exist; keep the robot's "
                                                                               "files together as they were shipped");
    pt::ptree included = readXml(file).get_child("mujocoinclude", pt::ptree());
    expandIncludes(included, model_dir, depth + 1);
    it = node.erase(it);
    for (auto& child : included) it = std::next(node.insert(it, child));
  }
}

void collectNames(const pt::ptree& node, RobotMjcf& robot) {
  for (const auto& [key, child] : node) {
    if (key == "body") robot.body_names.push_back(attribute(child, "name"));
    if (key == "joint") {
      const std::string type = attribute(child, "type");
      const std::string name = attribute(child, "name");
      if ((type.empty() || type == "hinge" || type == "slide") && !name.empty()) robot.joint_names.push_back(name);
    }
    if (key != kAttributes) collectNames(child, robot);
  }
}

std::string absoluteDir(const fs::path& model_dir, const std::string& dir) {
  if (fs::path(dir).is_absolute()) return dir;
  std::string text = (model_dir / dir).lexically_normal().string();
  if (text.empty() || text.back() != '/') text += '/';
  return text;
}

std::string toXml(const std::string& key, const pt::ptree& node) {
  std::ostringstream out;
  const pt::xml_writer_settings<std::string> settings(' ', 2);
  pt::xml_parser::write_xml_element(out, key, node, 1, settings);
  return out.str();
}

}  // namespace

RobotMjcf flattenRobotMjcf(const std::string& path) {
  const fs::path file = fs::absolute(path);
  if (!fs::is_regular_file(file))
    throw ConfigError("model", "'" + path + "' is not a file; give the path of the robot's MJCF (.xml) model");
  pt::ptree document = readXml(file);
  auto root = document.get_child_optional("mujoco");
  if (!root) throw ConfigError("model", "'" + path + "' has no <mujoco> root element; give a MuJoCo MJCF model");
  const fs::path model_dir = file.parent_path();
  expandIncludes(*root, model_dir, 0);

  RobotMjcf robot;
  // Bodies and joints live in the worldbody (<default> and <tendon> have <joint>s too).
  for (const auto& [key, node] : *root)
    if (key == "worldbody") collectNames(node, robot);
  const std::set<std::string> bodies(robot.body_names.begin(), robot.body_names.end());
  bool saw_meshdir = false, saw_texturedir = false;
  std::ostringstream sections, worldbodies;
  for (auto& [key, node] : *root) {
    if (key == kAttributes) continue;
    if (key == "option" || key == "visual" || key == "statistic" || key == "keyframe") {
      robot.notes.push_back("dropped the robot's <" + key + ">");
      continue;
    }
    if (key == "worldbody") {
      for (const auto& [child_key, child] : node) {
        if (child_key == "body") worldbodies << toXml(child_key, child);
        else if (child_key != kAttributes) robot.notes.push_back("dropped a worldbody <" + child_key + "> (scenery)");
      }
      continue;
    }
    if (key == "compiler") {
      // Asset paths resolve against the main model file's folder; the world's model lives elsewhere.
      for (const char* dir : {"meshdir", "texturedir"})
        if (auto value = node.get_optional<std::string>(std::string(kAttributes) + "." + dir)) {
          node.put(std::string(kAttributes) + "." + dir, absoluteDir(model_dir, *value));
          (std::string(dir) == "meshdir" ? saw_meshdir : saw_texturedir) = true;
        }
    }
    if (key == "contact") {
      for (auto it = node.begin(); it != node.end();) {
        const bool dangling = it->first == "exclude" && (!bodies.count(attribute(it->second, "body1")) ||
                                                         !bodies.count(attribute(it->second, "body2")));
        if (!dangling) { ++it; continue; }
        robot.notes.push_back("dropped a contact exclusion naming a body the model lacks: " +
                              attribute(it->second, "body1") + " / " + attribute(it->second, "body2"));
        it = node.erase(it);
      }
    }
    if (key == "actuator")
      for (const auto& [kind, actuator] : node)
        if (!attribute(actuator, "joint").empty()) {
          robot.actuated_joints.push_back(attribute(actuator, "joint"));
          robot.actuator_names.push_back(attribute(actuator, "name"));
        }
    sections << toXml(key, node);
  }
  const std::string dir = absoluteDir(model_dir, "");
  if (!saw_meshdir) sections << "  <compiler meshdir=\"" << dir << "\"/>\n";
  if (!saw_texturedir) sections << "  <compiler texturedir=\"" << dir << "\"/>\n";
  robot.sections = sections.str();
  robot.bodies = worldbodies.str();
  if (robot.bodies.empty()) throw ConfigError("model", "'" + path + "' has no <body> in its worldbody: no robot to add");
  return robot;
}

std::string positionActuators(const std::vector<std::string>& joints, double kp) {
  if (joints.empty()) return "";
  std::ostringstream out;
  out << "  <actuator>\n";
  for (const auto& joint : joints)
    out << "    <position name=\"aom_" << joint << "\" joint=\"" << joint << "\" kp=\"" << kp << "\"/>\n";
  out << "  </actuator>\n";
  return out.str();
}

}  // namespace aom::sim
