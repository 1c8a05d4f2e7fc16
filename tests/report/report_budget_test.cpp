// The run report's size budget with a model and a mesh far above the
// viewer's limits (a 0.2 m sphere of 200 000 points with its loop labels, a
// 160 000-triangle mesh): the page subsamples the points to at most
// kMaxViewerPoints, clusters the mesh below kMaxViewerTriangles, stays under
// 2 MB, and is the same bytes when written twice. And the colouring by loop
// on a small synthetic folder: offered with model_loops.ply only, its labels
// point for point, its legend, its refusal of a file that does not match.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <aom/errors.hpp>

#include "aom/evaluation/metrics.hpp"
#include "aom/report/report.hpp"
#include "test_support.hpp"

namespace aom::test {
namespace {
namespace fs = std::filesystem;

Eigen::Vector3f onSphere(double u, double v, double radius) {
  const double theta = 2 * M_PI * u, phi = std::acos(1 - 2 * v);
  return Eigen::Vector3d(radius * std::sin(phi) * std::cos(theta), radius * std::sin(phi) * std::sin(theta),
                         radius * std::cos(phi)).cast<float>();
}

/// A latitude-longitude sphere: `rings` x `segments` quads, two triangles each.
TriangleMesh sphereMesh(int rings, int segments, double radius) {
  TriangleMesh mesh;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s < segments; ++s) mesh.vertices.push_back(onSphere(double(s) / segments, double(r) / rings, radius));
  const auto at = [&](int r, int s) { return r * segments + s % segments; };
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      mesh.faces.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      mesh.faces.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
  return mesh;
}

/// model_loops.ply as aom run writes it (pipeline::Outputs::writeModelLoops).
void writeLoops(const fs::path& file, const std::vector<std::uint8_t>& loops) {
  std::ofstream out(file, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\nelement vertex " << loops.size() << "\nproperty uchar loop\nend_header\n";
  out.write(reinterpret_cast<const char*>(loops.data()), std::streamsize(loops.size()));
}

std::vector<std::uint8_t> fromBase64(const std::string& text) {
  const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  unsigned bits = 0, value = 0;
  for (const char c : text) {
    if (c == '=') break;
    value = value << 6 | unsigned(digits.find(c)), bits += 6;
    if (bits >= 8) out.push_back(std::uint8_t(value >> (bits - 8) & 255u)), bits -= 8;
  }
  return out;
}

nlohmann::json viewerData(const std::string& page) {
  const std::string tag = "<script type='application/json' id='aom-viewer-data'>";
  const std::size_t start = page.find(tag) + tag.size();
  return nlohmann::json::parse(page.substr(start, page.find("</script>", start) - start));
}

TEST(RunReportBudget, ALargeModelAndMeshStayWithinTheViewersLimits) {
  TempFolder folder("report_budget");
  PointCloud model;
  for (int i = 0; i < 200000; ++i) {
    model.xyz.push_back(onSphere(std::fmod(i * 0.6180339887, 1.0), (i + 0.5) / 200000.0, 0.1));
    model.rgb.push_back({std::uint8_t(i % 256), 128, 40});
  }
  evaluation::writePly((folder.path() / "model.ply").string(), model);
  std::vector<std::uint8_t> loops;
  for (int i = 0; i < 200000; ++i) loops.push_back(model.xyz[std::size_t(i)].z() > 0 ? 1 : 2);
  writeLoops(folder.path() / "model_loops.ply", loops);
  const TriangleMesh mesh = sphereMesh(200, 400, 0.1);
  ASSERT_EQ(mesh.faces.size(), 160000u);
  evaluation::writePly((folder.path() / "mesh.ply").string(), mesh);
  std::ofstream(folder.path() / "metrics.json") << R"({"complete": true, "loops": 2, "frames": 60, "model_points": 200000,
    "stop_reason": "the model is complete: a test", "wall_s": 1.0, "compute_s": 0.5})";

