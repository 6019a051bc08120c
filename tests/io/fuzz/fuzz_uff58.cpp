// libFuzzer target (scripts/fuzz.sh uff58): the UFF58 reader on arbitrary bytes (text_target.h).
#include <cstddef>
#include <cstdint>

#include "text_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return roughvib::io::fuzz::ReadTextInTwoLocales(roughvib::io::Uff58Format(), "fuzz.uff", data,
                                                  size);
}
