#pragma once
// How high, how far and how near its edge to push an object, derived from the
// first view of each stance when the config leaves them at 0. Library-internal.
#include <string>

namespace aom::push_planners {

/// What the first view of a stance shows: the top's height above the table
/// and the footprint's half extents (m).
struct StanceSize {
  double top = 0.0;
  double half_narrow = 0.0;
  double half_wide = 0.0;
};

/// One push setting: its value (m) and why it has it.
struct PushSetting {
  double value = 0.0;
  bool derived = false;
  std::string reason;
};

struct PushScale {
  PushSetting height, distance, inset;
};

/// `given_*` > 0 are the config's values and are kept; 0 derives the setting:
/// - height: a push at height h slides an object of friction mu (table) rather
///   than tipping it over the far bottom edge while h mu < d, d the centre's
///   distance from that edge. mu is not seen: with mu up to 0.7 the push stays
///   below 0.8 d / 0.7 (d the footprint's narrower half extent), and below
///   half the top; 10 mm at least.
/// - distance: 0.4 of the footprint's narrower extent, within 15-50 mm: each
///   push moves the object a step the frame-to-frame registration can follow.
/// - inset: 0.15 of the narrower extent, within 5-20 mm: the finger meets the
///   face, not its corner, and the lever stays long.
PushScale derivePushScale(const StanceSize& size, double given_height, double given_distance, double given_inset);

}  // namespace aom::push_planners
