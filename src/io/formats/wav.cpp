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
#include "io/formats/wav_check.h"
#include "io/units.h"

namespace roughvib::io {
namespace {

using binary::Fail;

using wav::DecodeWidePcm;
using wav::Printable;
using wav::RiffInfo;
using wav::ScanRiff;

struct SfCloser {
  void operator()(SNDFILE* s) const { sf_close(s); }
};

std::string FormatName(int format, int which) {
  SF_FORMAT_INFO fi{};
  fi.format = format & which;
  if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &fi, sizeof fi) == 0 && fi.name) return fi.name;
  return "unknown";
}

int SniffWav(std::span<const std::uint8_t> h, std::string_view ext);

Record ReadWav(const std::string& path, const ImportOptions& options) {
  const std::vector<std::uint8_t> bytes = binary::ReadWholeFile(path);
  RiffInfo riff = ScanRiff(bytes, path);
  // Without a container header libsndfile guesses: it tries MPEG audio (libmpg123 then prints
  // its own warnings to stderr) and raw streams. Measurements come in a container; the rest is
  // refused here, in one line.
  if (!riff.riff_family && SniffWav(bytes, "") < 60)
    Fail(path, 0,
         "no audio container header: the file starts with '" +
             Printable({reinterpret_cast<const char*>(bytes.data()),
                        std::min<std::size_t>(bytes.size(), 4)}) +
             "' (expected RIFF/RIFX/RF64/BW64 ... WAVE, FORM ... AIFF/AIFC, fLaC, caff, a Wave64 "
             "GUID or .snd)");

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
    a["encoding"] = "signed " + std::to_string(riff.bits) + "-bit PCM in " + std::to_string(cont) +
                    "-byte containers";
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
    a["container"] =
        riff.riff_family ? riff.container : FormatName(info.format, SF_FORMAT_TYPEMASK);
    a["encoding"] = FormatName(info.format, SF_FORMAT_SUBMASK);
    nlohmann::json tags = nlohmann::json::object();
    const std::pair<int, const char*> names[] = {
        {SF_STR_TITLE, "title"}, {SF_STR_COMMENT, "comment"}, {SF_STR_SOFTWARE, "software"},
        {SF_STR_DATE, "date"},   {SF_STR_ARTIST, "artist"},   {SF_STR_COPYRIGHT, "copyright"}};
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
      rec.warnings.push_back(
          path + ": data chunk at byte offset " + std::to_string(riff.data_offset - 8) +
          " declares " + std::to_string(riff.data_declared) + " bytes but the file ends after " +
          std::to_string(riff.data_present) + " (reached EOF): " +
          std::to_string(data.empty() ? 0 : data[0].size()) + " complete frames read");
    }
    if (!data.empty() && riff.block_align && data[0].size() != riff.data_present / riff.block_align)
      throw Error(path + ": libsndfile returned " + std::to_string(data[0].size()) +
                  " frames but the data chunk holds " +
                  std::to_string(riff.data_present / riff.block_align) +
                  " (refusing a partial read)");
  }
  if (data.empty() || data[0].empty()) throw Error(path + ": the audio stream holds no frames");
  a["sample_rate_Hz"] = rate;

  std::string unit, original = "full scale";
  double scale = 1.0, offset = 0.0;
  if (options.calibration) {  // checked by ImportOptions::Validate: finite, known unit
    const SiConversion si =
        ToSi(options.calibration_unit).value_or(SiConversion{});  // no unit: SI unit "", scale 1
    unit = si.si_unit;
    scale = *options.calibration * si.scale;
    a["calibration"] = {{"per_full_scale", *options.calibration},
                        {"unit", options.calibration_unit}};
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
  if ((is(0, "RIFF") || is(0, "RIFX") || is(0, "RF64") || is(0, "BW64")) && is(8, "WAVE"))
    return 100;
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
                      RateUse::kUnused,
                      &SniffWav,
                      [](const std::string& path, const ImportOptions& options) {
                        return WholeRecordSource(ReadWav(path, options), "wav");
                      }};
}

}  // namespace roughvib::io
