#pragma once
// The Kinect v1 depth sensor model: axial noise after Nguyen, Izadi & Lovell
// (2012), lateral noise, disparity quantisation, range and incidence limits,
// dropouts at depth discontinuities, RGB noise and RGB-to-depth misalignment.
// Every term is a parameter; `enabled = false` gives exact depth.
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <aom/random.hpp>

namespace aom::sim {

struct KinectNoise {
  bool enabled = true;
  double lateral_sigma_px = 0.8;       ///< ray jitter, pixels (Nguyen 2012: ~0.8 px)
  double baseline_m = 0.075;           ///< IR projector to IR camera
  double disparity_focal_px = 580.0;   ///< focal length of the IR camera
  double disparity_step_px = 0.125;    ///< 1/8 px sub-pixel disparity resolution
  double min_range_m = 0.5;
  double max_range_m = 4.0;
  double max_incidence_rad = 78.0 * M_PI / 180.0;
  double edge_jump_m = 0.03;           ///< a neighbour this much farther/closer marks a depth edge
  double edge_dropout_probability = 0.6;
  double rgb_sigma = 2.0;              ///< 8-bit levels
  int rgb_offset_u_px = 1;             ///< the RGB image is this many pixels off the depth image
  int rgb_offset_v_px = 0;
};

/// Standard deviation of the depth error, metres, at depth z (m) and
/// incidence angle theta (rad, 0 = fronto-parallel), Nguyen et al. 2012, eq. 5.
inline double axialSigma(double z, double theta) {
  const double base = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
  const double angular = theta <= 0.0 ? 0.0 : 0.0001 / std::sqrt(z) * theta * theta / ((M_PI_2 - theta) * (M_PI_2 - theta));
  return base + angular;
}

/// Depth after rounding the disparity f*b/z to the sensor's sub-pixel step.
inline double quantiseDepth(double z, const KinectNoise& model) {
  const double fb = model.disparity_focal_px * model.baseline_m;
  const double steps = std::round(fb / z / model.disparity_step_px);
  return steps <= 0.0 ? INFINITY : fb / (steps * model.disparity_step_px);
}

/// Depth step between two neighbouring quantisation levels at depth z.
inline double quantisationStep(double z, const KinectNoise& model) {
  return z * z * model.disparity_step_px / (model.disparity_focal_px * model.baseline_m);
}

/// One measured depth from the true depth and incidence, or NaN for no
/// return; `standard_normal` is a draw of N(0, 1).
inline float measureDepth(double z, double theta, const KinectNoise& model, double standard_normal) {
  if (!model.enabled) return float(z);
  if (z < model.min_range_m || z > model.max_range_m || theta > model.max_incidence_rad) return NAN;
  return float(quantiseDepth(z + axialSigma(z, theta) * standard_normal, model));
}

/// N(0, 1) draws from a table filled once from the seed, indexed by a
/// splitmix64 stream: ~2 ns a draw against ~20 ns for std::normal_distribution,
/// which matters at 2 million draws a frame. Deterministic for a seed.
class FastNormal {
 public:
  explicit FastNormal(std::uint64_t seed = 0) { reseed(seed); }
  void reseed(std::uint64_t seed) {
    stream_.state = seed;
    std::mt19937_64 rng(seed);
    std::normal_distribution<float> normal(0.0f, 1.0f);
    table_.resize(std::size_t(1) << kBits);
    for (auto& value : table_) value = normal(rng);
  }
  float operator()() { return table_[next() >> (64 - kBits)]; }
  /// Uniform in [0, 1).
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  /// Where the stream stands (the table is a function of the seed): for resume.
  std::uint64_t position() const { return stream_.state; }
  void seek(std::uint64_t position) { stream_.state = position; }

 private:
  static constexpr int kBits = 16;  // 256 KB: stays in cache (a 4 MB table costs a frame dearly in misses)
  std::uint64_t next() { return stream_.next(); }
  SplitMix64 stream_;
  std::vector<float> table_;
};

}  // namespace aom::sim
