// libFuzzer target for our HDF5 pre-check (scripts/fuzz.sh hdf5): the global heap walk
// (collections, objects, references) that runs before libhdf5 reads a record, on arbitrary
// bytes. Any input must either pass or throw roughvib::Error; crashes, hangs, sanitizer reports
// and other exceptions are bugs. Inputs that start like an HDF5 file keep the superblock so
// the fuzzer reaches the heap structures.
#include <cstdint>

#include "common/errors.h"
#include "io/internal/hdf5_precheck.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)roughvib::io::internal::ScanHdf5GlobalHeaps(data, size, "fuzz.h5");
  } catch (const roughvib::Error&) {
  }
  return 0;
}
