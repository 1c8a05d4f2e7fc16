#include "viewer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include <aom/errors.hpp>

#include "html.hpp"
#include "ply_file.hpp"

namespace aom::report {
namespace {
namespace fs = std::filesystem;

constexpr double kDistanceStepMm = 0.02;  ///< one byte a point: 0 to 5.1 mm, 255 = farther

std::string base64(const void* data, std::size_t size) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const unsigned v = unsigned(bytes[i]) << 16 | (i + 1 < size ? unsigned(bytes[i + 1]) << 8 : 0u) |
                       (i + 2 < size ? unsigned(bytes[i + 2]) : 0u);
    out += digits[v >> 18 & 63];
    out += digits[v >> 12 & 63];
    out += i + 1 < size ? digits[v >> 6 & 63] : '=';
    out += i + 2 < size ? digits[v & 63] : '=';
  }
  return out;
}

template <typename T>
std::string base64Of(const std::vector<T>& values) { return base64(values.data(), values.size() * sizeof(T)); }

/// Distance colours: blue through green to yellow up to 3 mm (the F-score's
/// threshold), orange to red beyond; 256 entries, one per byte step.
std::vector<std::array<int, 3>> distanceRamp() {
  const std::array<std::pair<double, std::array<int, 3>>, 6> stops{{{0.0, {48, 18, 160}}, {1.0, {33, 145, 140}},
                                                                     {2.0, {94, 201, 98}}, {3.0, {253, 231, 37}},
                                                                     {3.01, {255, 150, 0}}, {5.1, {200, 0, 0}}}};
  std::vector<std::array<int, 3>> ramp;
  for (int q = 0; q < 256; ++q) {
    const double mm = q * kDistanceStepMm;
    std::size_t k = 1;
    while (k + 1 < stops.size() && mm > stops[k].first) ++k;
    const double t = std::clamp((mm - stops[k - 1].first) / (stops[k].first - stops[k - 1].first), 0.0, 1.0);
    std::array<int, 3> c;
    for (int i = 0; i < 3; ++i) c[i] = int(std::lround(stops[k - 1].second[i] + t * (stops[k].second[i] - stops[k - 1].second[i])));
    ramp.push_back(c);
  }
  return ramp;
}

/// Positions as int16 steps from a common origin (0.01 mm steps on a 0.3 m object).
struct Quantiser {
  std::array<double, 3> origin{}, centre{};
  double scale = 1e-5, radius = 0.1;
  std::vector<std::int16_t> encode(const std::vector<std::array<float, 3>>& xyz) const {
    std::vector<std::int16_t> q;
    q.reserve(xyz.size() * 3);
    for (const auto& p : xyz)
      for (int i = 0; i < 3; ++i) q.push_back(std::int16_t(std::clamp(std::lround((p[i] - origin[i]) / scale), -32767L, 32767L)));
    return q;
  }
};

Quantiser quantiserFor(const std::vector<std::array<float, 3>>& a, const std::vector<std::array<float, 3>>& b) {
  std::array<double, 3> low{INFINITY, INFINITY, INFINITY}, high{-INFINITY, -INFINITY, -INFINITY};
  for (const auto* cloud : {&a, &b})
    for (const auto& p : *cloud)
      for (int i = 0; i < 3; ++i)
        if (std::isfinite(p[i])) low[i] = std::min(low[i], double(p[i])), high[i] = std::max(high[i], double(p[i]));
  Quantiser q;
  if (!std::isfinite(low[0])) return q;
  double span = 1e-3;
  for (int i = 0; i < 3; ++i) {
    q.centre[i] = (low[i] + high[i]) / 2, q.origin[i] = q.centre[i];
    span = std::max(span, high[i] - low[i]);
  }
  q.scale = span / 65000;
  q.radius = 0.5 * std::sqrt(std::pow(high[0] - low[0], 2) + std::pow(high[1] - low[1], 2) + std::pow(high[2] - low[2], 2));
  return q;
}

