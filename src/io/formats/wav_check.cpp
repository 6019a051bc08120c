#include "io/formats/wav_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string_view>

#include "io/formats/binary_common.h"

namespace roughvib::io::wav {

using binary::Fail;

std::string Printable(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c >= 32 && c < 127) {
      out += c;
    } else {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", static_cast<unsigned char>(c));
      out += b;
    }
  }
  return out;
}

namespace {

// The fmt chunk's fields, each refused with the byte offset of the field (fmt chunk body + 0:
// format tag, + 2: channels, + 4: sample rate, + 12: blockAlign, + 14: bits per sample).
void CheckFmtFields(const RiffInfo& info, const std::string& name) {
  const std::uint64_t at = info.fmt_offset + 8;
  const std::uint16_t tag = info.format_tag == 0xFFFE ? info.sub_format : info.format_tag;
  if (tag == 7 || tag == 6)
    Fail(name, at,
         std::string("unsupported wave format ") +
             (tag == 7 ? "MULAW (mu-law, format tag 7)" : "ALAW (A-law, format tag 6)") +
             ": companded 8-bit audio is not accepted as measurement data; store linear PCM or "
             "float");
  if (tag != 1 && tag != 3)
    Fail(
        name, at, "unknown wave file format tag 0x" + [&] {
          char b[8];
          std::snprintf(b, sizeof b, "%04X", tag);
          return std::string(b);
        }() + " (supported: PCM 1, IEEE float 3, extensible with either)");
  if (info.channels == 0) Fail(name, at + 2, "fmt chunk declares 0 channels");
  // libsndfile keeps the rate in an int: 2^31 and above would reach it negative and fail with
  // its own "SF_INFO struct incomplete" (issue 34).
  constexpr std::uint32_t kMaxRate = 0x7FFFFFFFu;
  if (info.rate == 0 || info.rate > kMaxRate)
    Fail(name, at + 4,
         "fmt chunk field sample rate (nSamplesPerSec) = " + std::to_string(info.rate) +
             " Hz; expected 1 to " + std::to_string(kMaxRate) +
             " Hz (a damaged header; give the true rate by rewriting the file)");
  if (info.bits == 0 || info.bits > 64)
    Fail(name, at + 14, "fmt chunk declares " + std::to_string(info.bits) + " bits per sample");
  const std::uint32_t container = (info.bits + 7u) / 8u;
  if (info.block_align != info.channels * container)
    Fail(name, at + 12,
         "header is invalid: blockAlign " + std::to_string(info.block_align) + " but " +
             std::to_string(info.channels) + " channels x " + std::to_string(container) +
             " bytes per sample = " + std::to_string(info.channels * container));
  if (tag == 3 && info.bits != 32 && info.bits != 64)
    Fail(name, at + 14,
         "IEEE float with " + std::to_string(info.bits) + " bits (expected 32 or 64)");
}

}  // namespace

