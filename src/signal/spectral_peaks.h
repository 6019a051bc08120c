// Peaks of an amplitude spectrum with sub-bin frequency, amplitude, an uncertainty from the
// SNR, a -3 dB width and Q.
//
// Frequency estimation (FrequencyEstimator):
//  1. the bin of the local maximum of the windowed amplitude spectrum (find_peaks semantics);
//  2. three-point interpolation: a parabola through the log-amplitudes (Gaussian interpolation)
//     for Hann, Hamming and Blackman-Harris; through the amplitudes for the flat-top (whose top
//     is flat, not Gaussian) and the rectangular window. Worst-case bias on a noiseless tone,
//     N = 4096 (measured by spectral_peaks_test): Hann 0.016 bin, Hamming 0.016,
//     Blackman-Harris 0.0032, flat-top 0.14, rectangular 0.23; this is the start of step 3,
//     never the final answer unless asked for (kInterpolated);
//  3. Newton iterations on the periodogram J(f) = |sum_n v_n e^{-2 pi j f t_n / fs}|^2 with its
//     analytic first and second derivatives (one O(N) pass per iteration, 2-4 iterations: they
//     stop at a step below 1% of the peak's own bound), started from step 2 and kept within 1
//     bin of it:
//       kMaximumLikelihood (default): v = detrended x, i.e. the rectangular window (the
//         maximum-likelihood estimator of a complex tone, Rife & Boorstyn 1974), then Newton
//         steps on the exact real-sinusoid likelihood (the least-squares fit of a cos + b sin,
//         which also accounts for the tone's negative-frequency image: that image moves the
//         periodogram maximum by up to 2e-4 bin at N = 4096, as much as the bound at 30 dB).
//         Reaches the Cramer-Rao bound (spectral_peaks_test: RMSE 0.95-1.1 sqrt(CRB)). With
//         several peaks, the rectangular window's slow sidelobes would bias each by its
//         neighbours, so the tones are fitted jointly by relaxation (RELAX, Li & Stoica 1996):
//         every tone is refined on the record minus all other fitted tones, two sweeps, started
//         from kWindowedDtft. Applied only to the lines whose bound is their uncertainty:
//         those phase-coherent over the record, or not tested (step 4); a wandering line keeps
//         kWindowedDtft, its scatter being its sigma. Costs ~35 passes over the record per line
//         refined; records longer than `ml_max_samples` use kWindowedDtft;
//       kWindowedDtft: v = w x. Immune to distant strong peaks, but its variance is
//         WindowProperties::frequency_variance_factor times the bound (Hann 2.34, i.e. RMSE
//         1.53 sqrt(CRB); flat-top ~1e4: do not estimate frequencies with a flat-top window).
//  Broad peaks (bin -3 dB width above 1.5 times the window's own) are not tones: they keep the
//  interpolated maximum (step 2) and a centroid-style sigma, (width / 2) / sqrt(rho * width_bins)
//  with rho the peak-to-noise power ratio (an estimate, not a bound).
// Amplitude: 2 |sum w v e^{...}| / sum w at the estimated frequency (the windowed DTFT, free of
// scalloping loss for any window); times 2 pi f for velocity spectra.
// Frequency sigma, the bound: sqrt(eta * CRB), CRB = 12 fs^2 / ((2 pi)^2 SNR N (N^2 - 1)) (Kay
// 1993, Example 3.14) with the per-sample SNR = A^2 / (2 sigma^2) (not SpectralPeak::snr_dB),
// sigma^2 the white-noise variance estimated from the median of the amplitude spectrum around
// the peak (median |X_k|^2 = ln 2 * mean for Gaussian noise), eta = 1 for kMaximumLikelihood and
// the window's factor otherwise (for kInterpolated a lower bound).
// Step 4, line stability (internal/line_scatter.h): the bound is the uncertainty of a stationary
// tone. Each peak is tested for phase coherence over scatter_segments segments; a line that is
// not coherent gets sigma = max(bound, its frequency scatter across the segments / sqrt(S)), and
// is drifting when that scatter exceeds drift_factor times the bound.
#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "signal/peaks.h"
#include "signal/spectrum.h"

