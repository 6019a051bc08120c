// `roughvib peaks RECORD... [--channel NAME] [--rpm N] [--min-prominence A] [--band LO:HI]
// [--max-peaks N]
//  [--window hann] [--velocity] [--json]`: spectral peaks of each record with sub-bin frequency
// and its standard deviation, amplitude, prominence, -3 dB width, Q and a label (order-K,
// structural, roughness, unknown), plus the main roughness-induced peak.
//   Constant speed: --rpm, else the record's spindle_rpm, labels orders; without a speed a
//   harmonic comb is searched and its fundamental reported. A record whose rpm channel varies by
//   more than 5% is a run-up: ridges are tracked over the spectrogram and classified by
//   d ln f / d ln(rpm) (+1 order, 0 structural, -1 roughness: Eq. (40)).
//   Every peak's frequency_sigma_Hz is the bound (bound_sigma_Hz), or for a line that is not
//   phase-coherent over the record the larger of the bound and its scatter over 8 segments
//   (scatter_sigma_Hz); drifting lines carry drift_Hz_per_s (signal/spectral_peaks.h, step 4).
//   Main peak: the largest-amplitude "roughness" peak (or ridge) in the band, else the
//   largest-amplitude "unknown" one; null (with a message) when there is none. All of it is
//   signal::AnalysePeaks, the analysis `analyze` runs per recording: the same file with the same
//   settings gives the same numbers.
// --json writes {"provenance", "records": [{file, channel, load_N, speed_m_s, spindle_rpm, ...,
// peaks: [{frequency_Hz, frequency_sigma_Hz, amplitude, prominence, width_Hz, label, ...}],
// main_peak}]}; keys named in issue 4 are a contract (the fits consume them).
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <ostream>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/read_flags.h"
#include "common/errors.h"
#include "common/json_optional.h"
#include "common/text.h"
#include "io/import.h"
#include "io/io.h"
#include "signal/record_peaks.h"
#include "signal/signal.h"

