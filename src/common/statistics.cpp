#include "common/statistics.h"

#include <cmath>

#include <unsupported/Eigen/SpecialFunctions>

namespace roughvib {

double ChiSquareSurvival(double x, int dof) {
  if (dof <= 0) return NAN;
  if (!(x > 0)) return 1.0;
  Eigen::ArrayXd a(1), xx(1);
  a << dof / 2.0;
  xx << x / 2.0;
  return Eigen::igammac(a, xx)(0);
}

LineFit FitLine(std::span<const double> x, std::span<const double> y, std::span<const double> w) {
  LineFit f;
  const std::size_t n = x.size();
  auto wt = [&](std::size_t i) { return w.empty() ? 1.0 : w[i]; };
  double sw = 0, sx = 0, sy = 0;
  for (std::size_t i = 0; i < n; ++i) sw += wt(i), sx += wt(i) * x[i], sy += wt(i) * y[i];
  if (n < 2 || !(sw > 0)) return f;
  f.mean_x = sx / sw;
  f.mean_y = sy / sw;
  double sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    f.sxx += wt(i) * (x[i] - f.mean_x) * (x[i] - f.mean_x);
    sxy += wt(i) * (x[i] - f.mean_x) * (y[i] - f.mean_y);
  }
  if (!(f.sxx > 0)) return f;
  f.ok = true;
  f.slope = sxy / f.sxx;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = y[i] - f.mean_y - f.slope * (x[i] - f.mean_x);
    f.rss += wt(i) * e * e;
  }
  return f;
}

}  // namespace roughvib
