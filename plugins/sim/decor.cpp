#include "decor.hpp"

#include <algorithm>

#include <aom/errors.hpp>
#include <opencv2/imgproc.hpp>
#ifdef AOM_SIM_HAVE_ARUCO
#include <opencv2/aruco/charuco.hpp>
#endif

namespace aom::sim {

namespace {

RenderMesh quad(const std::array<Eigen::Vector3d, 4>& corners, double uv_scale_u, double uv_scale_v) {
  RenderMesh mesh;
  const Eigen::Vector2f uvs[4] = {{0, 0}, {float(uv_scale_u), 0}, {float(uv_scale_u), float(uv_scale_v)}, {0, float(uv_scale_v)}};
  for (int i = 0; i < 4; ++i) {
    mesh.positions.push_back(corners[i].cast<float>());
    mesh.uvs.push_back(uvs[i]);
  }
  mesh.faces = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

/// Light wood with fine grain; tiles without visible seams at this scale.
std::shared_ptr<Texture> woodTexture(std::mt19937_64& rng) {
  auto texture = std::make_shared<Texture>();
  texture->width = texture->height = 256;
  texture->rgb.resize(256 * 256 * 3);
  std::normal_distribution<double> grain(0.0, 6.0);
  for (int y = 0; y < 256; ++y) {
    const double band = 10.0 * std::sin(2.0 * M_PI * y / 64.0) + grain(rng);
    for (int x = 0; x < 256; ++x) {
      const double n = band + grain(rng) * 0.5;
      const int i = 3 * (y * 256 + x);
      texture->rgb[i] = std::uint8_t(std::clamp(196.0 + n, 0.0, 255.0));
      texture->rgb[i + 1] = std::uint8_t(std::clamp(160.0 + n, 0.0, 255.0));
      texture->rgb[i + 2] = std::uint8_t(std::clamp(118.0 + n, 0.0, 255.0));
    }
  }
  return texture;
}

/// A printed sheet: a base colour with stripes, dots and blocks, different per sheet.
std::shared_ptr<Texture> sheetTexture(std::mt19937_64& rng) {
  auto texture = std::make_shared<Texture>();
  texture->width = 210;
  texture->height = 297;
  texture->rgb.assign(std::size_t(210 * 297 * 3), 255);
  std::uniform_int_distribution<int> channel(30, 230), x_pos(0, 209), y_pos(0, 296), size(4, 40), count(25, 60);
  const Rgb base{std::uint8_t(channel(rng)), std::uint8_t(channel(rng)), std::uint8_t(channel(rng))};
  auto put = [&](int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= 210 || y >= 297) return;
    const int i = 3 * (y * 210 + x);
    texture->rgb[i] = c.r, texture->rgb[i + 1] = c.g, texture->rgb[i + 2] = c.b;
  };
  for (int y = 0; y < 297; ++y)
    for (int x = 0; x < 210; ++x) put(x, y, base);
  const int marks = count(rng);
  for (int m = 0; m < marks; ++m) {
    const Rgb c{std::uint8_t(channel(rng)), std::uint8_t(channel(rng)), std::uint8_t(channel(rng))};
    const int cx = x_pos(rng), cy = y_pos(rng), w = size(rng), h = size(rng);
    const bool round = m % 3 == 0;
    for (int y = -h; y <= h; ++y)
      for (int x = -w; x <= w; ++x)
        if (!round || x * x * h * h + y * y * w * w <= w * w * h * h) put(cx + x, cy + y, c);
  }
  return texture;
}

}  // namespace

RenderMesh boxMesh(const Eigen::Vector3d& h) {
  RenderMesh mesh;
  for (int i = 0; i < 8; ++i)
    mesh.positions.emplace_back(float(i & 1 ? h.x() : -h.x()), float(i & 2 ? h.y() : -h.y()), float(i & 4 ? h.z() : -h.z()));
  mesh.faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

std::vector<Decor> makeDecor(const DecorConfig& config, std::mt19937_64& rng) {
  std::vector<Decor> decor;
  const double hx = config.table_size.x() / 2, hy = config.table_size.y() / 2, h = config.table_height;
  auto wood = woodTexture(rng);
  // Table top, textured every 0.25 m.
  decor.push_back({quad({{{-hx, -hy, 0}, {hx, -hy, 0}, {hx, hy, 0}, {-hx, hy, 0}}}, 2 * hx / 0.25, 2 * hy / 0.25), wood, {}});
  RenderMesh sides = boxMesh({hx, hy, 0.02});
  for (auto& p : sides.positions) p.z() -= 0.02f;
  decor.push_back({sides, nullptr, {150, 110, 80}});
  for (const int sx : {-1, 1})
    for (const int sy : {-1, 1}) {
      RenderMesh leg = boxMesh({0.03, 0.03, (h - 0.04) / 2});
      for (auto& p : leg.positions) p += Eigen::Vector3f(float(sx * (hx - 0.05)), float(sy * (hy - 0.05)), float(-0.04 - (h - 0.04) / 2));
      decor.push_back({leg, nullptr, {120, 90, 60}});
    }
  decor.push_back({quad({{{-5, -5, -h}, {5, -5, -h}, {5, 5, -h}, {-5, 5, -h}}}, 1, 1), nullptr, {110, 110, 115}});

  // Sheets: A4 or A5, anywhere on the table but not under the object (nor over the board).
  std::uniform_real_distribution<double> x(-hx + 0.12, hx - 0.12), y(-hy + 0.12, hy - 0.12), yaw(-M_PI, M_PI);
  std::bernoulli_distribution a5(0.4);
  const double board_radius =
      config.board ? 0.5 * std::hypot((config.board->squares_x + 1) * config.board->square,
                                      (config.board->squares_y + 1) * config.board->square)
                   : 0.0;
  for (int placed = 0, tries = 0; placed < config.sheets && tries < 200 * (config.sheets + 1); ++tries) {
    const Eigen::Vector2d centre(x(rng), y(rng));
    if ((centre - config.keep_clear_centre).norm() < config.keep_clear_radius + 0.15) continue;
    if (config.board && (centre - config.board->centre).norm() < board_radius + 0.15) continue;
    const auto overLandmark = [&](const LandmarkSheet& sheet) {
      return (centre - sheet.centre).norm() < 0.5 * sheet.size.norm() + 0.15;
    };
    if (std::any_of(config.landmark_sheets.begin(), config.landmark_sheets.end(), overLandmark)) continue;
    const double scale = a5(rng) ? 0.7071 : 1.0;
    const double w = 0.105 * scale, l = 0.1485 * scale, angle = yaw(rng);
    const Eigen::Rotation2Dd R(angle);
    std::array<Eigen::Vector3d, 4> corners;
    const Eigen::Vector2d local[4] = {{-w, -l}, {w, -l}, {w, l}, {-w, l}};
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d p = centre + R * local[i];
      corners[i] = {p.x(), p.y(), 0.0005 + 0.0001 * placed};  // paper thickness, no z-fighting
    }
    decor.push_back({quad(corners, 1, 1), sheetTexture(rng), {}});
    ++placed;
  }
  if (config.board) decor.push_back(makeBoard(*config.board));
  for (const LandmarkSheet& sheet : config.landmark_sheets) decor.push_back(makeLandmarkSheet(sheet));
  return decor;
}

Decor makeLandmarkSheet(const LandmarkSheet& sheet) {
  return {quad(rectangleCorners(sheet.centre, sheet.yaw_deg, sheet.size, sheet.height), 1, 1), nullptr, {245, 245, 242}};
}

Decor makeBoard(const CharucoBoard& board) {
  const auto& names = arucoDictionaries();
  const auto found = std::find(names.begin(), names.end(), board.dictionary);
  if (found == names.end())
    throw ConfigError("board_dictionary", "unknown ArUco dictionary '" + board.dictionary + "'; use one of OpenCV's "
                                          "predefined ones, e.g. DICT_4X4_50");
#ifdef AOM_SIM_HAVE_ARUCO
  // Drawn at 10 px per mm and averaged down to 1 texel per mm, so that texel i
  // covers [i, i + 1) mm of the board within a twentieth of a millimetre.
  constexpr int kFine = 10;
  const int square_px = int(std::lround(board.square * 1000.0));
  if (std::abs(square_px - board.square * 1000.0) > 1e-6)
    throw ConfigError("board_square", "the simulated board needs a whole number of millimetres per square; got " +
                                          std::to_string(board.square * 1000.0) + " mm");
  const int margin_px = square_px / 2;
  const auto dictionary = cv::aruco::getPredefinedDictionary(
      cv::aruco::PREDEFINED_DICTIONARY_NAME(int(found - names.begin())));
  const auto charuco =
      cv::aruco::CharucoBoard::create(board.squares_x, board.squares_y, float(board.square), float(board.marker), dictionary);
  const cv::Size fine((board.squares_x * square_px + 2 * margin_px) * kFine, (board.squares_y * square_px + 2 * margin_px) * kFine);
  cv::Mat drawn, coarse, rgb;
  charuco->draw(fine, drawn, margin_px * kFine, 1);
  cv::resize(drawn, coarse, cv::Size(fine.width / kFine, fine.height / kFine), 0, 0, cv::INTER_AREA);
  cv::cvtColor(coarse, rgb, cv::COLOR_GRAY2RGB);
  auto texture = std::make_shared<Texture>();
  texture->width = rgb.cols;
  texture->height = rgb.rows;
  texture->rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  // Quad corners in the board frame: uv (0, 0) is the image's bottom-left, i.e. board (-m, H + m).
  const double m = margin_px / 1000.0, w = board.squares_x * board.square, h = board.squares_y * board.square;
  const Pose3 T_W_B = boardPose(board);
  const std::array<Eigen::Vector3d, 4> corners{T_W_B * Eigen::Vector3d(-m, h + m, 0), T_W_B * Eigen::Vector3d(w + m, h + m, 0),
                                               T_W_B * Eigen::Vector3d(w + m, -m, 0), T_W_B * Eigen::Vector3d(-m, -m, 0)};
  return {quad(corners, 1, 1), texture, {}};
#else
  throw ConfigError("calibration_board", "this build of the simulation has no OpenCV aruco (libopencv-contrib-dev); "
                                         "install it (scripts/install-deps.sh) and rebuild");
#endif
}

}  // namespace aom::sim
