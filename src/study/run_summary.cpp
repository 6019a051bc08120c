#include "study/run_summary.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "common/errors.h"
#include "signal/record_peaks.h"

namespace roughvib::study {

namespace {

// The record analysis RunSummaryJson runs on a simulated run: no spindle, no stability test,
// the spectral module's defaults but the windowed-DTFT estimator and 2 x kRunSummaryPeaks peaks
// (half of them the most prominent, which hold the largest listed here): only the largest
// frequencies are listed, a simulated run's lines stand thousands of bins apart (Hann's leakage
// there is below 1e-9 of a bin), and RELAX over a periodic run's 64 harmonics cost ~15x the
// engine's own time (a 2 s ball run at 400 kHz: 0.22 s engine, 3.7 s).
signal::RecordPeakOptions SummaryPeakOptions(std::optional<int> spectrum_threads) {
  signal::RecordPeakOptions po;
  po.peaks = signal::SpectralPeakOptions{};
  po.peaks.estimator = signal::FrequencyEstimator::kWindowedDtft;
  po.peaks.max_peaks = 2 * kRunSummaryPeaks;
  po.peaks.spectrum.threads = spectrum_threads;
  po.label_spindle = false;
  po.peaks.scatter_segments = 0;  // only the frequencies are kept
  return po;
}

}  // namespace

void PrepareRunSummary(const sim::Scene& scene, std::optional<int> spectrum_threads) {
  // The sampler's times t_k = k dt inside the flights, which end at duration_s: k dt <
  // duration_s, n = the first k at or past it. A run that stops early has fewer samples (and
  // plans again: nothing is wrong, only slower).
  const double dt = 1.0 / scene.output.sample_rate_Hz, T = scene.duration_s;
  auto n = static_cast<std::size_t>(std::ceil(T / dt));
  while (n > 0 && static_cast<double>(n - 1) * dt >= T) --n;
  while (static_cast<double>(n) * dt < T) ++n;
  signal::PrepareAmplitudeSpectrum(n, SummaryPeakOptions(spectrum_threads).peaks.spectrum);
}

nlohmann::json RunSummaryJson(const sim::Scene& scene, const sim::SimulationResult& r,
                              std::optional<int> spectrum_threads) {
  nlohmann::json j = sim::ToJson(r.summary);
  std::vector<std::string> notes;
  for (const auto& [channel, key] : {std::pair<std::string, std::string>{"xdot", "peaks_xdot_Hz"},
                                     {"phidot", "peaks_phidot_Hz"}}) {
    nlohmann::json list = nlohmann::json::array();
    auto it = r.series.channels.find(channel);
    if (it != r.series.channels.end() && it->second.size() >= 64) {
      try {
        const signal::RecordPeakOptions po = SummaryPeakOptions(spectrum_threads);
        auto found =
            signal::AnalysePeaks(it->second, scene.output.sample_rate_Hz, 0.0, {}, po).peaks;
        std::sort(found.peaks.begin(), found.peaks.end(),
                  [](const auto& a, const auto& b) { return a.amplitude > b.amplitude; });
        for (std::size_t k = 0; k < found.peaks.size() && k < kRunSummaryPeaks; ++k)
          list.push_back(found.peaks[k].frequency_Hz);
        if (found.peaks.empty()) notes.push_back(channel + ": " + found.message);
      } catch (const Error& e) {
        notes.push_back(channel + ": no spectrum (" + e.what() + ")");
      }
    }
    j[key] = list;
  }
  if (!notes.empty()) j["peaks_notes"] = notes;
  return j;
}

nlohmann::json SceneSeeds(const nlohmann::json& scene_json) {
  nlohmann::json seeds = nlohmann::json::object();
  std::function<void(const nlohmann::json&, const std::string&)> walk =
      [&](const nlohmann::json& j, const std::string& prefix) {
        if (!j.is_object()) return;
        for (const auto& [k, v] : j.items()) {
          const std::string p = prefix.empty() ? k : prefix + "." + k;
          if (v.is_object()) {
            walk(v, p);
          } else if (k.find("seed") != std::string::npos) {
            seeds[p] = v;
          }
        }
      };
  walk(scene_json, "");
  return seeds;
}

}  // namespace roughvib::study
