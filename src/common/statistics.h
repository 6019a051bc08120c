// Statistics the modules share: the chi-square distribution (fit: p-values; signal: the phase-
// coherence test of spectral lines) and the weighted least-squares straight line (signal: phase
// and frequency trends over segments, ridge slopes; campaign: d ln f / d ln F of a series).
#pragma once
#include <span>

namespace roughvib {

// P(X > x) for X ~ chi-square with `dof` degrees of freedom: the regularised upper incomplete
// gamma function Q(dof / 2, x / 2) (Eigen's igammac). 1 for x <= 0; NaN for dof <= 0.
double ChiSquareSurvival(double x, int dof);

// y = mean_y + slope (x - mean_x) by weighted least squares (weights w, empty: all 1; the means
// are weighted). rss = sum w (y - fit)^2, sxx = sum w (x - mean_x)^2. ok = false (slope 0) when
// there are fewer than 2 points or x does not vary (sxx = 0).
struct LineFit {
  double slope = 0, mean_x = 0, mean_y = 0, rss = 0, sxx = 0;
  bool ok = false;
};
LineFit FitLine(std::span<const double> x, std::span<const double> y,
                std::span<const double> w = {});

}  // namespace roughvib
