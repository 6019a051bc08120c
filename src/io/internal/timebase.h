// Explicit time (abscissa) columns: uniformity check and linear resampling.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace roughvib::io::internal {

struct TimeBase {
  double t0 = 0, dt = 0;          // from the first and last value: dt = (t_n-1 - t_0)/(n-1)
  std::size_t bad = 0;            // first index k whose step breaks the rule; 0 = uniform
  bool non_increasing = false;    // the break is t_k <= t_k-1
  std::string why;                // human-readable description of the break
};

// Every step t_k - t_k-1 must be > 0 and within tol * dt + 2 * half_ulp of the running mean
// step (half_ulp: the printed resolution of the values, PrintedHalfUlp). Needs t.size() >= 2.
TimeBase CheckTimeBase(const std::vector<double>& t, double tol, double half_ulp);

// Where the last resampled point lies: at the last time given (CSV, LVM, UFF58), or on the
// grid t0 + (n-1) dt like the others (MAT, MDF).
enum class GridEnd { kLastTime, kUniform };

// y sampled at increasing t (t.size() >= 2), linearly interpolated onto t0 + k dt,
// k < t.size(), the last point as `end` says.
std::vector<double> ResampleLinear(const std::vector<double>& t, const std::vector<double>& y,
                                   double t0, double dt, GridEnd end = GridEnd::kLastTime);

}  // namespace roughvib::io::internal
