// Single-sided amplitude spectrum: a sinusoid A cos(2 pi f t + p) reads A at its bin (window
// coherent gain corrected), and velocity spectra from a displacement record.
#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "signal/window.h"

namespace roughvib::signal {

enum class Detrend {
  kNone,      // as recorded
  kConstant,  // subtract the mean (scipy's 'constant')
  kLinear,    // subtract the least-squares straight line (scipy's 'linear')
};

// What the spectrum is of.
enum class SpectrumQuantity {
  kAsRecorded,
  // Velocity from a displacement record, in the frequency domain: V(f) = j 2 pi f X(f), so
  // amplitudes are multiplied by 2 pi f (PSDs by (2 pi f)^2). Chosen over differentiating in
  // time because it is exact for every bin up to Nyquist, whereas a central difference has the
  // gain sin(2 pi f dt) / (2 pi f dt) (-10% at fs/8, -36% at fs/4). Caveat: window leakage
  // sitting in bin k is weighted by 2 pi f_k, not by its source frequency (negligible within a
  // peak's main lobe; peak amplitudes from FindSpectralPeaks use the refined frequency).
  kVelocityFromDisplacement,
};

struct AmplitudeSpectrumOptions {
  WindowType window = WindowType::kHann;
  Detrend detrend = Detrend::kConstant;  // the mean would leak into the lowest bins
  // FFT length >= the record length; absent: the record length. Larger values zero-pad (finer
  // bins, same resolution).
  std::optional<std::size_t> nfft;
  SpectrumQuantity quantity = SpectrumQuantity::kAsRecorded;
  // FFTW threads for records of at least `threaded_min_samples` samples (>= 1; absent: all cores).
  std::optional<int> threads;
  std::size_t threaded_min_samples = std::size_t{1} << 18;
  // Throws roughvib::Error naming the field and value.
  void Validate() const;
};

struct AmplitudeSpectrum {
  std::vector<double> frequency_Hz;  // k * df_Hz, k = 0..nfft/2
  std::vector<double> amplitude;     // unit of the record (or its unit / s for velocity)
  double df_Hz = 0.0;                // sample_rate_Hz / nfft
  double sample_rate_Hz = 0.0;
  std::size_t samples = 0;  // record length N
  std::size_t nfft = 0;
  WindowProperties window;  // of the N-point analysis window
  double enbw_Hz = 0.0;     // window.enbw_bins * sample_rate_Hz / samples
  SpectrumQuantity quantity = SpectrumQuantity::kAsRecorded;
};

// Amplitude spectrum of x sampled at sample_rate_Hz: amplitude[k] = c_k |sum_n w[n] x[n]
// e^{-2 pi j k n / nfft}| / sum(w), c_k = 2 except c_0 = 1 and (nfft even) c_{nfft/2} = 1.
// Throws roughvib::Error for fewer than 4 samples, NaN/Inf samples (naming the index), a
// constant record, a non-positive rate or an nfft shorter than the record.
AmplitudeSpectrum ComputeAmplitudeSpectrum(std::span<const double> x, double sample_rate_Hz,
                                           const AmplitudeSpectrumOptions& options = {});

// Plans the transform that ComputeAmplitudeSpectrum uses for a record of n samples with these
// options (FFTW plans are cached per process) and works out the window's properties (also
// remembered), so that a caller can pay for both ahead, e.g. on another thread while the samples
// are being made. A process's first plan also sets up FFTW's planner: 6-12 ms on the 2-core test
// machine without wisdom (FftPlanCache::SetWisdom), more than a short simulated run takes.
void PrepareAmplitudeSpectrum(std::size_t n, const AmplitudeSpectrumOptions& options = {});

// Removes the trend in place (Detrend::kNone: nothing).
void RemoveTrend(std::span<double> x, Detrend detrend);

std::string DetrendName(Detrend d);
Detrend ParseDetrend(const std::string& name);  // "none", "constant", "linear"

}  // namespace roughvib::signal
