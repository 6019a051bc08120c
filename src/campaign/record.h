// One recording of a campaign, analysed: read, its operating point resolved against the manifest,
// the peak analysis of signal/record_peaks.h (the same `roughvib peaks` runs) with the campaign's
// settings, and the reduced plot data of the report. The result is also the cache entry.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/manifest.h"
#include "signal/record_peaks.h"

namespace roughvib::campaign {

// What one recording gave (also the cache entry, as JSON).
struct RecordResult {
  std::string file, path, hash;
  bool from_cache = false;
  std::string format, channel, unit, mode;  // mode: signal::kModeSteady | kModeRunUp
  std::size_t samples = 0;
  double sample_rate_Hz = 0, duration_s = 0;
  double load_N = 0, speed_m_s = 0;
  std::optional<double> spindle_rpm;
  std::vector<std::string> filled, warnings;
  bool clipped = false;
  std::optional<double> gauge_range_m;  // from the record's metadata (the simulator clips to it)
  struct Peak {
    double frequency_Hz = 0, frequency_sigma_Hz = 0, amplitude = 0, snr_dB = 0, width_Hz = 0;
    std::string label;
    int order = 0;
    double jitter_sigma_Hz =
        0;  // main peak: its scatter over segments when that is its sigma, else 0
  };
  std::vector<Peak> peaks;
  std::optional<Peak> main_peak;
  std::string message;  // why there is no main peak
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
  double seconds = 0;  // import + analysis wall time

  nlohmann::json ToJson() const;
  static RecordResult FromJson(const nlohmann::json& j);
};

// The campaign's settings as the record analysis's options at sample rate fs: the analysis band
// (its upper edge clipped to Nyquist), window and SNR threshold; the record analysis's defaults
// otherwise (signal/record_peaks.h).
signal::RecordPeakOptions PeakOptions(const CampaignAnalysis& analysis, double sample_rate_Hz);

// Reads and analyses one recording. Throws roughvib::Error naming the manifest entry (the file, a
// conflicting operating point, a channel that cannot be analysed).
// `flags`: roughvib analyze's reading flags, over the manifest's (EffectiveImport).
RecordResult AnalyseRecording(const Campaign& campaign, const CampaignRecording& recording,
                              const CampaignImport& flags = {});

}  // namespace roughvib::campaign
