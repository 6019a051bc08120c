#include "campaign/record.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/errors.h"
#include "common/format.h"
#include "common/json_optional.h"
#include "io/format.h"
#include "io/import.h"
#include "signal/spectrogram.h"
#include "signal/window.h"

namespace roughvib::campaign {
namespace {

using Clock = std::chrono::steady_clock;

RecordResult::Peak ToPeak(const signal::SpectralPeak& p) {
  return {p.frequency_Hz, p.frequency_sigma_Hz, p.amplitude, p.snr_dB, p.width_Hz, p.label,
          p.order};
}

// Plot data: 50 ms of displacement (<= 2000 points), the spectrum up to 2 band_hi (<= 1200
// points, the maximum of each group so that peaks survive).
void ReducePlotData(const io::Channel& ch, double fs, const signal::AmplitudeSpectrum& sp,
                    const CampaignAnalysis& a, RecordResult& out) {
  const std::size_t n =
      std::min<std::size_t>(ch.samples.size(), static_cast<std::size_t>(0.05 * fs) + 1);
  const std::size_t stride = std::max<std::size_t>(1, n / 2000);
  for (std::size_t k = 0; k < n; k += stride) {
    out.excerpt_t_s.push_back(ch.t0_s + static_cast<double>(k) / fs);
    out.excerpt_m.push_back(ch.samples[k]);
  }
  const double fmax = std::min(0.5 * fs, 2.0 * a.band_hi_Hz);
  std::size_t kmax = 0;
  while (kmax + 1 < sp.frequency_Hz.size() && sp.frequency_Hz[kmax + 1] <= fmax) ++kmax;
  const std::size_t group = std::max<std::size_t>(1, (kmax + 1) / 1200);
  for (std::size_t k = 1; k <= kmax; k += group) {
    std::size_t best = k;
    for (std::size_t i = k; i < std::min(kmax + 1, k + group); ++i)
      if (sp.amplitude[i] > sp.amplitude[best]) best = i;
    out.spectrum_Hz.push_back(sp.frequency_Hz[best]);
    out.spectrum_amp.push_back(sp.amplitude[best]);
  }
}

// Run-up: the spectrogram for the plot, <= 160 frames x the band's bins (<= 120), amplitude.
void ReduceSpectrogram(const io::Channel& ch, double fs, const signal::SpectrogramOptions& so2,
                       const CampaignAnalysis& a, RecordResult& out) {
  const auto sg = signal::ComputeSpectrogram(ch.samples, fs, so2, ch.t0_s);
  const std::size_t fstep = std::max<std::size_t>(1, sg.frames() / 160);
  std::vector<std::size_t> bins;
  for (std::size_t k = 0; k < sg.bins(); ++k)
    if (sg.frequency_Hz[k] >= a.band_lo_Hz * 0.5 &&
        sg.frequency_Hz[k] <= std::min(2.0 * a.band_hi_Hz, 0.5 * fs))
      bins.push_back(k);
  const std::size_t bstep = std::max<std::size_t>(1, bins.size() / 120);
  for (std::size_t k = 0; k < bins.size(); k += bstep)
    out.sg_freq_Hz.push_back(sg.frequency_Hz[bins[k]]);
  for (std::size_t i = 0; i < sg.frames(); i += fstep) {
    out.sg_time_s.push_back(sg.time_s[i]);
    for (std::size_t k = 0; k < bins.size(); k += bstep) {
      double m = 0;
      for (std::size_t q = k; q < std::min(bins.size(), k + bstep); ++q)
        m = std::max(m, sg.at(i, bins[q]));
      out.sg_amp.push_back(m);
    }
  }
}

}  // namespace

signal::RecordPeakOptions PeakOptions(const CampaignAnalysis& a, double fs) {
  signal::RecordPeakOptions o;
  o.peaks.spectrum.window = a.window;
  o.peaks.band.lo_Hz = a.band_lo_Hz;
  o.peaks.band.hi_Hz = std::min(a.band_hi_Hz, 0.5 * fs);
  o.peaks.min_peak_to_noise_dB = a.min_snr_dB;
  o.runup_segment_s = a.runup_segment_s;
  return o;
}

namespace {
io::ImportSettings ToImportSettings(const CampaignImport& im) {
  io::ReadChoices c;  // as the reading flags give it (cli/read_flags.h)
  c.rate_Hz = im.rate_Hz;
  c.decimal_comma = im.decimal_comma.value_or(false);
  c.resample = im.resample.value_or(false);
  c.format = im.format.value_or("");
  c.units = im.units.value_or("");
  c.names = im.names;
  return io::ImportSettingsFor(c);
}
}  // namespace

RecordResult AnalyseRecording(const Campaign& c, const CampaignRecording& cr,
                              const CampaignImport& flags) {
  const auto t0 = Clock::now();
  RecordResult out;
  out.file = cr.file;
  out.path = cr.path;
  const CampaignImport im = EffectiveImport(c, cr, flags);
  io::Record rec;
  try {
    rec = io::ReadRecord(cr.path, ToImportSettings(im));
  } catch (const Error& e) {
    throw Error(cr.location + ": " + e.what());
  }
  const ResolvedPoint p = ResolveOperatingPoint(c, cr, rec);
  out.load_N = p.load_N;
  out.speed_m_s = p.speed_m_s;
  out.filled = p.filled;
  out.format = rec.source_format;
  out.warnings = rec.warnings;
  out.gauge_range_m = rec.gauge.range_m;
  for (const auto& w : rec.warnings)
    if (w.find("clipping") != std::string::npos) out.clipped = true;
  const std::string where = cr.location + " (" + cr.file + ")";
  const io::ChannelChoice choice = io::ChooseAnalysisChannel(rec, im.channel.value_or(""), where,
                                                             "add \"channel\" to this recording");
  const io::Channel& ch = *choice.channel;
  out.channel = ch.name;
  if (!im.channel && choice.reason != "the channel named displacement")
    out.warnings.push_back(cr.file + ": analysed channel \"" + ch.name + "\": " + choice.reason);
  out.unit = ch.unit;
  const double fs = ch.rate_Hz();
  out.sample_rate_Hz = fs;
  out.samples = ch.samples.size();
  out.duration_s = static_cast<double>(ch.samples.size()) / fs;
  // The band is searched up to the Nyquist frequency only (PeakOptions): a band wholly above it
  // cannot hold a peak (one reaching past it is warned about for the campaign: analysis.cpp).
  if (!(c.analysis.band_lo_Hz < 0.5 * fs))
    throw Error(where + ": analysis band " + FormatNumber(c.analysis.band_lo_Hz) + "-" +
                FormatNumber(c.analysis.band_hi_Hz) +
                " Hz lies above this recording's Nyquist frequency " + FormatNumber(0.5 * fs) +
                " Hz (sampled at " + FormatNumber(fs) +
                " Hz): lower analysis.band_lo_Hz or record faster");

  const signal::RecordSpeed speed = signal::RecordSpindleSpeed(rec, p.spindle_rpm);
  if (!speed.filled.empty()) out.filled.push_back(speed.filled);
  out.spindle_rpm = speed.rpm;
  out.mode = speed.run_up ? signal::kModeRunUp : signal::kModeSteady;
  signal::RecordPeaks res;
  try {
    res = signal::AnalysePeaks(ch.samples, fs, ch.t0_s, speed, PeakOptions(c.analysis, fs));
  } catch (const Error& e) {
    throw Error(where + ": channel \"" + ch.name + "\": " + e.what());
  }
  for (const auto& pk : res.peaks.peaks) out.peaks.push_back(ToPeak(pk));
  for (const auto& r : res.ridges)
    out.ridges.push_back(
        {r.time_s, r.frequency_Hz, r.slope, r.slope_sigma, r.mean_frequency_Hz, r.label, r.order});
  if (const auto& m = res.main_peak) {
    RecordResult::Peak mp;
    if (m->peak) {
      mp = out.peaks[*m->peak];
    } else {
      mp.label = "roughness";  // a ridge
    }
    mp.frequency_Hz = m->frequency_Hz;
    mp.frequency_sigma_Hz = m->frequency_sigma_Hz;
    mp.jitter_sigma_Hz = m->jitter_sigma_Hz;
    out.main_peak = mp;
  }
  out.message = res.message;
  ReducePlotData(ch, fs, res.peaks.spectrum, c.analysis, out);
  if (res.run_up) ReduceSpectrogram(ch, fs, res.runup_spectrogram, c.analysis, out);
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

nlohmann::json RecordResult::ToJson() const {
  nlohmann::json j;
  j["file"] = file;
  j["hash"] = hash;
  j["format"] = format;
  j["channel"] = channel;
  j["unit"] = unit;
  j["mode"] = mode;
  j["samples"] = samples;
  j["sample_rate_Hz"] = sample_rate_Hz;
  j["duration_s"] = duration_s;
  j["load_N"] = load_N;
  j["speed_m_s"] = speed_m_s;
  j["spindle_rpm"] = JsonOrNull(spindle_rpm);
  j["filled_from_file"] = filled;
  j["warnings"] = warnings;
  j["clipped"] = clipped;
  j["gauge_range_m"] = JsonOrNull(gauge_range_m);
  auto pj = [](const Peak& p) {
    return nlohmann::json{{"frequency_Hz", p.frequency_Hz},
                          {"frequency_sigma_Hz", p.frequency_sigma_Hz},
                          {"jitter_sigma_Hz", p.jitter_sigma_Hz},
                          {"amplitude", p.amplitude},
                          {"snr_dB", p.snr_dB},
                          {"width_Hz", p.width_Hz},
                          {"label", p.label},
                          {"order", p.order}};
  };
  j["peaks"] = nlohmann::json::array();
  for (const auto& p : peaks) j["peaks"].push_back(pj(p));
  j["main_peak"] = main_peak ? pj(*main_peak) : nlohmann::json(nullptr);
  j["message"] = message;
  j["plot"] = {{"excerpt_t_s", excerpt_t_s},
               {"excerpt_m", excerpt_m},
               {"spectrum_Hz", spectrum_Hz},
               {"spectrum_amp", spectrum_amp},
               {"sg_time_s", sg_time_s},
               {"sg_freq_Hz", sg_freq_Hz},
               {"sg_amp", sg_amp}};
  j["ridges"] = nlohmann::json::array();
  for (const auto& r : ridges)
    j["ridges"].push_back({{"time_s", r.time_s},
                           {"frequency_Hz", r.frequency_Hz},
                           {"slope", r.slope},
                           {"slope_sigma", r.slope_sigma},
                           {"mean_frequency_Hz", r.mean_frequency_Hz},
                           {"label", r.label},
                           {"order", r.order}});
  j["seconds"] = seconds;
  return j;
}

RecordResult RecordResult::FromJson(const nlohmann::json& j) {
  RecordResult r;
  r.file = j.at("file");
  r.hash = j.at("hash");
  r.format = j.at("format");
  r.channel = j.at("channel");
  r.unit = j.at("unit");
  r.mode = j.at("mode");
  r.samples = j.at("samples");
  r.sample_rate_Hz = j.at("sample_rate_Hz");
  r.duration_s = j.at("duration_s");
  r.load_N = j.at("load_N");
  r.speed_m_s = j.at("speed_m_s");
  r.spindle_rpm = OptionalNumber(j, "spindle_rpm");
  r.filled = j.at("filled_from_file").get<std::vector<std::string>>();
  r.warnings = j.at("warnings").get<std::vector<std::string>>();
  r.clipped = j.at("clipped");
  r.gauge_range_m = OptionalNumber(j, "gauge_range_m");
  auto pk = [](const nlohmann::json& p) {
    return Peak{p.at("frequency_Hz"), p.at("frequency_sigma_Hz"),
                p.at("amplitude"),    p.at("snr_dB"),
                p.at("width_Hz"),     p.at("label"),
                p.at("order"),        p.value("jitter_sigma_Hz", 0.0)};
  };
  for (const auto& p : j.at("peaks")) r.peaks.push_back(pk(p));
  if (!j.at("main_peak").is_null()) r.main_peak = pk(j.at("main_peak"));
  r.message = j.at("message");
  const auto& pl = j.at("plot");
  r.excerpt_t_s = pl.at("excerpt_t_s").get<std::vector<double>>();
  r.excerpt_m = pl.at("excerpt_m").get<std::vector<double>>();
  r.spectrum_Hz = pl.at("spectrum_Hz").get<std::vector<double>>();
  r.spectrum_amp = pl.at("spectrum_amp").get<std::vector<double>>();
  r.sg_time_s = pl.at("sg_time_s").get<std::vector<double>>();
  r.sg_freq_Hz = pl.at("sg_freq_Hz").get<std::vector<double>>();
  r.sg_amp = pl.at("sg_amp").get<std::vector<double>>();
  for (const auto& x : j.at("ridges"))
    r.ridges.push_back({x.at("time_s").get<std::vector<double>>(),
                        x.at("frequency_Hz").get<std::vector<double>>(), x.at("slope"),
                        x.at("slope_sigma"), x.at("mean_frequency_Hz"), x.at("label"),
                        x.at("order")});
  r.seconds = j.at("seconds");
  return r;
}

}  // namespace roughvib::campaign
