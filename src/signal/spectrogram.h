// Short-time amplitude spectra (spectrogram): the record cut into overlapping windowed frames,
// each scaled like ComputeAmplitudeSpectrum so a steady sinusoid of amplitude A reads A.
#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "signal/spectrum.h"
#include "signal/window.h"

namespace roughvib::signal {

struct SpectrogramOptions {
  std::size_t segment_length = 1024;   // samples per frame, >= 4
  std::optional<std::size_t> overlap;  // default 3/4 of segment_length (smooth ridges)
  WindowType window = WindowType::kHann;
  Detrend detrend = Detrend::kConstant;
  std::optional<std::size_t> nfft;  // >= segment_length; absent: segment_length
  SpectrumQuantity quantity = SpectrumQuantity::kAsRecorded;
  std::size_t overlap_samples() const { return overlap.value_or(3 * segment_length / 4); }
  void Validate() const;  // throws roughvib::Error naming the field
};

struct Spectrogram {
  std::vector<double> time_s;        // frame centres: t0_s + (start + L/2) / fs (as scipy)
  std::vector<double> frequency_Hz;  // k fs / nfft
  std::vector<double> amplitude;     // frames x bins, row-major: amplitude[i * bins() + k]
  std::size_t segment_length = 0, overlap = 0, nfft = 0;
  double sample_rate_Hz = 0.0;
  WindowProperties window;
  std::size_t frames() const { return time_s.size(); }
  std::size_t bins() const { return frequency_Hz.size(); }
  std::span<const double> frame(std::size_t i) const {
    return std::span<const double>(amplitude).subspan(i * bins(), bins());
  }
  double at(std::size_t i, std::size_t k) const { return amplitude[i * bins() + k]; }
};

// Throws roughvib::Error for a record shorter than one frame (naming both lengths), NaN/Inf
// samples, a constant record, a non-positive rate.
Spectrogram ComputeSpectrogram(std::span<const double> x, double sample_rate_Hz,
                               const SpectrogramOptions& options = {}, double t0_s = 0.0);

}  // namespace roughvib::signal
