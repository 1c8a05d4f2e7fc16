#include "objects_paint.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

namespace aom::sim::paint {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kLine = cv::LINE_AA;  // smooth edges look like print, and OpenCV's AA is deterministic

cv::Point toPixel(double x, double y) { return {int(std::lround(x)), int(std::lround(y))}; }

int thicknessFor(double px) { return std::max(1, int(std::lround(px))); }

/// A random word of capitals and digits (letters that are easy to tell apart).
std::string randomWord(Rng& rng) {
  static const std::string kLetters = "ABCDEFGHJKLMNPQRSTUVWXYZ0123456789";
  std::string word(std::size_t(rng.integer(2, 8)), ' ');
  for (char& c : word) c = kLetters[std::size_t(rng.integer(0, int(kLetters.size()) - 1))];
  return word;
}

/// One row of words at baseline y; stops where the next word would leave the area.
void drawWordRow(cv::Mat& image, const cv::Rect& area, int baseline, double glyph_px, const cv::Scalar& ink,
                 Rng& rng) {
  static const int kFonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX, cv::FONT_HERSHEY_TRIPLEX,
                               cv::FONT_HERSHEY_COMPLEX};
  const int font = kFonts[rng.integer(0, 3)];
  const double scale = glyph_px / 22.0;  // Hershey capitals are ~22 px high at scale 1
  const int thickness = thicknessFor(glyph_px / 9.0);
  double x = area.x + rng.uniform(0.0, glyph_px);
  for (;;) {
    const std::string word = randomWord(rng);
    int ignored = 0;
    const cv::Size size = cv::getTextSize(word, font, scale, thickness, &ignored);
    if (x + size.width > area.x + area.width) return;
    cv::putText(image, word, toPixel(x, baseline), font, scale, ink, thickness, kLine);
    x += size.width + glyph_px * rng.uniform(0.5, 1.4);
  }
}

/// One row of strokes of varying widths, like small print seen from afar or a bar code.
void drawStrokeRow(cv::Mat& image, const cv::Rect& area, int baseline, double glyph_px, const cv::Scalar& ink,
                   Rng& rng) {
  double x = area.x;
  while (x < area.x + area.width) {
    const double w = glyph_px * rng.uniform(0.12, 0.9);
    const double h = glyph_px * rng.uniform(0.55, 1.0);
    cv::rectangle(image, toPixel(x, baseline - h), toPixel(x + w, baseline), ink, cv::FILLED, kLine);
    x += w + glyph_px * (rng.chance(0.12) ? rng.uniform(1.0, 2.0) : rng.uniform(0.15, 0.6));
  }
}

void drawMark(cv::Mat& image, cv::Point2d c, double size, const cv::Scalar& colour, Rng& rng) {
  switch (rng.integer(0, 4)) {
    case 0:
      cv::circle(image, toPixel(c.x, c.y), std::max(1, int(size / 2)), colour, cv::FILLED, kLine);
      break;
    case 1: {
      const cv::RotatedRect box(c, cv::Size2f(float(size), float(size * rng.uniform(0.3, 1.0))),
                                float(rng.uniform(0.0, 180.0)));
      cv::Point2f corners[4];
      box.points(corners);
      std::vector<cv::Point> polygon;
      for (const cv::Point2f& p : corners) polygon.push_back(toPixel(p.x, p.y));
      cv::fillConvexPoly(image, polygon, colour, kLine);
      break;
    }
    case 2:
      cv::circle(image, toPixel(c.x, c.y), std::max(2, int(size / 2)), colour, thicknessFor(size * 0.12), kLine);
      break;
    case 3: {
      const double angle = rng.uniform(0.0, kPi);
      const cv::Point2d d(std::cos(angle) * size / 2, std::sin(angle) * size / 2);
      cv::line(image, toPixel(c.x - d.x, c.y - d.y), toPixel(c.x + d.x, c.y + d.y), colour,
               thicknessFor(size * 0.15), kLine);
      break;
    }
    default: {
      std::vector<cv::Point> triangle;
      const double start = rng.uniform(0.0, 2 * kPi);
      for (int k = 0; k < 3; ++k) {
        const double a = start + k * 2 * kPi / 3 + rng.uniform(-0.5, 0.5);
        triangle.push_back(toPixel(c.x + std::cos(a) * size / 2, c.y + std::sin(a) * size / 2));
      }
      cv::fillConvexPoly(image, triangle, colour, kLine);
    }
  }
}

