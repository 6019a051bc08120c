#include "study/sim_spectra.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "signal/spectrum.h"
#include "sim/phases.h"

namespace roughvib::study {

namespace {

// The largest bin of the smoothed mean in [lo, hi]; with `local`, among local peaks only (a bin
// above its left neighbour and not below its right one, whose flat top then falls: never the
// band's edge or a monotone flank).
std::optional<SpectrumMaximum> BestInBand(const signal::SpectrumAverageResult& a, double lo,
                                          double hi, double smooth_Hz, bool local) {
  const size_t n = a.frequency_Hz.size();
  if (n < (local ? 3u : 2u)) return std::nullopt;
  const std::vector<double> v = SmoothedMean(a, smooth_Hz);
  std::optional<SpectrumMaximum> best;
  for (size_t k = local ? 1 : 0; k < (local ? n - 1 : n); ++k) {
    const double f = a.frequency_Hz[k];
    if (f < lo || f > hi) continue;
    if (local) {
      if (!(v[k] > v[k - 1] && v[k] >= v[k + 1])) continue;
      size_t j = k;
      while (j + 1 < n && v[j + 1] == v[k]) ++j;
      if (j + 1 >= n || v[j + 1] > v[k]) continue;
    }
    if (!best || v[k] > best->amplitude) best = SpectrumMaximum{f, v[k]};
  }
  return best;
}

std::optional<SpectrumMaximum> MaxInBand(const signal::SpectrumAverageResult& a, double lo,
                                         double hi, double smooth_Hz) {
  return BestInBand(a, lo, hi, smooth_Hz, false);
}

}  // namespace

std::vector<double> SmoothedMean(const signal::SpectrumAverageResult& a, double smooth_Hz) {
  const size_t n = a.frequency_Hz.size();
  if (n < 2) return a.mean;
  const double df = a.frequency_Hz[1] - a.frequency_Hz[0];
  const long half = static_cast<long>(std::floor(0.5 * smooth_Hz / df));
  std::vector<double> prefix(n + 1, 0.0), out(n);
  for (size_t k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + a.mean[k];
  for (size_t k = 0; k < n; ++k) {
    const long i0 = std::max(0L, static_cast<long>(k) - half);
    const long i1 = std::min(static_cast<long>(n) - 1, static_cast<long>(k) + half);
    out[k] = (prefix[static_cast<size_t>(i1) + 1] - prefix[static_cast<size_t>(i0)]) /
             static_cast<double>(i1 - i0 + 1);
  }
  return out;
}

std::optional<SpectrumMaximum> LargestLocalPeakInBand(const signal::SpectrumAverageResult& a,
                                                      double lo_Hz, double hi_Hz,
                                                      double smooth_Hz) {
  return BestInBand(a, lo_Hz, hi_Hz, smooth_Hz, true);
}

SimulatedSpectra SimulateSpectra(const sim::Scene& scene, const SimulatedSpectraOptions& options) {
  SimulatedSpectra out;
  sim::Scene s = scene;
  s.output.impacts = false;
  const bool slider = s.body.kind == sim::BodyKind::kSlider;
  s.output.channels =
      slider ? std::vector<std::string>{"xdot", "phidot"} : std::vector<std::string>{"xdot"};
  signal::SpectrumAverager ax, ap;
  const double fs = s.output.sample_rate_Hz;
  sim::PhaseOptions phases;
  phases.phases = options.phases;
  phases.failed = sim::FailedPhase::kStop;
  phases.stop_note = "no spectrum";
  const sim::PhasesSummary ran = sim::RunPhases(s, phases, [&](const sim::PhaseRun& run) {
    const sim::SimulationResult& r = run.result;
    out.impacts += r.summary.impacts;
    out.wall_s += r.summary.wall_s;
    const auto sx = signal::ComputeAmplitudeSpectrum(r.series.channels.at("xdot"), fs);
    ax.Add(sx.frequency_Hz, sx.amplitude);
    if (slider) {
      const auto sp = signal::ComputeAmplitudeSpectrum(r.series.channels.at("phidot"), fs);
      ap.Add(sp.frequency_Hz, sp.amplitude);
    }
  });
  out.runs = ran.runs;
  out.xdot = ax.Result();
  out.xdot_peak = MaxInBand(out.xdot, options.band_lo_Hz, options.band_hi_Hz, options.smooth_Hz);
  if (slider) {
    out.phidot = ap.Result();
    out.phidot_peak =
        MaxInBand(out.phidot, options.band_lo_Hz, options.band_hi_Hz, options.smooth_Hz);
  }
  return out;
}

std::optional<SpectrumMaximum> MaximumInBand(const signal::SpectrumAverageResult& a, double lo_Hz,
                                             double hi_Hz, double smooth_Hz) {
  return MaxInBand(a, lo_Hz, hi_Hz, smooth_Hz);
}

}  // namespace roughvib::study