namespace roughvib::signal {

enum class FrequencyEstimator { kBin, kInterpolated, kWindowedDtft, kMaximumLikelihood };
std::string EstimatorName(FrequencyEstimator e);

// A frequency band [lo_Hz, hi_Hz]; absent sides mean 0 and Nyquist.
struct Band {
  std::optional<double> lo_Hz, hi_Hz;
  // Throws roughvib::Error if lo > hi, lo < 0 or hi > Nyquist (naming the band and Nyquist).
  void Validate(double nyquist_Hz) const;
  bool Contains(double f) const { return (!lo_Hz || f >= *lo_Hz) && (!hi_Hz || f <= *hi_Hz); }
};

struct SpectralPeakOptions {
  AmplitudeSpectrumOptions spectrum;  // window (Hann), detrend (mean), velocity, threads
  Band band;                          // peaks searched within; default the whole spectrum
  // find_peaks conditions on the amplitude spectrum (amplitude units; distance, width in bins).
  FindPeaksOptions find;
  // Peak bin power over the local mean noise power (robust median estimate). 12 dB: a bin of
  // pure Gaussian noise exceeds the true mean by that with probability exp(-10^1.2) = 1.4e-7;
  // with the estimated floor's own scatter about 1e-5 per bin was seen (spectral_peaks_test).
  double min_peak_to_noise_dB = 12.0;
  FrequencyEstimator estimator = FrequencyEstimator::kMaximumLikelihood;
  std::size_t ml_max_samples = std::size_t{1} << 24;  // longer records: kWindowedDtft
  // Drop local maxima that a larger peak's window sidelobes explain (amplitude within
  // leakage_margin_dB of the window's sidelobe envelope at that distance): with a low noise
  // floor, Hann's -31 dB sidelobes would otherwise come out as peaks.
  bool reject_leakage = true;
  double leakage_margin_dB = 6.0;
  // The peaks kept and refined: alternately the most prominent and the most significant (highest
  // snr_dB), so that both the strongest lines and those standing highest over their floor appear.
  std::size_t max_peaks = 64;
  // Lines kept beyond max_peaks: for each frequency here [Hz], the best-ranked candidate
  // within keep_tolerance_Hz (plus one bin) of it. The record analysis passes the first spindle
  // orders, so that a 40 dB line at 30 Hz is not crowded out by lines a hundred times stronger at
  // kHz.
  std::vector<double> keep_near_Hz;
  double keep_tolerance_Hz = 0.0;
  std::size_t noise_half_width_bins = 64;  // neighbourhood of the noise-floor median
  // Step 4, line stability (internal/line_scatter.h): S segments (0 = off: the bound alone;
  // else 4..64). 8 leaves each segment an eighth of the resolution and the test 6 degrees of
  // freedom; records shorter than 16 S samples are not tested.
  std::size_t scatter_segments = 8;
  // False-alarm probability of the phase-coherence test: a stationary tone is called drifting
  // once in 1000 records.
  double coherence_p = 1e-3;
  // A line that is not coherent and whose scatter exceeds the bound by this factor is drifting.
  double drift_factor = 3.0;
  void Validate() const;
};

struct SpectralPeak {
  double frequency_Hz = 0.0;
  // The uncertainty (step 4): the bound, or for a line that is not phase-coherent over the
  // record the larger of the bound and the scatter across segments.
  double frequency_sigma_Hz = 0.0;
  double bound_sigma_Hz = 0.0;  // from the SNR (Cramer-Rao; centroid estimate for broad peaks)
  std::optional<double> scatter_sigma_Hz;  // std(f_s) / sqrt(S), when measured
  std::optional<double> coherence_p;       // of the phase-coherence test, when measured
  std::string scatter_note;                // why the scatter was not measured ("" when it was)
  bool drifting = false;                   // not coherent, scatter > drift_factor * bound
  double drift_Hz_per_s = 0.0;             // slope of the segment frequencies (when measured)
  double amplitude = 0.0;                  // record unit (or its unit / s for velocity spectra)
  double prominence = 0.0;                 // find_peaks prominence on the amplitude spectrum
  double width_Hz = 0.0;                   // -3 dB full width on the amplitude spectrum (>= the
                                           // window's main lobe: Hann 1.44 bins)
  double q_factor = 0.0;                   // frequency_Hz / width_Hz
  bool resolution_limited = false;         // width within 20% of the window's own -3 dB width
  // The one SNR, the quantity min_peak_to_noise_dB thresholds (so snr_dB >= it always): the
  // peak bin's power over the local noise floor, 10 log10(|X_k|^2 / floor), floor = the median
  // bin power within noise_half_width_bins (at least 4 main lobes) of the peak, its own lobe and
  // leakage skirt excluded, over ln 2 (the median of an exponential variable is ln 2 times its
  // mean). Not the per-sample SNR A^2 / (2 sigma^2) of the bound, which is lower by
  // 10 log10(N / (2 ENBW)) (N samples; 47 dB for a 10 s record at 12 kHz, Hann).
  double snr_dB = 0.0;
  double noise_amplitude = 0.0;  // RMS noise amplitude per bin around the peak
  std::size_t bin = 0;
  FrequencyEstimator estimator = FrequencyEstimator::kBin;  // the one actually used
  std::string label = "unknown";  // "order-K", "structural", "roughness", "unknown"
  int order = 0;                  // K for order labels
};

struct SpectralPeaksResult {
  AmplitudeSpectrum spectrum;
  std::vector<SpectralPeak> peaks;  // ascending frequency
  std::string message;              // e.g. why no peak was found
};

// Peaks within the window's main-lobe half width (K bins for a K-term cosine window) of 0 Hz or
// Nyquist are not reported: they cannot be told from the DC (mean) or the Nyquist component.
// Throws roughvib::Error for bad records (see ComputeAmplitudeSpectrum), a band outside
// [0, Nyquist], invalid options. A record without a peak above the thresholds gives no peaks
// and a message saying so; it never invents one.
SpectralPeaksResult FindSpectralPeaks(std::span<const double> x, double sample_rate_Hz,
                                      const SpectralPeakOptions& options = {});

// Cramer-Rao bound on the standard deviation of the frequency [Hz] of a real sinusoid of
// amplitude A in white noise of variance sigma^2 (SNR = A^2 / (2 sigma^2)), N samples at fs.
double FrequencyCrbSigma_Hz(double snr, std::size_t n, double sample_rate_Hz);

// Newton refinement of a periodogram maximum (step 3 above): returns the frequency [Hz] that
// maximises |sum_n v_n e^{-2 pi j f n / fs}| within +-1 bin of f_start_Hz, where v = x
// (window empty) or w x; converged when a step is below tolerance_bins (bins of fs / N), with
// *magnitude (when given) set to that maximum |sum ...|. Returns nullopt if it left that range or
// did not converge.
std::optional<double> RefineDtftPeak(std::span<const double> x, std::span<const double> window,
                                     double sample_rate_Hz, double f_start_Hz,
                                     double tolerance_bins = 1e-9, double* magnitude = nullptr);

}  // namespace roughvib::signal