/// One pass of vertex clustering: every vertex moves to the mean of its grid
/// cell's vertices (colours averaged too); triangles that collapse go.
PlyContent clustered(const PlyContent& mesh, const std::array<double, 3>& centre, double cell) {
  std::unordered_map<std::uint64_t, std::uint32_t> cluster_of_cell;
  std::vector<std::uint32_t> cluster(mesh.xyz.size());
  std::vector<std::array<double, 6>> sum;  // x y z r g b
  std::vector<int> members;
  for (std::size_t i = 0; i < mesh.xyz.size(); ++i) {
    std::uint64_t key = 0;  // 21 bits a axis
    for (int k = 0; k < 3; ++k) key = key * 2097152u + std::uint64_t(std::llround((mesh.xyz[i][k] - centre[k]) / cell) + 1048576);
    const auto [it, fresh] = cluster_of_cell.emplace(key, std::uint32_t(sum.size()));
    if (fresh) sum.push_back({}), members.push_back(0);
    cluster[i] = it->second;
    for (int k = 0; k < 3; ++k) {
      sum[it->second][k] += mesh.xyz[i][k];
      if (!mesh.rgb.empty()) sum[it->second][3 + k] += mesh.rgb[i][k];
    }
    ++members[it->second];
  }
  PlyContent out;
  for (std::size_t c = 0; c < sum.size(); ++c) {
    const double n = members[c];
    out.xyz.push_back({float(sum[c][0] / n), float(sum[c][1] / n), float(sum[c][2] / n)});
    if (!mesh.rgb.empty()) out.rgb.push_back({std::uint8_t(sum[c][3] / n), std::uint8_t(sum[c][4] / n), std::uint8_t(sum[c][5] / n)});
  }
  for (const auto& t : mesh.triangles) {
    const std::array<std::uint32_t, 3> u{cluster[t[0]], cluster[t[1]], cluster[t[2]]};
    if (u[0] != u[1] && u[1] != u[2] && u[0] != u[2]) out.triangles.push_back(u);
  }
  return out;
}

/// The mesh within kMaxViewerTriangles: clustered on a grid made 1.5 times
/// coarser until it fits; deterministic (clusters numbered in vertex order).
/// `cell_m`: the grid used, 0 when the mesh fits as it is.
PlyContent simplified(const PlyContent& mesh, double& cell_m) {
  PlyContent out = mesh;
  const Quantiser bounds = quantiserFor(mesh.xyz, {});
  cell_m = 0;
  for (double cell = bounds.radius / 400; out.triangles.size() > kMaxViewerTriangles; cell *= 1.5) {
    out = clustered(mesh, bounds.centre, cell);
    cell_m = cell;
  }
  return out;
}

struct ViewerObb {
  bool found = false;
  std::array<double, 3> extents{};
  std::array<double, 16> column_major{};
};

/// obb_model.json: the last loop's OBB in the model frame (aom run writes it).
ViewerObb readModelObb(const fs::path& file) {
  ViewerObb obb;
  std::ifstream in(file);
  if (!in) return obb;
  nlohmann::json j;
  try {
    in >> j;
    for (int i = 0; i < 3; ++i) obb.extents[std::size_t(i)] = j.at("extents_m").at(i).get<double>();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) obb.column_major[std::size_t(c * 4 + r)] = j.at("T_M_B").at(r).at(c).get<double>();
  } catch (const std::exception& error) {
    throw Error(file.string() + ": expected {\"extents_m\": [3 numbers], \"T_M_B\": 4 x 4 rows} (" + error.what() +
                "); aom run writes it; delete it to draw no box, or re-run");
  }
  obb.found = true;
  return obb;
}

/// Splats that close the surface: about the spacing of `shown` points spread
/// over the box's surface (the OBB's, else the bounding sphere's).
double pointSize(const ViewerObb& obb, const Quantiser& q, std::size_t shown) {
  const auto& e = obb.extents;
  const double area = obb.found ? 2 * (e[0] * e[1] + e[1] * e[2] + e[2] * e[0]) : 4 * M_PI * q.radius * q.radius / 2;
  return std::clamp(1.2 * std::sqrt(area / double(std::max<std::size_t>(shown, 1))), 0.001, 0.008);
}

