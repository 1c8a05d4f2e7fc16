#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "html.hpp"

namespace aom::report {
namespace {

const char* const kColours[] = {"#0072B2", "#E69F00", "#009E73", "#CC79A7", "#D55E00", "#56B4E9", "#F0E442", "#000000"};
const char* kText = "font-family='sans-serif' font-size='11' fill='#333'";

/// Coordinates as short, reproducible text.
std::string at(double v) { return fixed(v, 1); }

struct Frame {
  double left = 58, right = 14, top = 38, bottom = 40;
  double width = 0, height = 0;
  double x_low = 0, x_high = 1, y_low = 0, y_high = 1;
  double x(double v) const { return left + (width - left - right) * (v - x_low) / (x_high - x_low); }
  double y(double v) const { return top + (height - top - bottom) * (y_high - v) / (y_high - y_low); }
  double plotBottom() const { return height - bottom; }
};

void padRange(double& low, double& high) {
  if (!std::isfinite(low) || !std::isfinite(high)) low = 0, high = 1;
  if (high - low < 1e-12 * std::max(1.0, std::abs(high))) {
    const double pad = std::max(std::abs(high) * 0.05, 1e-6);
    low -= pad, high += pad;
  }
}

void header(std::ostringstream& svg, const Frame& f, const std::string& title) {
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << at(f.width) << "' height='" << at(f.height)
      << "' viewBox='0 0 " << at(f.width) << " " << at(f.height) << "' role='img' aria-label='" << escaped(title)
      << "'><rect width='100%' height='100%' fill='#fff'/>";
  svg << "<text x='4' y='14' " << kText << " font-weight='bold'>" << escaped(title) << "</text>";
}

/// Legend entries left to right, on more lines when they do not fit; returns
/// the lines used, so the plot starts below them.
int legend(std::ostringstream* svg, const Frame& f, const std::vector<std::string>& names,
           const std::vector<std::string>& colours) {
  double x = f.left;
  int line = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i].empty()) continue;
    const double w = 26 + 6.2 * double(names[i].size());
    if (x > f.left && x + w > f.width - f.right) x = f.left, ++line;
    if (svg != nullptr)
      *svg << "<rect x='" << at(x) << "' y='" << 20 + 14 * line << "' width='10' height='10' fill='" << colours[i]
           << "'/><text x='" << at(x + 14) << "' y='" << 29 + 14 * line << "' " << kText << ">" << escaped(names[i])
           << "</text>";
    x += w;
  }
  return line + 1;
}

void yAxis(std::ostringstream& svg, const Frame& f, const std::string& label) {
  for (const double t : niceTicks(f.y_low, f.y_high)) {
    svg << "<line x1='" << at(f.left) << "' x2='" << at(f.width - f.right) << "' y1='" << at(f.y(t)) << "' y2='"
        << at(f.y(t)) << "' stroke='#e8e8e8'/><text x='" << at(f.left - 5) << "' y='" << at(f.y(t) + 4) << "' " << kText
        << " text-anchor='end'>" << shown(t, 6) << "</text>";
  }
  svg << "<line x1='" << at(f.left) << "' x2='" << at(f.left) << "' y1='" << at(f.top) << "' y2='" << at(f.plotBottom())
      << "' stroke='#888'/>";
  svg << "<text transform='translate(12 " << at((f.top + f.plotBottom()) / 2) << ") rotate(-90)' " << kText
      << " text-anchor='middle'>" << escaped(label) << "</text>";
}

void xAxis(std::ostringstream& svg, const Frame& f, const std::string& label, bool integer) {
  for (const double t : niceTicks(f.x_low, f.x_high, 8)) {
    if (integer && std::abs(t - std::round(t)) > 1e-9) continue;
    svg << "<line x1='" << at(f.x(t)) << "' x2='" << at(f.x(t)) << "' y1='" << at(f.plotBottom()) << "' y2='"
        << at(f.plotBottom() + 4) << "' stroke='#888'/><text x='" << at(f.x(t)) << "' y='" << at(f.plotBottom() + 15)
        << "' " << kText << " text-anchor='middle'>" << shown(t) << "</text>";
  }
  svg << "<line x1='" << at(f.left) << "' x2='" << at(f.width - f.right) << "' y1='" << at(f.plotBottom()) << "' y2='"
      << at(f.plotBottom()) << "' stroke='#888'/>";
  svg << "<text x='" << at((f.left + f.width - f.right) / 2) << "' y='" << at(f.height - 6) << "' " << kText
      << " text-anchor='middle'>" << escaped(label) << "</text>";
}

std::string hover(const Series& s, const PlotPoint& p) {
  return p.title.empty() ? s.name + ": " + shown(p.x) + ", " + shown(p.y) : p.title;
}

void drawSeries(std::ostringstream& svg, const Frame& f, const Series& s) {
  const bool line = s.style == Series::Style::Line || s.style == Series::Style::LineAndDots;
  if (line && s.points.size() > 1) {
    svg << "<polyline fill='none' stroke='" << s.colour << "' stroke-width='1.4' points='";
    for (const auto& p : s.points) svg << at(f.x(p.x)) << "," << at(f.y(p.y)) << " ";
    svg << "'/>";
  }
  if (s.style == Series::Style::Line && s.points.size() > 1) return;
  for (const auto& p : s.points) {
    const double x = f.x(p.x), y = f.y(p.y);
    if (s.style == Series::Style::Crosses)
      svg << "<path d='M" << at(x - 4) << " " << at(y - 4) << "l8 8m0 -8l-8 8' stroke='" << s.colour
          << "' stroke-width='2'><title>" << escaped(hover(s, p)) << "</title></path>";
    else
      svg << "<circle cx='" << at(x) << "' cy='" << at(y) << "' r='2.6' fill='" << s.colour << "'><title>"
          << escaped(hover(s, p)) << "</title></circle>";
  }
}

}  // namespace

