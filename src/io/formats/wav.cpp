// WAV and other audio containers through libsndfile (RIFF, RIFX, RF64, WAVE_FORMAT_EXTENSIBLE,
// IEEE float, AIFF, FLAC, AU, W64, CAF, ...). Samples are normalised to full scale [-1, 1)
// (integer PCM: value / 2^(container bits - 1)) and multiplied by ImportOptions::calibration.
//
// Before libsndfile opens a RIFF-family file we walk its chunks ourselves: libsndfile repairs
// some broken headers silently, and the importer must instead name what is wrong (inconsistent
// blockAlign, missing data chunk, truncated data, incomplete chunk id) and reject companded
// mu-law / A-law audio. PCM in 5..8-byte containers (36..64-bit), which libsndfile does not
// read, is decoded here.
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "io/formats/binary_common.h"
#include "io/formats/readers.h"
#include "io/units.h"

namespace roughvib::io {
namespace {

using binary::Fail;

struct RiffInfo {
  bool riff_family = false;
  bool big_endian = false;
  std::string container;  // "RIFF", "RIFX", "RF64"
  std::uint16_t format_tag = 0;     // 1 PCM, 3 float, 6 A-law, 7 mu-law, 0xFFFE extensible
  std::uint16_t sub_format = 0;     // extensible: first two bytes of the GUID
  std::uint16_t channels = 0;
  std::uint32_t rate = 0;
  std::uint16_t block_align = 0;
  std::uint16_t bits = 0;
  std::uint16_t valid_bits = 0;
  std::uint64_t data_offset = 0;
  std::uint64_t data_declared = 0;
  std::uint64_t data_present = 0;
  std::vector<std::string> chunks;
};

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
      Fail(name, pos, "incomplete chunk ID '" + Printable({reinterpret_cast<const char*>(f.data() + pos), left}) +
                          "' after " + last + " (file ends)");
    std::string id(reinterpret_cast<const char*>(f.data() + pos), 4);
    if (left < 8) Fail(name, pos, "incomplete size of chunk '" + Printable(id) + "' (file ends)");
    std::uint64_t size = binary::Load<std::uint32_t>(f.data() + pos + 4, be);
    const std::uint64_t body = pos + 8;
    info.chunks.push_back(Printable(id));
    if (id == "ds64") {
      if (size < 24 || f.size() - body < 24) Fail(name, pos, "ds64 chunk too short (" + std::to_string(size) + " bytes)");
      ds64_data = binary::Load<std::uint64_t>(f.data() + body + 8, be);
    } else if (id == "fmt ") {
      if (size < 16 || f.size() - body < 16)
        Fail(name, pos, "fmt chunk too short (" + std::to_string(size) + " bytes, needs 16)");
      const std::uint8_t* p = f.data() + body;
      info.format_tag = binary::Load<std::uint16_t>(p, be);
      info.channels = binary::Load<std::uint16_t>(p + 2, be);
      info.rate = binary::Load<std::uint32_t>(p + 4, be);
      info.block_align = binary::Load<std::uint16_t>(p + 12, be);
      info.bits = binary::Load<std::uint16_t>(p + 14, be);
      info.valid_bits = info.bits;
      if (info.format_tag == 0xFFFE) {
        if (size < 40 || f.size() - body < 40)
          Fail(name, pos, "WAVE_FORMAT_EXTENSIBLE fmt chunk too short (" + std::to_string(size) + " bytes, needs 40)");
        info.valid_bits = binary::Load<std::uint16_t>(p + 18, be);
        // GUID Data1 (u32, byte order of the file: RIFX stores it big-endian) = format tag.
        info.sub_format = static_cast<std::uint16_t>(binary::Load<std::uint32_t>(p + 24, be) & 0xFFFFu);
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
        Fail(name, pos, "chunk '" + Printable(id) + "' declares " + std::to_string(size) + " bytes, " +
                            std::to_string(f.size() - body) + " present (file truncated)");
      break;
    }
    pos = body + size + (size & 1);
  }
  if (!have_fmt) Fail(name, f.size(), "unexpected end of file: no fmt chunk (chunks: " + [&] {
                   std::string s;
                   for (auto& c : info.chunks) s += (s.empty() ? "" : ", ") + c;
                   return s;
                 }() + ")");
  if (!have_data)
    Fail(name, f.size(), "unexpected end of file: no data chunk after " + last);
  const std::uint16_t tag = info.format_tag == 0xFFFE ? info.sub_format : info.format_tag;
  if (tag == 7 || tag == 6)
    Fail(name, 20, std::string("unsupported wave format ") + (tag == 7 ? "MULAW (mu-law, format tag 7)" : "ALAW (A-law, format tag 6)") +
                       ": companded 8-bit audio is not accepted as measurement data; store linear PCM or float");
  if (tag != 1 && tag != 3)
    Fail(name, 20, "unknown wave file format tag 0x" + [&] {
      char b[8];
      std::snprintf(b, sizeof b, "%04X", tag);
      return std::string(b);
    }() + " (supported: PCM 1, IEEE float 3, extensible with either)");
  if (info.channels == 0) Fail(name, 22, "fmt chunk declares 0 channels");
  if (info.rate == 0) Fail(name, 24, "fmt chunk declares sample rate 0");
  if (info.bits == 0 || info.bits > 64) Fail(name, 34, "fmt chunk declares " + std::to_string(info.bits) + " bits per sample");
  const std::uint32_t container = (info.bits + 7u) / 8u;
  if (info.block_align != info.channels * container)
    Fail(name, 32, "header is invalid: blockAlign " + std::to_string(info.block_align) + " but " +
                       std::to_string(info.channels) + " channels x " + std::to_string(container) +
                       " bytes per sample = " + std::to_string(info.channels * container));
  if (tag == 3 && info.bits != 32 && info.bits != 64)
    Fail(name, 34, "IEEE float with " + std::to_string(info.bits) + " bits (expected 32 or 64)");
  return info;
}

// 36..64-bit integer PCM in 5..8-byte containers (libsndfile reads up to 32 bits).
std::vector<std::vector<double>> DecodeWidePcm(const std::vector<std::uint8_t>& f, const RiffInfo& info) {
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

struct SfCloser {
  void operator()(SNDFILE* s) const { sf_close(s); }
};

std::string FormatName(int format, int which) {
  SF_FORMAT_INFO fi{};
  fi.format = format & which;
  if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &fi, sizeof fi) == 0 && fi.name)
    return fi.name;
  return "unknown";
}

