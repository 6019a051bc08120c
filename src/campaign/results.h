// What a campaign analysis gives, each struct with its one description right below it
// (common/output.h): per member its key, unit, description and the outputs that carry it. The
// cache entry of a recording (cache.h), summary.json, results.h5 (report/), the docs
// (data_schema/results.md, `roughvib schema results --markdown`) and, next, the Python module
// are all written from these descriptions: to add an output field, add the member and its
// description line here; no writer changes. The blocks of summary.json that gather them are in
// outputs.h. Stage statuses are enums with their names and messages (results.cpp).
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "common/binding.h"
#include "common/output.h"

namespace roughvib::campaign {

// ---- One recording's result (record.h makes it; it is also its cache entry).

// A spectral peak of a recording (signal/spectral_peaks.h), with its campaign label.
struct RecordPeak {
  double frequency_Hz = 0, frequency_sigma_Hz = 0, amplitude = 0, snr_dB = 0, width_Hz = 0;
  std::string label;  // order-K | structural | mains | roughness | unknown
  int order = 0;      // K for order labels, else 0
};
inline const output::Description<RecordPeak>& RecordPeakFields() {
  static const auto d =
      output::Description<RecordPeak>("peak", "A spectral peak of a recording.",
                                      output::kCache | output::kTable)
          .Add("frequency_Hz", &RecordPeak::frequency_Hz, output::Doc("Peak frequency.").Unit("Hz"))
          .Add("frequency_sigma_Hz", &RecordPeak::frequency_sigma_Hz,
               output::Doc("Its standard uncertainty.").Unit("Hz"))
          .Add("amplitude", &RecordPeak::amplitude,
               output::Doc("Its amplitude in the amplitude spectrum.").ChannelUnit())
          .Add("snr_dB", &RecordPeak::snr_dB, output::Doc("Peak to noise floor.").Unit("dB"))
          .Add("width_Hz", &RecordPeak::width_Hz, output::Doc("Half-power width.").Unit("Hz"))
          .Add("label", &RecordPeak::label,
               output::Doc("order-K | structural | mains | roughness | unknown."))
          .Add("order", &RecordPeak::order, output::Doc("K for order labels, else 0."));
  return d;
}

// The main (roughness-induced) peak: a peak of RecordResult::peaks (steady records) or a run-up
// ridge, found by the record analysis (signal/record_peaks.h) and never found again by value.
struct MainPeak {
  std::optional<std::size_t> peak;   // index into RecordResult::peaks
  std::optional<std::size_t> ridge;  // index into RecordResult::ridges (run-up)
  double frequency_Hz = 0;           // the peak's, or the ridge's mean
  double frequency_sigma_Hz = 0;     // the peak's sigma widened by its scatter; a ridge's spread
  double jitter_sigma_Hz = 0;        // that scatter, when it is the sigma (else 0)
};
inline const output::Description<MainPeak>& MainPeakFields() {
  static const auto d =
      output::Description<MainPeak>("main peak", "The main roughness-induced peak of a recording.",
                                    output::kCache)
          .Add("peak", &MainPeak::peak, output::Doc("Its index in peaks (null: a run-up ridge)."))
          .Add("ridge", &MainPeak::ridge, output::Doc("Its index in ridges (run-up), else null."))
          .Add("frequency_Hz", &MainPeak::frequency_Hz, output::Doc("Its frequency.").Unit("Hz"))
          .Add("frequency_sigma_Hz", &MainPeak::frequency_sigma_Hz,
               output::Doc("Its standard uncertainty (the scatter over segments when larger).")
                   .Unit("Hz"))
          .Add("jitter_sigma_Hz", &MainPeak::jitter_sigma_Hz,
               output::Doc("That scatter when it is the sigma, else 0.").Unit("Hz"));
  return d;
}

// A run-up's ridge (signal/orders.h), classified by d ln f / d ln(rpm).
struct RecordRidge {
  std::vector<double> time_s, frequency_Hz;
  double slope = 0, slope_sigma = 0, mean_frequency_Hz = 0;
  std::string label;
  int order = 0;
};
inline const output::Description<RecordRidge>& RecordRidgeFields() {
  static const auto d =
      output::Description<RecordRidge>("ridge", "A ridge of a run-up's spectrogram.",
                                       output::kCache)
          .Add("time_s", &RecordRidge::time_s, output::Doc("Frame times.").Unit("s"))
          .Add("frequency_Hz", &RecordRidge::frequency_Hz,
               output::Doc("Its frequency per frame.").Unit("Hz"))
          .Add("slope", &RecordRidge::slope, output::Doc("d ln f / d ln(rpm)."))
          .Add("slope_sigma", &RecordRidge::slope_sigma, output::Doc("Its standard uncertainty."))
          .Add("mean_frequency_Hz", &RecordRidge::mean_frequency_Hz,
               output::Doc("Mean frequency.").Unit("Hz"))
          .Add("label", &RecordRidge::label, output::Doc("roughness | order-K | other."))
          .Add("order", &RecordRidge::order, output::Doc("K for order ridges, else 0."));
  return d;
}

// The report's plot data, reduced: 50 ms of the channel and its amplitude spectrum up to
// 2 band_hi_Hz (<= 1200 points, each group's maximum); a run-up's spectrogram.
struct RecordPlot {
  std::vector<double> excerpt_t_s, excerpt_m;  // excerpt_m: in the channel's unit (any quantity,
                                               // the key kept for the cache entries' sake)
  std::vector<double> spectrum_Hz, spectrum_amp;
  std::vector<double> sg_time_s, sg_freq_Hz, sg_amp;  // frames x bins, row-major
};
inline const output::Description<RecordPlot>& RecordPlotFields() {
  static const auto d =
      output::Description<RecordPlot>("plot", "The report's plot data of a recording, reduced.",
                                      output::kCache)
          .Add("excerpt_t_s", &RecordPlot::excerpt_t_s,
               output::Doc("Times of the first 50 ms.").Unit("s"))
          .Add("excerpt_m", &RecordPlot::excerpt_m,
               output::Doc("The channel over them (<= 2000 points).").ChannelUnit())
          .Add("spectrum_Hz", &RecordPlot::spectrum_Hz,
               output::Doc(
                   "Frequencies of the amplitude spectrum up to 2 band_hi_Hz (<= 1200 points).",
                   output::kCache | output::kTable)
                   .Unit("Hz"))
          .Add("spectrum_amp", &RecordPlot::spectrum_amp,
               output::Doc("The amplitude there: each group's maximum, so that peaks survive.",
                           output::kCache | output::kTable)
                   .ChannelUnit()
                   .TableKey("spectrum_amplitude"))
          .Add("sg_time_s", &RecordPlot::sg_time_s,
               output::Doc("Run-up: spectrogram frame times.").Unit("s"))
          .Add("sg_freq_Hz", &RecordPlot::sg_freq_Hz, output::Doc("Run-up: its bins.").Unit("Hz"))
          .Add("sg_amp", &RecordPlot::sg_amp,
               output::Doc("Run-up: its amplitude, frames x bins, row-major.").ChannelUnit());
  return d;
}

// The quantity a channel of SI unit `unit` measures, as the outputs name it (records[].quantity):
// "displacement" (m), "velocity" (m/s), "acceleration" (m/s^2), io::QuantityName for another
// known unit (a force sensor's "force"), kNoStatedQuantity for volts, a ratio, no unit or one
// not known (io/units.h).
inline constexpr const char* kNoStatedQuantity = "signal (no stated quantity)";
std::string ChannelQuantity(const std::string& unit);

// What one recording gave.
struct RecordResult {
  using Peak = RecordPeak;
  using Ridge = RecordRidge;
  std::string file, path, hash;  // path: resolved; hash: the cache entry's name
  bool from_cache = false;
  std::string format, channel, unit, mode;  // unit: the channel's (SI); mode: steady | run-up
  std::size_t samples = 0;
  double sample_rate_Hz = 0, duration_s = 0;
  double load_N = 0, speed_m_s = 0;
  std::optional<double> spindle_rpm;
  std::vector<std::string> filled, warnings;
  bool clipped = false;
  std::optional<double> gauge_range_m;  // from the record's metadata (the simulator clips to it)
  std::vector<Peak> peaks;
  std::optional<MainPeak> main_peak;
  std::string message;  // why there is no main peak
  RecordPlot plot;
  std::vector<Ridge> ridges;
  double seconds = 0;  // import + analysis wall time

