// libFuzzer target for our WAV pre-check (scripts/fuzz.sh wav): the RIFF chunk walk and the
// wide-PCM decoder on arbitrary bytes. Any input must either pass or throw roughvib::Error;
// crashes, hangs, sanitizer reports and other exceptions are bugs.
#include <cstdint>
#include <vector>

#include "common/errors.h"
#include "io/formats/wav_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace roughvib::io;
  const std::vector<std::uint8_t> f(data, data + size);
  try {
    const wav::RiffInfo info = wav::ScanRiff(f, "fuzz.wav");
    const std::uint16_t tag = info.format_tag == 0xFFFE ? info.sub_format : info.format_tag;
    // The importer decodes 5..8-byte PCM itself (wav.cpp: tag 1 and container > 4 bytes).
    if (info.riff_family && tag == 1 && (info.bits + 7u) / 8u > 4)
      (void)wav::DecodeWidePcm(f, info);
  } catch (const roughvib::Error&) {
  }
  return 0;
}
