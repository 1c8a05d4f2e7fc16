#include "push_scale.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace aom::push_planners {
namespace {

std::string mm(double metres) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(0) << 1000.0 * metres << " mm";
  return out.str();
}

PushSetting given(double value, const char* key) {
  return {value, false, std::string(key) + " " + mm(value) + " from the config"};
}

// A push at height h slides the object rather than tipping it while h mu < d.
constexpr double kMaxTableFriction = 0.7;  // cardboard, plastic, wood on a table top: 0.2-0.6
constexpr double kSafety = 0.8;

/// Rounded to the millimetre: the same stance seen again derives the same value.
double roundMm(double metres) { return std::round(metres * 1000.0) / 1000.0; }

}  // namespace

PushScale derivePushScale(const StanceSize& size, double given_height, double given_distance, double given_inset) {
  PushScale scale;
  const double narrow = 2.0 * size.half_narrow;
  const std::string seen = "the first view of this stance shows a footprint " + mm(narrow) + " x " +
                           mm(2.0 * size.half_wide) + " and its top " + mm(size.top) + " above the table";
  if (given_height > 0) {
    scale.height = given(given_height, "push_height");
  } else {
    const double tip = kSafety / kMaxTableFriction * size.half_narrow, half_top = 0.5 * size.top;
    const double value = roundMm(std::max(0.01, std::min(tip, half_top)));
    scale.height = {value, true,
                    seen + "; " + (tip <= half_top ? "below 0.8 x (narrower half footprint) / (table friction 0.7 at most) it slides, not tips"
                                                   : "half its height") +
                        (std::min(tip, half_top) < 0.01 ? " (10 mm at least: the fingers' lowest reach)" : "")};
  }
  if (given_distance > 0) {
    scale.distance = given(given_distance, "push_distance");
  } else {
    scale.distance = {roundMm(std::clamp(0.4 * narrow, 0.015, 0.05)), true,
                      seen + "; 0.4 of the narrower side, within 15-50 mm, is a step registration follows"};
  }
  if (given_inset > 0) {
    scale.inset = given(given_inset, "edge_inset");
  } else {
    scale.inset = {roundMm(std::clamp(0.15 * narrow, 0.005, 0.02)), true,
                   seen + "; 0.15 of the narrower side, within 5-20 mm, meets the face and keeps the lever"};
  }
  return scale;
}

}  // namespace aom::push_planners
