#pragma once
// What the mesh readers (mesh_obj.cpp, mesh_ply.cpp, mesh_stl.cpp, mesh_io.cpp)
// share: the entry points of each format, and the tokens, numbers and messages
// of text files. Every problem is a ConfigError("object", ...) naming the file
// (and the line where there is one) and what to do about it.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <aom/errors.hpp>

#include "object_model.hpp"

namespace aom::sim {

namespace fs = std::filesystem;
using Tokens = std::vector<std::string_view>;

[[noreturn]] inline void fail(const std::string& message) { throw ConfigError("object", message); }

inline std::string lower(std::string text) {
  for (char& c : text) c = char(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

inline std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

inline std::string location(const fs::path& path, int line) { return path.string() + ":" + std::to_string(line); }

inline std::string readWholeFile(const fs::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open " + what + " " + quoted(path) + " for reading; check its permissions");
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) fail("cannot read " + what + " " + quoted(path) + " (I/O error); copy the file again");
  return content.str();
}

/// Splits at spaces and tabs; a token starting with '#' ends the line (comment).
inline Tokens split(std::string_view line) {
  Tokens tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i == start) break;
    if (line[start] == '#') break;
    tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

/// Everything after the keyword, trimmed: file names may contain spaces.
inline std::string restOfLine(std::string_view line, std::string_view keyword) {
  std::size_t start = line.find(keyword) + keyword.size();
  std::size_t end = line.size();
  while (start < end && std::isspace(static_cast<unsigned char>(line[start]))) ++start;
  while (end > start && std::isspace(static_cast<unsigned char>(line[end - 1]))) --end;
  return std::string(line.substr(start, end - start));
}

/// Calls f(line, number) for every line of text (1-based numbers, '\r' kept for split() to drop).
template <class F>
void forEachLine(const std::string& text, F&& f) {
  std::size_t start = 0;
  for (int number = 1; start < text.size(); ++number) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    f(std::string_view(text).substr(start, end - start), number);
    start = end + 1;
  }
}

inline bool parseNumber(std::string_view token, double& value) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);  // from_chars rejects a leading '+'
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  return result.ec == std::errc() && result.ptr == token.data() + token.size() && std::isfinite(value);
}

inline double numberAt(const Tokens& tokens, std::size_t i, const fs::path& file, int line) {
  double value = 0;
  if (i >= tokens.size()) {
    fail(location(file, line) + ": '" + std::string(tokens[0]) + "' line has too few numbers (needs at least " +
         std::to_string(i) + "); fix or remove the line");
  }
  if (!parseNumber(tokens[i], value)) {
    fail(location(file, line) + ": cannot read '" + std::string(tokens[i]) +
         "' as a finite number; fix the line (a decimal point, not a comma)");
  }
  return value;
}

/// Unique points in a fixed order, so that hull inputs stay small and deterministic.
inline std::vector<Eigen::Vector3f> uniquePoints(std::vector<Eigen::Vector3f> points) {
  auto less = [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(points.begin(), points.end(), less);
  points.erase(std::unique(points.begin(), points.end()), points.end());
  return points;
}

inline void requireFaces(const RenderMesh& mesh, const fs::path& path, const std::string& how) {
  if (mesh.faces.empty()) {
    fail("mesh file " + quoted(path) + " has no faces (" + how +
         "); a mesh for an object needs triangles: export the surface, not only its points");
  }
}

/// OBJ with its MTL and texture image, for rendering.
ObjectModel loadObj(const fs::path& path);
/// PLY with vertex colours, for rendering.
ObjectModel loadPly(const fs::path& path);
/// The collision parts of a mesh: the `*_coacd_*.stl` pieces beside it, or its hull.
std::vector<CollisionPart> collisionParts(const fs::path& mesh_path, const RenderMesh& mesh);

}  // namespace aom::sim