/// A random rectangle of the given relative size range, allowed to overhang the image a little.
cv::Rect randomRect(const cv::Size& image, double min_w, double max_w, double min_h, double max_h, Rng& rng) {
  const double w = image.width * rng.uniform(min_w, max_w);
  const double h = image.height * rng.uniform(min_h, max_h);
  const double x = rng.uniform(-0.1 * image.width, image.width - 0.9 * w);
  const double y = rng.uniform(-0.1 * image.height, image.height - 0.9 * h);
  return {int(x), int(y), std::max(1, int(w)), std::max(1, int(h))};
}

}  // namespace

double Rng::logUniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }

int AtlasLayout::add(int width, int height) {
  const int w = width + 2 * padding_;
  const int h = height + 2 * padding_;
  if (cursor_x_ > 0 && cursor_x_ + w > max_width_) {  // start a new shelf
    shelf_y_ += shelf_height_;
    cursor_x_ = 0;
    shelf_height_ = 0;
  }
  padded_.emplace_back(cursor_x_, shelf_y_, w, h);
  cursor_x_ += w;
  shelf_height_ = std::max(shelf_height_, h);
  width_ = std::max(width_, cursor_x_);
  return int(padded_.size()) - 1;
}

cv::Rect AtlasLayout::visible(int region) const {
  const cv::Rect& r = padded_.at(std::size_t(region));
  return {r.x + padding_, r.y + padding_, r.width - 2 * padding_, r.height - 2 * padding_};
}

cv::Rect AtlasLayout::padded(int region) const { return padded_.at(std::size_t(region)); }

void drawTextRows(cv::Mat& image, const cv::Rect& area, double glyph_px, const cv::Scalar& ink, Rng& rng) {
  const double row_px = glyph_px * rng.uniform(1.4, 1.9);
  for (double baseline = area.y + glyph_px; baseline <= area.y + area.height; baseline += row_px) {
    if (rng.chance(0.7)) {
      drawWordRow(image, area, int(baseline), glyph_px, ink, rng);
    } else {
      drawStrokeRow(image, area, int(baseline), glyph_px, ink, rng);
    }
  }
}

void drawLogo(cv::Mat& image, cv::Point2d centre, double radius_px, const cv::Scalar& disc, const cv::Scalar& shape,
              Rng& rng) {
  const cv::Point c = toPixel(centre.x, centre.y);
  cv::circle(image, c, int(radius_px), disc, cv::FILLED, kLine);
  cv::circle(image, c, int(radius_px * 0.84), shape, thicknessFor(radius_px * 0.05), kLine);
  // A star with an odd number of uneven points: it has corners for keypoint
  // detectors and no rotation maps it onto itself.
  const int points = rng.integer(5, 8);
  const double start = rng.uniform(0.0, 2 * kPi);
  std::vector<cv::Point> star;
  for (int k = 0; k < 2 * points; ++k) {
    const double r = radius_px * (k % 2 == 0 ? rng.uniform(0.55, 0.72) : rng.uniform(0.22, 0.38));
    const double a = start + k * kPi / points;
    star.push_back(toPixel(centre.x + r * std::cos(a), centre.y + r * std::sin(a)));
  }
  cv::fillPoly(image, std::vector<std::vector<cv::Point>>{star}, shape, kLine);
  cv::circle(image, c, std::max(1, int(radius_px * 0.12)), disc, cv::FILLED, kLine);
}

void drawStripes(cv::Mat& image, const cv::Rect& area, bool vertical, double min_px, double max_px,
                 const cv::Scalar& a, const cv::Scalar& b, Rng& rng) {
  const double across_end = vertical ? area.x + area.width : area.y + area.height;
  const double along_start = vertical ? area.y : area.x;
  const double along = vertical ? area.height : area.width;
  bool first = true;
  for (double pos = vertical ? area.x : area.y; pos < across_end; first = !first) {
    const double next = std::min(across_end, pos + rng.uniform(min_px, max_px));
    // Ragged ends: every stripe starts and stops somewhere else, so that no two
    // places along the band look alike (plain bands repeat along their length).
    const double from = along_start + along * rng.uniform(0.0, 0.3);
    const double to = along_start + along * rng.uniform(0.7, 1.0);
    const cv::Rect band = vertical ? cv::Rect(toPixel(pos, from), toPixel(next, to))
                                   : cv::Rect(toPixel(from, pos), toPixel(to, next));
    cv::rectangle(image, band, first ? a : b, cv::FILLED);
    pos = next;
  }
}

