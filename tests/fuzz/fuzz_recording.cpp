// Recordings (aom run --record, replay_camera, aom import's output). The first
// byte chooses the reader, the rest is its file:
//   0 camera.yaml (readCameraFile)     1 actions.jsonl (readActions)
//   2 motion_estimates.jsonl           3 colour PNG (readRgbPng; byte 1, 2: width, height)
//   4 depth PNG (readDepthPng; ditto)  5 rgb.txt / depth.txt (readFileList)
//   6 associations.txt                 7 groundtruth.txt (readTrajectory)
//   8 a whole recording folder: camera.yaml, rgb.txt, depth.txt, actions.jsonl,
//     groundtruth.txt, motion_estimates.jsonl, each after a line "#--file--";
//     its images (rgb/00000N.png, depth/00000N.png, N < 3) are valid 32 x 24
//     PNGs; Reader, checkImages and the first frames are read
//   9 that folder with valid text files and rgb/000000.png = the rest
#include <aom/errors.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "aom/recording/recording.hpp"
#include "fuzz_support.hpp"

namespace {
namespace fs = std::filesystem;
using namespace aom;

const char* const kCamera =
    "width: 32\nheight: 24\nfx: 40\nfy: 40\ncx: 16\ncy: 12\ndepth_factor: 5000\n"
    "T_W_C: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.5, 0, 0, 0, 1]\n";
const char* const kRgbList = "# color images\n1.500000 rgb/000000.png\n1.750000 rgb/000001.png\n";
const char* const kDepthList = "# depth maps\n1.500000 depth/000000.png\n1.750000 depth/000001.png\n";

/// Writes the folder's images once and returns its path.
const fs::path& folder() {
  static const fs::path path = [] {
    const fs::path dir = fuzz::scratch("recording") / "rec";
    fs::create_directories(dir / "rgb"), fs::create_directories(dir / "depth");
    RgbdFrame frame;
    frame.intrinsics.width = 32, frame.intrinsics.height = 24;
    frame.intrinsics.fx = frame.intrinsics.fy = 40, frame.intrinsics.cx = 16, frame.intrinsics.cy = 12;
    frame.rgb.assign(32 * 24 * 3, 128);
    frame.depth.assign(32 * 24, 0.5f);
    for (int i = 0; i < 3; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", i);
      recording::writeRgbPng((dir / "rgb" / name).string(), frame);
      recording::writeDepthPng((dir / "depth" / name).string(), frame, recording::kDepthFactor);
    }
    return dir;
  }();
  return path;
}

void readFolder(const std::vector<std::string_view>& files) {
  const char* const names[] = {"camera.yaml", "rgb.txt", "depth.txt", "actions.jsonl", "groundtruth.txt",
                               "motion_estimates.jsonl"};
  for (std::size_t i = 0; i < 6; ++i) {
    const fs::path file = folder() / names[i];
    if (i < files.size())
      fuzz::write(file, files[i]);
    else
      fs::remove(file);
  }
  const recording::Reader reader(folder().string());
  reader.checkImages();
  for (std::size_t i = 0; i < std::min<std::size_t>(reader.frameCount(), 3); ++i) (void)reader.frame(i);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view body(reinterpret_cast<const char*>(data) + 1, size - 1);
  const fs::path& dir = fuzz::scratch("recording");
  try {
    switch (data[0] % 10) {
      case 0: (void)recording::readCameraFile(fuzz::write(dir / "camera.yaml", body)); break;
      case 1: (void)recording::readActions(fuzz::write(dir / "actions.jsonl", body)); break;
      case 2: (void)recording::readEstimates(fuzz::write(dir / "motion_estimates.jsonl", body)); break;
      case 3:
      case 4: {
        if (body.size() < 2) break;
        const int width = 1 + std::uint8_t(body[0]) % 64, height = 1 + std::uint8_t(body[1]) % 64;
        const std::string path = fuzz::write(dir / "image.png", body.substr(2));
        if (data[0] % 10 == 3)
          (void)recording::readRgbPng(path, width, height);
        else
          (void)recording::readDepthPng(path, width, height, recording::kDepthFactor);
        break;
      }
      case 5: (void)recording::readFileList(fuzz::write(dir / "rgb.txt", body)); break;
      case 6: (void)recording::readAssociations(fuzz::write(dir / "associations.txt", body)); break;
      case 7: (void)recording::readTrajectory(fuzz::write(dir / "groundtruth.txt", body)); break;
      case 8: readFolder(fuzz::split(data + 1, size - 1, "\n#--file--\n")); break;
      case 9: {
        readFolder({kCamera, kRgbList, kDepthList});
        const fs::path image = folder() / "rgb" / "000000.png";
        const std::string kept = [&] {
          std::ifstream in(image, std::ios::binary);
          return std::string(std::istreambuf_iterator<char>(in), {});
        }();
        fuzz::write(image, body);
        try {
          readFolder({kCamera, kRgbList, kDepthList});
        } catch (const Error&) {
          fuzz::write(image, kept);
          throw;
        }
        fuzz::write(image, kept);
        break;
      }
    }
  } catch (const Error&) {
  }
  return 0;
}
