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

}  // namespace roughvib
