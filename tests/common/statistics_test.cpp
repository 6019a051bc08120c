#include "common/statistics.h"

#include <cmath>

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

}  // namespace
}  // namespace roughvib
