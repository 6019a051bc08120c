// Our own walk of a RIFF-family WAV file (RIFF, RIFX, RF64, BW64) before libsndfile opens it,
// and the decoder of the integer PCM widths libsndfile does not read (wav.cpp uses both; the
// libFuzzer target tests/io/fuzz/wav_fuzz.cpp drives them directly).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace roughvib::io::wav {

// What the chunk walk found. riff_family false: not a RIFF-family WAVE file (left to libsndfile).
struct RiffInfo {
  bool riff_family = false;
  bool big_endian = false;
  std::string container;         // "RIFF", "RIFX", "RF64"
  std::uint16_t format_tag = 0;  // 1 PCM, 3 float, 6 A-law, 7 mu-law, 0xFFFE extensible
  std::uint16_t sub_format = 0;  // extensible: first two bytes of the GUID
  std::uint16_t channels = 0;
  std::uint32_t rate = 0;
  std::uint16_t block_align = 0;
  std::uint16_t bits = 0;
  std::uint16_t valid_bits = 0;
  std::uint64_t fmt_offset = 0;  // byte offset of the fmt chunk's id (its fields follow at +8)
  std::uint64_t data_offset = 0;
  std::uint64_t data_declared = 0;
  std::uint64_t data_present = 0;
  std::vector<std::string> chunks;
};

// Walks the chunks of `f`; throws roughvib::Error naming `name`, the byte offset and what is
// wrong (inconsistent blockAlign, missing fmt or data chunk, a chunk past the end before the
// data, an incomplete chunk id, companded mu-law / A-law, an unknown format tag, a sample rate
// outside 1 .. 2^31 - 1 Hz, which libsndfile holds in an int). A file that is not RIFF-family
// returns riff_family = false.
RiffInfo ScanRiff(const std::vector<std::uint8_t>& f, const std::string& name);

// `s` with every byte outside printable ASCII written as \xNN (chunk ids in messages).
std::string Printable(std::string_view s);

// 36..64-bit integer PCM in 5..8-byte containers, one vector per channel, normalised to
// [-1, 1). Precondition: `info` came from ScanRiff(f, ...) on the same bytes.
std::vector<std::vector<double>> DecodeWidePcm(const std::vector<std::uint8_t>& f,
                                               const RiffInfo& info);

}  // namespace roughvib::io::wav