namespace roughvib::cli {
namespace {

struct PeaksOptions {
  std::vector<std::string> files;
  std::string channel, band, window = "hann";
  std::optional<double> rpm, min_prominence;
  double min_snr_dB = signal::RecordPeakOptions{}.peaks.min_peak_to_noise_dB;
  std::size_t max_peaks = signal::RecordPeakOptions{}.peaks.max_peaks;
  double runup_segment_s = signal::RecordPeakOptions{}.runup_segment_s;
  bool velocity = false, json = false;
  ReadFlags read;
};

signal::Band ParseBand(const std::string& s) {
  signal::Band b;
  if (s.empty()) return b;
  const auto colon = s.find(':');
  auto num = [&](const std::string& t) -> std::optional<double> {
    if (t.empty()) return std::nullopt;
    const auto v = ParseFinite(t);
    if (!v) throw Error("--band \"" + s + "\": \"" + t + "\" is not a number (Hz)");
    return v;
  };
  if (colon == std::string::npos)
    throw Error("--band \"" + s + "\": expected LO:HI in Hz, e.g. 50:2000 (either may be empty)");
  b.lo_Hz = num(s.substr(0, colon));
  b.hi_Hz = num(s.substr(colon + 1));
  return b;
}

nlohmann::json PeakJson(const signal::SpectralPeak& p) {
  return {{"frequency_Hz", p.frequency_Hz},
          {"frequency_sigma_Hz", p.frequency_sigma_Hz},
          {"amplitude", p.amplitude},
          {"prominence", p.prominence},
          {"width_Hz", p.width_Hz},
          {"q_factor", p.q_factor},
          {"snr_dB", p.snr_dB},
          {"label", p.label},
          {"estimator", signal::EstimatorName(p.estimator)},
          {"resolution_limited", p.resolution_limited},
          {"bound_sigma_Hz", p.bound_sigma_Hz},
          {"scatter_sigma_Hz", JsonOrNull(p.scatter_sigma_Hz)},
          {"coherence_p", JsonOrNull(p.coherence_p)},
          {"scatter_note",
           p.scatter_note.empty() ? nlohmann::json(nullptr) : nlohmann::json(p.scatter_note)},
          {"drifting", p.drifting},
          {"drift_Hz_per_s",
           p.scatter_sigma_Hz ? nlohmann::json(p.drift_Hz_per_s) : nlohmann::json(nullptr)}};
}

// The stability column: "drifting -0.012 Hz/s", "wanders" (not coherent, within drift_factor
// of the bound), "steady" (coherent), or "-" when not measured.
std::string StabilityText(const signal::SpectralPeak& p) {
  if (!p.coherence_p) return "-";
  if (p.drifting) return "drifting " + FormatNumber(p.drift_Hz_per_s, 2) + " Hz/s";
  return p.frequency_sigma_Hz > p.bound_sigma_Hz ? "wanders" : "steady";
}

nlohmann::json RidgeJson(const signal::Ridge& r) {
  const auto [lo, hi] = std::minmax_element(r.frequency_Hz.begin(), r.frequency_Hz.end());
  return {{"label", r.label},
          {"slope", r.slope},
          {"slope_sigma", r.slope_sigma},
          {"mean_frequency_Hz", r.mean_frequency_Hz},
          {"min_frequency_Hz", *lo},
          {"max_frequency_Hz", *hi},
          {"mean_amplitude", r.mean_amplitude},
          {"frames", r.frequency_Hz.size()},
          {"t_start_s", r.time_s.front()},
          {"t_end_s", r.time_s.back()}};
}

nlohmann::json AnalyseRecord(const std::string& file, const PeaksOptions& o,
                             std::vector<std::string>& lines) {
  io::ImportSettings settings = io::ImportSettingsFor(o.read);
  const io::Record rec = io::ReadRecord(file, settings);
  const io::ChannelChoice choice =
      io::ChooseAnalysisChannel(rec, o.channel, file, "pass --channel NAME");
  const io::Channel& ch = *choice.channel;
  const double fs = ch.rate_Hz();
  nlohmann::json j;
  j["file"] = file;
  j["channel"] = ch.name;
  j["channel_choice"] = choice.reason;
  j["unit"] = o.velocity ? (ch.unit.empty() ? "1/s" : ch.unit + "/s") : ch.unit;
  j["load_N"] = JsonOrNull(rec.operating_point.load_N);
  j["speed_m_s"] = JsonOrNull(rec.operating_point.speed_m_s);
  j["surface"] = rec.surface.empty() ? nlohmann::json(nullptr) : nlohmann::json(rec.surface);
  j["sample_rate_Hz"] = fs;
  j["samples"] = ch.samples.size();

  // The one record analysis (signal/record_peaks.h), as `analyze` runs it per recording.
  signal::RecordPeakOptions ro;
  ro.peaks.spectrum.window = signal::ParseWindow(o.window);
  if (o.velocity) ro.peaks.spectrum.quantity = signal::SpectrumQuantity::kVelocityFromDisplacement;
  ro.peaks.band = ParseBand(o.band);
  ro.peaks.min_peak_to_noise_dB = o.min_snr_dB;
  ro.peaks.max_peaks = o.max_peaks;
  if (o.min_prominence) ro.peaks.find.prominence.min = *o.min_prominence;
  ro.runup_segment_s = o.runup_segment_s;
  const signal::RecordSpeed speed =
      signal::RecordSpindleSpeed(rec, o.rpm ? o.rpm : rec.operating_point.spindle_rpm);
  signal::RecordPeaks res;
  try {
    res = signal::AnalysePeaks(ch.samples, fs, ch.t0_s, speed, ro);
  } catch (const Error& e) {
    throw Error(file + ": channel \"" + ch.name + "\": " + e.what());
  }
  j["spindle_rpm"] = JsonOrNull(res.spindle_rpm);
  j["mode"] = res.run_up ? signal::kModeRunUp : signal::kModeSteady;
  j["window"] = signal::WindowName(ro.peaks.spectrum.window);
  j["df_Hz"] = res.peaks.spectrum.df_Hz;
  j["enbw_Hz"] = res.peaks.spectrum.enbw_Hz;
  if (res.comb) {
    const auto& comb = *res.comb;
    j["comb"] = comb.found ? nlohmann::json{{"fundamental_Hz", comb.fundamental_Hz},
                                            {"fundamental_sigma_Hz", comb.fundamental_sigma_Hz},
                                            {"harmonics", comb.matched},
                                            {"spindle_rpm_estimate", 60.0 * comb.fundamental_Hz}}
                           : nlohmann::json(nullptr);
  }
  nlohmann::json peaks = nlohmann::json::array();
  for (const auto& p : res.peaks.peaks) peaks.push_back(PeakJson(p));
  j["peaks"] = peaks;
  if (res.run_up) {
    nlohmann::json ridges = nlohmann::json::array();
    for (const auto& r : res.ridges) ridges.push_back(RidgeJson(r));
    j["ridges"] = ridges;
  }
  j["main_peak"] = nullptr;
  if (const auto& m = res.main_peak) {
    if (m->ridge) {
      const signal::Ridge& r = res.ridges[*m->ridge];
      j["main_peak"] = RidgeJson(r);
      j["main_peak"]["amplitude"] = r.mean_amplitude;
      j["main_peak"]["from"] = "ridge";
    } else {
      j["main_peak"] = PeakJson(res.peaks.peaks[*m->peak]);
      j["main_peak"]["from"] = "spectrum";
    }
    // A ridge's uncertainty is its scatter over frames.
    j["main_peak"]["frequency_Hz"] = m->frequency_Hz;
    j["main_peak"]["frequency_sigma_Hz"] = m->frequency_sigma_Hz;
    j["main_peak"]["bound_sigma_Hz"] = m->peak ? res.peaks.peaks[*m->peak].bound_sigma_Hz : 0.0;
    j["main_peak"]["jitter_sigma_Hz"] = m->jitter_sigma_Hz;
  }
  j["message"] = res.message.empty() ? nlohmann::json(nullptr) : nlohmann::json(res.message);

  // Human-readable summary.
  if (o.channel.empty() && choice.reason != "the channel named displacement")
    lines.push_back(file + ": analysing channel \"" + ch.name + "\": " + choice.reason);
  lines.push_back(file + ": channel \"" + ch.name + "\", " + std::to_string(ch.samples.size()) +
                  " samples at " + FormatNumber(fs) + " Hz, " +
                  (res.spindle_rpm ? "spindle " + FormatNumber(*res.spindle_rpm) + " rpm"
                                   : std::string("no spindle speed")) +
                  (res.run_up ? " (run-up)" : ""));
  Table t({"frequency [Hz]", "sigma [Hz]", "amplitude [" + j["unit"].get<std::string>() + "]",
           "prominence", "-3 dB width [Hz]", "Q", "SNR [dB]", "label", "stability"},
          {Table::Align::kRight, Table::Align::kRight, Table::Align::kRight, Table::Align::kRight,
           Table::Align::kRight, Table::Align::kRight, Table::Align::kRight, Table::Align::kLeft,
           Table::Align::kLeft});
  for (const auto& p : res.peaks.peaks) {
    t.AddRow({FormatNumber(p.frequency_Hz, 8), FormatNumber(p.frequency_sigma_Hz, 3),
              FormatNumber(p.amplitude, 5), FormatNumber(p.prominence, 4),
              FormatNumber(p.width_Hz, 4), FormatNumber(p.q_factor, 4), FormatNumber(p.snr_dB, 3),
              p.label, StabilityText(p)});
  }
  std::ostringstream os;
  t.Print(os);
  lines.push_back(os.str());
  if (res.main_peak)
    lines.push_back("main roughness-induced peak: " + FormatNumber(res.main_peak->frequency_Hz, 8) +
                    " +- " + FormatNumber(res.main_peak->frequency_sigma_Hz, 3) + " Hz");
  if (!res.message.empty()) lines.push_back(res.message);
  return j;
}

void RunPeaks(const PeaksOptions& o, const Streams& io) {
  ParseBand(o.band);  // bad flags fail before any file is read
  nlohmann::json out;
  out["provenance"] = Provenance("peaks");
  out["provenance"]["inputs"] = o.files;
  out["records"] = nlohmann::json::array();
  std::vector<std::string> lines;
  for (const auto& f : o.files) out["records"].push_back(AnalyseRecord(f, o, lines));
  if (o.json) {
    *io.out << out.dump(2) << "\n";
  } else {
    // The lines name files and channels: escaped on the terminal (common/text.h).
    for (const auto& l : lines) *io.out << PrintableText(l, {.keep_newlines = true}) << "\n";
  }
}

}  // namespace

void SetupPeaks(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<PeaksOptions>();
  CLI::App* sub = app.add_subcommand("peaks",
                                     "Spectral peaks with frequency uncertainty, width and Q; "
                                     "spindle orders told from roughness peaks");
  sub->add_option("files", opt->files, "Records (HDF5) or any files roughvib reads")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option(
      "--channel", opt->channel,
      "Channel to analyse (default: displacement, else the first vibration channel by quantity: "
      "displacement, velocity, acceleration, unitless; the output says which)");
  AddReadFlags(sub, opt->read);
  sub->add_option("--rpm", opt->rpm,
                  "Spindle speed [rpm] (default: the record's spindle_rpm, else its rpm channel's "
                  "mean; a record "
                  "whose rpm channel varies by > 5% is a run-up whatever is given)")
      ->check(CLI::Validator(MustBePositive, "> 0"));
  sub->add_option("--min-prominence", opt->min_prominence,
                  "Smallest prominence on the amplitude spectrum, in the channel's unit (m, or m/s "
                  "with --velocity)")
      ->check(CLI::Validator(MustBeNonNegative, ">= 0"));
  sub->add_option("--min-snr-dB", opt->min_snr_dB,
                  "Smallest peak-to-noise power ratio of the peak bin [dB]")
      ->capture_default_str();
  sub->add_option("--band", opt->band, "Search band LO:HI [Hz], either side may be empty");
  sub->add_option("--max-peaks", opt->max_peaks,
                  "Peaks kept and refined, alternately the most prominent and the most significant "
                  "(highest SNR over their local floor); at a known spindle speed, orders 1-10 "
                  "above the floor are kept besides")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  sub->add_option("--runup-segment-s", opt->runup_segment_s,
                  "Spectrogram frame of run-up records [s]")
      ->check(CLI::Validator(MustBePositive, "> 0"))
      ->capture_default_str();
  sub->add_option("--window", opt->window, "rectangular, hann, hamming, blackmanharris, flattop")
      ->capture_default_str();
  sub->add_flag("--velocity", opt->velocity,
                "Peaks of the velocity spectrum (2 pi f times the displacement's)");
  sub->add_flag("--json", opt->json,
                "JSON output: {provenance, records: [{file, load_N, speed_m_s, spindle_rpm, peaks, "
                "main_peak, ...}]}");
  sub->callback([opt, io] { RunPeaks(*opt, io); });
}

}  // namespace roughvib::cli
