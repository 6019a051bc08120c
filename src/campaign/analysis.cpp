#include "campaign/analysis.h"

#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <numbers>
#include <sstream>
#include <thread>

#include "fit/frequency_model.h"
#include "io/atomic_file.h"
#include "io/format.h"
#include "common/errors.h"
#include "common/provenance.h"
#include "signal/orders.h"
#include "signal/spectral_peaks.h"
#include "signal/spectrogram.h"
#include "signal/window.h"
#include "study/rough_ensemble.h"
#include "sim/engine.h"

namespace roughvib::campaign {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr double kPi = std::numbers::pi;
// Bump when the per-record analysis changes, so old cache entries are not reused.
constexpr const char* kCacheVersion = "campaign-record-4";

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string Fmt(double v, int prec = 6) {
  std::ostringstream os;
  os.precision(prec);
  os << v;
  return os.str();
}

nlohmann::json Opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }
std::optional<double> OptGet(const nlohmann::json& j, const char* k) {
  if (!j.contains(k) || j[k].is_null()) return std::nullopt;
  return j[k].get<double>();
}

// A 64-bit content key: CRC-32 in the high word, Adler-32 in the low word (zlib, already a
// dependency for deflate). The cache only needs to notice a changed file, not to resist an
// adversary; two independent 32-bit checksums of the same bytes make an accidental match of a
// changed recording (~2^-64 for random changes) negligible.
struct ContentKey {
  uLong crc = crc32_z(0L, Z_NULL, 0);
  uLong adler = adler32_z(0L, Z_NULL, 0);
  void Update(const void* data, std::size_t n) {
    const auto* b = static_cast<const Bytef*>(data);
    crc = crc32_z(crc, b, n);
    adler = adler32_z(adler, b, n);
  }
  std::uint64_t Digest() const {
    return (static_cast<std::uint64_t>(crc & 0xffffffffu) << 32) | (adler & 0xffffffffu);
  }
};

std::uint64_t HashBytes(const void* data, std::size_t n) {
  ContentKey k;
  k.Update(data, n);
  return k.Digest();
}

// The content key of the file's bytes, streamed in 4 MiB pieces.
std::uint64_t HashFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");
  ContentKey k;
  std::vector<char> buf(4u << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto got = in.gcount();
    if (got > 0) k.Update(buf.data(), static_cast<std::size_t>(got));
  }
  return k.Digest();
}

std::string Hex(std::uint64_t h) {
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(h));
  return s;
}

RecordResult::Peak ToPeak(const signal::SpectralPeak& p) {
  return {p.frequency_Hz, p.frequency_sigma_Hz, p.amplitude, p.snr_dB, p.width_Hz, p.label, p.order};
}

