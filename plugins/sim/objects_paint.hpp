#pragma once
// Texture painting for the generated objects: a portable random source, an
// atlas layout and packaging-like motifs (panels, text, logos, stripes, marks)
// drawn with OpenCV on an RGB image. Internal to aom_sim_core: only its .cpp
// files include this header (it needs OpenCV's include path).
#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

namespace aom::sim::paint {

/// Uniform numbers from std::mt19937. The standard fixes mt19937's output
/// sequence but not what std::uniform_*_distribution make of it, so the
/// mapping is done here: the textures are then identical with every standard
/// library, not only with the one they were first generated with.
class Rng {
 public:
  explicit Rng(std::uint32_t seed) : engine_(seed) {}
  /// In [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * (double(engine_()) / 4294967296.0); }
  /// In [lo, hi], both included. The modulo bias (< 1e-6 for our ranges) is harmless.
  int integer(int lo, int hi) { return lo + int(engine_() % std::uint32_t(hi - lo + 1)); }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  /// Log-uniform in [lo, hi): as many marks of 2-4 mm as of 15-30 mm per octave.
  double logUniform(double lo, double hi);
  template <class T>
  const T& pick(const std::vector<T>& items) { return items[std::size_t(integer(0, int(items.size()) - 1))]; }

 private:
  std::mt19937 engine_;
};

/// Colours of one design, as RGB in cv::Scalar (channel 0 = red).
struct Palette {
  cv::Scalar base;
  std::vector<cv::Scalar> shades;   ///< panel colours, close to the base
  std::vector<cv::Scalar> inks;     ///< text and most small marks
  std::vector<cv::Scalar> accents;  ///< logos, stripes and a few marks
};

/// Shelf packing of rectangular regions into one atlas. Each region gets
/// `padding` texels on every side which the painter fills like the region
/// itself, so that bilinear sampling at a face's edge never reads a
/// neighbouring face (no bleeding) and there is no dark seam either.
class AtlasLayout {
 public:
  AtlasLayout(int max_width, int padding) : max_width_(max_width), padding_(padding) {}
  /// Adds a region whose visible part is width x height texels; returns its index.
  int add(int width, int height);
  int width() const { return width_; }
  int height() const { return shelf_y_ + shelf_height_; }
  cv::Rect visible(int region) const;  ///< the part the UVs cover
  cv::Rect padded(int region) const;   ///< visible plus padding: what to paint

 private:
  int max_width_;
  int padding_;
  int width_ = 0;
  int cursor_x_ = 0;
  int shelf_y_ = 0;
  int shelf_height_ = 0;
  std::vector<cv::Rect> padded_;
};

/// Rows of text-like marks in `area`: random words with real letter shapes
/// (Hershey fonts) and bar-code-like strokes of varying widths.
void drawTextRows(cv::Mat& image, const cv::Rect& area, double glyph_px, const cv::Scalar& ink, Rng& rng);
/// A logo: a filled disc, a ring and a star-like polygon of `shape` colour.
void drawLogo(cv::Mat& image, cv::Point2d centre, double radius_px, const cv::Scalar& disc,
              const cv::Scalar& shape, Rng& rng);
/// Parallel bands of random widths (between min_px and max_px) alternating two colours.
void drawStripes(cv::Mat& image, const cv::Rect& area, bool vertical, double min_px, double max_px,
                 const cv::Scalar& a, const cv::Scalar& b, Rng& rng);
/// `count` random discs, boxes, rings, bars and triangles of sizes log-uniform in [min_px, max_px].
void drawMarks(cv::Mat& image, int count, double min_px, double max_px, const std::vector<cv::Scalar>& colours,
               Rng& rng);

/// A whole packaging face (one box side or a can label): panels of the shades,
/// a band of stripes, a logo, blocks of text and marks of 2-30 mm, laid out at
/// random so that no two faces and no two places look alike.
void paintPackagingFace(cv::Mat image, const Palette& palette, double px_per_mm, Rng& rng);

/// A grey metal disc (can lid or bottom) inscribed in `image`: concentric
/// rings, a rim and a stamped code so that it is not rotationally symmetric.
void paintMetalCap(cv::Mat image, double px_per_mm, Rng& rng);

}  // namespace aom::sim::paint
