#pragma once
// Inline SVG plots for the report pages: lines and dots over x, and grouped
// bars. Styles are attributes, so a plot cut out of the page is a complete
// SVG file; every mark carries a <title> that the browser shows on hover.
#include <string>
#include <vector>

namespace aom::report {

/// Okabe-Ito: distinguishable with the common colour-vision deficiencies.
const char* seriesColour(std::size_t i);

struct PlotPoint {
  double x = 0, y = 0;
  std::string title;  ///< hover text; empty: "name: x, y"
};

struct Series {
  enum class Style { Line, Dots, LineAndDots, Crosses };
  std::string name, colour;
  std::vector<PlotPoint> points;
  Style style = Style::LineAndDots;
};

/// A dashed vertical line across the plot, e.g. where a loop starts.
struct Boundary {
  double x = 0;
  std::string label;
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::vector<Boundary> boundaries;
  double width = 580, height = 240;
  bool y_from_zero = true;
  bool integer_x = false;  ///< ticks at whole numbers only
  std::string empty_note;  ///< shown when no series has a point
};

std::string svgPlot(const Plot& plot);

struct BarGroup {
  std::string label;
  std::vector<double> values;  ///< one per series; NaN: no bar
};

struct BarPlot {
  std::string title, y_label;
  std::vector<std::string> series;  ///< names; colours by index
  std::vector<BarGroup> groups;
  double width = 380, height = 240;
};

std::string svgBars(const BarPlot& plot);

/// Axis ticks at 1, 2 or 5 times a power of ten between low and high.
std::vector<double> niceTicks(double low, double high, int target = 5);

}  // namespace aom::report
