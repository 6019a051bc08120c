// libFuzzer target (scripts/fuzz.sh lvm): the LVM reader on arbitrary bytes (text_target.h).
#include <cstddef>
#include <cstdint>

#include "text_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return roughvib::io::fuzz::ReadTextInTwoLocales(roughvib::io::LvmFormat(), "fuzz.lvm", data,
                                                  size);
}
