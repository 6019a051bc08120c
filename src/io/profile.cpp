#include "io/profile.h"

#include <hdf5.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "common/format.h"

namespace roughvib::io {

namespace {

// `row` names a CSV line ("line 7") or an HDF5 index ("index 6").
void Check(ProfileTrace& p, const std::vector<std::string>& row, const ProfileReadOptions& o) {
  const size_t n = p.position_m.size();
  for (size_t k = 0; k < n; ++k) {
    if (!std::isfinite(p.position_m[k]))
      throw Error(p.source + ": " + row[k] + ": position_m = " + FormatShortest(p.position_m[k]) +
                  " is not a finite number");
    if (!std::isfinite(p.height_m[k]))
      throw Error(p.source + ": " + row[k] + ": height_m = " + FormatShortest(p.height_m[k]) +
                  " is not a finite number");
    if (k > 0 && !(p.position_m[k] > p.position_m[k - 1]))
      throw Error(p.source + ": " + row[k] + ": position_m = " + FormatShortest(p.position_m[k]) +
                  " does not increase (previous " + FormatShortest(p.position_m[k - 1]) +
                  "); positions must be strictly increasing");
  }
  if (static_cast<int>(n) < o.min_points)
    throw Error(p.source + ": " + std::to_string(n) + " points; a profile needs at least " +
                std::to_string(o.min_points));
  p.spacing_m = (p.position_m.back() - p.position_m.front()) / static_cast<double>(n - 1);
  for (size_t k = 1; k < n; ++k) {
    const double d = p.position_m[k] - p.position_m[k - 1];
    if (std::fabs(d - p.spacing_m) > o.spacing_tolerance * p.spacing_m)
      throw Error(p.source + ": " + row[k] + ": spacing " + FormatShortest(d) +
                  " m differs from the mean " + FormatShortest(p.spacing_m) + " m by more than " +
                  FormatShortest(o.spacing_tolerance) +
                  " relative; the profile must be sampled uniformly");
  }
}

ProfileTrace ReadCsv(const std::string& path, const ProfileReadOptions& o) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the profile file");
  ProfileTrace p;
  p.source = path;
  std::vector<std::string> rows;
  std::string line;
  int lineno = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lineno == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
      line.erase(0, 3);
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != "position_m,height_m")
        throw Error(path + ": line " + std::to_string(lineno) + ": header \"" + line +
                    "\", expected \"position_m,height_m\"");
      header = true;
      continue;
    }
    const auto comma = line.find(',');
    if (comma == std::string::npos || line.find(',', comma + 1) != std::string::npos)
      throw Error(path + ": line " + std::to_string(lineno) + ": \"" + line +
                  "\" is not two comma-separated numbers");
    auto parse = [&](const std::string& f, const char* what) {
      // strtod accepts "nan"/"inf": Check() rejects them naming the row and value.
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      if (f.empty() || end == f.c_str() || *end != '\0')
        throw Error(path + ": line " + std::to_string(lineno) + ": " + what + " \"" + f +
                    "\" is not a number");
      return v;
    };
    p.position_m.push_back(parse(line.substr(0, comma), "position_m"));
    p.height_m.push_back(parse(line.substr(comma + 1), "height_m"));
    rows.push_back("line " + std::to_string(lineno));
  }
  if (!header) throw Error(path + ": no header line \"position_m,height_m\"");
  Check(p, rows, o);
  return p;
}

std::vector<double> ReadDataset(hid_t f, const std::string& path, const char* name) {
  if (H5Lexists(f, name, H5P_DEFAULT) <= 0)
    throw Error(path + ": no dataset /" + std::string(name) +
                " (expected /position_m and /height_m)");
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  if (d < 0) throw Error(path + ": cannot open dataset /" + std::string(name));
  const hid_t sp = H5Dget_space(d);
  const int rank = H5Sget_simple_extent_ndims(sp);
  hsize_t dims[2] = {0, 0};
  if (rank == 1) H5Sget_simple_extent_dims(sp, dims, nullptr);
  H5Sclose(sp);
  if (rank != 1) {
    H5Dclose(d);
    throw Error(path + ": dataset /" + std::string(name) + " has rank " + std::to_string(rank) +
                ", expected a 1-D array");
  }
  std::vector<double> v(dims[0]);
  const herr_t e =
      v.empty() ? 0 : H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  if (e < 0) throw Error(path + ": dataset /" + std::string(name) + " is not numeric");
  return v;
}

ProfileTrace ReadHdf5(const std::string& path, const ProfileReadOptions& o) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw Error(path + ": cannot open as HDF5");
  ProfileTrace p;
  p.source = path;
  try {
    p.position_m = ReadDataset(f, path, "position_m");
    p.height_m = ReadDataset(f, path, "height_m");
  } catch (...) {
    H5Fclose(f);
    throw;
  }
  H5Fclose(f);
  if (p.position_m.size() != p.height_m.size())
    throw Error(path + ": /position_m has " + std::to_string(p.position_m.size()) +
                " values, /height_m " + std::to_string(p.height_m.size()) + "; they must match");
  std::vector<std::string> rows;
  for (size_t k = 0; k < p.position_m.size(); ++k) rows.push_back("index " + std::to_string(k));
  Check(p, rows, o);
  return p;
}

bool EndsWith(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

}  // namespace

ProfileTrace ReadProfile(const std::string& path, const ProfileReadOptions& options) {
  if (EndsWith(path, ".csv")) return ReadCsv(path, options);
  if (EndsWith(path, ".h5") || EndsWith(path, ".hdf5")) return ReadHdf5(path, options);
  throw Error(path + ": unknown profile file type (expected .csv, .h5 or .hdf5)");
}

}  // namespace roughvib::io
