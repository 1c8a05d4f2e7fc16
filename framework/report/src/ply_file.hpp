#pragma once
// Reading the binary little-endian PLY files aom writes (model.ply, mesh.ply,
// model_truth_distance.ply) for the report's viewer: any scalar property
// types, faces as lists.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace aom::report {

struct PlyContent {
  std::vector<std::array<float, 3>> xyz;
  std::vector<std::array<std::uint8_t, 3>> rgb;  ///< empty when the vertices have no colours
  std::vector<float> scalar;                     ///< the vertex property asked for; empty when absent
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// Throws Error naming the file and what is wrong. `scalar_property`: a vertex
/// property to read into `scalar` (e.g. "distance_mm").
PlyContent readPly(const std::filesystem::path& path, const std::string& scalar_property = "");

}  // namespace aom::report
