// Explicit time (abscissa) columns: the one rule for whether they are a uniform time base, and
// linear resampling when they are not. Every importer with a time column calls it (CSV, LVM,
// UFF 58, MDF masters, MAT time vectors, TDMS timestamp channels).
#pragma once
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "io/record.h"

namespace roughvib::io::internal {

// A DAQ's time stamps are its sample clock read out with rounding and latency: they scatter
// about a uniform grid t0 + i dt, they do not drift from it. So the grid is the least-squares
// line through (i, t_i), and the stamps are a uniform time base when every step is > 0 and the
// largest deviation from that line is at most max_jitter_fraction * dt, plus half_ulp (half the
// printed resolution of the values: how far printing can move a stamp). The default fraction,
// ImportOptions::max_time_jitter = 0.25, is half the smallest signature of a missing or extra
// sample: all stamps after it shift by dt, so two neighbouring residuals differ by ~dt and the
// larger is >= dt/2. Jitter below dt/4 therefore never hides a lost sample, while the rounding
// of printed times (0.010019 vs 0.01002 s: 1e-3 of dt) and a DAQ's latency pass.
struct TimeBase {
  // The least-squares grid t_i ~ t0 + i dt [s] when the stamps are uniform; when they are not,
  // the grid from the first to the last time, dt = (t_n-1 - t_0) / (n - 1): what resampling
  // interpolates onto, never extrapolating.
  double t0 = 0, dt = 0;
  double jitter_max_s = 0;      // max_i |t_i - (t0 + i dt)| [s]
  std::size_t bad = 0;          // the first non-increasing index, else the worst deviation's
                                // index when it breaks the rule; 0 = uniform
  bool non_increasing = false;  // the break is t_k <= t_k-1
  std::string why;              // human-readable description of the break
};

// Needs t.size() >= 2 and finite values; max_jitter_fraction > 0.
TimeBase CheckTimeBase(std::span<const double> t, double max_jitter_fraction, double half_ulp = 0);

// The channel on the grid: t0_s, dt_s from `tb` and attributes["time_jitter_max_s"] [s], the
// record's statement of how far the file's stamps scatter about it.
void ApplyTimeBase(const TimeBase& tb, Channel& ch);

// Where the last resampled point lies: at the last time given (CSV, LVM, UFF58), or on the
// grid t0 + (n-1) dt like the others (MAT, MDF, TDMS).
enum class GridEnd { kLastTime, kUniform };

// y sampled at increasing t (t.size() >= 2), linearly interpolated onto t0 + k dt,
// k < t.size(), the last point as `end` says.
std::vector<double> ResampleLinear(const std::vector<double>& t, const std::vector<double>& y,
                                   double t0, double dt, GridEnd end = GridEnd::kLastTime);

}  // namespace roughvib::io::internal
