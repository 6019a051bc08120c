#include "io/writers/lab_files.h"

#include <matio.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "common/errors.h"
#include "common/format.h"
#include "io/atomic_file.h"

namespace roughvib::io {
namespace {

void CheckLabFile(const LabFile& f, const std::string& path) {
  if (!(f.rate_Hz > 0))
    throw Error(path + ": lab file: rate " + FormatNumber(f.rate_Hz) + " Hz, expected > 0");
  if (f.tach && f.tach->samples.size() != f.vibration.samples.size())
    throw Error(path + ": lab file: tach has " + std::to_string(f.tach->samples.size()) +
                " samples, the vibration " + std::to_string(f.vibration.samples.size()) +
                "; expected the same number");
}

// Frees a matvar_t (and, for a struct, its fields) when it goes out of scope.
struct MatVarFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatVarPtr = std::unique_ptr<matvar_t, MatVarFree>;

// A double column vector / scalar / char row vector, the data copied into the matvar.
matvar_t* LabMatDoubles(const std::vector<double>& v) {
  std::size_t dims[2] = {v.size(), 1};
  return Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(v.data()),
                       0);
}
matvar_t* LabMatScalar(double v) {
  std::size_t dims[2] = {1, 1};
  return Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &v, 0);
}
matvar_t* LabMatText(const std::string& s) {
  std::size_t dims[2] = {1, s.size()};
  return Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT8, 2, dims, const_cast<char*>(s.data()), 0);
}

void WriteLabStruct(mat_t* m, const char* name, const std::vector<const char*>& fields,
                    const std::vector<matvar_t*>& values, const std::string& path) {
  std::size_t one[2] = {1, 1};
  MatVarPtr s(Mat_VarCreateStruct(name, 2, one, const_cast<const char**>(fields.data()),
                                  static_cast<unsigned>(fields.size())));
  if (!s) throw Error(path + ": libmatio could not create the struct " + name);
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (!values[k]) throw Error(path + ": libmatio could not create " + name + "." + fields[k]);
    Mat_VarSetStructFieldByName(s.get(), fields[k], 0, values[k]);
  }
  // Uncompressed: libmatio 1.5.23's zlib-compressed structs declare 8 bytes more than they hold
  // (scipy reads them; roughvib's MAT check, formats/mat_check.cpp, refuses them).
  if (Mat_VarWrite(m, s.get(), MAT_COMPRESSION_NONE) != 0)
    throw Error(path + ": libmatio could not write the struct " + name);
}

void WriteChannelStruct(mat_t* m, const LabChannel& c, double rate_Hz, const std::string& path) {
  WriteLabStruct(m, c.name.c_str(), {"data", "units", "fs"},
                 {LabMatDoubles(c.samples), LabMatText(c.unit), LabMatScalar(rate_Hz)}, path);
}

}  // namespace

void WriteLabCsv(const LabFile& f, const std::string& path) {
  CheckLabFile(f, path);
  // Decimals of the time column: enough that k / rate reads back to better than 1% of a sample.
  const int decimals = std::max(0, static_cast<int>(std::ceil(std::log10(f.rate_Hz) + 2)));
  std::string s = "# load: " + FormatNumber(f.load_N * 1e3, 6) +
                  " mN\n# speed: " + FormatNumber(f.speed_m_s, 6) +
                  " m/s\n# surface: " + f.surface + "\n";
  s += "time [s]," + f.vibration.name + " [" + f.vibration.unit + "]";
  if (f.tach) s += "," + f.tach->name + " [" + f.tach->unit + "]";
  s += "\n";
  const auto& x = f.vibration.samples;
  s.reserve(s.size() + x.size() * 32);
  for (std::size_t k = 0; k < x.size(); ++k) {
    s += FormatFixed(static_cast<double>(k) / f.rate_Hz, decimals);
    s += ',';
    s += FormatNumber(x[k], 7);
    if (f.tach) {
      s += ',';
      s += FormatNumber(f.tach->samples[k], 7);
    }
    s += '\n';
  }
  WriteFileAtomic(path, s);
}

void WriteLabMat(const LabFile& f, const std::string& path) {
  CheckLabFile(f, path);
  WriteFileAtomicWith(path, [&](const std::string& tmp) {
    // A fixed header (MATLAB writes its platform and a date here): reproducible bytes.
    mat_t* m =
        Mat_CreateVer(tmp.c_str(), "MATLAB 5.0 MAT-file, written by roughvib synth", MAT_FT_MAT5);
    if (!m) throw Error(path + ": libmatio could not create the file");
    try {
      if (f.tach) WriteChannelStruct(m, *f.tach, f.rate_Hz, path);
      WriteChannelStruct(m, f.vibration, f.rate_Hz, path);
      WriteLabStruct(m, "info", {"load_N", "speed_m_s", "surface"},
                     {LabMatScalar(f.load_N), LabMatScalar(f.speed_m_s), LabMatText(f.surface)},
                     path);
    } catch (...) {
      Mat_Close(m);
      throw;
    }
    if (Mat_Close(m) != 0) throw Error(path + ": libmatio could not close the file");
  });
}

}  // namespace roughvib::io
