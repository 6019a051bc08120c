// libFuzzer target for our MAT pre-checks (scripts/fuzz.sh mat): the v4/v5 element walk
// (zlib streams included) and, for v7.3 (HDF5) files, the global heap check, on arbitrary
// bytes. Any input must either pass or throw roughvib::Error; crashes, hangs, sanitizer reports
// and other exceptions are bugs.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/errors.h"
#include "io/formats/mat_check.h"
#include "io/internal/hdf5_precheck.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace roughvib::io;
  try {
    std::vector<std::string> names;
    if (mat::CheckMatStructure(std::span<const std::uint8_t>(data, size), "fuzz.mat", &names) ==
        mat::MatKind::kV73)
      (void)internal::ScanHdf5GlobalHeaps(data, size, "fuzz.mat");
  } catch (const roughvib::Error&) {
  }
  return 0;
}
