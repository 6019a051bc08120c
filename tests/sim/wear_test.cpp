// Eq. (39)'s run-in wear and the fitted local radius of curvature (sim/wear.h), on shapes whose
// answers are known exactly.
#include "sim/wear.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"

namespace roughvib::sim {
namespace {

using ::testing::HasSubstr;

WearSpec Spec() {
  WearSpec w;
  w.u_max_m = 2e-6;
  w.steady_tolerance = 0.1;
  return w;
}

TEST(Wear, Eq39RecedesEachPointByUmaxTimesItsShareOfWmax) {
  std::vector<double> h = {0, 1e-7, 2e-7, 3e-7, 4e-7};
  const std::vector<double> W = {0.5, 2.0, 0.0, -1e-20,
                                 1.0};  // a tiny negative W (rounding) wears nothing
  const std::vector<double> before = h;
  const WearStep step = ApplyRunInWear(h, W, 25e-6, Spec());
  for (size_t i = 0; i < h.size(); ++i) {
    const double u = 2e-6 * std::max(W[i], 0.0) / 2.0;
    EXPECT_EQ(step.recession_m[i], u) << i;  // the formula, to the bit
    EXPECT_EQ(h[i], before[i] - u) << i;     // applied once, in place
  }
  EXPECT_EQ(step.recession_m[1], 2e-6);  // the most loaded point recedes by u_max
}

TEST(Wear, UniformRecessionOrTiltIsSteadyACrownIsNot) {
  // W linear in position: the recession is a tilt, which keeps the contact shape: rms 0.
  std::vector<double> h(50, 0.0);
  std::vector<double> W(50);
  for (size_t i = 0; i < W.size(); ++i) W[i] = 1.0 + 0.01 * static_cast<double>(i);
  EXPECT_TRUE(ApplyRunInWear(h, W, 25e-6, Spec()).steady);
  // W concentrated at the ends (a crowning wear): far from a line.
  for (size_t i = 0; i < W.size(); ++i) W[i] = (i < 5 || i >= 45) ? 1.0 : 0.01;
  const WearStep crown = ApplyRunInWear(h, W, 25e-6, Spec());
  EXPECT_FALSE(crown.steady);
  EXPECT_GT(crown.detrended_rms_m, 0.1 * 2e-6);
  // One or two worn points are no conforming shape at all (rms = u_max by definition).
  std::vector<double> two(50, 0.0);
  two[10] = 1, two[20] = 1;
  EXPECT_EQ(ApplyRunInWear(h, two, 25e-6, Spec()).detrended_rms_m, 2e-6);
}

TEST(Wear, NoEnergyDissipatedIsARunFailure) {
  std::vector<double> h(10, 0.0);
  try {
    ApplyRunInWear(h, std::vector<double>(10, 0.0), 25e-6, Spec());
    FAIL() << "expected RunFailed";
  } catch (const RunFailed& e) {
    EXPECT_THAT(e.what(), HasSubstr("Eq. (39) has no W_max"));
  }
}

TEST(Wear, FittedRadiusOfAnArc) {
  // h = -y^2 / (2 R) with R = 2.5 m (Fig. 9's 2-3 m) over the slider's 10 mm: recovered to
  // rounding (the fit is exact for a parabola).
  std::vector<double> h(400);
  for (size_t i = 0; i < h.size(); ++i) {
    const double y = (static_cast<double>(i) - 199.5) * 25e-6;
    h[i] = 1e-6 - y * y / (2 * 2.5);
  }
  EXPECT_NEAR(FittedRadius(h, 25e-6), 2.5, 1e-6);
  EXPECT_EQ(FittedRadius({1.0, 2.0}, 25e-6), 0.0);  // fewer than 3 points
}

}  // namespace
}  // namespace roughvib::sim