void drawMarks(cv::Mat& image, int count, double min_px, double max_px, const std::vector<cv::Scalar>& colours,
               Rng& rng) {
  for (int i = 0; i < count; ++i) {
    const cv::Point2d c(rng.uniform(0.0, image.cols), rng.uniform(0.0, image.rows));
    drawMark(image, c, rng.logUniform(min_px, max_px), rng.pick(colours), rng);
  }
}

void paintPackagingFace(cv::Mat image, const Palette& palette, double px_per_mm, Rng& rng) {
  image.setTo(palette.base);
  const cv::Size size = image.size();
  for (int i = rng.integer(2, 4); i > 0; --i) {
    cv::rectangle(image, randomRect(size, 0.25, 0.7, 0.15, 0.5, rng), rng.pick(palette.shades), cv::FILLED);
  }
  const bool vertical = rng.chance(0.5);
  const cv::Rect band =
      vertical ? randomRect(size, 0.1, 0.3, 0.4, 0.8, rng) : randomRect(size, 0.4, 0.8, 0.06, 0.18, rng);
  drawStripes(image, band, vertical, 1.5 * px_per_mm, 8 * px_per_mm, rng.pick(palette.accents),
              rng.pick(palette.shades), rng);
  std::vector<cv::Scalar> marks = palette.inks;
  marks.insert(marks.end(), palette.accents.begin(), palette.accents.end());
  const double area_mm2 = size.area() / (px_per_mm * px_per_mm);
  drawMarks(image, int(area_mm2 / 900), 2 * px_per_mm, 30 * px_per_mm, marks, rng);
  for (int i = rng.integer(2, 4); i > 0; --i) {
    const double glyph_mm = i == 1 ? rng.uniform(8.0, 14.0) : rng.uniform(2.5, 6.0);  // one title, some small print
    drawTextRows(image, randomRect(size, 0.35, 0.85, 0.08, 0.3, rng), glyph_mm * px_per_mm, rng.pick(palette.inks),
                 rng);
  }
  const double radius = std::min(rng.uniform(8.0, 20.0) * px_per_mm, 0.3 * std::min(size.width, size.height));
  drawLogo(image, {rng.uniform(radius, size.width - radius), rng.uniform(radius, size.height - radius)}, radius,
           rng.pick(palette.accents), cv::Scalar(255, 255, 255), rng);
  drawMarks(image, int(area_mm2 / 500), 2 * px_per_mm, 12 * px_per_mm, marks, rng);  // some on top of the text
}

void paintMetalCap(cv::Mat image, double px_per_mm, Rng& rng) {
  image.setTo(cv::Scalar(120, 120, 124));  // outside the disc: never sampled, a neutral grey
  const cv::Point c(image.cols / 2, image.rows / 2);
  const double radius = std::min(image.cols, image.rows) / 2.0;
  cv::circle(image, c, int(radius), cv::Scalar(178, 179, 183), cv::FILLED, kLine);
  for (double f : {0.96, 0.9, 0.8, 0.62}) {
    const double grey = rng.uniform(120.0, 215.0);
    cv::circle(image, c, int(radius * (f + rng.uniform(-0.02, 0.02))), cv::Scalar(grey, grey, grey + 4),
               thicknessFor(rng.uniform(0.4, 1.2) * px_per_mm), kLine);
  }
  // A stamped batch code and a few dents make the lid's rotation observable.
  const cv::Rect code(int(c.x - radius * 0.45), int(c.y - radius * 0.3), int(radius * 0.9), int(radius * 0.5));
  drawTextRows(image, code, 3.0 * px_per_mm, cv::Scalar(70, 70, 74), rng);
  const cv::Rect disc(int(c.x - radius * 0.7), int(c.y - radius * 0.7), int(radius * 1.4), int(radius * 1.4));
  cv::Mat inner = image(disc & cv::Rect(0, 0, image.cols, image.rows));
  drawMarks(inner, 6, 1.5 * px_per_mm, 5 * px_per_mm, {cv::Scalar(140, 140, 145), cv::Scalar(205, 205, 210)}, rng);
}

}  // namespace aom::sim::paint