template <typename T>
std::vector<T> everyKth(const std::vector<T>& values, std::size_t k) {
  std::vector<T> out;
  for (std::size_t i = 0; i < values.size(); i += k) out.push_back(values[i]);
  return out;
}

std::string numbers(const double* values, std::size_t n, int decimals) {
  std::string out = "[";
  for (std::size_t i = 0; i < n; ++i) out += (i ? "," : "") + fixed(values[i], decimals);
  return out + "]";
}

struct ViewerData {
  std::string json, points_note, mesh_note;
  bool distances = false, mesh = false, obb = false;
  std::vector<std::size_t> points_of_loop;  ///< model.ply's points by label (0: near no loop); empty: no model_loops.ply
};

/// Loop colours: Okabe and Ito's qualitative palette (told apart with the
/// common colour-vision deficiencies), repeating after seven; 0 grey.
std::array<int, 3> loopColour(std::size_t loop) {
  static const std::array<std::array<int, 3>, 7> kPalette{
      {{0, 114, 178}, {230, 159, 0}, {0, 158, 115}, {204, 121, 167}, {86, 180, 233}, {213, 94, 0}, {240, 228, 66}}};
  return loop == 0 ? std::array<int, 3>{150, 150, 150} : kPalette[(loop - 1) % kPalette.size()];
}

/// model_loops.ply's loop of each model.ply point; empty without the file.
std::vector<std::uint8_t> loopLabels(const RunFolder& run, std::size_t points) {
  if (!run.has("model_loops.ply")) return {};
  const fs::path file = run.path / "model_loops.ply";
  const PlyContent loops = readPly(file, "loop");
  if (loops.scalar.size() != points)
    throw Error(file.string() + ": " + std::to_string(loops.scalar.size()) + " values of the vertex property 'loop' for the " +
                std::to_string(points) + " points of model.ply; they must match point for point: delete it to show no "
                "colouring by loop (aom run writes it with model.ply)");
  std::vector<std::uint8_t> labels;
  labels.reserve(points);
  for (const float loop : loops.scalar) labels.push_back(std::uint8_t(std::clamp(loop, 0.0f, 255.0f)));
  return labels;
}

/// "loop" (each shown point's label, a byte) and "loop_palette" (a colour per label).
void loopJson(std::ostream& j, const std::vector<std::uint8_t>& labels, std::size_t stride, ViewerData& d) {
  for (const std::uint8_t loop : labels) {
    if (loop >= d.points_of_loop.size()) d.points_of_loop.resize(loop + 1u, 0);
    ++d.points_of_loop[loop];
  }
  if (d.points_of_loop.size() < 2) d.points_of_loop.resize(2, 0);  // loop 1 in the legend even for an empty model
  j << ",\"loop\":\"" << base64Of(everyKth(labels, stride)) << "\",\"loop_palette\":[";
  for (std::size_t loop = 0; loop < d.points_of_loop.size(); ++loop) {
    const auto c = loopColour(loop);
    j << (loop ? "," : "") << "[" << c[0] << "," << c[1] << "," << c[2] << "]";
  }
  j << "]";
}

/// Each shown point's distance to the truth as one byte (kDistanceStepMm steps).
std::string distanceBytes(const RunFolder& run, std::size_t points, std::size_t stride) {
  const fs::path file = run.path / "model_truth_distance.ply";
  const PlyContent distance = readPly(file, "distance_mm");
  if (distance.scalar.size() != points)
    throw Error(file.string() + ": " + std::to_string(distance.scalar.size()) + " distances for the " +
                std::to_string(points) + " points of model.ply; they must match point for point: run `aom eval " +
                run.path.string() + "` to write it again");
  std::vector<std::uint8_t> steps;
  for (const float mm : everyKth(distance.scalar, stride))
    steps.push_back(std::uint8_t(std::isfinite(mm) ? std::min(255L, std::lround(mm / kDistanceStepMm)) : 255));
  return base64Of(steps);
}

