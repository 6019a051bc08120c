// How steady a spectral line is over the record (FindSpectralPeaks, step 4 in spectral_peaks.h):
// the record is cut into S consecutive segments; in each, the line's phase at the record's
// estimate f and its own frequency (the segment spectrum's interpolated maximum near f).
//
// Phase-coherence test. A stationary tone keeps its phase from segment to segment, up to a
// straight line in the segment index when f is off by a little: the phases phi_s are unwrapped,
// fitted by weighted least squares a + b s (weights 1 / var(phi_s), var(phi_s) =
// sigma^2 sum(w^2) / (2 |Z_s|^2) from the white-noise variance sigma^2 and the segment's windowed
// DTFT Z_s), and T = sum of the squared normalised residuals is chi-square with S - 2 degrees of
// freedom for a stationary tone in white noise. The line is coherent unless P(chi2 > T) <
// coherence_p. On synthetic tones T averages 6.1 for S = 8 (expected 6); on the real records of
// shared/data/real most strong lines give T in the hundreds to thousands (shaft speed, load and
// temperature move them), a few are coherent.
//
// Scatter. For a line that is not coherent, the Cramer-Rao bound (a stationary tone's) does not
// say how well the record pins it; the frequency scatter across segments does: std(f_s) / sqrt(S).
// Calibrated on the real records (tests/signal/real_split_half_test.py): the first-half and
// second-half estimates of 47 top lines differ by z-scores whose spread is 1.5 with this sigma
// and 24 with the bound alone. A slow drift that a half does not show (MFPT's 3 s record: each
// half coherent, the halves 4e-5 apart in relative frequency) is not caught: z to -5.4 there.
#pragma once
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "signal/spectrum.h"

namespace roughvib::signal::internal {

// The S segment spectra of one record, computed once for all its lines.
struct SegmentSpectra {
  std::size_t segments = 0, length = 0;  // S, L = N / S samples
  std::vector<AmplitudeSpectrum> spectra;
  std::vector<double> window;  // the L-point analysis window
  double window_sum_sq = 0;    // sum w^2
  std::string unusable;        // why no line can be measured (e.g. a constant segment)
};
// `x`: the detrended record. A segment without a spectrum (constant: a decay that has died out)
// makes the set `unusable`.
SegmentSpectra MakeSegmentSpectra(std::span<const double> x, double sample_rate_Hz,
                                  std::size_t segments, WindowType window);

struct LineScatter {
  bool measured = false;
  std::string why_not;          // when not measured
  double coherence_chi2 = 0;    // T
  int dof = 0;                  // S - 2
  double coherence_p = 1;       // P(chi2_dof > T)
  double scatter_sigma_Hz = 0;  // std(f_s) / sqrt(S)
  double drift_Hz_per_s = 0;    // least-squares slope of f_s against the segment centre times
};

// The line at f_Hz of the detrended record x (white-noise variance noise_variance per sample).
// Not measured (and said why) when a segment holds fewer than 4 periods, when f lies within 3
// segment bins of 0 Hz or Nyquist, or when a segment spectrum has no local maximum within
// search_bins segment bins of f (1.5: the Hann main lobe's half width less a margin; wider for a
// line whose neighbour merges with it in the segments).
LineScatter MeasureLineScatter(std::span<const double> x, double sample_rate_Hz,
                               const SegmentSpectra& seg, double f_Hz, double noise_variance,
                               double search_bins = 1.5);

// Three-point interpolation of a spectrum's maximum at bin k (offset in bins, |offset| <= 0.5):
// a parabola through the log-amplitudes for Hann, Hamming and Blackman-Harris, through the
// amplitudes otherwise (spectral_peaks.h, estimator step 2).
double InterpolatePeakOffset(std::span<const double> amplitude, std::size_t k, WindowType window);

}  // namespace roughvib::signal::internal
