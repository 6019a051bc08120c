// `roughvib analyze CAMPAIGN`: a rig campaign end to end (issue 8).
//  1. import every recording (in parallel, `analysis.threads` at once), saying per file what was
//     read and what its metadata filled in;
//  2. amplitude spectrum and peaks per recording (signal::FindSpectralPeaks, ML frequencies with
//     uncertainty), spindle orders labelled (the recording's rpm); run-up recordings (rpm channel
//     varying > 5%): ridges over the spectrogram classified by d ln f / d ln rpm; the main
//     roughness-induced peak per recording (signal::MainRoughnessPeak); recordings without one
//     listed with the reason;
//  3. frequency-vs-load series (points at the most common speed) and frequency-vs-speed series
//     (the rest), fitted jointly (fit::Fit, identifiability stated);
//  4. predictions at every operating point: the closed form (fit's model) at the fitted kappa and
//     the simulator (two-contact sawtooth, report::SimulateSpectra) at the fitted eps and xi;
//     when the manifest asks (simulate.rough), rough-surface ensembles (report::RunRoughEnsemble)
//     at the same eps and xi; a point whose runs fail keeps no prediction and gets a warning;
//  5. outputs written atomically to the output folder: summary.json, series.csv, peaks.csv,
//     results.h5 (data_schema/results.md), report.html.
// Per-record results are cached in OUT/cache/ keyed by a 64-bit checksum (CRC-32 + Adler-32) of the file's bytes and the
// analysis settings: a re-run reuses them and says so; a changed file is re-analysed.
#pragma once
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fit/fit.h"
#include "campaign/manifest.h"

namespace roughvib::campaign {

struct AnalyzeOptions {
  std::string out_dir;        // "" = CAMPAIGN/analysis
  bool use_cache = true;
  bool progress = false;      // per-stage lines on stderr (the CLI sets it when stderr is a tty)
  std::string command;        // provenance
};

// What one recording gave (also the cache entry, as JSON).
struct RecordResult {
  std::string file, path, hash;
  bool from_cache = false;
  std::string format, channel, unit, mode;   // mode: "steady" | "run-up"
  std::size_t samples = 0;
  double sample_rate_Hz = 0, duration_s = 0;
  double load_N = 0, speed_m_s = 0;
  std::optional<double> spindle_rpm;
  std::vector<std::string> filled, warnings;
  bool clipped = false;
  std::optional<double> gauge_range_m;       // from the record's metadata (the simulator clips to it)
  struct Peak {
    double frequency_Hz = 0, frequency_sigma_Hz = 0, amplitude = 0, snr_dB = 0, width_Hz = 0;
    std::string label;
    int order = 0;
    double jitter_sigma_Hz = 0;   // main peak: scatter over 8 segments / sqrt(8) (in frequency_sigma_Hz)
  };
  std::vector<Peak> peaks;
  std::optional<Peak> main_peak;
  std::string message;                       // why there is no main peak
  // Plot data, reduced: an excerpt of the displacement and the spectrum up to 2 x band_hi.
  std::vector<double> excerpt_t_s, excerpt_m, spectrum_Hz, spectrum_amp;
  // Run-up: spectrogram (frames x bins, amplitude), ridges.
  std::vector<double> sg_time_s, sg_freq_Hz, sg_amp;
  struct Ridge {
    std::vector<double> time_s, frequency_Hz;
    double slope = 0, slope_sigma = 0, mean_frequency_Hz = 0;
    std::string label;
    int order = 0;
  };
  std::vector<Ridge> ridges;
  double seconds = 0;                         // import + analysis wall time

  nlohmann::json ToJson() const;
  static RecordResult FromJson(const nlohmann::json& j);
};

struct OperatingPointResult {
  std::size_t record = 0;                     // index into CampaignResult::records
  std::string file, series;                   // series "" = not in the fit
  double load_N = 0, speed_m_s = 0;
  std::optional<double> main_peak_Hz, main_peak_sigma_Hz;
  std::optional<double> predicted_closed_form_Hz, predicted_sim_Hz;
  std::optional<double> residual_Hz;          // measured - closed form
  // Rough-surface ensembles (simulate.rough): the realisation-mean |Xdot| maximum, initial and
  // after the run-in wear cycles, each with the standard error of the per-realisation maxima.
  std::optional<double> predicted_rough_Hz, predicted_rough_sigma_Hz;
  std::optional<double> predicted_rough_worn_Hz, predicted_rough_worn_sigma_Hz;
};

struct StageTime {
  std::string stage;
  double seconds = 0;
};

struct CampaignResult {
  Campaign campaign;
  std::vector<RecordResult> records;
  std::vector<OperatingPointResult> points;
  std::vector<fit::Series> series;
  std::optional<fit::FitResult> fit;          // absent when too few peaks to fit
  std::string fit_message;
  // The closed form refitted to the frequencies divided by the simulator's departure from it at
  // each point (iterated; see campaign_analysis.cpp): kappa as the simulator would have it.
  std::optional<fit::FitResult> fit_corrected;
  int corrected_iterations = 0;
  std::size_t corrected_dropped = 0;         // fitted points without a simulated peak
  std::string sim_message;                    // why the simulator did not run, if it did not
  std::string rough_message;                  // why the rough ensembles did not run (asked but not run)
  double sim_eps = 0, sim_xi_deg = 0;         // what the simulators ran with (the corrected fit's, once made)
  std::size_t rough_run = 0, rough_reused = 0, rough_failed = 0;  // operating points
  long rough_impacts = 0;
  std::vector<std::string> warnings;
  std::vector<std::string> no_peak;           // "file: reason"
  std::size_t reused = 0, analysed = 0;
  std::vector<StageTime> stages;
  std::string out_dir;                        // outputs and cache/ go here
  std::string command;                        // provenance (AnalyzeOptions::command)
  std::chrono::steady_clock::time_point started;  // for the "total" stage
  nlohmann::json summary;                     // summary.json, once report::WriteCampaignOutputs wrote it
};

// Runs the pipeline (report::WriteCampaignOutputs writes the outputs). Throws roughvib::Error for bad input (manifest,
// recordings, conflicts), naming the file.
CampaignResult AnalyzeCampaign(const Campaign& campaign, const AnalyzeOptions& options);


}  // namespace roughvib::campaign