// The per-record stage: read, resolve the operating point, spectrum, peaks, orders, main peak.
RecordResult AnalyseRecord(const Campaign& c, const CampaignRecording& cr) {
  const auto t0 = Clock::now();
  RecordResult out;
  out.file = cr.file;
  out.path = cr.path;
  io::Record rec;
  try {
    rec = io::ReadRecord(cr.path);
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
  const io::Channel& ch = io::PickAnalysisChannel(rec, cr.channel, cr.location + " (" + cr.file + ")", "add \"channel\" to this recording");
  out.channel = ch.name;
  out.unit = ch.unit;
  const double fs = ch.rate_Hz();
  out.sample_rate_Hz = fs;
  out.samples = ch.samples.size();
  out.duration_s = static_cast<double>(ch.samples.size()) / fs;
  const auto& a = c.analysis;
  signal::Band band;
  band.lo_Hz = a.band_lo_Hz;
  band.hi_Hz = std::min(a.band_hi_Hz, 0.5 * fs);

  // Run-up: an rpm channel whose speed varies by more than 5% (as `roughvib peaks`).
  const io::Channel* rpm_ch = nullptr;
  if (!rec.operating_point.rpm_channel.empty() && rec.has_channel(rec.operating_point.rpm_channel))
    rpm_ch = &rec.channel(rec.operating_point.rpm_channel);
  signal::SpeedProfile profile;
  bool run_up = false;
  std::optional<double> rpm = p.spindle_rpm;
  if (rpm_ch && !rpm_ch->samples.empty()) {
    const double to_rpm = rpm_ch->unit == "1/s" ? 60.0 : 1.0;
    const auto [lo, hi] = std::minmax_element(rpm_ch->samples.begin(), rpm_ch->samples.end());
    if (*lo > 0 && *hi / *lo > 1.05) {
      run_up = true;
      profile.t0_s = rpm_ch->t0_s;
      profile.dt_s = rpm_ch->dt_s;
      for (double v : rpm_ch->samples) profile.rpm.push_back(v * to_rpm);
    } else if (!rpm) {
      double s = 0;
      for (double v : rpm_ch->samples) s += v;
      rpm = s / static_cast<double>(rpm_ch->samples.size()) * to_rpm;
      out.filled.push_back("spindle_rpm = " + Fmt(*rpm) + " rpm from channel \"" + rpm_ch->name + "\"");
    }
  }
  out.spindle_rpm = rpm;
  out.mode = run_up ? "run-up" : "steady";

  signal::SpectralPeakOptions so;
  so.spectrum.window = signal::ParseWindow(a.window);
  so.band = band;
  so.min_peak_to_noise_dB = a.min_snr_dB;
  so.max_peaks = 24;  // the most prominent; each costs ~2 passes over the record (RELAX)
  // Longer records (> 2^21 samples, 21 s at 100 kHz): the windowed-DTFT Newton refinement (a few
  // passes) instead of RELAX's ~(2P + 20); its variance is 2.34x the bound (Hann), immaterial
  // beside the bounce's own jitter, and a one-minute 100 kHz record costs ~10x less.
  so.ml_max_samples = std::size_t{1} << 21;
  signal::SpectralPeaksResult res;
  try {
    res = signal::FindSpectralPeaks(ch.samples, fs, so);
  } catch (const Error& e) {
    throw Error(cr.location + " (" + cr.file + "): channel \"" + ch.name + "\": " + e.what());
  }
  if (!run_up) {
    if (rpm) {
      signal::LabelSpindleOrders(res.peaks, *rpm);
    } else {
      const auto comb = signal::DetectHarmonicComb(res.peaks);
      if (comb.found) signal::LabelComb(res.peaks, comb);
    }
    if (const auto m = signal::MainRoughnessPeak(res.peaks, band)) {
      out.main_peak = ToPeak(res.peaks[*m]);
      // The bounce is chaotic (physics notes): its frequency wanders, and the SNR bound of one
      // long record understates how well the record pins it. The scatter of the peak over
      // kSegments consecutive segments, std / sqrt(kSegments), is combined in quadrature.
      constexpr std::size_t kSegments = 8;
      const std::size_t L = ch.samples.size() / kSegments;
      const double f0 = out.main_peak->frequency_Hz;
      if (L >= static_cast<std::size_t>(10.0 * fs / f0)) {  // >= 10 periods per segment
        signal::SpectralPeakOptions seg = so;
        seg.band.lo_Hz = std::max(0.0, 0.85 * f0);
        seg.band.hi_Hz = std::min(0.5 * fs, 1.15 * f0);
        seg.max_peaks = 4;
        seg.estimator = signal::FrequencyEstimator::kWindowedDtft;  // a scatter, not a bound
        std::vector<double> fseg;
        for (std::size_t k = 0; k < kSegments; ++k) {
          const auto r = signal::FindSpectralPeaks(std::span<const double>(ch.samples).subspan(k * L, L), fs, seg);
          const signal::SpectralPeak* bestp = nullptr;
          for (const auto& pk : r.peaks)
            if (!bestp || pk.amplitude > bestp->amplitude) bestp = &pk;
          if (bestp) fseg.push_back(bestp->frequency_Hz);
        }
        if (fseg.size() >= 3) {
          double mean = 0, s2 = 0;
          for (double v : fseg) mean += v;
          mean /= static_cast<double>(fseg.size());
          for (double v : fseg) s2 += (v - mean) * (v - mean);
          const double jitter = std::sqrt(s2 / (fseg.size() - 1.0) / static_cast<double>(fseg.size()));
          out.main_peak->jitter_sigma_Hz = jitter;
          out.main_peak->frequency_sigma_Hz = std::hypot(out.main_peak->frequency_sigma_Hz, jitter);
        }
      }
    } else {
      out.message = res.message.empty() ? "every peak in the band is a spindle order or structural: no roughness-induced peak"
                                        : res.message;
    }
  }
  for (const auto& pk : res.peaks) out.peaks.push_back(ToPeak(pk));

  // Plot data: 50 ms of displacement (<= 2000 points), the spectrum up to 2 band_hi (<= 1200
  // points, the maximum of each group so that peaks survive).
  {
    const std::size_t n = std::min<std::size_t>(ch.samples.size(), static_cast<std::size_t>(0.05 * fs) + 1);
    const std::size_t stride = std::max<std::size_t>(1, n / 2000);
    for (std::size_t k = 0; k < n; k += stride) {
      out.excerpt_t_s.push_back(ch.t0_s + static_cast<double>(k) / fs);
      out.excerpt_m.push_back(ch.samples[k]);
    }
    const auto& sp = res.spectrum;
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

  if (run_up) {
    signal::RidgeOptions ro;
    ro.band = band;
    ro.spectrogram.window = so.spectrum.window;
    ro.spectrogram.segment_length = std::max<std::size_t>(
        64, std::min<std::size_t>(ch.samples.size() / 8, static_cast<std::size_t>(a.runup_segment_s * fs)));
    ro.min_peak_to_noise_dB = a.min_snr_dB;
    const auto ru = signal::TrackRunUpRidges(ch.samples, fs, ch.t0_s, profile, ro);
    const RecordResult::Ridge* main = nullptr;
    for (const auto& r : ru.ridges) {
      RecordResult::Ridge rr{r.time_s, r.frequency_Hz, r.slope, r.slope_sigma, r.mean_frequency_Hz, r.label, r.order};
      out.ridges.push_back(rr);
    }
    for (const auto& r : out.ridges)
      if (r.label == "roughness") {
        main = &r;
        break;
      }
    if (main) {
      RecordResult::Peak mp;
      mp.frequency_Hz = main->mean_frequency_Hz;
      // Scatter of the ridge about its mean, over the frames (a run-up has no single frequency).
      double s2 = 0;
      for (double f : main->frequency_Hz) s2 += (f - main->mean_frequency_Hz) * (f - main->mean_frequency_Hz);
      mp.frequency_sigma_Hz = std::sqrt(s2 / std::max<double>(1.0, main->frequency_Hz.size() - 1.0));
      mp.label = "roughness";
      out.main_peak = mp;
    } else {
      out.message = "run-up: no ridge with slope near -1 (roughness) in the band";
    }
    // Spectrogram for the plot: <= 160 frames x the band's bins (<= 120), amplitude.
    signal::SpectrogramOptions so2 = ro.spectrogram;
    const auto sg = signal::ComputeSpectrogram(ch.samples, fs, so2, ch.t0_s);
    const std::size_t fstep = std::max<std::size_t>(1, sg.frames() / 160);
    std::vector<std::size_t> bins;
    for (std::size_t k = 0; k < sg.bins(); ++k)
      if (sg.frequency_Hz[k] >= a.band_lo_Hz * 0.5 && sg.frequency_Hz[k] <= std::min(2.0 * a.band_hi_Hz, 0.5 * fs)) bins.push_back(k);
    const std::size_t bstep = std::max<std::size_t>(1, bins.size() / 120);
    for (std::size_t k = 0; k < bins.size(); k += bstep) out.sg_freq_Hz.push_back(sg.frequency_Hz[bins[k]]);
    for (std::size_t i = 0; i < sg.frames(); i += fstep) {
      out.sg_time_s.push_back(sg.time_s[i]);
      for (std::size_t k = 0; k < bins.size(); k += bstep) {
        double m = 0;
        for (std::size_t q = k; q < std::min(bins.size(), k + bstep); ++q) m = std::max(m, sg.at(i, bins[q]));
        out.sg_amp.push_back(m);
      }
    }
  }
  out.seconds = Since(t0);
  return out;
}

}  // namespace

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
  j["spindle_rpm"] = Opt(spindle_rpm);
  j["filled_from_file"] = filled;
  j["warnings"] = warnings;
  j["clipped"] = clipped;
  j["gauge_range_m"] = Opt(gauge_range_m);
  auto pj = [](const Peak& p) {
    return nlohmann::json{{"frequency_Hz", p.frequency_Hz}, {"frequency_sigma_Hz", p.frequency_sigma_Hz},
                          {"jitter_sigma_Hz", p.jitter_sigma_Hz},
                          {"amplitude", p.amplitude}, {"snr_dB", p.snr_dB}, {"width_Hz", p.width_Hz},
                          {"label", p.label}, {"order", p.order}};
  };
  j["peaks"] = nlohmann::json::array();
  for (const auto& p : peaks) j["peaks"].push_back(pj(p));
  j["main_peak"] = main_peak ? pj(*main_peak) : nlohmann::json(nullptr);
  j["message"] = message;
  j["plot"] = {{"excerpt_t_s", excerpt_t_s}, {"excerpt_m", excerpt_m}, {"spectrum_Hz", spectrum_Hz},
               {"spectrum_amp", spectrum_amp}, {"sg_time_s", sg_time_s}, {"sg_freq_Hz", sg_freq_Hz},
               {"sg_amp", sg_amp}};
  j["ridges"] = nlohmann::json::array();
  for (const auto& r : ridges)
    j["ridges"].push_back({{"time_s", r.time_s}, {"frequency_Hz", r.frequency_Hz}, {"slope", r.slope},
                           {"slope_sigma", r.slope_sigma}, {"mean_frequency_Hz", r.mean_frequency_Hz},
                           {"label", r.label}, {"order", r.order}});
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
  r.spindle_rpm = OptGet(j, "spindle_rpm");
  r.filled = j.at("filled_from_file").get<std::vector<std::string>>();
  r.warnings = j.at("warnings").get<std::vector<std::string>>();
  r.clipped = j.at("clipped");
  r.gauge_range_m = OptGet(j, "gauge_range_m");
  auto pk = [](const nlohmann::json& p) {
    return Peak{p.at("frequency_Hz"), p.at("frequency_sigma_Hz"), p.at("amplitude"), p.at("snr_dB"),
                p.at("width_Hz"), p.at("label"), p.at("order"), p.value("jitter_sigma_Hz", 0.0)};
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
    r.ridges.push_back({x.at("time_s").get<std::vector<double>>(), x.at("frequency_Hz").get<std::vector<double>>(),
                        x.at("slope"), x.at("slope_sigma"), x.at("mean_frequency_Hz"), x.at("label"), x.at("order")});
  r.seconds = j.at("seconds");
  return r;
}

namespace {

// Mean of the main x-peak frequency over sawtooth phases: the simulator's counterpart of a
// measured record (chaotic runs: averaged over phases, physics notes).
struct SimPrediction {
  std::optional<double> f_Hz, sigma_Hz;
  std::string message;
  int failed_phases = 0;
};

// `clip_m`: the recording's gauge range; the simulated x is measured like the record (zero at
// its mean, clipped to +-clip_m), so that clipping shifts both spectra alike.
SimPrediction Simulate(const Campaign& c, double load_N, double speed_m_s, double eps, double xi_deg, double kr,
                       std::optional<double> clip_m) {
  SimPrediction out;
  const auto& S = c.simulate;
  sim::Scene s;
  s.body.kind = sim::BodyKind::kSlider;
  s.body.mass_kg = *c.slider.mass_kg;
  s.body.width_m = c.slider.width_m.value_or(0.01);  // w does not enter the frequencies (Eq. 28)
  s.body.kl = *c.slider.kl;
  s.contacts.kind = sim::ContactsKind::kPair;
  s.contacts.kr = kr;
  s.surface.kind = sim::SurfaceKind::kSawtooth;
  s.surface.xi_rad = xi_deg * kPi / 180.0;
  s.surface.tooth_height_m = S.tooth_height_m;
  s.load_N = load_N;
  s.speed_m_s = speed_m_s;
  s.restitution.normal = eps;
  s.restitution.tangential = S.restitution_tangential;
  s.friction = S.friction;
  s.duration_s = S.duration_s;
  s.output.sample_rate_Hz = S.sample_rate_Hz;
  s.output.channels = {"x"};
  s.output.impacts = false;
  s.Validate();
  const double lambda = S.tooth_height_m / std::tan(s.surface.xi_rad);
  std::vector<double> f;
  signal::SpectralPeakOptions so;
  so.band.lo_Hz = c.analysis.band_lo_Hz;
  so.band.hi_Hz = std::min(c.analysis.band_hi_Hz, 0.5 * S.sample_rate_Hz);
  for (int k = 0; k < S.phases; ++k) {
    s.surface.phase_m = lambda * k / S.phases;
    const auto r = sim::Simulate(s);
    if (r.summary.regime != sim::Regime::kBouncing) {
      // A chaotic run may leave the bouncing regime (tip over) at one phase: that phase is left
      // out, and said so; only when every phase fails is there no prediction.
      out.message = std::string("run at phase ") + std::to_string(k) + " ended in regime " +
                    sim::RegimeName(r.summary.regime) + " (" + r.summary.message + ")";
      ++out.failed_phases;
      continue;
    }
    std::vector<double> x = r.series.channels.at("x");
    if (clip_m && !x.empty()) {
      double mean = 0;
      for (double v : x) mean += v;
      mean /= static_cast<double>(x.size());
      for (double& v : x) v = std::clamp(v - mean, -*clip_m, *clip_m);
    }
    const auto pk = signal::FindSpectralPeaks(x, S.sample_rate_Hz, so);
    if (const auto m = signal::MainRoughnessPeak(pk.peaks, so.band)) f.push_back(pk.peaks[*m].frequency_Hz);
  }
  if (f.empty()) {
    if (out.message.empty()) out.message = "no peak in the band in any simulated run";
    return out;
  }
  double mean = 0;
  for (double v : f) mean += v;
  mean /= static_cast<double>(f.size());
  double s2 = 0;
  for (double v : f) s2 += (v - mean) * (v - mean);
  out.f_Hz = mean;
  out.sigma_Hz = f.size() > 1 ? std::sqrt(s2 / (f.size() - 1.0) / static_cast<double>(f.size())) : 0.0;
  return out;
}

// Rough-surface ensemble at one operating point (Campaign::simulate.rough, campaign.h): the
// scene's profiles and numerics with the campaign's slider, operating point and fitted eps, xi.
struct RoughPrediction {
  std::optional<double> f_Hz, sigma_Hz, worn_Hz, worn_sigma_Hz;
  std::string message;          // why there is no prediction
  long impacts = 0;
  double wall_s = 0;
};

std::string Exact(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// The `--set` overrides the campaign applies to the rough scene at (F, v_s) with eps, xi: given
// as text so that the scene parser validates them exactly as it does the CLI's `--set`.
std::vector<std::string> RoughOverrides(const Campaign& c, const sim::Scene& base, double load_N, double speed_m_s,
                                        double eps, double xi_deg) {
  const auto& S = c.simulate;
  std::vector<std::string> o = {
      "body.kind=\"slider\"", "body.mass_kg=" + Exact(*c.slider.mass_kg), "body.kl=" + Exact(*c.slider.kl),
      "contacts.kr=" + Exact(*c.slider.kr), "load_N=" + Exact(load_N), "speed_m_s=" + Exact(speed_m_s),
      "restitution.normal=" + Exact(eps), "restitution.tangential=" + Exact(S.restitution_tangential),
      "friction=" + Exact(S.friction), "surface.xi_deg=" + Exact(xi_deg),
      "duration_s=" + Exact(S.rough->duration_s > 0 ? S.rough->duration_s : S.duration_s),
      "output.sample_rate_Hz=" + Exact(S.sample_rate_Hz), "output.channels=[\"xdot\",\"phidot\"]",
      "output.impacts=false"};
  if (c.slider.width_m) {
    o.push_back("body.width_m=" + Exact(*c.slider.width_m));
    // The contact face spans the slider's width: a generated profile is laid over it.
    const auto& cp = base.contacts.profile;
    if (cp.generator != "file" && cp.points > 1)
      o.push_back("contacts.profile.spacing_m=" + Exact(*c.slider.width_m / (cp.points - 1)));
  }
  return o;
}

RoughPrediction SimulateRough(const Campaign& c, const sim::Scene& scene, int threads) {
  const auto& R = *c.simulate.rough;
  RoughPrediction out;
  study::RoughEnsembleOptions eo;
  eo.realisations = R.realisations;
  eo.wear_cycles = R.wear_cycles;
  eo.threads = threads;
  eo.band_lo_Hz = c.analysis.band_lo_Hz;
  eo.band_hi_Hz = std::min(c.analysis.band_hi_Hz, 0.5 * c.simulate.sample_rate_Hz);
  eo.smooth_Hz = R.smooth_Hz;
  eo.history = false;
  const study::RoughEnsembleResult r = study::RunRoughEnsemble(scene, eo);
  out.impacts = r.impacts;
  out.wall_s = r.wall_s;
  // sigma: the bootstrap standard error of the mean spectrum's maximum (RoughEnsembleOptions::
  // bootstrap); with one realisation there is no spread to read (0, said in the schema).
  auto take = [&](const study::ShapeSpectra& sp, std::optional<double>& f, std::optional<double>& sg) {
    if (!sp.xdot_peak) return;
    f = sp.xdot_peak->frequency_Hz;
    sg = sp.xdot_peak_sigma_Hz;
  };
  take(r.initial, out.f_Hz, out.sigma_Hz);
  if (R.wear_cycles > 0) take(r.worn, out.worn_Hz, out.worn_sigma_Hz);
  if (!out.f_Hz) out.message = "no |Xdot| maximum in the analysis band";
  return out;
}

template <typename Fn>
void ParallelFor(std::size_t n, int threads, Fn fn) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t t = std::min<std::size_t>(n, threads > 0 ? static_cast<std::size_t>(threads) : hw);
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(n);
  auto work = [&] {
    for (std::size_t i; (i = next++) < n;) {
      try {
        fn(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k < t; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);  // the first failing recording in manifest order
}


}  // namespace

CampaignResult AnalyzeCampaign(const Campaign& campaign, const AnalyzeOptions& options) {
  CampaignResult R;
  R.campaign = campaign;
  const Campaign& c = campaign;
  R.out_dir = options.out_dir.empty() ? (fs::path(c.dir) / "analysis").string() : options.out_dir;
  auto say = [&](const std::string& s) {
    if (options.progress) std::cerr << "analyze: " << s << "\n";
  };
  const auto t_all = Clock::now();

  // ---- 1-2. Import and per-record spectra/peaks, in parallel, with the cache.
  auto t0 = Clock::now();
  const fs::path cache_dir = fs::path(R.out_dir) / "cache";
  nlohmann::json settings = {{"version", kCacheVersion}, {"analysis", c.json.value("analysis", nlohmann::json::object())},
                             {"surface", c.surface}, {"slider", c.json["slider"]}};
  R.records.resize(c.recordings.size());
  std::mutex mu;
  ParallelFor(c.recordings.size(), c.analysis.threads, [&](std::size_t i) {
    const auto& cr = c.recordings[i];
    nlohmann::json key = settings;
    key["entry"] = c.json["recordings"][i];
    const std::string ks = key.dump();
    const std::uint64_t h = HashFile(cr.path) ^ (HashBytes(ks.data(), ks.size()) * 0x9E3779B97F4A7C15ull);
    const std::string hash = Hex(h);
    const fs::path entry = cache_dir / (hash + ".json");
    if (options.use_cache && fs::is_regular_file(entry)) {
      try {
        std::ifstream in(entry);
        RecordResult r = RecordResult::FromJson(nlohmann::json::parse(in));
        r.from_cache = true;
        r.path = cr.path;
        r.file = cr.file;
        R.records[i] = std::move(r);
        return;
      } catch (const std::exception&) {
        // A damaged cache entry is not an error: analyse again and overwrite it.
      }
    }
    RecordResult r = AnalyseRecord(c, cr);
    r.hash = hash;
    if (options.use_cache) {
      fs::create_directories(cache_dir);
      io::WriteFileAtomic(entry.string(), r.ToJson().dump() + "\n");
    }
    {
      std::lock_guard<std::mutex> lock(mu);
      say(cr.file + ": " + std::to_string(r.samples) + " samples at " + Fmt(r.sample_rate_Hz) + " Hz" +
          (r.main_peak ? ", main peak " + Fmt(r.main_peak->frequency_Hz) + " Hz" : ", no main peak"));
    }
    R.records[i] = std::move(r);
  });
  for (const auto& r : R.records) (r.from_cache ? R.reused : R.analysed)++;
  R.stages.push_back({"import + spectra + peaks (" + std::to_string(R.analysed) + " analysed, " +
                          std::to_string(R.reused) + " from cache)",
                      Since(t0)});
  say(std::to_string(R.analysed) + " recording(s) analysed, " + std::to_string(R.reused) + " reused from the cache");

  // ---- 3. Series and fit.
  t0 = Clock::now();
  std::map<double, int> speed_count;
  for (const auto& r : R.records)
    if (r.mode == "steady" && r.main_peak) speed_count[r.speed_m_s]++;
  double v_ref = 0, F_ref = 0;
  int best = 0;
  for (const auto& [v, n] : speed_count)
    if (n > best) best = n, v_ref = v;
  std::map<double, int> load_count;
  for (const auto& r : R.records)
    if (r.mode == "steady" && r.main_peak && r.speed_m_s != v_ref) load_count[r.load_N]++;
  best = 0;
  for (const auto& [F, n] : load_count)
    if (n > best) best = n, F_ref = F;
  fit::Series by_load, by_speed;
  by_load.name = "frequency vs load at " + Fmt(v_ref) + " m/s";
  by_speed.name = "frequency vs speed at " + Fmt(F_ref) + " N";
  for (fit::Series* s : {&by_load, &by_speed}) {
    s->surface = c.surface;
    s->source = c.manifest;
    s->slider = c.slider;
  }
  for (std::size_t i = 0; i < R.records.size(); ++i) {
    const auto& r = R.records[i];
    OperatingPointResult op;
    op.record = i;
    op.file = r.file;
    op.load_N = r.load_N;
    op.speed_m_s = r.speed_m_s;
    if (r.main_peak) {
      op.main_peak_Hz = r.main_peak->frequency_Hz;
      op.main_peak_sigma_Hz = r.main_peak->frequency_sigma_Hz;
    } else {
      R.no_peak.push_back(r.file + ": " + r.message);
    }
    if (r.mode == "steady" && r.main_peak) {
      fit::SeriesPoint sp;
      sp.load_N = r.load_N;
      sp.speed_m_s = r.speed_m_s;
      sp.frequency_Hz = r.main_peak->frequency_Hz;
      sp.frequency_sigma_Hz = std::max(r.main_peak->frequency_sigma_Hz, 1e-9);
      sp.record = r.file;
      sp.location = c.manifest + ": " + r.file;
      fit::Series& s = r.speed_m_s == v_ref ? by_load : by_speed;
      op.series = s.name;
      s.points.push_back(sp);
    }
    R.points.push_back(op);
  }
  for (auto& s : {by_load, by_speed})
    if (!s.points.empty()) R.series.push_back(s);
  for (auto& s : R.series) fit::CompleteSlider(s, c.slider);
  std::size_t n_points = 0;
  for (const auto& s : R.series) n_points += s.points.size();
  const std::size_t n_free = c.fit.free.size() + c.fit.priors.size();
  if (n_points == 0) {
    R.fit_message = "no recording has a roughness-induced peak: nothing to fit";
  } else if (n_points < std::max<std::size_t>(1, n_free)) {
    R.fit_message = std::to_string(n_points) + " point(s) cannot determine " + std::to_string(n_free) + " free parameters";
  } else {
    fit::FitOptions fo = c.fit;
    R.fit = fit::Fit(R.series, fo);
    if (!R.fit->ok()) R.fit_message = "fit failed: " + R.fit->message;
  }
  if (!R.fit_message.empty()) R.warnings.push_back(R.fit_message);
  R.stages.push_back({"series + fit", Since(t0)});

  // ---- 4. Predictions.
  t0 = Clock::now();
  double eps = 0, xi_deg = 0, kr = *c.slider.kr, scale = 1;
  bool eps_known = false, xi_known = false;
  if (R.fit && R.fit->ok()) {
    for (const auto& p : R.fit->parameters) {
      const bool known = p.role == fit::ParameterEstimate::Role::kFixed || p.identifiable;
      if (p.name == "eps") eps = p.value, eps_known = known;
      if (p.name == "xi_deg") xi_deg = p.value, xi_known = known;
      if (p.name == "kr") kr = p.value;
      if (p.name == "scale") scale = p.value;
    }
    for (auto& op : R.points) {
      if (R.fit->kappa.available)
        op.predicted_closed_form_Hz = fit::FrequencyFromKappa(R.fit->model, op.load_N, op.speed_m_s, *c.slider.mass_kg,
                                                              *c.slider.kl, kr, R.fit->kappa.value, scale);
      if (op.main_peak_Hz && op.predicted_closed_form_Hz) op.residual_Hz = *op.main_peak_Hz - *op.predicted_closed_form_Hz;
    }
  }
  R.stages.push_back({"closed-form predictions", Since(t0)});
  t0 = Clock::now();
  std::atomic<std::size_t> sim_reused{0};
  double sim_eps = eps, sim_xi = xi_deg;  // the simulators' eps and xi: the corrected fit's, once made
  if (!c.simulate.enabled) {
    R.sim_message = "simulator prediction disabled in the manifest (simulate.enabled = false)";
  } else if (!(R.fit && R.fit->ok())) {
    R.sim_message = "no fitted parameters: no simulator prediction";
  } else if (!eps_known || !xi_known) {
    R.sim_message = "eps and xi are not separately identifiable from the frequencies (fix or give a prior to one): "
                    "the simulator, which needs both, was not run";
  } else {
    // Simulator runs are cached too, keyed by everything they depend on (exact doubles); the
    // rough-ensemble settings do not change the sawtooth runs.
    nlohmann::json sim_settings = c.json.value("simulate", nlohmann::json::object());
    sim_settings.erase("rough");
    auto round = [&](double e, double x) {
      std::vector<SimPrediction> preds(R.points.size());
      ParallelFor(R.points.size(), c.analysis.threads, [&](std::size_t i) {
        const nlohmann::json key = {{"version", kCacheVersion}, {"F", R.points[i].load_N}, {"v", R.points[i].speed_m_s},
                                    {"eps", e}, {"xi", x}, {"kr", kr}, {"slider", c.json["slider"]},
                                    {"clip_m", Opt(R.records[R.points[i].record].gauge_range_m)},
                                    {"simulate", sim_settings},
                                    {"analysis", c.json.value("analysis", nlohmann::json::object())}};
        const std::string ks = key.dump();
        const fs::path entry = cache_dir / ("sim-" + Hex(HashBytes(ks.data(), ks.size())) + ".json");
        if (options.use_cache && fs::is_regular_file(entry)) {
          try {
            std::ifstream in(entry);
            const auto j = nlohmann::json::parse(in);
            preds[i] = {OptGet(j, "f_Hz"), OptGet(j, "sigma_Hz"), j.at("message"), j.at("failed_phases")};
            ++sim_reused;
            return;
          } catch (const std::exception&) {
            // damaged entry: simulate again
          }
        }
        try {
          preds[i] = Simulate(c, R.points[i].load_N, R.points[i].speed_m_s, e, x, kr,
                              R.records[R.points[i].record].gauge_range_m);
        } catch (const Error& err) {
          preds[i].message = err.what();
        }
        if (options.use_cache) {
          fs::create_directories(cache_dir);
          io::WriteFileAtomic(entry.string(), nlohmann::json{{"f_Hz", Opt(preds[i].f_Hz)}, {"sigma_Hz", Opt(preds[i].sigma_Hz)},
                                                             {"message", preds[i].message},
                                                             {"failed_phases", preds[i].failed_phases}}.dump());
        }
      });
      return preds;
    };
    std::vector<SimPrediction> preds = round(eps, xi_deg);
    // Simulator-corrected fit: the simulator departs from the closed form (Table 2: up to 20%),
    // so kappa fitted with Eq. (40) to simulator-like data is biased. Fixed point: with
    // c_i = f_sim_i / f_closed_i at the current parameters, fit the closed form to f_i / c_i
    // (sigma_i / c_i, plus the simulator's own phase scatter), re-simulate, until kappa moves
    // by < 0.1% (at most simulate.corrected_iterations rounds).
    const fit::FitResult* cur = &*R.fit;
    double e = eps, x = xi_deg;
    for (int it = 0; it < c.simulate.corrected_iterations; ++it) {
      std::vector<fit::Series> cs = R.series;
      std::size_t dropped = 0;
      for (auto& se : cs) {
        std::vector<fit::SeriesPoint> kept;
        for (auto pt : se.points) {
          const OperatingPointResult* op = nullptr;
          for (const auto& q : R.points)
            if (q.file == pt.record) op = &q;
          const SimPrediction& sp = preds[op->record];
          if (!sp.f_Hz) {  // no simulated peak here: the point is left out of the corrected fit
            ++dropped;
            continue;
          }
          const double fc = fit::FrequencyFromKappa(cur->model, pt.load_N, pt.speed_m_s, *c.slider.mass_kg, *c.slider.kl,
                                                    kr, cur->kappa.value, scale);
          const double ci = *sp.f_Hz / fc;
          const double rel_sim = sp.sigma_Hz.value_or(0) / *sp.f_Hz;
          pt.frequency_Hz /= ci;
          pt.frequency_sigma_Hz = std::hypot(pt.frequency_sigma_Hz / ci, rel_sim * pt.frequency_Hz);
          kept.push_back(pt);
        }
        se.points = kept;
      }
      std::erase_if(cs, [](const fit::Series& x) { return x.points.empty(); });
      R.corrected_dropped = dropped;
      std::size_t left = 0;
      for (const auto& se : cs) left += se.points.size();
      if (left < std::max<std::size_t>(2, n_free + 1)) {
        R.warnings.push_back("simulator-corrected fit not made: the simulator gave a peak at only " + std::to_string(left) +
                             " fitted point(s)");
        break;
      }
      fit::FitResult fr = fit::Fit(cs, c.fit);
      if (!fr.ok()) {
        R.warnings.push_back("simulator-corrected fit failed: " + fr.message);
        break;
      }
      const double k_old = cur->kappa.value;
      R.fit_corrected = std::move(fr);
      R.corrected_iterations = it + 1;
      cur = &*R.fit_corrected;
      for (const auto& p : cur->parameters) {
        if (p.name == "eps") e = p.value;
        if (p.name == "xi_deg") x = p.value;
      }
      preds = round(e, x);
      sim_eps = e, sim_xi = x;
      if (std::abs(cur->kappa.value / k_old - 1) < 1e-3) break;
    }
    for (std::size_t i = 0; i < preds.size(); ++i) {
      R.points[i].predicted_sim_Hz = preds[i].f_Hz;
      if (!preds[i].f_Hz)
        R.warnings.push_back("simulator at " + R.points[i].file + " (F = " + Fmt(R.points[i].load_N) + " N, v_s = " +
                             Fmt(R.points[i].speed_m_s) + " m/s): " + preds[i].message);
    }
    if (R.corrected_dropped > 0)
      R.warnings.push_back("simulator-corrected fit: " + std::to_string(R.corrected_dropped) +
                           " point(s) left out (no simulated peak there)");
  }
  if (!R.sim_message.empty()) R.warnings.push_back(R.sim_message);
  R.stages.push_back({"simulator predictions + simulator-corrected fit (" + std::to_string(R.corrected_iterations + 1) +
                          " rounds of " + std::to_string(c.simulate.phases) + " phases x " + Fmt(c.simulate.duration_s) +
                          " s per point; " + std::to_string(sim_reused.load()) + " point runs from cache)",
                      Since(t0)});

  // ---- 4b. Rough-surface ensembles, when the manifest asks (simulate.rough). Points one after
  // the other: each ensemble runs its realisations on the analysis threads.
  if (c.simulate.rough) {
    t0 = Clock::now();
    const auto& RE = *c.simulate.rough;
    if (!(R.fit && R.fit->ok())) {
      R.rough_message = "no fitted parameters: no rough-surface ensembles";
    } else if (!eps_known || !xi_known) {
      R.rough_message = "eps and xi are not separately identifiable from the frequencies: the rough-surface "
                        "ensembles, which need eps (and xi for their initial state), were not run";
    } else {
      const sim::Scene base = sim::SceneFromJson(RE.scene_json, RE.scene);
      for (std::size_t i = 0; i < R.points.size(); ++i) {
        auto& op = R.points[i];
        RoughPrediction rp;
        const std::vector<std::string> ov = RoughOverrides(c, base, op.load_N, op.speed_m_s, sim_eps, sim_xi);
        bool reused = false;
        try {
          const sim::Scene scene = sim::SceneFromJson(RE.scene_json, RE.scene, ov);
          // Cached by everything the runs depend on: the resolved scene, the bytes of any profile
          // files it reads, the ensemble and band settings.
          nlohmann::json key = {{"version", kCacheVersion}, {"rough_version", 2}, {"scene", sim::SceneToJson(scene)},
                                {"realisations", RE.realisations}, {"wear_cycles", RE.wear_cycles},
                                {"smooth_Hz", RE.smooth_Hz}, {"band", {c.analysis.band_lo_Hz, c.analysis.band_hi_Hz}}};
          for (const auto* ps : {&scene.contacts.profile, &scene.surface.profile})
            if (!ps->file.empty() && fs::is_regular_file(ps->file)) key["files"].push_back(Hex(HashFile(ps->file)));
          const std::string ks = key.dump();
          const fs::path entry = cache_dir / ("rough-" + Hex(HashBytes(ks.data(), ks.size())) + ".json");
          if (options.use_cache && fs::is_regular_file(entry)) {
            try {
              std::ifstream in(entry);
              const auto j = nlohmann::json::parse(in);
              rp = {OptGet(j, "f_Hz"), OptGet(j, "sigma_Hz"), OptGet(j, "worn_Hz"), OptGet(j, "worn_sigma_Hz"),
                    j.at("message"), j.at("impacts"), j.at("wall_s")};
              reused = true;
            } catch (const std::exception&) {
              // damaged entry: run again
            }
          }
          if (!reused) {
            try {
              rp = SimulateRough(c, scene, c.analysis.threads);
            } catch (const RunFailed& err) {  // a regime other than bouncing: reported, cached
              rp.message = err.what();
            }
            if (options.use_cache) {
              fs::create_directories(cache_dir);
              io::WriteFileAtomic(entry.string(),
                                  nlohmann::json{{"f_Hz", Opt(rp.f_Hz)}, {"sigma_Hz", Opt(rp.sigma_Hz)},
                                                 {"worn_Hz", Opt(rp.worn_Hz)}, {"worn_sigma_Hz", Opt(rp.worn_sigma_Hz)},
                                                 {"message", rp.message}, {"impacts", rp.impacts}, {"wall_s", rp.wall_s}}
                                      .dump());
            }
          }
        } catch (const ConfigError& err) {  // the campaign's values do not fit the scene
          rp.message = err.what();
        }
        ++R.rough_run;
        if (reused) ++R.rough_reused;
        R.rough_impacts += rp.impacts;
        op.predicted_rough_Hz = rp.f_Hz;
        op.predicted_rough_sigma_Hz = rp.sigma_Hz;
        op.predicted_rough_worn_Hz = rp.worn_Hz;
        op.predicted_rough_worn_sigma_Hz = rp.worn_sigma_Hz;
        if (!rp.f_Hz) {
          ++R.rough_failed;
          R.warnings.push_back("rough-surface ensemble at " + op.file + " (F = " + Fmt(op.load_N) + " N, v_s = " +
                               Fmt(op.speed_m_s) + " m/s): " + rp.message);
        }
        say("rough-surface ensemble " + std::to_string(i + 1) + "/" + std::to_string(R.points.size()) + " (" + op.file +
            "): " + (rp.f_Hz ? Fmt(*rp.f_Hz, 5) + " Hz" : std::string("no prediction")) + (reused ? " (cache)" : ""));
      }
    }
    if (!R.rough_message.empty()) R.warnings.push_back(R.rough_message);
    R.stages.push_back({"rough-surface ensembles (" + std::to_string(RE.realisations) + " realisations x (1 + " +
                            std::to_string(RE.wear_cycles) + " wear cycles) per point; " +
                            std::to_string(R.rough_reused) + " point(s) from cache)",
                        Since(t0)});
  }

  // Warnings from the records and the fit.
  for (const auto& r : R.records) {
    if (r.clipped)
      R.warnings.push_back(r.file + ": the gauge clipped (samples at the range limit); frequencies are still "
                                    "read from the spectrum, amplitudes are not reliable");
  }
  for (const auto& s : R.no_peak) R.warnings.push_back("no clear roughness-induced peak: " + s);
  if (R.fit) {
    if (!R.fit->identifiable) R.warnings.push_back("not identifiable: " + R.fit->identifiability);
    for (const auto& w : R.fit->warnings) R.warnings.push_back("closed-form fit (Eq. " + std::string(fit::ModelName(R.fit->model)).substr(2) + "): " + w);
  }

  R.command = options.command;
  R.sim_eps = sim_eps;
  R.sim_xi_deg = sim_xi;
  R.started = t_all;
  return R;
}

}  // namespace roughvib::campaign
