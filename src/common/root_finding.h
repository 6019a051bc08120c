// Bracketed scalar root finding (Brent-Dekker), used by the closed forms (Eq. (21)) and the
// fits' profile intervals. Tested in tests/common/root_finding_test.cpp.
#pragma once
#include <functional>

namespace roughvib {

struct RootResult {
  double root = 0;
  double f_root = 0;
  int iterations = 0;
  bool converged = false;  // |bracket| <= x_tol (or f == 0) within max_iterations
};

// Finds a root of f in [a, b] given f(a) and f(b) of opposite signs (precondition, asserted).
// Brent's method: inverse quadratic interpolation guarded by bisection, so it never leaves the
// bracket and converges at least as fast as bisection. x_tol is an absolute tolerance on the root;
// the effective tolerance is x_tol + 4 * machine epsilon * |x|.
RootResult BrentRoot(const std::function<double(double)>& f, double a, double b, double fa,
                     double fb, double x_tol, int max_iterations = 200);

}  // namespace roughvib
