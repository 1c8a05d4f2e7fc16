// The Kinect v1 model's formulas against hand-computed values.
#include <gtest/gtest.h>

#include "kinect_model.hpp"

using namespace aom::sim;

TEST(KinectModel, AxialSigmaFollowsNguyen2012) {
  // 0.0012 + 0.0019 (z - 0.4)^2 at normal incidence.
  EXPECT_NEAR(axialSigma(0.8, 0.0), 0.0012 + 0.0019 * 0.16, 1e-12);
  EXPECT_NEAR(axialSigma(1.5, 0.0), 0.0012 + 0.0019 * 1.21, 1e-12);
  // At 60 degrees the angular term adds 0.0001/sqrt(z) * theta^2 / (pi/2 - theta)^2.
  const double theta = M_PI / 3;
  EXPECT_NEAR(axialSigma(1.0, theta), 0.0012 + 0.0019 * 0.36 + 0.0001 * theta * theta / std::pow(M_PI / 2 - theta, 2), 1e-12);
  EXPECT_GT(axialSigma(1.0, 1.3), axialSigma(1.0, 0.5));
}

TEST(KinectModel, QuantisedDepthsLieOnDisparitySteps) {
  KinectNoise model;
  const double fb = model.disparity_focal_px * model.baseline_m;  // 43.5 px m
  for (const double z : {0.6, 0.8, 1.234, 2.5}) {
    const double q = quantiseDepth(z, model);
    const double steps = fb / q / model.disparity_step_px;
    EXPECT_NEAR(steps, std::round(steps), 1e-9) << z;
    EXPECT_LE(std::abs(q - z), 0.5 * quantisationStep(z, model) * 1.01) << z;
  }
  // About 1.8 mm between levels at 0.8 m, 6.5 mm at 1.5 m.
  EXPECT_NEAR(quantisationStep(0.8, model), 0.64 * 0.125 / 43.5, 1e-12);
}

TEST(KinectModel, NoReturnOutsideRangeOrBeyondTheIncidenceLimit) {
  KinectNoise model;
  EXPECT_TRUE(std::isnan(measureDepth(0.3, 0.0, model, 0.0)));
  EXPECT_TRUE(std::isnan(measureDepth(4.5, 0.0, model, 0.0)));
  EXPECT_TRUE(std::isnan(measureDepth(1.0, 80.0 * M_PI / 180, model, 0.0)));
  EXPECT_FALSE(std::isnan(measureDepth(1.0, 0.1, model, 0.0)));
  // One sigma of noise moves the depth by sigma, then onto a disparity step.
  const double sigma = axialSigma(1.0, 0.0);
  EXPECT_NEAR(measureDepth(1.0, 0.0, model, 1.0), 1.0 + sigma, 0.5 * quantisationStep(1.0 + sigma, model) + 1e-6);
  model.enabled = false;
  EXPECT_EQ(measureDepth(0.3, 1.5, model, 0.0), 0.3f);  // exact when disabled
}

TEST(KinectModel, FastNormalDrawsHaveUnitVarianceAndRepeatPerSeed) {
  FastNormal a(7), b(7);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = a();
    EXPECT_EQ(x, b());
    sum += x, sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.02);
}
