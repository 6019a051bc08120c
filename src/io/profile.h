// Measured surface profiles (a profilometer trace): CSV `position_m,height_m` or HDF5 with 1-D
// float64 datasets /position_m and /height_m (data_schema/profile.md). Positions must increase
// with a uniform spacing: the simulator's counter surface is piecewise linear on a uniform grid.
#pragma once
#include <string>
#include <vector>

namespace roughvib::io {

struct ProfileTrace {
  std::vector<double> position_m;  // strictly increasing, uniform spacing
  std::vector<double> height_m;    // finite
  double spacing_m = 0;            // mean spacing (last - first) / (n - 1)
  std::string source;              // the file
};

struct ProfileReadOptions {
  int min_points = 3;  // fewer is an error (a profile needs at least two segments)
  // Relative deviation of any spacing from the mean spacing above which the trace is rejected:
  // 1e-6 admits positions printed with ~7 significant digits, nothing coarser.
  double spacing_tolerance = 1e-6;
};

// Reads `path` (.csv or .h5/.hdf5). Throws roughvib::Error naming the file, the row (CSV: line
// number; HDF5: index) and the value for: NaN/Inf, non-increasing positions, too few points,
// spacing mismatch, unreadable or malformed content.
ProfileTrace ReadProfile(const std::string& path, const ProfileReadOptions& options = {});

}  // namespace roughvib::io
