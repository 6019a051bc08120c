#include "common/root_finding.h"

#include <cmath>

#include <gtest/gtest.h>

namespace roughvib {
namespace {

TEST(BrentRoot, FindsCubicRootToTolerance) {
  auto f = [](double x) { return (x - 1.0 / 3.0) * (x * x + 1.0); };
  RootResult r = BrentRoot(f, 0.0, 2.0, f(0.0), f(2.0), 1e-15);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.root, 1.0 / 3.0, 4e-15);  // x_tol + a few ulps
}

TEST(BrentRoot, HandlesRootAtBracketEnd) {
  auto f = [](double x) { return x; };
  RootResult r = BrentRoot(f, 0.0, 1.0, 0.0, 1.0, 1e-12);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.root, 0.0);
}

TEST(BrentRoot, StaysInBracketOnFlatFunction) {
  // f is nearly flat then steep: interpolation steps would overshoot without the bisection guard.
  auto f = [](double x) { return std::pow(x, 21) - 1e-6; };
  RootResult r = BrentRoot(f, 0.0, 1.0, f(0.0), f(1.0), 1e-14);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.root, std::pow(1e-6, 1.0 / 21.0), 1e-13);
  EXPECT_LE(r.iterations, 200);
}

TEST(BrentRoot, TinyRootNearZero) {
  auto f = [](double x) { return x - 1e-200; };
  RootResult r = BrentRoot(f, 0.0, 1.0, f(0.0), f(1.0), 1e-300);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.root / 1e-200, 1.0, 1e-12);
}

}  // namespace
}  // namespace roughvib
