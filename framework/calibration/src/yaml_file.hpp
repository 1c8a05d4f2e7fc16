#pragma once
// The calibration's YAML files (board file, sheet layout) read with one
// wording for a file that cannot be read and for YAML that does not parse.
#include <string>

#include <yaml-cpp/yaml.h>

#include <aom/errors.hpp>

namespace aom::calibration {

/// "FILE:LINE: ", the start of every message about a place in a file.
inline std::string at(const std::string& file, const YAML::Mark& mark) {
  return file + ":" + std::to_string(mark.line + 1) + ": ";
}

/// The root of the YAML file `path`. Throws Error "WHAT 'PATH' cannot be read;
/// EXAMPLE is an example" or "PATH:LINE: not valid YAML: ...".
inline YAML::Node loadYamlFile(const std::string& path, const std::string& what, const std::string& example) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(what + " '" + path + "' cannot be read; " + example + " is an example");
  } catch (const YAML::Exception& e) {
    throw Error(at(path, e.mark) + "not valid YAML: " + e.msg);
  }
}

}  // namespace aom::calibration