  bool IsMainPeak(std::size_t i) const { return main_peak && main_peak->peak == i; }
};
inline const output::Description<RecordResult>& RecordFields() {
  static const auto d =
      output::Description<RecordResult>("record", "One recording of the campaign, analysed.",
                                        output::kCache)
          .Add("file", &RecordResult::file,
               output::Doc("The recording, as the manifest names it.", output::kEverywhere))
          .Add("path", &RecordResult::path,
               output::Doc("Its path, resolved against the campaign folder.", output::kModelOnly))
          .Add("hash", &RecordResult::hash,
               output::Doc("Its cache entry's name: a key of its bytes and the settings.",
                           output::kEverywhere))
          .Add("from_cache", &RecordResult::from_cache,
               output::Doc("Taken from the cache.", output::kSummary))
          .Add("format", &RecordResult::format,
               output::Doc("The file format read.", output::kCache | output::kSummary))
          .Add("channel", &RecordResult::channel,
               output::Doc("The channel analysed.", output::kCache | output::kSummary))
          .Add("unit", &RecordResult::unit,
               output::Doc("That channel's SI unit: the unit of its amplitudes (peaks, spectrum).",
                           output::kEverywhere))
          .Computed(
              "quantity", [](const RecordResult& r) { return ChannelQuantity(r.unit); },
              output::Doc("What that channel measures: displacement | velocity | acceleration | "
                          "signal (no stated quantity) (volts, unitless) | another quantity's "
                          "name.",
                          output::kSummary | output::kTable))
          .Add("mode", &RecordResult::mode, output::Doc("steady | run-up.", output::kEverywhere))
          .Add("samples", &RecordResult::samples,
               output::Doc("Samples of the channel.", output::kEverywhere))
          .Add("sample_rate_Hz", &RecordResult::sample_rate_Hz,
               output::Doc("Its sample rate.", output::kEverywhere).Unit("Hz"))
          .Add("duration_s", &RecordResult::duration_s,
               output::Doc("Its duration.", output::kEverywhere).Unit("s"))
          .Add("load_N", &RecordResult::load_N, output::Doc("Load F.").Unit("N"))
          .Add("speed_m_s", &RecordResult::speed_m_s,
               output::Doc("Sliding speed v_s (run-up: the nominal one).").Unit("m/s"))
          .Add("spindle_rpm", &RecordResult::spindle_rpm,
               output::Doc("Spindle speed (null: none, or a run-up's rpm channel).",
                           output::kEverywhere)
                   .Unit("rpm"))
          .Add("filled_from_file", &RecordResult::filled,
               output::Doc("What the recording's metadata supplied.",
                           output::kCache | output::kSummary))
          .Add("warnings", &RecordResult::warnings,
               output::Doc("What reading it said.", output::kCache | output::kSummary))
          .Add("clipped", &RecordResult::clipped,
               output::Doc("The gauge clipped (displacement channels only)."))
          .Add("gauge_range_m", &RecordResult::gauge_range_m,
               output::Doc("The gauge's range (metadata; displacement channels only; the "
                           "simulator clips to it).")
                   .Unit("m"))
          .Add("peaks", &RecordResult::peaks, RecordPeakFields(),
               output::Doc("Its spectral peaks."))
          .Computed(
              "peaks", [](const RecordResult& r) { return r.peaks.size(); },
              output::Doc("How many spectral peaks it has.", output::kSummary))
          .Add("main_peak", &RecordResult::main_peak, MainPeakFields(),
               output::Doc("The main roughness-induced peak (null: none)."))
          .Add("message", &RecordResult::message, output::Doc("Why there is no main peak."))
          .Add("plot", &RecordResult::plot, RecordPlotFields(),
               output::Doc("The report's plot data.", output::kCache | output::kTable))
          .Add("ridges", &RecordResult::ridges, RecordRidgeFields(), output::Doc("Run-up ridges."))
          .Add("seconds", &RecordResult::seconds,
               output::Doc("Import and analysis wall time.").Unit("s"));
  return d;
}

// ---- One operating point (series.h makes it; predictions.h adds the predictions).

inline constexpr const char* kWhenRough = "simulate.rough";  // results.h5: rough-ensemble columns

struct OperatingPointResult {
  std::size_t record = 0;    // index into CampaignResult::records
  std::string file, series;  // series "" = not in the fit
  std::string mode;          // the record's: steady | run-up
  double load_N = 0, speed_m_s = 0;
  std::optional<double> main_peak_Hz, main_peak_sigma_Hz;
  std::optional<double> predicted_closed_form_Hz, predicted_sim_Hz;
  std::optional<double> residual_Hz;  // measured - closed form
  // Rough-surface ensembles (simulate.rough): the realisation-mean |Xdot| maximum, initial and
  // after the run-in wear cycles, each with the standard error of the per-realisation maxima.
  std::optional<double> predicted_rough_Hz, predicted_rough_sigma_Hz;
  std::optional<double> predicted_rough_worn_Hz, predicted_rough_worn_sigma_Hz;
};
inline const output::Description<OperatingPointResult>& OperatingPointFields() {
  static const auto d =
      output::Description<OperatingPointResult>(
          "operating point", "One recording's operating point, measured and predicted.",
          output::kSummary | output::kTable)
          .Add("record", &OperatingPointResult::record,
               output::Doc("Its row of records.", output::kModelOnly))
          .Add("file", &OperatingPointResult::file, output::Doc("The recording."))
          .Add("series", &OperatingPointResult::series,
               output::Doc("The fit series it is in (\"\": not fitted)."))
          .Add("mode", &OperatingPointResult::mode,
               output::Doc("steady | run-up.", output::kSummary))
          .Add("load_N", &OperatingPointResult::load_N, output::Doc("Load F.").Unit("N"))
          .Add("speed_m_s", &OperatingPointResult::speed_m_s,
               output::Doc("Sliding speed v_s (run-up: the manifest's nominal speed).").Unit("m/s"))
          .Add("main_peak_Hz", &OperatingPointResult::main_peak_Hz,
               output::Doc("Main roughness-induced peak (null / NaN: none).").Unit("Hz"))
          .Add("main_peak_sigma_Hz", &OperatingPointResult::main_peak_sigma_Hz,
               output::Doc("Its standard uncertainty.").Unit("Hz"))
          .Add("predicted_closed_form_Hz", &OperatingPointResult::predicted_closed_form_Hz,
               output::Doc("The fit's model at the fitted kappa.").Unit("Hz"))
          .Add("predicted_sim_Hz", &OperatingPointResult::predicted_sim_Hz,
               output::Doc("The two-contact sawtooth simulator at the fit.").Unit("Hz"))
          .Add("residual_Hz", &OperatingPointResult::residual_Hz,
               output::Doc("main_peak_Hz - predicted_closed_form_Hz.").Unit("Hz"))
          .Add("predicted_rough_Hz", &OperatingPointResult::predicted_rough_Hz,
               output::Doc(
                   "Rough-surface ensemble: maximum of the realisation-mean |Xdot| spectrum in "
                   "the analysis band.")
                   .Unit("Hz")
                   .When(kWhenRough))
          .Add("predicted_rough_sigma_Hz", &OperatingPointResult::predicted_rough_sigma_Hz,
               output::Doc(
                   "Bootstrap standard error of that maximum (200 resamples of the realisations; "
                   "0 with one).")
                   .Unit("Hz")
                   .When(kWhenRough))
          .Add("predicted_rough_worn_Hz", &OperatingPointResult::predicted_rough_worn_Hz,
               output::Doc(
                   "The same after the run-in wear cycles (null / NaN when wear_cycles = 0).")
                   .Unit("Hz")
                   .When(kWhenRough))
          .Add("predicted_rough_worn_sigma_Hz",
               &OperatingPointResult::predicted_rough_worn_sigma_Hz,
               output::Doc("Its standard error.").Unit("Hz").When(kWhenRough));
  return d;
}

// ---- Campaign-level labels (lines.h).

// A line constant across the campaign's loads and speeds: structural, never the main peak.
struct StructuralLine {
  double frequency_Hz = 0, sigma_Hz = 0;  // mean over the recordings, std / sqrt(n) (or the
                                          // largest single sigma when larger)
  std::vector<std::string> files;
};
inline const output::Description<StructuralLine>& StructuralLineFields() {
  static const auto d =
      output::Description<StructuralLine>("structural line",
                                          "A line at the same frequency at every load and speed.",
                                          output::kSummary)
          .Add("frequency_Hz", &StructuralLine::frequency_Hz,
               output::Doc("Mean frequency over the recordings.").Unit("Hz"))
          .Add("frequency_sigma_Hz", &StructuralLine::sigma_Hz,
               output::Doc("std / sqrt(n), or the largest single sigma when larger.").Unit("Hz"))
          .Computed(
              "recordings", [](const StructuralLine& l) { return l.files.size(); },
              output::Doc("How many recordings have it."))
          .Add("files", &StructuralLine::files, output::Doc("Those recordings."));
  return d;
}

// The mains family (lines.h, LabelMains): lines at k x 50 Hz or k x 60 Hz in at least half the
// steady recordings, labelled "mains" in every recording that has them, never the main peak.
struct MainsLine {
  double frequency_Hz = 0;  // k base_Hz
  std::size_t records = 0;  // recordings that have it
};
inline const output::Description<MainsLine>& MainsLineFields() {
  static const auto d =
      output::Description<MainsLine>("mains line", "A line of the mains family.", output::kSummary)
          .Add("frequency_Hz", &MainsLine::frequency_Hz, output::Doc("k x base_Hz.").Unit("Hz"))
          .Add("records", &MainsLine::records, output::Doc("How many recordings have it."));
  return d;
}
struct MainsFamily {
  double base_Hz = 0;                // 50 or 60
  std::vector<double> harmonics_Hz;  // k base_Hz of its lines, ascending
  std::vector<MainsLine> lines;      // the same, each with its recordings
  std::size_t records = 0;           // recordings with at least one of its lines
  std::size_t of_records = 0;        // steady recordings
  std::vector<std::string> files;    // those recordings
};
inline const output::Description<MainsFamily>& MainsFamilyFields() {
  static const auto d =
      output::Description<MainsFamily>(
          "mains", "Mains hum: lines at k x 50 Hz or k x 60 Hz, never the main peak.",
          output::kSummary)
          .Add("base_Hz", &MainsFamily::base_Hz, output::Doc("The grid frequency.").Unit("Hz"))
          .Add("harmonics_Hz", &MainsFamily::harmonics_Hz,
               output::Doc("k x base_Hz of the lines found, ascending.").Unit("Hz"))
          .Add("lines", &MainsFamily::lines, MainsLineFields(),
               output::Doc("The same lines, each with how many recordings have it."))
          .Add("records", &MainsFamily::records,
               output::Doc("Recordings with at least one of its lines."))
          .Add("of_records", &MainsFamily::of_records, output::Doc("Steady recordings."))
          .Add("files", &MainsFamily::files, output::Doc("The recordings with its lines."));
  return d;
}

// d ln f / d ln x of a series (x the load for a series at one speed, else the speed) and whether
// its sign is the law's. Fewer than 2 distinct x: not judged (follows = true).
struct LawCheck {
  std::string series;
  double slope = 0;
  bool judged = false, follows = true;
  std::string variable;  // "load" | "speed"
};
inline const output::Description<LawCheck>& LawCheckFields() {
  static const auto d =
      output::Description<LawCheck>(
          "law check", "A series' main peaks against the signs of Eq. (40).", output::kSummary)
          .Add("series", &LawCheck::series, output::Doc("The series."))
          .Add("variable", &LawCheck::variable,
               output::Doc("load | speed: what the series varies."))
          .Add("judged", &LawCheck::judged, output::Doc("At least 2 distinct values of it."))
          .Computed(
              "dlnf_dlnx",
              [](const LawCheck& l) {
                return l.judged ? std::optional<double>(l.slope) : std::nullopt;
              },
              output::Doc(
                  "d ln f / d ln x (null: not judged); Eq. (40): +1 with load, -1 with speed."))
          .Add("follows_law", &LawCheck::follows,
               output::Doc("Its sign is the law's (true when not judged)."));
  return d;
}

// ---- How each stage ended: an enum, its names and its message (results.cpp).

// The closed-form fit of the series (CampaignResult::fit_status).
enum class FitOutcome { kFitted, kNoPeaks, kTooFewPoints, kNoLawFollowed, kFailed, kImplausible };
const config::EnumNames<FitOutcome>& FitOutcomeNames();
struct FitStatus {
  FitOutcome outcome = FitOutcome::kFitted;
  std::string message;  // summary.json's fit_message: "" when fitted, else why not
  static FitStatus Fitted() { return {}; }
  static FitStatus NoPeaks();
  static FitStatus TooFewPoints(std::size_t points, std::size_t free_parameters);
  static FitStatus NoLawFollowed();
  static FitStatus Failed(const std::string& reason);  // the solver's message
  // Eq. (40) is orders of magnitude from every measured line (checks.h): the reason, with the fix.
  static FitStatus Implausible(const std::string& reason);
};

// The simulator's predictions (CampaignResult::sim_status).
enum class SimulatorStatus { kRan, kDisabled, kNoFit, kNotIdentifiable };
const config::EnumNames<SimulatorStatus>& SimulatorStatusNames();
std::string Message(SimulatorStatus s);  // summary.json's simulator.message ("" when it ran)

// The rough-surface ensembles (CampaignResult::rough_status).
enum class RoughStatus { kNotAsked, kRan, kNoFit, kNotIdentifiable };
const config::EnumNames<RoughStatus>& RoughStatusNames();
std::string Message(RoughStatus s);  // summary.json's rough_ensemble.message ("" unless asked
                                     // for and not run)

// ---- The two fits and the law of the leading one (analysis.h chooses).

enum class FitKind { kClosedForm, kSimCorrected };
const config::EnumNames<FitKind>& FitKindNames();  // closed_form, sim_corrected
std::string FitTitle(FitKind k);  // "closed-form fit (Eq. (40))", "simulator-corrected fit"

// A fit's frequency law, f = C' F / v_s (Eq. (40) at the fitted kappa: C' = K_lr / (4 m kappa)),
// with C = f m v_s / F and C' = C / m [Hz (m/s) / N = 1/kg] and their 95% intervals.
struct FrequencyLaw {
  double c = 0, c_lo = 0, c_hi = 0;
  double c_prime = 0, c_prime_lo = 0, c_prime_hi = 0;
};
inline const output::Description<FrequencyLaw>& FrequencyLawFields() {
  static const auto d =
      output::Description<FrequencyLaw>("frequency law", "The leading fit's law f = C' F / v_s.",
                                        output::kSummary)
          .Computed(
              "law", [](const FrequencyLaw&) { return std::string("f = C' F / v_s"); },
              output::Doc("The law."))
          .Add("c_prime_Hz_m_per_s_per_N", &FrequencyLaw::c_prime,
               output::Doc("C' = f v_s / F.").Unit("Hz m/s / N"))
          .Computed(
              "c_prime_ci95",
              [](const FrequencyLaw& l) {
                return std::vector<double>{l.c_prime_lo, l.c_prime_hi};
              },
              output::Doc("Its 95% interval [lo, hi].").Unit("Hz m/s / N"))
          .Add("f_m_v_s_per_F", &FrequencyLaw::c,
               output::Doc("C = f m v_s / F, the number the series pin."))
          .Computed(
              "f_m_v_s_per_F_ci95",
              [](const FrequencyLaw& l) {
                return std::vector<double>{l.c_lo, l.c_hi};
              },
              output::Doc("Its 95% interval [lo, hi]."));
  return d;
}

// ---- Wall time per stage.

struct StageTime {
  std::string stage;
  double seconds = 0;
};
inline const output::Description<StageTime>& StageTimeFields() {
  static const auto d =
      output::Description<StageTime>("stage", "A stage's wall time.", output::kSummary)
          .Add("stage", &StageTime::stage, output::Doc("The stage."))
          .Add("seconds", &StageTime::seconds, output::Doc("Its wall time.").Unit("s"));
  return d;
}

}  // namespace roughvib::campaign