  const std::string page = report::runReportHtml(folder.path().string());
  EXPECT_LT(page.size(), 2u << 20) << "the page's budget is 2 MB";
  const nlohmann::json data = viewerData(page);
  const std::size_t points = data["points"]["xyz"].get<std::string>().size() / 4 * 3 / 6;
  EXPECT_LE(points, report::kMaxViewerPoints);
  EXPECT_GE(points, report::kMaxViewerPoints * 9 / 10) << "every k-th point: close to the limit, not far below";
  const std::size_t index_bytes = data["mesh"]["index_bytes"].get<std::size_t>();
  const std::string& faces = data["mesh"]["faces"].get_ref<const std::string&>();
  std::size_t padding = 0;
  while (padding < faces.size() && faces[faces.size() - 1 - padding] == '=') ++padding;
  const std::size_t triangles = (faces.size() / 4 * 3 - padding) / (3 * index_bytes);
  EXPECT_LE(triangles, report::kMaxViewerTriangles);
  EXPECT_GE(triangles, report::kMaxViewerTriangles / 4) << "clustered no coarser than it needs";
  EXPECT_NE(page.find("160000 clustered at"), std::string::npos) << "the page says the mesh was simplified";
  EXPECT_EQ(report::runReportHtml(folder.path().string()), page) << "the same folder gave other bytes";
  EXPECT_EQ(fromBase64(data["points"]["loop"].get<std::string>()).size(), points) << "a loop label a shown point";
}

/// 1 000 points on a line, the first 600 seen in loop 1, then 390 in loop 2
/// and 10 near no loop's frames; no truth (a real run's folder).
fs::path twoLoopFolder(const TempFolder& folder, std::vector<std::uint8_t>& loops) {
  PointCloud model;
  for (int i = 0; i < 1000; ++i) {
    model.xyz.emplace_back(float(i) * 1e-4f, 0.0f, 0.0f);
    model.rgb.push_back({90, 90, 90});
    loops.push_back(i < 600 ? 1 : i < 990 ? 2 : 0);
  }
  evaluation::writePly((folder.path() / "model.ply").string(), model);
  std::ofstream(folder.path() / "metrics.json") << R"({"complete": true, "loops": 2, "frames": 40, "model_points": 1000,
    "stop_reason": "the model is complete: a test", "wall_s": 1.0, "compute_s": 0.5})";
  return folder.path();
}

TEST(RunReportLoops, OffersColouringByLoopWithTheLabelsAndALegend) {
  TempFolder folder("report_loops");
  std::vector<std::uint8_t> loops;
  const fs::path run = twoLoopFolder(folder, loops);
  const std::string without = report::runReportHtml(run.string());
  EXPECT_EQ(without.find("value='loop'"), std::string::npos) << "offered by loop without model_loops.ply";
  EXPECT_EQ(without.find("data-aom-legend='loop'"), std::string::npos);
  EXPECT_FALSE(viewerData(without)["points"].contains("loop"));

  writeLoops(run / "model_loops.ply", loops);
  const std::string page = report::runReportHtml(run.string());
  EXPECT_NE(page.find("<option value='loop'>colour: the loop that first saw it</option>"), std::string::npos);
  EXPECT_EQ(page.find("value='distance'"), std::string::npos) << "no truth: no distance colouring";
  EXPECT_NE(page.find("data-aom-loop='1' data-aom-points='600'"), std::string::npos);
  EXPECT_NE(page.find("loop 2 (390 points)"), std::string::npos);
  EXPECT_NE(page.find("near no loop's frames (10)"), std::string::npos);
  EXPECT_EQ(page.find("data-aom-loop='3'"), std::string::npos) << "a legend entry for a loop the file does not name";
  const nlohmann::json data = viewerData(page);
  EXPECT_EQ(fromBase64(data["points"]["loop"].get<std::string>()), loops) << "labels not point for point";
  const nlohmann::json palette = data["points"]["loop_palette"];
  ASSERT_EQ(palette.size(), 3u) << "a colour for 0 (none), loop 1 and loop 2";
  EXPECT_NE(palette[1], palette[2]);
  EXPECT_NE(palette[0], palette[1]);
  EXPECT_NE(page.find("rgb(" + std::to_string(palette[2][0].get<int>()) + "," + std::to_string(palette[2][1].get<int>())),
            std::string::npos) << "the legend's swatch is not the palette's colour";
}

TEST(RunReportLoops, RefusesLabelsThatDoNotMatchModelPlyNamingTheFileAndTheFix) {
  TempFolder folder("report_loops_refused");
  std::vector<std::uint8_t> loops;
  const fs::path run = twoLoopFolder(folder, loops);
  loops.resize(999);
  writeLoops(run / "model_loops.ply", loops);
  try {
    report::runReportHtml(run.string());
    FAIL() << "999 labels for 1000 points were accepted";
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find((run / "model_loops.ply").string()), std::string::npos) << message;
    EXPECT_NE(message.find("999 values of the vertex property 'loop' for the 1000 points"), std::string::npos) << message;
    EXPECT_NE(message.find("delete it"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace aom::test
