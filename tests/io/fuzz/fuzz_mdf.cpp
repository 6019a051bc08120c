// libFuzzer target for the MDF parser (scripts/fuzz.sh mdf): any input must either parse or
// throw roughvib::Error; crashes, hangs, sanitizer reports and other exceptions are bugs.
#include <cstdint>
#include <vector>

#include "common/errors.h"
#include "io/formats/mdf.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace roughvib::io;
  try {
    mdf::File f = mdf::File::FromBytes(std::vector<std::uint8_t>(data, data + size), "fuzz.mf4");
    for (std::size_t i = 0; i < f.channels().size(); ++i) {
      if (!f.channels()[i].numeric) continue;
      try {
        (void)f.ReadPhysical(i);
      } catch (const roughvib::Error&) {
      }
    }
    ImportOptions o;
    o.resample = true;
    (void)mdf::ReadRecordFromFile(f, o);
  } catch (const roughvib::Error&) {
  }
  return 0;
}
