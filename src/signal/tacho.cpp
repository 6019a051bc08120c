#include "signal/tacho.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"
#include "common/format.h"
#include "io/record.h"

namespace roughvib::signal {

void TachoOptions::Validate() const {
  if (!(pulses_per_rev > 0) || !std::isfinite(pulses_per_rev))
    throw Error("pulses_per_rev = " + FormatNumber(pulses_per_rev) +
                " must be > 0 (pulses per revolution of the tachometer)");
  if (!(grid_dt_s >= 0) || !std::isfinite(grid_dt_s))
    throw Error("grid_dt_s = " + FormatNumber(grid_dt_s) + " s must be >= 0 (0: the mean period)");
}

namespace {
// Step 2: rising crossings of the mid level, each after a stay in the low band.
std::vector<double> RisingCrossings(std::span<const double> x, double fs, double t0_s, double low,
                                    double high) {
  const double mid = 0.5 * (low + high), band = io::kStateBand * (high - low);
  std::vector<double> t;
  bool armed = false;     // has been in the low band since the last pulse
  std::size_t below = 0;  // last sample below mid
  bool have_below = false;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] < mid) below = k, have_below = true;
    if (x[k] <= low + band) armed = true;
    if (armed && have_below && x[k] >= high - band && below < k) {
      // x[below] < mid <= x[below + 1]: linear interpolation of the crossing.
      const double a = x[below], b = x[below + 1];
      t.push_back(t0_s + (static_cast<double>(below) + (mid - a) / (b - a)) / fs);
      armed = false;
    }
  }
  return t;
}
}  // namespace

TachoResult TachoRpm(std::span<const double> x, double fs, double t0_s, const TachoOptions& o) {
  o.Validate();
  if (!(fs > 0) || !std::isfinite(fs))
    throw Error("tachometer sample rate " + FormatNumber(fs) + " Hz must be > 0");
  TachoResult out;
  const io::StateLevels lv = io::FindStateLevels(x);
  out.low_level = lv.low, out.high_level = lv.high;
  if (!lv.two_level) {
    out.message = "not a two-level pulse train: " + FormatNumber(100.0 * lv.fraction_near) +
                  " % of the samples lie within " + FormatNumber(100.0 * io::kStateBand) +
                  " % of the pulse height of the levels " + FormatNumber(lv.low) + " and " +
                  FormatNumber(lv.high) + " (needs " + FormatNumber(100.0 * io::kTwoLevelFraction) +
                  " %)";
    return out;
  }
  out.pulse_times_s = RisingCrossings(x, fs, t0_s, lv.low, lv.high);
  const std::size_t n = out.pulses();
  if (n < 3) {
    out.message = std::to_string(n) + " pulse" + (n == 1 ? "" : "s") +
                  " in the record: a speed needs at least 3 (2 periods); record longer";
    return out;
  }
  const auto& tp = out.pulse_times_s;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    out.midpoint_time_s.push_back(0.5 * (tp[i] + tp[i + 1]));
    out.midpoint_rpm.push_back(60.0 / (o.pulses_per_rev * (tp[i + 1] - tp[i])));
  }
  out.mean_rpm = 60.0 * static_cast<double>(n - 1) / (o.pulses_per_rev * (tp.back() - tp.front()));
  const auto [lo, hi] = std::minmax_element(out.midpoint_rpm.begin(), out.midpoint_rpm.end());
  out.min_rpm = *lo, out.max_rpm = *hi;
  // Step 4: a uniform grid over [first, last midpoint], linear between midpoints (n >= 3: two).
  const auto& tm = out.midpoint_time_s;
  const auto& rm = out.midpoint_rpm;
  SpeedProfile p;
  p.t0_s = tm.front();
  p.dt_s = o.grid_dt_s > 0 ? o.grid_dt_s : (tp.back() - tp.front()) / static_cast<double>(n - 1);
  const double span = tm.back() - tm.front();
  const auto m = static_cast<std::size_t>(std::floor(span / p.dt_s + 1e-9)) + 1;
  std::size_t j = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const double t = p.t0_s + static_cast<double>(k) * p.dt_s;
    while (j + 2 < tm.size() && tm[j + 1] < t) ++j;
    const double w = std::clamp((t - tm[j]) / (tm[j + 1] - tm[j]), 0.0, 1.0);
    p.rpm.push_back(rm[j] + w * (rm[j + 1] - rm[j]));
  }
  out.profile = std::move(p);
  return out;
}

}  // namespace roughvib::signal
