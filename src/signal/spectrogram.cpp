#include "signal/spectrogram.h"

#include <cmath>
#include <complex>
#include <numbers>

#include "common/errors.h"
#include "signal/fft_plan.h"
#include "signal/internal/checks.h"

namespace roughvib::signal {

void SpectrogramOptions::Validate() const {
  if (segment_length < 4) {
    throw ParameterError("segment_length", static_cast<double>(segment_length), "samples", ">= 4");
  }
  if (overlap_samples() >= segment_length) {
    throw Error("overlap = " + std::to_string(overlap_samples()) +
                " samples must be smaller than segment_length = " + std::to_string(segment_length));
  }
  if (nfft && *nfft < segment_length) {
    throw Error("nfft = " + std::to_string(*nfft) +
                " is shorter than segment_length = " + std::to_string(segment_length));
  }
}

Spectrogram ComputeSpectrogram(std::span<const double> x, double sample_rate_Hz,
                               const SpectrogramOptions& options, double t0_s) {
  options.Validate();
  internal::CheckSampleRate(sample_rate_Hz);
  const std::size_t L = options.segment_length;
  if (x.size() < L) {
    throw Error("segment_length = " + std::to_string(L) + " samples is longer than the record (" +
                std::to_string(x.size()) + " samples); expected segment_length <= record length");
  }
  internal::CheckRecord(x, L, "record");
  Spectrogram s;
  s.segment_length = L;
  s.overlap = options.overlap_samples();
  s.nfft = options.nfft.value_or(L);
  s.sample_rate_Hz = sample_rate_Hz;
  const std::size_t step = L - s.overlap, nb = s.nfft / 2 + 1;
  const std::vector<double> w = MakeWindow(options.window, L);
  s.window = ComputeWindowProperties(options.window, w);
  const std::size_t frames = (x.size() - L) / step + 1;
  s.frequency_Hz.resize(nb);
  const double df = sample_rate_Hz / static_cast<double>(s.nfft);
  for (std::size_t k = 0; k < nb; ++k) s.frequency_Hz[k] = static_cast<double>(k) * df;
  s.time_s.resize(frames);
  s.amplitude.resize(frames * nb);
  auto plan =
      FftPlanCache::Instance().Get(s.nfft, FftPlacement::kOutOfPlace, 1, FftRigor::kMeasure);
  AlignedBuffer<double> in(s.nfft);
  AlignedBuffer<std::complex<double>> out(nb);
  for (std::size_t k = 0; k < s.nfft; ++k) in[k] = 0.0;
  const double scale = 2.0 / s.window.sum;
  const double two_pi = 2.0 * std::numbers::pi;
  for (std::size_t i = 0; i < frames; ++i) {
    const std::size_t start = i * step;
    for (std::size_t k = 0; k < L; ++k) in[k] = x[start + k];
    RemoveTrend(std::span<double>(in.data(), L), options.detrend);
    for (std::size_t k = 0; k < L; ++k) in[k] *= w[k];
    plan->Execute(in.data(), out.data());
    s.time_s[i] =
        t0_s + (static_cast<double>(start) + 0.5 * static_cast<double>(L)) / sample_rate_Hz;
    for (std::size_t k = 0; k < nb; ++k) {
      const bool single = k == 0 || (s.nfft % 2 == 0 && k == s.nfft / 2);
      double a = std::abs(out[k]) * (single ? 0.5 * scale : scale);
      if (options.quantity == SpectrumQuantity::kVelocityFromDisplacement)
        a *= two_pi * s.frequency_Hz[k];
      s.amplitude[i * nb + k] = a;
    }
  }
  return s;
}

}  // namespace roughvib::signal
