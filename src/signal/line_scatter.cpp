#include "signal/internal/line_scatter.h"

#include <cmath>
#include <complex>
#include <numbers>

#include "common/errors.h"
#include "common/format.h"
#include "common/statistics.h"
#include "signal/internal/dtft.h"

namespace roughvib::signal::internal {

SegmentSpectra MakeSegmentSpectra(std::span<const double> x, double fs, std::size_t segments,
                                  WindowType window) {
  SegmentSpectra seg;
  seg.segments = segments;
  seg.length = x.size() / segments;
  AmplitudeSpectrumOptions o;
  o.window = window;
  o.detrend = Detrend::kConstant;  // each segment's own mean would leak into its lowest bins
  o.threads = 1;
  for (std::size_t s = 0; s < segments && seg.unusable.empty(); ++s) {
    try {
      seg.spectra.push_back(ComputeAmplitudeSpectrum(x.subspan(s * seg.length, seg.length), fs, o));
    } catch (const Error& e) {
      seg.unusable =
          "segment " + std::to_string(s + 1) + " of " + std::to_string(segments) + ": " + e.what();
    }
  }
  seg.window = MakeWindow(window, seg.length);
  for (double w : seg.window) seg.window_sum_sq += w * w;
  return seg;
}

namespace {

// Windowed DTFT of segment s at omega [rad/sample], phase referred to the record's sample 0 (so
// that a stationary tone has the same phase in every segment): times t = i + n0.
std::complex<double> SegmentDtft(std::span<const double> x, const SegmentSpectra& seg,
                                 std::size_t s, double omega) {
  const std::size_t n0 = s * seg.length;
  return Sums(x.subspan(n0, seg.length), seg.window, omega, -static_cast<double>(n0), false).y0;
}

}  // namespace

LineScatter MeasureLineScatter(std::span<const double> x, double fs, const SegmentSpectra& seg,
                               double f_Hz, double noise_variance, double search_bins) {
  LineScatter out;
  if (!seg.unusable.empty()) {
    out.why_not = seg.unusable;
    return out;
  }
  const std::size_t S = seg.segments, L = seg.length;
  const double seg_bin_Hz = fs / static_cast<double>(L);
  if (!(noise_variance > 0) || !std::isfinite(noise_variance)) {
    out.why_not = "no noise floor";
    return out;
  }
  if (f_Hz * static_cast<double>(L) / fs < 4.0) {
    out.why_not = "a segment holds fewer than 4 periods";
    return out;
  }
  if (f_Hz < 3 * seg_bin_Hz || f_Hz > 0.5 * fs - 3 * seg_bin_Hz) {
    out.why_not = "within 3 segment bins of 0 Hz or Nyquist";
    return out;
  }
  const double omega = 2.0 * std::numbers::pi * f_Hz / fs;
  std::vector<double> phase(S), weight(S), f_seg(S);
  for (std::size_t s = 0; s < S; ++s) {
    const std::complex<double> z = SegmentDtft(x, seg, s, omega);
    phase[s] = std::arg(z);
    // var(phi) = var(Z) / (2 |Z|^2), var(Z) = sigma^2 sum w^2 (white noise).
    weight[s] = 2.0 * std::norm(z) / (noise_variance * seg.window_sum_sq);
    if (s > 0) {  // unwrap
      while (phase[s] - phase[s - 1] > std::numbers::pi) phase[s] -= 2 * std::numbers::pi;
      while (phase[s] - phase[s - 1] < -std::numbers::pi) phase[s] += 2 * std::numbers::pi;
    }
    const AmplitudeSpectrum& sp = seg.spectra[s];
    const std::span<const double> a(sp.amplitude);
    const double kf = f_Hz / sp.df_Hz;
    const double half = search_bins * static_cast<double>(sp.nfft) / static_cast<double>(L);
    std::size_t best = 0;
    for (std::size_t k = static_cast<std::size_t>(std::max(1.0, std::ceil(kf - half)));
         k <= static_cast<std::size_t>(std::floor(kf + half)) && k + 1 < a.size(); ++k) {
      if (a[k] >= a[k - 1] && a[k] >= a[k + 1] && (best == 0 || a[k] > a[best])) best = k;
    }
    if (best == 0) {
      out.why_not = "no local maximum within " + FormatNumber(search_bins, 3) +
                    " segment bins of the line in segment " + std::to_string(s + 1) + " of " +
                    std::to_string(S);
      return out;
    }
    f_seg[s] =
        (static_cast<double>(best) + InterpolatePeakOffset(a, best, sp.window.type)) * sp.df_Hz;
  }
  out.measured = true;
  out.dof = static_cast<int>(S) - 2;
  std::vector<double> index(S);
  for (std::size_t s = 0; s < S; ++s) index[s] = static_cast<double>(s);
  out.coherence_chi2 = FitLine(index, phase, weight).rss;
  out.coherence_p = ChiSquareSurvival(out.coherence_chi2, out.dof);
  const LineFit trend = FitLine(index, f_seg);
  double s2 = 0;
  for (double f : f_seg) s2 += (f - trend.mean_y) * (f - trend.mean_y);
  out.scatter_sigma_Hz = std::sqrt(s2 / (static_cast<double>(S) - 1.0) / static_cast<double>(S));
  out.drift_Hz_per_s = trend.slope / (static_cast<double>(L) / fs);  // per segment -> per second
  return out;
}

}  // namespace roughvib::signal::internal
