#include "io/internal/timebase.h"

#include <algorithm>
#include <cmath>

#include "io/internal/text.h"

namespace roughvib::io::internal {

TimeBase CheckTimeBase(const std::vector<double>& t, double tol, double half_ulp) {
  TimeBase tb;
  const std::size_t n = t.size();
  tb.t0 = t.front();
  tb.dt = (t.back() - t.front()) / static_cast<double>(n - 1);
  for (std::size_t k = 1; k < n; ++k) {
    const double step = t[k] - t[k - 1];
    if (!(step > 0)) {
      tb.bad = k;
      tb.non_increasing = true;
      tb.why = "time is not increasing: t = " + Exact(t[k]) + " s follows t = " + Exact(t[k - 1]) + " s";
      return tb;
    }
    if (k >= 2) {
      const double mean = (t[k - 1] - t[0]) / static_cast<double>(k - 1);
      const double limit = tol * mean + 2 * half_ulp;
      if (std::fabs(step - mean) > limit && tb.bad == 0) {
        tb.bad = k;
        tb.why = "time is not uniform: step " + Exact(step) + " s at t = " + Exact(t[k]) +
                 " s differs from the mean step " + Exact(mean) + " s by more than " + Exact(limit) + " s";
      }
    }
  }
  return tb;
}

std::vector<double> ResampleLinear(const std::vector<double>& t, const std::vector<double>& y,
                                   double t0, double dt, GridEnd end) {
  const std::size_t n = t.size();
  std::vector<double> out(n);
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double tk = end == GridEnd::kLastTime && k + 1 == n ? t.back() : t0 + static_cast<double>(k) * dt;
    while (j + 2 < n && t[j + 1] < tk) ++j;
    const double w = std::clamp((tk - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
    out[k] = y[j] + w * (y[j + 1] - y[j]);
  }
  return out;
}

}  // namespace roughvib::io::internal
