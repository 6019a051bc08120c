// libFuzzer target for the TDMS parser (scripts/fuzz.sh tdms): any input must either parse
// or throw roughvib::Error; crashes, hangs, sanitizer reports and other exceptions are bugs.
#include <cstdint>
#include <span>

#include "common/errors.h"
#include "io/formats/tdms.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace roughvib::io;
  try {
    tdms::File f = tdms::File::FromBytes(std::span<const std::uint8_t>(data, size), "fuzz.tdms");
    for (std::size_t i = 0; i < f.channels().size(); ++i) {
      if (!f.channels()[i].numeric) continue;
      // Bounded work: a 4 KiB input can declare billions of values; read at most 1 Mi of them.
      if (f.channels()[i].values > (1u << 20)) continue;
      try {
        f.ReadChannel(i, 4096, [](std::span<const double>) {});
      } catch (const roughvib::Error&) {
      }
    }
    ImportOptions o;
    o.rate_Hz = 1.0;
    bool small = true;
    for (const auto& c : f.channels()) small &= c.values <= (1u << 20);
    if (small) (void)tdms::OpenSource(std::move(f), o)->ReadAll();
  } catch (const roughvib::Error&) {
  }
  return 0;
}
