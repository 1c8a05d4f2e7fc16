// The run report's size budget with a model and a mesh far above the
// viewer's limits (a 0.2 m sphere of 200 000 points, a 160 000-triangle
// mesh): the page subsamples the points to at most kMaxViewerPoints, clusters
// the mesh below kMaxViewerTriangles, stays under 2 MB, and is the same bytes
// when written twice.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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
}

}  // namespace
}  // namespace aom::test