Record ReadWav(const std::string& path, const ImportOptions& options) {
  const std::vector<std::uint8_t> bytes = binary::ReadWholeFile(path);
  RiffInfo riff = ScanRiff(bytes, path);

  Record rec;
  rec.source_file = path;
  rec.source_format = "wav";
  std::vector<std::vector<double>> data;
  double rate = 0;
  nlohmann::json& a = rec.attributes;

  const std::uint32_t cont = riff.riff_family ? (riff.bits + 7u) / 8u : 0;
  const std::uint16_t tag = riff.format_tag == 0xFFFE ? riff.sub_format : riff.format_tag;
  if (riff.riff_family && tag == 1 && cont > 4) {
    data = DecodeWidePcm(bytes, riff);
    rate = riff.rate;
    a["container"] = riff.container;
    a["encoding"] = "signed " + std::to_string(riff.bits) + "-bit PCM in " + std::to_string(cont) + "-byte containers";
  } else {
    SF_INFO info{};
    std::unique_ptr<SNDFILE, SfCloser> sf(sf_open(path.c_str(), SFM_READ, &info));
    if (!sf) throw Error(path + ": libsndfile cannot read it: " + sf_strerror(nullptr));
    if (info.channels <= 0 || info.samplerate <= 0)
      throw Error(path + ": " + std::to_string(info.channels) + " channels at " +
                  std::to_string(info.samplerate) + " Hz is not a valid audio stream");
    const int sub = info.format & SF_FORMAT_SUBMASK;
    if (sub == SF_FORMAT_ULAW || sub == SF_FORMAT_ALAW)
      throw Error(path + ": unsupported encoding " + FormatName(info.format, SF_FORMAT_SUBMASK) +
                  ": companded audio is not accepted as measurement data");
    // Integer PCM normalised by 2^(bits-1) (libsndfile's default for double reads); float as is.
    sf_command(sf.get(), SFC_SET_NORM_DOUBLE, nullptr, SF_TRUE);
    std::vector<double> inter;
    std::vector<double> block(static_cast<std::size_t>(info.channels) * 8192);
    for (;;) {
      sf_count_t got = sf_readf_double(sf.get(), block.data(), 8192);
      if (got <= 0) break;
      inter.insert(inter.end(), block.begin(), block.begin() + got * info.channels);
    }
    if (sf_error(sf.get()) != SF_ERR_NO_ERROR)
      throw Error(path + ": read error: " + sf_strerror(sf.get()));
    const std::size_t frames = inter.size() / static_cast<std::size_t>(info.channels);
    data.assign(info.channels, std::vector<double>(frames));
    for (std::size_t k = 0; k < frames; ++k)
      for (int c = 0; c < info.channels; ++c) data[c][k] = inter[k * info.channels + c];
    rate = info.samplerate;
    a["container"] = riff.riff_family ? riff.container : FormatName(info.format, SF_FORMAT_TYPEMASK);
    a["encoding"] = FormatName(info.format, SF_FORMAT_SUBMASK);
    nlohmann::json tags = nlohmann::json::object();
    const std::pair<int, const char*> names[] = {{SF_STR_TITLE, "title"},       {SF_STR_COMMENT, "comment"},
                                                 {SF_STR_SOFTWARE, "software"}, {SF_STR_DATE, "date"},
                                                 {SF_STR_ARTIST, "artist"},     {SF_STR_COPYRIGHT, "copyright"}};
    for (auto [id, key] : names)
      if (const char* s = sf_get_string(sf.get(), id)) tags[key] = binary::SanitizeUtf8(s);
    if (!tags.empty()) a["tags"] = tags;
  }
  if (riff.riff_family) {
    a["format_tag"] = riff.format_tag;
    a["bits_per_sample"] = riff.bits;
    a["valid_bits"] = riff.valid_bits;
    a["chunks"] = riff.chunks;
    if (riff.data_present < riff.data_declared) {
      rec.warnings.push_back(path + ": data chunk at byte offset " + std::to_string(riff.data_offset - 8) +
                             " declares " + std::to_string(riff.data_declared) + " bytes but the file ends after " +
                             std::to_string(riff.data_present) + " (reached EOF): " +
                             std::to_string(data.empty() ? 0 : data[0].size()) + " complete frames read");
    }
    if (!data.empty() && riff.block_align && data[0].size() != riff.data_present / riff.block_align)
      throw Error(path + ": libsndfile returned " + std::to_string(data[0].size()) + " frames but the data chunk holds " +
                  std::to_string(riff.data_present / riff.block_align) + " (refusing a partial read)");
  }
  if (data.empty() || data[0].empty())
    throw Error(path + ": the audio stream holds no frames");
  a["sample_rate_Hz"] = rate;

  std::string unit, original = "full scale";
  double scale = 1.0, offset = 0.0;
  if (options.calibration) {
    if (!std::isfinite(*options.calibration) || *options.calibration == 0)
      throw Error(path + ": calibration = " + std::to_string(*options.calibration) + " must be finite and non-zero");
    const auto known = ToSi(options.calibration_unit);
    if (!options.calibration_unit.empty() && !known)
      throw Error(path + ": calibration unit \"" + options.calibration_unit + "\" is not a unit roughvib knows");
    const SiConversion si = known.value_or(SiConversion{});  // no unit: SI unit "", scale 1
    if (si.offset != 0)
      throw Error(path + ": calibration unit \"" + options.calibration_unit + "\" has an offset; give it in an absolute unit");
    unit = si.si_unit;
    scale = *options.calibration * si.scale;
    a["calibration"] = {{"per_full_scale", *options.calibration}, {"unit", options.calibration_unit}};
  } else {
    a["calibration"] = "uncalibrated, full scale = 1";
  }
  for (std::size_t c = 0; c < data.size(); ++c) {
    Channel ch;
    ch.name = "ch" + std::to_string(c + 1);
    ch.unit = unit;
    ch.original_unit = original;
    ch.si_scale = scale;
    ch.si_offset = offset;
    ch.dt_s = 1.0 / rate;
    ch.samples = std::move(data[c]);
    if (scale != 1.0)
      for (double& v : ch.samples) v *= scale;
    rec.channels.push_back(std::move(ch));
  }
  return rec;
}

int SniffWav(std::span<const std::uint8_t> h, std::string_view ext) {
  auto is = [&](std::size_t off, const char* m) {
    std::size_t n = std::strlen(m);
    return h.size() >= off + n && std::memcmp(h.data() + off, m, n) == 0;
  };
  if ((is(0, "RIFF") || is(0, "RIFX") || is(0, "RF64") || is(0, "BW64")) && is(8, "WAVE")) return 100;
  if (is(0, "FORM") && (is(8, "AIFF") || is(8, "AIFC"))) return 95;
  if (is(0, "fLaC") || is(0, "caff") || is(0, "riff")) return 90;  // FLAC, CAF, W64 (GUID "riff")
  if (is(0, ".snd")) return 60;
  for (const char* e : {".wav", ".wave", ".aif", ".aiff", ".flac", ".au", ".w64", ".caf", ".rf64"})
    if (ext == e) return 5;
  return 0;
}

}  // namespace

FormatReader WavFormat() {
  return FormatReader{"wav",
                      {".wav", ".wave", ".rf64", ".w64", ".aif", ".aiff", ".flac", ".au", ".caf"},
                      &SniffWav,
                      &ReadWav};
}

}  // namespace roughvib::io
