// Peak finding on a sampled sequence with scipy.signal.find_peaks' vocabulary and semantics
// (scipy 1.10, scipy/signal/_peak_finding.py): local maxima (plateaus -> their middle sample),
// then height, threshold, distance, prominence and width conditions, in scipy's order. Indices
// and measures are in samples (bins); FindSpectralPeaks converts them to Hz.
#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace roughvib::signal {

// A [min, max] condition; either side may be absent (scipy's None).
struct Interval {
  std::optional<double> min, max;
  bool Contains(double v) const { return (!min || v >= *min) && (!max || v <= *max); }
  bool active() const { return min.has_value() || max.has_value(); }
};

struct FindPeaksOptions {
  Interval height;                 // x[peak] within
  Interval threshold;              // both vertical distances to the direct neighbours within
  std::optional<double> distance;  // >= 1: minimal horizontal distance in samples; the higher
                                   // peak wins (scipy's priority by height)
  Interval prominence;             // topographic prominence within
  Interval width;                  // width at rel_height of the prominence within (samples)
  std::optional<double> wlen;      // window for prominence, samples (> 1); none = whole sequence
  double rel_height = 0.5;         // where the width is measured, fraction of the prominence (>= 0)
  void Validate() const;           // throws roughvib::Error naming the field
};

struct FoundPeak {
  std::size_t index = 0;  // sample of the peak (middle of a plateau, rounded down)
  double height = 0.0;    // x[index]
  std::size_t plateau_size = 1;
  std::size_t left_edge = 0, right_edge = 0;  // plateau edges
  // Filled when prominence or width was asked for (scipy returns them only then; we always do):
  double prominence = 0.0;
  std::size_t left_base = 0, right_base = 0;
  double width = 0.0;                      // samples, at width_height
  double width_height = 0.0;               // x[index] - prominence * rel_height
  double left_ips = 0.0, right_ips = 0.0;  // interpolated crossing positions (samples)
};

std::vector<FoundPeak> FindPeaks(std::span<const double> x, const FindPeaksOptions& options = {});

// The pieces, as scipy exposes them (peak_prominences, peak_widths). `wlen` <= 1 or absent:
// whole sequence.
void ComputeProminences(std::span<const double> x, std::vector<FoundPeak>& peaks,
                        std::optional<double> wlen = std::nullopt);
void ComputeWidths(std::span<const double> x, std::vector<FoundPeak>& peaks, double rel_height);

}  // namespace roughvib::signal