void pointsJson(std::ostream& j, const RunFolder& run, const PlyContent& model, const Quantiser& q,
                const ViewerObb& obb, ViewerData& d) {
  const std::size_t stride = std::max<std::size_t>(1, (model.xyz.size() + kMaxViewerPoints - 1) / kMaxViewerPoints);
  const std::vector<std::array<float, 3>> xyz = everyKth(model.xyz, stride);
  std::vector<std::uint8_t> rgb;
  for (const auto& c : everyKth(model.rgb, stride)) rgb.insert(rgb.end(), c.begin(), c.end());
  if (rgb.empty()) rgb.assign(xyz.size() * 3, 120);
  j << ",\"points\":{\"xyz\":\"" << base64Of(q.encode(xyz)) << "\",\"rgb\":\"" << base64Of(rgb) << "\",\"size_m\":"
    << fixed(pointSize(obb, q, xyz.size()), 5);
  d.distances = run.has("model_truth_distance.ply");
  if (d.distances) j << ",\"distance\":\"" << distanceBytes(run, model.xyz.size(), stride) << "\"";
  const std::vector<std::uint8_t> labels = loopLabels(run, model.xyz.size());
  if (run.has("model_loops.ply")) loopJson(j, labels, stride, d);
  j << "}";
  d.points_note = std::to_string(xyz.size()) + " of " + std::to_string(model.xyz.size()) + " points" +
                  (stride > 1 ? " (every " + std::to_string(stride) + "th)" : "");
}

void meshJson(std::ostream& j, const PlyContent& mesh, const Quantiser& q, ViewerData& d) {
  double cell_m = 0;
  const PlyContent shown_mesh = simplified(mesh, cell_m);
  std::vector<std::uint8_t> rgb;
  for (const auto& c : shown_mesh.rgb) rgb.insert(rgb.end(), c.begin(), c.end());
  const bool small = shown_mesh.xyz.size() < 65536;  // 16-bit indices halve the faces' bytes
  std::vector<std::uint16_t> faces16;
  std::vector<std::uint32_t> faces32;
  for (const auto& t : shown_mesh.triangles)
    for (const auto v : t) small ? faces16.push_back(std::uint16_t(v)) : faces32.push_back(v);
  j << ",\"mesh\":{\"xyz\":\"" << base64Of(q.encode(shown_mesh.xyz)) << "\",\"faces\":\""
    << (small ? base64Of(faces16) : base64Of(faces32)) << "\",\"index_bytes\":" << (small ? 2 : 4);
  if (!rgb.empty()) j << ",\"rgb\":\"" << base64Of(rgb) << "\"";
  j << "}";
  d.mesh = true;
  d.mesh_note = std::to_string(shown_mesh.triangles.size()) + " triangles" +
                (cell_m > 0 ? " (mesh.ply's " + std::to_string(mesh.triangles.size()) + " clustered at " +
                                  fixed(cell_m * 1e3, 1) + " mm)"
                            : "");
}

ViewerData viewerData(const RunFolder& run) {
  ViewerData d;
  const PlyContent model = readPly(run.path / "model.ply");
  PlyContent mesh;
  if (run.has("mesh.ply")) mesh = readPly(run.path / "mesh.ply");
  const Quantiser q = quantiserFor(model.xyz, mesh.xyz);
  const ViewerObb obb = readModelObb(run.path / "obb_model.json");
  std::ostringstream j;
  j << "{\"origin\":" << numbers(q.origin.data(), 3, 6) << ",\"scale\":" << shown(q.scale, 8)
    << ",\"centre\":" << numbers(q.centre.data(), 3, 6) << ",\"radius\":" << fixed(q.radius, 6);
  pointsJson(j, run, model, q, obb, d);
  if (!mesh.triangles.empty()) meshJson(j, mesh, q, d);
  if (obb.found) {
    j << ",\"obb\":{\"extents\":" << numbers(obb.extents.data(), 3, 6)
      << ",\"T_M_B_column_major\":" << numbers(obb.column_major.data(), 16, 6) << "}";
    d.obb = true;
  }
  j << ",\"ramp\":[";
  const auto ramp = distanceRamp();
  for (std::size_t i = 0; i < ramp.size(); ++i)
    j << (i ? "," : "") << "[" << ramp[i][0] << "," << ramp[i][1] << "," << ramp[i][2] << "]";
  j << "]}";
  d.json = j.str();
  return d;
}

