// libFuzzer target (scripts/fuzz.sh lvm): the LVM reader on arbitrary bytes. Bad input must end in
// roughvib::Error; anything else (crash, sanitizer report, other exception, hang) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/errors.h"
#include "io/formats/readers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (int variant = 0; variant < 2; ++variant) {
    roughvib::io::ImportOptions o;
    o.decimal_comma = variant == 1;
    o.resample = (size & 1) != 0;
    o.rate_Hz = 1000;
    try {
      (void)roughvib::io::LvmFormat().open_bytes(text, "fuzz.lvm", o)->ReadAll();
    } catch (const roughvib::Error&) {
    }
  }
  return 0;
}
