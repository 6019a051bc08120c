// The body the LVM and UFF58 libFuzzer targets share: the reader on arbitrary bytes, once with a
// decimal point and once with a decimal comma, resampling on odd sizes, a given rate of 1 kHz (so
// that a file without a time base still reaches the sample parser). Bad input must end in
// roughvib::Error; anything else (crash, sanitizer report, other exception, hang) is a bug.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/errors.h"
#include "io/formats/readers.h"

namespace roughvib::io::fuzz {

inline int ReadTextInTwoLocales(const FormatReader& reader, const char* name,
                                const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (int variant = 0; variant < 2; ++variant) {
    ImportOptions o;
    o.decimal_comma = variant == 1;
    o.resample = (size & 1) != 0;
    o.rate_Hz = 1000;
    try {
      (void)reader.open_bytes(text, name, o)->ReadAll();
    } catch (const roughvib::Error&) {
    }
  }
  return 0;
}

}  // namespace roughvib::io::fuzz