std::string distanceLegend() {
  const auto ramp = distanceRamp();
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='300' height='30' viewBox='0 0 300 30'>";
  for (std::size_t i = 0; i < ramp.size(); i += 4)
    svg << "<rect x='" << fixed(20 + double(i), 0) << "' y='2' width='4' height='10' fill='rgb(" << ramp[i][0] << ","
        << ramp[i][1] << "," << ramp[i][2] << ")'/>";
  for (int mm = 0; mm <= 5; ++mm)
    svg << "<text x='" << fixed(20 + mm / kDistanceStepMm, 0) << "' y='26' font-family='sans-serif' font-size='10' fill='#444' "
        << "text-anchor='middle'>" << mm << (mm == 5 ? "+ mm" : "") << "</text>";
  svg << "</svg>";
  return svg.str();
}

/// A swatch and a count a loop; shown while the points are coloured by loop.
std::string loopLegend(const std::vector<std::size_t>& points_of_loop) {
  std::ostringstream html;
  html << "<span data-aom-legend='loop' hidden>";
  for (std::size_t loop = 1; loop < points_of_loop.size(); ++loop) {
    const auto c = loopColour(loop);
    html << "<span class=swatch data-aom-loop='" << loop << "' data-aom-points='" << points_of_loop[loop]
         << "'><i style='background:rgb(" << c[0] << "," << c[1] << "," << c[2] << ")'></i>loop " << loop << " ("
         << points_of_loop[loop] << " points)</span> ";
  }
  if (points_of_loop[0] > 0)
    html << "<span class=swatch><i style='background:rgb(150,150,150)'></i>near no loop's frames (" << points_of_loop[0]
         << ")</span>";
  html << "<br></span>";
  return html.str();
}

std::string checkbox(const std::string& id, const std::string& label, bool checked) {
  return "<label><input type=checkbox id='aom-viewer-" + id + "'" + (checked ? " checked" : "") + "> " + label + "</label>";
}

}  // namespace

std::string viewerSection(const RunFolder& run) {
  if (!run.has("model.ply")) return "<div class=viewer><p class=meta>No model.ply in this folder: nothing to show.</p></div>";
  const ViewerData d = viewerData(run);
  std::ostringstream html;
  html << "<div class=viewer><div class=controls><b>3-D model</b>" << checkbox("points", escaped(d.points_note), true);
  if (d.mesh) html << checkbox("mesh", "mesh, " + escaped(d.mesh_note), false);
  if (d.obb) html << checkbox("obb", "OBB", true);
  html << "<select id='aom-viewer-colour' aria-label='point colours'>";
  if (d.distances) html << "<option value='distance'>colour: distance to the truth</option>";
  if (!d.points_of_loop.empty()) html << "<option value='loop'>colour: the loop that first saw it</option>";
  html << "<option value='model'>colour: the model's own</option></select><button id='aom-viewer-home'>reset view</button>"
       << "</div><div id='aom-viewer'></div><div class=meta>";
  if (d.distances) html << "<span data-aom-legend='distance'>" << distanceLegend() << "<br></span>";
  if (!d.points_of_loop.empty()) html << loopLegend(d.points_of_loop);
  html << "drag: orbit · wheel: zoom · right-drag: pan" << (d.obb ? "" : " · no obb_model.json: no box drawn")
       << "</div></div>\n<script type='application/json' id='aom-viewer-data'>" << d.json << "</script>\n<script>"
       << viewerScript() << "</script>\n";
  return html.str();
}

}  // namespace aom::report
