#include "common/statistics.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace roughvib {
namespace {

// Quantiles from scipy.stats.chi2.ppf (an independent implementation): 1e-12 is rounding.
TEST(ChiSquare, SurvivalMatchesTables) {
  EXPECT_NEAR(ChiSquareSurvival(3.841458820694124, 1), 0.05, 1e-12);  // 95% quantile, 1 dof
  EXPECT_NEAR(ChiSquareSurvival(18.307038053275146, 10), 0.05, 1e-12);
  EXPECT_NEAR(ChiSquareSurvival(22.457744484825323, 6), 0.001, 1e-12);  // the coherence test's
  EXPECT_EQ(ChiSquareSurvival(0.0, 3), 1.0);
  EXPECT_TRUE(std::isnan(ChiSquareSurvival(1.0, 0)));
}

// Worked by hand: x = 0..3, y = 1, 3, 2, 5 gives x = 1.5, y = 2.75, Sxy = 5.5, Sxx = 5, so slope
// 1.1 and residuals -0.1, 0.8, -1.3, 0.6 (rss 2.7); weight 0 on the last point leaves the first
// three (slope 0.5, residuals -0.5, 1, -0.5: rss 1.5). 1e-12: rounding of sums of a few terms.
TEST(FitLine, SlopeAndResidualsAsWorkedByHand) {
  const std::vector<double> x{0, 1, 2, 3}, y{1, 3, 2, 5};
  const LineFit f = FitLine(x, y);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.slope, 1.1, 1e-12);
  EXPECT_NEAR(f.mean_y, 2.75, 1e-12);
  EXPECT_NEAR(f.rss, 2.7, 1e-12);
  EXPECT_NEAR(f.sxx, 5.0, 1e-12);
  const LineFit g = FitLine(x, y, std::vector<double>{1, 1, 1, 0});
  EXPECT_NEAR(g.slope, 0.5, 1e-12);
  EXPECT_NEAR(g.rss, 1.5, 1e-12);
  EXPECT_FALSE(
      FitLine(std::vector<double>{2, 2, 2}, std::vector<double>{1, 2, 3}).ok);  // x does not vary
  EXPECT_FALSE(FitLine(std::vector<double>{1}, std::vector<double>{1}).ok);
}

}  // namespace
}  // namespace roughvib
