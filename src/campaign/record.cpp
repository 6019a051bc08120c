#include "campaign/record.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/errors.h"
#include "common/format.h"
#include "io/format.h"
#include "io/import.h"
#include "io/units.h"
#include "signal/spectrogram.h"
#include "signal/window.h"

namespace roughvib::campaign {
namespace {

using Clock = std::chrono::steady_clock;

RecordPeak ToPeak(const signal::SpectralPeak& p) {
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
    out.plot.excerpt_t_s.push_back(ch.t0_s + static_cast<double>(k) / fs);
    out.plot.excerpt_m.push_back(ch.samples[k]);
  }
  const double fmax = std::min(0.5 * fs, 2.0 * a.band_hi_Hz);
  std::size_t kmax = 0;
  while (kmax + 1 < sp.frequency_Hz.size() && sp.frequency_Hz[kmax + 1] <= fmax) ++kmax;
  const std::size_t group = std::max<std::size_t>(1, (kmax + 1) / 1200);
  for (std::size_t k = 1; k <= kmax; k += group) {
    std::size_t best = k;
    for (std::size_t i = k; i < std::min(kmax + 1, k + group); ++i)
      if (sp.amplitude[i] > sp.amplitude[best]) best = i;
    out.plot.spectrum_Hz.push_back(sp.frequency_Hz[best]);
    out.plot.spectrum_amp.push_back(sp.amplitude[best]);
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
    out.plot.sg_freq_Hz.push_back(sg.frequency_Hz[bins[k]]);
  for (std::size_t i = 0; i < sg.frames(); i += fstep) {
    out.plot.sg_time_s.push_back(sg.time_s[i]);
    for (std::size_t k = 0; k < bins.size(); k += bstep) {
      double m = 0;
      for (std::size_t q = k; q < std::min(bins.size(), k + bstep); ++q)
        m = std::max(m, sg.at(i, bins[q]));
      out.plot.sg_amp.push_back(m);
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
  const std::string where = cr.location + " (" + cr.file + ")";
  const io::ChannelChoice choice = io::ChooseAnalysisChannel(
      rec, im.channel.value_or(""), where,
      "add \"channel\": \"NAME\" to this recording in campaign.json (or pass --channel NAME)");
  const io::Channel& ch = *choice.channel;
  out.channel = ch.name;
  // Stated when there was a choice (several candidates, or a tachometer stored first).
  if (!choice.warning.empty()) out.warnings.push_back(cr.file + ": " + choice.warning);
  out.unit = ch.unit;
  // A gauge range bounds a displacement (a capacitance gauge's +-50 um); it means nothing for a
  // velocity or an acceleration. Clipped: the import's clipping scan (length channels only,
  // io/format.h) found the analysed channel pinned at the range.
  if (io::QuantityOf(ch.unit) == io::Quantity::kDisplacement) {
    out.gauge_range_m = rec.gauge.range_m;
    for (const auto& w : rec.warnings)
      if (w.find("channel \"" + ch.name + "\": gauge clipping") != std::string::npos)
        out.clipped = true;
  }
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

  const signal::RecordSpeed speed = signal::RecordSpindleSpeed(rec, p.spindle_rpm, cr.file);
  if (!speed.filled.empty()) out.filled.push_back(speed.filled);
  for (const auto& w : speed.warnings) out.warnings.push_back(w);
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
  if (const auto& m = res.main_peak)
    out.main_peak =
        MainPeak{m->peak, m->ridge, m->frequency_Hz, m->frequency_sigma_Hz, m->jitter_sigma_Hz};
  out.message = res.message;
  ReducePlotData(ch, fs, res.peaks.spectrum, c.analysis, out);
  if (res.run_up) ReduceSpectrogram(ch, fs, res.runup_spectrogram, c.analysis, out);
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace roughvib::campaign
