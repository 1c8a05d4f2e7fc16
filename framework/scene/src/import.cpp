// aom import: PCD clouds, TIFF pairs or a TUM RGB-D folder into the recording layout.
#include "aom/scene/import.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <regex>

#include <aom/errors.hpp>

#include "aom/recording/recording.hpp"
#include "aom/scene/frame_sources.hpp"
#include "aom/scene/scene_objects.hpp"
#include "aom/scene/table_frame.hpp"

namespace aom::scene {
namespace {
namespace fs = std::filesystem;

/// One frame to import: its name, stamp and how to read it with given intrinsics.
struct Pending {
  std::string name;  ///< the file that names the frame in messages
  double stamp = 0.0;
  std::function<RgbdFrame(const Intrinsics&)> load;
};

struct Source {
  std::string format;
  std::vector<Pending> frames;
  std::optional<IntrinsicsFit> grid;  ///< PCD: the first cloud's grid
  std::vector<std::string> notes;
};

std::string printed(const char* format, double a, double b = 0, double c = 0, double d = 0) {
  char text[256];
  std::snprintf(text, sizeof text, format, a, b, c, d);
  return text;
}

/// Seconds of the day from a stamp in the name (PCL grabbers: frame_20121214T142255.814212).
std::optional<double> stampInName(const std::string& name) {
  static const std::regex pattern("(\\d{8})T(\\d{2})(\\d{2})(\\d{2}(\\.\\d+)?)");
  std::smatch m;
  if (!std::regex_search(name, m, pattern)) return std::nullopt;
  return std::stod(m[2].str()) * 3600 + std::stod(m[3].str()) * 60 + std::stod(m[4].str());
}

std::vector<fs::path> filesEndingIn(const fs::path& folder, const std::vector<std::string>& endings) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    for (const auto& ending : endings)
      if (entry.is_regular_file() && name.size() > ending.size() &&
          name.compare(name.size() - ending.size(), ending.size(), ending) == 0)
        files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// Stamps from the names when every name has one (sorted by them), else by name at 30 Hz.
void stampByName(std::vector<Pending>& frames, std::vector<std::string>& notes) {
  std::vector<std::optional<double>> stamps;
  for (const auto& f : frames) stamps.push_back(stampInName(fs::path(f.name).filename().string()));
  const bool all = std::all_of(stamps.begin(), stamps.end(), [](const auto& s) { return s.has_value(); });
  for (std::size_t i = 0; i < frames.size(); ++i) frames[i].stamp = all ? *stamps[i] : double(i) / 30.0;
  if (all) {
    std::stable_sort(frames.begin(), frames.end(), [](const Pending& a, const Pending& b) { return a.stamp < b.stamp; });
    notes.push_back("frames ordered by the stamps in their names");
  } else {
    notes.push_back("frames ordered by name, 1/30 s apart (not every name holds a stamp like 20121214T142255.814212)");
  }
  const double first = frames.front().stamp;
  for (auto& f : frames) f.stamp -= first;
}

Source pcdSource(const std::vector<fs::path>& files) {
  Source source;
  source.format = "pcd";
  for (const auto& file : files)
    source.frames.push_back({file.string(), 0.0, [path = file.string()](const Intrinsics& K) {
                               const OrganisedCloud cloud = readOrganisedPcd(path);
                               if (cloud.width != K.width || cloud.height != K.height)
                                 throw Error(path + ": " + std::to_string(cloud.width) + " x " +
                                             std::to_string(cloud.height) + " points but the first frame is " +
                                             std::to_string(K.width) + " x " + std::to_string(K.height) +
                                             "; one recording holds one camera: import these files separately");
                               if (!cloud.has_colour)
                                 throw Error(path + ": no rgb or rgba field; a recording needs colour images");
                               return frameFromCloud(cloud, K);
                             }});
  stampByName(source.frames, source.notes);
  source.grid = fitIntrinsics(readOrganisedPcd(source.frames.front().name));
  return source;
}

Source tiffSource(const fs::path& folder) {
  Source source;
  source.format = "tiff";
  for (const auto& rgb : filesEndingIn(folder, {"_rgb.tiff", "_rgb.tif"})) {
    std::string depth = rgb.string();
    depth.replace(depth.rfind("_rgb."), 5, "_depth.");
    if (!fs::exists(depth))
      throw Error(depth + ": missing: the colour image " + rgb.string() + " has no depth image beside it (FRAME_rgb.tiff "
                  "needs FRAME_depth.tiff); add it or remove the colour image");
    source.frames.push_back({rgb.string(), 0.0, [rgb = rgb.string(), depth](const Intrinsics& K) {
                               return readTiffPair(rgb, depth, K);
                             }});
  }
  stampByName(source.frames, source.notes);
  return source;
}

Source tumSource(const fs::path& folder) {
  Source source;
  source.format = "tum";
  std::vector<recording::FramePair> pairs;
  const fs::path associations = folder / "associations.txt";
  if (fs::exists(associations)) {
    pairs = recording::readAssociations(associations.string());
    source.notes.push_back("frames paired by associations.txt");
  } else {
    if (!fs::exists(folder / "depth.txt"))
      throw Error((folder / "depth.txt").string() + ": missing: a TUM folder with rgb.txt needs depth.txt (or "
                  "associations.txt) to pair colour with depth");
    const auto rgb = recording::readFileList((folder / "rgb.txt").string());
    pairs = recording::associate(rgb, recording::readFileList((folder / "depth.txt").string()), 0.02);
    source.notes.push_back("frames paired by time as TUM's associate.py does (within 20 ms): " +
                           std::to_string(pairs.size()) + " of " + std::to_string(rgb.size()) + " colour images");
  }
  if (pairs.empty())
    throw Error(folder.string() + ": no colour image has a depth image (the TUM lists are empty or never within 20 ms)");
  const double first = pairs.front().rgb.stamp;
  for (const auto& pair : pairs) {
    const std::string rgb = (folder / pair.rgb.file).string(), depth = (folder / pair.depth.file).string();
    source.frames.push_back({rgb, pair.rgb.stamp - first, [rgb, depth](const Intrinsics& K) {
                               if (!fs::exists(depth))
                                 throw Error(depth + ": missing: the depth image listed for " + rgb +
                                             " does not exist; fix the lists or restore the file");
                               RgbdFrame frame;
                               frame.intrinsics = K;
                               frame.rgb = recording::readRgbPng(rgb, K.width, K.height);
                               frame.depth = recording::readDepthPng(depth, K.width, K.height, recording::kDepthFactor);
                               return frame;
                             }});
  }
  return source;
}

Source findSource(const std::string& path) {
  const fs::path source(path);
  if (fs::is_regular_file(source)) {
    if (source.extension() != ".pcd")
      throw Error(path + ": aom import reads .pcd files, or a folder of .pcd files, of TIFF pairs or a TUM RGB-D folder");
    return pcdSource({source});
  }
  if (!fs::is_directory(source)) throw Error(path + ": does not exist; give a .pcd file or a folder of frames");
  if (fs::exists(source / "associations.txt") || fs::exists(source / "rgb.txt")) return tumSource(source);
  const auto pcd = filesEndingIn(source, {".pcd"});
  if (!pcd.empty()) return pcdSource(pcd);
  if (!filesEndingIn(source, {"_rgb.tiff", "_rgb.tif"}).empty()) return tiffSource(source);
  throw Error(path + ": holds no .pcd files, no FRAME_rgb.tiff + FRAME_depth.tiff pairs and no TUM lists "
              "(associations.txt, or rgb.txt and depth.txt); aom import reads those");
}

/// Width and height of the source's frames, for intrinsics given without them.
std::pair<int, int> frameSize(const Source& source) {
  if (source.grid) return {source.grid->K.width, source.grid->K.height};
  return imageSize(source.frames.front().name);
}

Intrinsics chooseIntrinsics(const Source& source, const ImportOptions& o, std::string& how) {
  const int given = int(o.fx.has_value()) + int(o.fy.has_value()) + int(o.cx.has_value()) + int(o.cy.has_value());
  if (given != 0 && given != 4) throw Error("--fx --fy --cx --cy: give all four or none");
  if (given == 4 || !o.intrinsics_file.empty() || !o.tum_camera.empty()) {
    const auto [width, height] = frameSize(source);
    Intrinsics K;
    if (given == 4) {
      K.width = width, K.height = height, K.fx = *o.fx, K.fy = *o.fy, K.cx = *o.cx, K.cy = *o.cy;
      how = "given (--fx --fy --cx --cy)";
    } else if (!o.intrinsics_file.empty()) {
      K = intrinsicsFromFile(o.intrinsics_file, width, height, &how);
    } else {
      K = tumCamera(o.tum_camera);
      how = "the TUM benchmark's published calibration of " + o.tum_camera;
      if (K.width != width || K.height != height)
        throw Error("--tum-camera " + o.tum_camera + ": 640 x 480 intrinsics but the frames are " + std::to_string(width) +
                    " x " + std::to_string(height));
    }
    if (source.grid)
      how += printed(" (the clouds' grid gives fx %.2f fy %.2f cx %.2f cy %.2f)", source.grid->K.fx, source.grid->K.fy,
                     source.grid->K.cx, source.grid->K.cy);
    return K;
  }
  if (source.grid) {
    how = printed("fitted to the organised grid of the first cloud (u = fx x/z + cx over %.0f points, RMS %.4f px)",
                  double(source.grid->points), source.grid->rms_px);
    return source.grid->K;
  }
  if (source.format == "tum")
    throw Error(source.frames.front().name + ": a TUM folder does not carry its intrinsics; give --tum-camera fr1, fr2 "
                "or fr3 (the benchmark's published calibrations), --fx --fy --cx --cy, or --intrinsics FILE");
  throw Error(source.frames.front().name + ": TIFF pairs do not carry their intrinsics; give --fx --fy --cx --cy, or "
              "--intrinsics FILE (a camera.yaml, PCL's grabber .xml of the frame, or an organised .pcd of the same "
              "camera, whose grid gives them)");
}

void requireEmptyFolder(const std::string& out) {
  if (fs::exists(out) && !(fs::is_directory(out) && fs::is_empty(out)))
    throw Error(out + ": exists and is not an empty folder; aom import writes a new recording (give a new --out)");
}

}  // namespace

Intrinsics tumCamera(const std::string& name) {
  // https://cvg.cit.tum.de/data/datasets/rgbd-dataset/file_formats (colour camera, 640 x 480).
  Intrinsics K;
  if (name == "fr1") K.fx = 517.3, K.fy = 516.5, K.cx = 318.6, K.cy = 255.3;
  else if (name == "fr2") K.fx = 520.9, K.fy = 521.0, K.cx = 325.1, K.cy = 249.7;
  else if (name == "fr3") K.fx = 535.4, K.fy = 539.2, K.cx = 320.1, K.cy = 247.6;
  else throw Error("--tum-camera " + name + ": unknown; the TUM benchmark's cameras are fr1, fr2 and fr3");
  return K;
}

ImportResult importFrames(const std::string& source_path, const std::string& out, const ImportOptions& options) {
  requireEmptyFolder(out);
  Source source = findSource(source_path);
  ImportResult result;
  result.format = source.format;
  result.notes = source.notes;
  result.K = chooseIntrinsics(source, options, result.intrinsics_source);

  RgbdFrame first = source.frames.front().load(result.K);
  const TablePlane plane = estimateTablePlane(first);
  result.notes.push_back(printed("table plane of the first frame: %.1f%% of the pixels with depth, RMS %.1f mm, camera "
                                 "%.3f m above it, seen at %.1f deg",
                                 plane.inlier_share * 100, plane.rms_mm, plane.distance, plane.facing_deg));
  if (!options.calibration.empty()) {
    result.T_W_C = recording::readCameraFile(options.calibration).T_W_C;
    result.pose_source = "T_W_C from " + options.calibration;
    const CalibrationCheck check = checkCalibration(first, plane, result.T_W_C);
    (check.agrees ? result.notes : result.warnings).push_back(check.message);
  } else {
    const TableFromData table = tableFrameFromData(first, plane, objectsAbovePlane(first, plane, {}));
    result.T_W_C = table.T_W_C;
    result.pose_source = "T_W_C from the table plane of the first frame (no calibration; " + table.reason + ")";
  }

  recording::Writer writer(out, "aom import " + source_path + " (" + source.format + ", " +
                                    std::to_string(source.frames.size()) + " frames; intrinsics " +
                                    result.intrinsics_source + "; " + result.pose_source + ")");
  for (std::size_t i = 0; i < source.frames.size(); ++i) {
    RgbdFrame frame = i == 0 ? std::move(first) : source.frames[i].load(result.K);
    frame.T_W_C = result.T_W_C;
    frame.index = i;
    frame.stamp = source.frames[i].stamp;
    writer.addFrame(frame, nullptr);
  }
  result.frames = source.frames.size();
  if (writer.depthsOutOfRange() > 0)
    result.warnings.push_back(std::to_string(writer.depthsOutOfRange()) +
                              " depth values beyond the 16-bit TUM range (13.1 m) were stored as no return");
  return result;
}

}  // namespace aom::scene