const char* seriesColour(std::size_t i) { return kColours[i % (sizeof kColours / sizeof *kColours)]; }

std::vector<double> niceTicks(double low, double high, int target) {
  const double span = high - low;
  if (!(span > 0) || !std::isfinite(span)) return {low};
  const double raw = span / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / power;
  const double step = r < 1.5 ? power : r < 3.5 ? 2 * power : r < 7.5 ? 5 * power : 10 * power;
  std::vector<double> ticks;
  for (double t = std::ceil(low / step - 1e-9) * step; t <= high + step * 1e-9; t += step)
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0 : t);
  return ticks;
}

std::string svgPlot(const Plot& plot) {
  Frame f;
  f.width = plot.width, f.height = plot.height;
  double x_low = INFINITY, x_high = -INFINITY, y_low = plot.y_from_zero ? 0 : INFINITY, y_high = -INFINITY;
  for (const auto& s : plot.series)
    for (const auto& p : s.points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      x_low = std::min(x_low, p.x), x_high = std::max(x_high, p.x);
      y_low = std::min(y_low, p.y), y_high = std::max(y_high, p.y);
    }
  std::ostringstream svg;
  header(svg, f, plot.title);
  if (!std::isfinite(x_low)) {
    svg << "<text x='" << at(f.width / 2) << "' y='" << at(f.height / 2) << "' " << kText << " text-anchor='middle'>"
        << escaped(plot.empty_note.empty() ? "no data recorded" : plot.empty_note) << "</text></svg>";
    return svg.str();
  }
  padRange(x_low, x_high);
  if (plot.integer_x) x_low -= 0.5, x_high += 0.5;
  padRange(y_low, y_high);
  f.x_low = x_low, f.x_high = x_high, f.y_low = y_low, f.y_high = y_high + (y_high - y_low) * 0.06;
  std::vector<std::string> names, colours;
  for (const auto& s : plot.series) names.push_back(s.name), colours.push_back(s.colour);
  f.top += 14 * (legend(nullptr, f, names, colours) - 1);
  legend(&svg, f, names, colours);
  yAxis(svg, f, plot.y_label);
  xAxis(svg, f, plot.x_label, plot.integer_x);
  for (const auto& b : plot.boundaries)
    svg << "<line x1='" << at(f.x(b.x)) << "' x2='" << at(f.x(b.x)) << "' y1='" << at(f.top) << "' y2='"
        << at(f.plotBottom()) << "' stroke='#999' stroke-dasharray='4 3'/><text x='" << at(f.x(b.x) + 3) << "' y='"
        << at(f.top + 10) << "' font-family='sans-serif' font-size='10' fill='#777'>" << escaped(b.label) << "</text>";
  for (const auto& s : plot.series) drawSeries(svg, f, s);
  svg << "</svg>";
  return svg.str();
}

std::string svgBars(const BarPlot& plot) {
  Frame f;
  f.width = plot.width, f.height = plot.height;
  double high = 0;
  for (const auto& g : plot.groups)
    for (const double v : g.values)
      if (std::isfinite(v)) high = std::max(high, v);
  f.y_low = 0, f.y_high = high > 0 ? high * 1.08 : 1;
  std::ostringstream svg;
  header(svg, f, plot.title);
  std::vector<std::string> colours;
  for (std::size_t i = 0; i < plot.series.size(); ++i) colours.push_back(seriesColour(i));
  f.top += 14 * (legend(nullptr, f, plot.series, colours) - 1);
  legend(&svg, f, plot.series, colours);
  yAxis(svg, f, plot.y_label);
  const double plot_w = f.width - f.left - f.right;
  const double group_w = plot_w / double(std::max<std::size_t>(1, plot.groups.size()));
  const double bar_w = std::min(40.0, 0.7 * group_w / double(std::max<std::size_t>(1, plot.series.size())));
  for (std::size_t g = 0; g < plot.groups.size(); ++g) {
    const double centre = f.left + group_w * (double(g) + 0.5);
    const double first = centre - bar_w * double(plot.series.size()) / 2;
    for (std::size_t s = 0; s < plot.groups[g].values.size(); ++s) {
      const double v = plot.groups[g].values[s];
      if (!std::isfinite(v)) continue;
      svg << "<rect x='" << at(first + bar_w * double(s)) << "' y='" << at(f.y(v)) << "' width='" << at(bar_w - 2)
          << "' height='" << at(f.plotBottom() - f.y(v)) << "' fill='" << colours[s % colours.size()] << "'><title>"
          << escaped(plot.groups[g].label + ", " + (s < plot.series.size() ? plot.series[s] : "") + ": " + shown(v, 6))
          << "</title></rect><text x='" << at(first + bar_w * (double(s) + 0.5) - 1) << "' y='" << at(f.y(v) - 3)
          << "' font-family='sans-serif' font-size='10' fill='#333' text-anchor='middle'>" << shown(v, 6) << "</text>";
    }
    svg << "<text x='" << at(centre) << "' y='" << at(f.plotBottom() + 15) << "' " << kText << " text-anchor='middle'>"
        << escaped(plot.groups[g].label) << "</text>";
  }
  svg << "<line x1='" << at(f.left) << "' x2='" << at(f.width - f.right) << "' y1='" << at(f.plotBottom()) << "' y2='"
      << at(f.plotBottom()) << "' stroke='#888'/></svg>";
  return svg.str();
}

}  // namespace aom::report
