#include "common/root_finding.h"

#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

namespace roughvib {

// Brent (1973), "Algorithms for Minimization without Derivatives", ch. 4 (zeroin).
RootResult BrentRoot(const std::function<double(double)>& f, double a, double b, double fa,
                     double fb, double x_tol, int max_iterations) {
  assert((fa <= 0 && fb >= 0) || (fa >= 0 && fb <= 0));
  RootResult r;
  if (fa == 0) return {a, 0, 0, true};
  if (fb == 0) return {b, 0, 0, true};
  const double eps = std::numeric_limits<double>::epsilon();
  double c = a, fc = fa, d = b - a, e = d;
  for (r.iterations = 1; r.iterations <= max_iterations; ++r.iterations) {
    if ((fb > 0) == (fc > 0)) {  // keep the root between b and c
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::fabs(fc) < std::fabs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol = 2 * eps * std::fabs(b) + 0.5 * x_tol;
    const double m = 0.5 * (c - b);
    if (std::fabs(m) <= tol || fb == 0) {
      r.root = b;
      r.f_root = fb;
      r.converged = true;
      return r;
    }
    if (std::fabs(e) >= tol && std::fabs(fa) > std::fabs(fb)) {
      double p, q, s = fb / fa;
      if (a == c) {  // secant
        p = 2 * m * s;
        q = 1 - s;
      } else {  // inverse quadratic interpolation
        const double qa = fa / fc, rr = fb / fc;
        p = s * (2 * m * qa * (qa - rr) - (b - a) * (rr - 1));
        q = (qa - 1) * (rr - 1) * (s - 1);
      }
      if (p > 0)
        q = -q;
      else
        p = -p;
      if (2 * p < std::min(3 * m * q - std::fabs(tol * q), std::fabs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = e = m;
      }
    } else {
      d = e = m;
    }
    a = b;
    fa = fb;
    b += std::fabs(d) > tol ? d : (m > 0 ? tol : -tol);
    fb = f(b);
  }
  r.root = b;
  r.f_root = fb;
  r.converged = false;
  return r;
}

}  // namespace roughvib