RiffInfo ScanRiff(const std::vector<std::uint8_t>& f, const std::string& name) {
  RiffInfo info;
  if (f.size() < 12) return info;
  std::string magic(reinterpret_cast<const char*>(f.data()), 4);
  if ((magic != "RIFF" && magic != "RIFX" && magic != "RF64" && magic != "BW64") ||
      std::memcmp(f.data() + 8, "WAVE", 4) != 0)
    return info;
  info.riff_family = true;
  info.container = magic;
  info.big_endian = magic == "RIFX";
  const bool be = info.big_endian;
  std::uint64_t ds64_data = 0;
  bool have_fmt = false, have_data = false;
  std::uint64_t pos = 12;
  std::string last = "WAVE header";
  while (pos < f.size()) {
    const std::uint64_t left = f.size() - pos;
    if (left < 4)
      Fail(name, pos,
           "incomplete chunk ID '" +
               Printable({reinterpret_cast<const char*>(f.data() + pos), left}) + "' after " +
               last + " (file ends)");
    std::string id(reinterpret_cast<const char*>(f.data() + pos), 4);
    if (left < 8) Fail(name, pos, "incomplete size of chunk '" + Printable(id) + "' (file ends)");
    std::uint64_t size = binary::Load<std::uint32_t>(f.data() + pos + 4, be);
    const std::uint64_t body = pos + 8;
    info.chunks.push_back(Printable(id));
    if (id == "ds64") {
      if (size < 24 || f.size() - body < 24)
        Fail(name, pos, "ds64 chunk too short (" + std::to_string(size) + " bytes)");
      ds64_data = binary::Load<std::uint64_t>(f.data() + body + 8, be);
    } else if (id == "fmt ") {
      if (size < 16 || f.size() - body < 16)
        Fail(name, pos, "fmt chunk too short (" + std::to_string(size) + " bytes, needs 16)");
      const std::uint8_t* p = f.data() + body;
      info.fmt_offset = pos;
      info.format_tag = binary::Load<std::uint16_t>(p, be);
      info.channels = binary::Load<std::uint16_t>(p + 2, be);
      info.rate = binary::Load<std::uint32_t>(p + 4, be);
      info.block_align = binary::Load<std::uint16_t>(p + 12, be);
      info.bits = binary::Load<std::uint16_t>(p + 14, be);
      info.valid_bits = info.bits;
      if (info.format_tag == 0xFFFE) {
        if (size < 40 || f.size() - body < 40)
          Fail(name, pos,
               "WAVE_FORMAT_EXTENSIBLE fmt chunk too short (" + std::to_string(size) +
                   " bytes, needs 40)");
        info.valid_bits = binary::Load<std::uint16_t>(p + 18, be);
        // GUID Data1 (u32, byte order of the file: RIFX stores it big-endian) = format tag.
        info.sub_format =
            static_cast<std::uint16_t>(binary::Load<std::uint32_t>(p + 24, be) & 0xFFFFu);
      }
      have_fmt = true;
    } else if (id == "data") {
      if (size == 0xFFFFFFFFu && ds64_data) size = ds64_data;
      if (info.container == "RF64" && ds64_data) size = ds64_data;
      info.data_offset = body;
      info.data_declared = size;
      info.data_present = std::min<std::uint64_t>(size, f.size() - body);
      have_data = true;
      if (body + size >= f.size()) break;
    }
    last = "chunk '" + Printable(id) + "'";
    if (size > f.size() - body) {
      if (!have_data)
        Fail(name, pos,
             "chunk '" + Printable(id) + "' declares " + std::to_string(size) + " bytes, " +
                 std::to_string(f.size() - body) + " present (file truncated)");
      break;
    }
    pos = body + size + (size & 1);
  }
  if (!have_fmt)
    Fail(
        name, f.size(), "unexpected end of file: no fmt chunk (chunks: " + [&] {
          std::string s;
          for (auto& c : info.chunks) s += (s.empty() ? "" : ", ") + c;
          return s;
        }() + ")");
  if (!have_data) Fail(name, f.size(), "unexpected end of file: no data chunk after " + last);
  CheckFmtFields(info, name);
  return info;
}

// 36..64-bit integer PCM in 5..8-byte containers (libsndfile reads up to 32 bits).
std::vector<std::vector<double>> DecodeWidePcm(const std::vector<std::uint8_t>& f,
                                               const RiffInfo& info) {
  const std::uint32_t cont = info.block_align / info.channels;
  const std::uint64_t frames = info.data_present / info.block_align;
  std::vector<std::vector<double>> out(info.channels, std::vector<double>(frames));
  for (std::uint64_t k = 0; k < frames; ++k) {
    for (std::uint16_t c = 0; c < info.channels; ++c) {
      const std::uint8_t* p = f.data() + info.data_offset + k * info.block_align + c * cont;
      std::uint64_t u = 0;
      for (std::uint32_t b = 0; b < cont; ++b) {
        std::uint8_t byte = info.big_endian ? p[b] : p[cont - 1 - b];
        u = (u << 8) | byte;
      }
      u <<= 64 - 8 * cont;  // left-justify, so the sign bit is bit 63
      out[c][k] = std::ldexp(static_cast<double>(static_cast<std::int64_t>(u)), -63);  // [-1, 1)
    }
  }
  return out;
}

}  // namespace roughvib::io::wav
