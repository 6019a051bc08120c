// Power spectral density by Welch's method (averaged modified periodograms), numerically the
// same as scipy.signal.welch (same segments, periodic window, detrend, scaling, one-sided
// doubling), plus what scipy lacks: chi-square confidence bounds per bin as MATLAB's
// pwelch(..., 'ConfidenceLevel', p), and a streaming accumulator for records larger than memory.
#pragma once
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "signal/spectrum.h"
#include "signal/window.h"

namespace roughvib::signal {

enum class PsdScaling {
  kDensity,   // unit^2 / Hz: P_k = c_k |X_k|^2 / (fs sum w^2)   (scipy 'density')
  kSpectrum,  // unit^2:      P_k = c_k |X_k|^2 / (sum w)^2      (scipy 'spectrum'; a sinusoid of
              //              amplitude A reads A^2 / 2 at its bin)
};

// Degrees of freedom of the chi-square law used for the confidence bounds.
enum class ConfidenceDof {
  kSegments,          // nu = 2 K for K averaged segments: MATLAB pwelch's rule (ignores overlap)
  kOverlapCorrected,  // Welch (1967): nu = 2 K / (1 + 2 sum_{m=1}^{K-1} (1 - m/K) rho(m S)^2),
                      // rho(s) = sum_n w[n] w[n+s] / sum w^2, S = step; honest for 50% overlap
};

struct WelchOptions {
  std::size_t segment_length = 4096;      // samples per segment (scipy nperseg), >= 4
  std::optional<std::size_t> overlap;     // samples shared by neighbours; default segment/2
  WindowType window = WindowType::kHann;  // periodic, as scipy's get_window
  Detrend detrend = Detrend::kConstant;   // per segment, as scipy's default
  PsdScaling scaling = PsdScaling::kDensity;
  std::optional<std::size_t> nfft;  // >= segment_length; absent: segment_length
  SpectrumQuantity quantity = SpectrumQuantity::kAsRecorded;
  std::optional<double> confidence_level;  // e.g. 0.95: fill lower/upper; must be in (0, 1)
  ConfidenceDof confidence_dof = ConfidenceDof::kSegments;
  std::optional<int> threads;              // worker threads over segments (>= 1); absent: all cores
  std::size_t threaded_min_segments = 64;  // fewer segments than this: one thread

  std::size_t overlap_samples() const { return overlap.value_or(segment_length / 2); }
  // Throws roughvib::Error naming the field, value and rule.
  void Validate() const;
};

struct WelchResult {
  std::vector<double> frequency_Hz;  // k fs / nfft, k = 0..nfft/2
  std::vector<double> psd;           // see PsdScaling
  std::vector<double> lower, upper;  // confidence bounds (empty without confidence_level)
  double confidence_level = 0.0;     // 0 when no bounds
  double dof = 0.0;                  // chi-square degrees of freedom used for the bounds
  std::size_t segments = 0;          // K
  std::size_t samples = 0;           // samples seen
  std::size_t samples_used = 0;      // covered by a segment (the tail after the last is not)
  std::size_t segment_length = 0, overlap = 0, nfft = 0;
  double sample_rate_Hz = 0.0;
  WindowProperties window;
  double enbw_bins = 0.0;  // of the window
  double enbw_Hz = 0.0;    // enbw_bins * fs / segment_length: resolution of the PSD
  PsdScaling scaling = PsdScaling::kDensity;
  SpectrumQuantity quantity = SpectrumQuantity::kAsRecorded;
};

// Incremental Welch: feed a record in chunks of any size (e.g. HDF5 hyperslabs) and get the
// same result as ComputeWelch on the whole record (to rounding: sums are taken in another order).
// Memory: O(segment_length + nfft) beyond the caller's chunk; segments lying wholly inside a
// chunk are processed from the chunk without copying, in parallel.
class WelchAccumulator {
 public:
  // Throws roughvib::Error for invalid options or sample rate.
  WelchAccumulator(double sample_rate_Hz, WelchOptions options = {});
  ~WelchAccumulator();
  WelchAccumulator(WelchAccumulator&&) noexcept;
  WelchAccumulator& operator=(WelchAccumulator&&) noexcept;

  // Appends samples. Throws roughvib::Error on NaN/Inf naming the global sample index.
  void Add(std::span<const double> chunk);
  std::size_t samples() const;
  std::size_t segments() const;
  // The PSD so far. Throws roughvib::Error if the record seen so far is shorter than one segment
  // (naming both lengths) or constant.
  WelchResult Result() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot Welch PSD of a record in memory.
WelchResult ComputeWelch(std::span<const double> x, double sample_rate_Hz,
                         const WelchOptions& options = {});

// Chi-square degrees of freedom for K segments of window w at step S (see ConfidenceDof).
double WelchDof(const std::vector<double>& w, std::size_t step, std::size_t segments,
                ConfidenceDof rule);

std::string ScalingName(PsdScaling s);

}  // namespace roughvib::signal
