#include "io/internal/timebase.h"

#include <algorithm>
#include <cmath>

#include "common/format.h"
#include "io/internal/text.h"

namespace roughvib::io::internal {

TimeBase CheckTimeBase(std::span<const double> t, double max_jitter_fraction, double half_ulp) {
  TimeBase tb;
  const std::size_t n = t.size();
  for (std::size_t k = 1; k < n; ++k) {
    if (!(t[k] > t[k - 1])) {
      tb.bad = k;
      tb.non_increasing = true;
      tb.why = "time is not increasing: t = " + FormatShortest(t[k]) +
               " s follows t = " + FormatShortest(t[k - 1]) + " s";
      tb.t0 = t.front();
      tb.dt = (t.back() - t.front()) / static_cast<double>(n - 1);
      return tb;
    }
  }
  // Least squares in centred coordinates (u_i = t_i - t_0 avoids cancellation for absolute
  // clocks): dt = sum (i - ibar)(u_i - ubar) / sum (i - ibar)^2, the denominator n (n^2 - 1) / 12.
  const double nn = static_cast<double>(n), ibar = (nn - 1) / 2;
  double ubar = 0;
  for (std::size_t i = 0; i < n; ++i) ubar += t[i] - t[0];
  ubar /= nn;
  double sxy = 0;
  for (std::size_t i = 0; i < n; ++i) sxy += (static_cast<double>(i) - ibar) * (t[i] - t[0] - ubar);
  tb.dt = sxy / (nn * (nn * nn - 1) / 12);
  tb.t0 = t[0] + (ubar - tb.dt * ibar);
  const double limit =
      max_jitter_fraction * tb.dt + half_ulp;  // a printed stamp is off by <= half_ulp
  std::size_t first_out = n;  // the first stamp off the grid by more than the limit
  for (std::size_t i = 0; i < n; ++i) {
    const double dev = std::fabs(t[i] - t[0] - (ubar + tb.dt * (static_cast<double>(i) - ibar)));
    tb.jitter_max_s = std::max(tb.jitter_max_s, dev);
    if (dev > limit && first_out == n) first_out = i;
  }
  if (first_out < n) {
    const double dev = std::fabs(t[first_out] - tb.t0 - tb.dt * static_cast<double>(first_out));
    tb.bad = first_out == 0 ? 1 : first_out;
    tb.why = "time is not uniform: t = " + FormatShortest(t[first_out]) + " s lies " +
             FormatNumber(dev, 6) +
             " s from the least-squares grid t0 + i dt (dt = " + FormatShortest(tb.dt) +
             " s), more than " + FormatShortest(max_jitter_fraction) +
             " dt (a missing or repeated sample, or an irregular clock)";
    tb.t0 = t.front();
    tb.dt = (t.back() - t.front()) / static_cast<double>(n - 1);
  }
  return tb;
}

void ApplyTimeBase(const TimeBase& tb, Channel& ch) {
  ch.t0_s = tb.t0;
  ch.dt_s = tb.dt;
  ch.attributes["time_jitter_max_s"] = tb.jitter_max_s;
}

std::vector<double> ResampleLinear(const std::vector<double>& t, const std::vector<double>& y,
                                   double t0, double dt, GridEnd end) {
  const std::size_t n = t.size();
  std::vector<double> out(n);
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double tk =
        end == GridEnd::kLastTime && k + 1 == n ? t.back() : t0 + static_cast<double>(k) * dt;
    while (j + 2 < n && t[j + 1] < tk) ++j;
    const double w = std::clamp((tk - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
    out[k] = y[j] + w * (y[j + 1] - y[j]);
  }
  return out;
}

}  // namespace roughvib::io::internal
