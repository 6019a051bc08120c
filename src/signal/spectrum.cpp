#include "signal/spectrum.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "common/errors.h"
#include "common/parallel.h"
#include "signal/fft_plan.h"
#include "signal/internal/checks.h"

namespace roughvib::signal {

void RemoveTrend(std::span<double> x, Detrend detrend) {
  const std::size_t n = x.size();
  if (detrend == Detrend::kNone || n == 0) return;
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  if (detrend == Detrend::kConstant || n < 2) {
    for (double& v : x) v -= mean;
    return;
  }
  // Least squares line through (k, x_k): slope = sum (k - kbar)(x_k - xbar) / sum (k - kbar)^2.
  const double kbar = 0.5 * static_cast<double>(n - 1);
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double dk = static_cast<double>(k) - kbar;
    sxy += dk * (x[k] - mean);
    sxx += dk * dk;
  }
  const double slope = sxy / sxx;
  for (std::size_t k = 0; k < n; ++k) x[k] -= mean + slope * (static_cast<double>(k) - kbar);
}

std::string DetrendName(Detrend d) {
  switch (d) {
    case Detrend::kNone:
      return "none";
    case Detrend::kConstant:
      return "constant";
    case Detrend::kLinear:
      return "linear";
  }
  return "none";
}

Detrend ParseDetrend(const std::string& name) {
  if (name == "none") return Detrend::kNone;
  if (name == "constant" || name == "mean") return Detrend::kConstant;
  if (name == "linear") return Detrend::kLinear;
  throw Error("detrend = \"" + name + "\" is not known; expected none, constant or linear");
}

void AmplitudeSpectrumOptions::Validate() const {
  if (threads && *threads < 1)
    throw ParameterError("threads", *threads, "", ">= 1 (absent: all cores)");
}

namespace {

int SpectrumThreads(std::size_t n, const AmplitudeSpectrumOptions& options) {
  return n >= options.threaded_min_samples ? ThreadCount(options.threads) : 1;
}

}  // namespace

void PrepareAmplitudeSpectrum(std::size_t n, const AmplitudeSpectrumOptions& options) {
  options.Validate();
  FftPlanCache::Instance().Get(std::max(n, options.nfft.value_or(n)), FftPlacement::kInPlace,
                               SpectrumThreads(n, options));
  (void)ComputeWindowProperties(options.window, n);  // remembered per (window, n)
}

AmplitudeSpectrum ComputeAmplitudeSpectrum(std::span<const double> x, double sample_rate_Hz,
                                           const AmplitudeSpectrumOptions& options) {
  options.Validate();
  internal::CheckSampleRate(sample_rate_Hz);
  internal::CheckRecord(x, 4, "record");
  const std::size_t n = x.size();
  const std::size_t nfft = options.nfft.value_or(n);
  if (nfft < n) {
    throw Error("nfft = " + std::to_string(nfft) + " is shorter than the record (" +
                std::to_string(n) + " samples); expected nfft >= the record length (or no nfft)");
  }
  AmplitudeSpectrum r;
  r.window = ComputeWindowProperties(options.window, n);
  r.sample_rate_Hz = sample_rate_Hz;
  r.samples = n;
  r.nfft = nfft;
  r.df_Hz = sample_rate_Hz / static_cast<double>(nfft);
  r.enbw_Hz = r.window.enbw_bins * sample_rate_Hz / static_cast<double>(n);
  r.quantity = options.quantity;

  const int threads = SpectrumThreads(n, options);
  auto plan = FftPlanCache::Instance().Get(nfft, FftPlacement::kInPlace, threads);
  const std::size_t nbins = nfft / 2 + 1;
  AlignedBuffer<double> buf(2 * nbins);

  // Trend: mean (and least-squares slope about the centre) from per-block partial sums.
  double mean = 0.0, slope = 0.0;
  const double kbar = 0.5 * static_cast<double>(n - 1);
  if (options.detrend != Detrend::kNone) {
    std::vector<double> s0(threads, 0.0), s1(threads, 0.0);
    ParallelBlocks(n, threads, [&](std::size_t b, std::size_t e, int t) {
      double a0 = 0.0, a1 = 0.0;
      for (std::size_t k = b; k < e; ++k) {
        a0 += x[k];
        a1 += (static_cast<double>(k) - kbar) * x[k];
      }
      s0[t] = a0;
      s1[t] = a1;
    });
    for (int t = 0; t < threads; ++t) mean += s0[t];
    mean /= static_cast<double>(n);
    if (options.detrend == Detrend::kLinear) {
      double sxy = 0.0;
      for (int t = 0; t < threads; ++t) sxy += s1[t];
      const double N = static_cast<double>(n);
      slope = sxy / (N * (N * N - 1.0) / 12.0);  // sum (k - kbar)^2 = N (N^2 - 1) / 12
    }
  }
  // One fused pass: detrend, window (WindowSamples, a chunk at a time: no N-sample window
  // array), zero pad.
  const WindowType wt = options.window;
  ParallelBlocks(2 * nbins, threads, [&](std::size_t b, std::size_t e, int) {
    constexpr std::size_t kChunk = 4096;
    double wk[kChunk];
    for (std::size_t c0 = b; c0 < e; c0 += kChunk) {
      const std::size_t c1 = std::min(e, c0 + kChunk), w1 = std::min(c1, n);
      if (c0 < w1) WindowSamples(wt, n, c0, w1, wk);
      for (std::size_t k = c0; k < c1; ++k) {
        buf[k] = k < n ? (x[k] - mean - slope * (static_cast<double>(k) - kbar)) * wk[k - c0] : 0.0;
      }
    }
  });
  plan->ExecuteInPlace(buf.data());
  const auto* X = reinterpret_cast<const std::complex<double>*>(buf.data());

  r.amplitude.resize(nbins);
  r.frequency_Hz.resize(nbins);
  const double scale = 2.0 / r.window.sum;
  const double two_pi = 2.0 * std::numbers::pi;
  const bool velocity = options.quantity == SpectrumQuantity::kVelocityFromDisplacement;
  ParallelBlocks(nbins, threads, [&](std::size_t b, std::size_t e, int) {
    for (std::size_t k = b; k < e; ++k) {
      const bool single = k == 0 || (nfft % 2 == 0 && k == nfft / 2);
      // sqrt(re^2 + im^2): hypot's overflow guard is not needed for finite samples and is 5x
      // slower.
      double a = std::sqrt(std::norm(X[k])) * (single ? 0.5 * scale : scale);
      const double f = static_cast<double>(k) * r.df_Hz;
      if (velocity) a *= two_pi * f;
      r.amplitude[k] = a;
      r.frequency_Hz[k] = f;
    }
  });
  return r;
}

}  // namespace roughvib::signal
