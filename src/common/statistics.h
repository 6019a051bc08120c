// Distribution functions the modules share (fit: p-values of chi-square; signal: the phase-
// coherence test of spectral lines).
#pragma once

namespace roughvib {

// P(X > x) for X ~ chi-square with `dof` degrees of freedom: the regularised upper incomplete
// gamma function Q(dof / 2, x / 2) (Eigen's igammac). 1 for x <= 0; NaN for dof <= 0.
double ChiSquareSurvival(double x, int dof);

}  // namespace roughvib
