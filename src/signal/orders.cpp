#include "signal/orders.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "common/errors.h"
#include "common/statistics.h"
#include "signal/internal/checks.h"
#include "signal/internal/leakage.h"

namespace roughvib::signal {
namespace {

double MedianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct CombFit {
  double f1 = 0.0, sigma = 0.0;
  std::vector<int> orders;
  std::size_t matched = 0;
  double fill = 0.0, amplitude = 0.0;
};

CombFit FitComb(const std::vector<SpectralPeak>& peaks, double f1, double tol) {
  CombFit fit;
  for (int pass = 0; pass < 3; ++pass) {
    fit.orders.assign(peaks.size(), 0);
    std::set<int> distinct;
    double num = 0.0, den = 0.0;
    fit.amplitude = 0.0;
    fit.matched = 0;
    for (std::size_t i = 0; i < peaks.size(); ++i) {
      const double r = peaks[i].frequency_Hz / f1;
      const int K = static_cast<int>(std::lround(r));
      if (K < 1 || std::abs(r - K) > tol || distinct.count(K)) continue;
      distinct.insert(K);
      fit.orders[i] = K;
      ++fit.matched;
      fit.amplitude += peaks[i].amplitude;
      const double s = peaks[i].frequency_sigma_Hz > 0 ? peaks[i].frequency_sigma_Hz : 1.0;
      num += K * peaks[i].frequency_Hz / (s * s);
      den += static_cast<double>(K) * K / (s * s);
    }
    if (fit.matched == 0) break;
    f1 = num / den;
    fit.sigma = 1.0 / std::sqrt(den);
    fit.fill = static_cast<double>(fit.matched) / static_cast<double>(*distinct.rbegin());
  }
  fit.f1 = f1;
  return fit;
}

// A peak of one spectrogram frame.
struct FramePeak {
  double f, amp;  // [Hz], frame amplitude
};

// A ridge being tracked, with the frame it was last seen in.
struct Track {
  Ridge r;
  std::size_t last_frame;
};

// The peaks of frame `a` within bins [k_lo, k_hi] that stand min_peak_to_noise_dB above the
// frame's noise floor (median bin power over ln 2), at the Gaussian-interpolated maximum,
// leakage rejected (options.reject_leakage), strongest first.
std::vector<FramePeak> FramePeaks(std::span<const double> a, std::size_t k_lo, std::size_t k_hi,
                                  double df, double bins_per_window_bin,
                                  const RidgeOptions& options) {
  const double ln2 = std::log(2.0);
  std::vector<double> pw;
  for (std::size_t k = k_lo; k <= k_hi; ++k) pw.push_back(a[k] * a[k]);
  const double noise = MedianOf(pw) / ln2;
  std::vector<FramePeak> pks;
  const std::vector<FoundPeak> fp = FindPeaks(a.subspan(k_lo - 1, k_hi - k_lo + 3));
  for (const FoundPeak& q : fp) {
    const std::size_t k = q.index + k_lo - 1;
    if (!(noise > 0) || 10 * std::log10(a[k] * a[k] / noise) < options.min_peak_to_noise_dB)
      continue;
    double off = 0.0;
    if (a[k - 1] > 0 && a[k + 1] > 0) {
      const double l = std::log(a[k - 1]), m = std::log(a[k]), r = std::log(a[k + 1]);
      const double den = l - 2 * m + r;
      if (den < 0) off = std::clamp(0.5 * (l - r) / den, -0.5, 0.5);
    }
    pks.push_back({(static_cast<double>(k) + off) * df, a[k]});
  }
  if (options.reject_leakage && pks.size() > 1) {
    std::vector<double> pos, am;
    for (const FramePeak& p : pks) {
      pos.push_back(p.f / df);
      am.push_back(p.amp);
    }
    const auto mask =
        internal::LeakageMask(pos, am, options.spectrogram.window, bins_per_window_bin);
    std::vector<FramePeak> kept;
    for (std::size_t j = 0; j < pks.size(); ++j)
      if (!mask[j]) kept.push_back(pks[j]);
    pks.swap(kept);
  }
  std::sort(pks.begin(), pks.end(),
            [](const FramePeak& p, const FramePeak& q) { return p.amp > q.amp; });
  return pks;
}

// Links the peaks of frame i (strongest first) to the open ridges: each to the nearest untaken
// ridge within max(max_step_relative f, 1.5 df) per frame since it was last seen, else a new
// ridge. Then moves the ridges that missed more than max_gap_frames frames to `closed`.
void LinkFrame(const std::vector<FramePeak>& pks, std::size_t i, double t_mid, double rpm,
               double df, const RidgeOptions& options, std::vector<Track>& open,
               std::vector<Track>& closed) {
  std::vector<char> taken(open.size(), 0);
  for (const FramePeak& p : pks) {
    std::optional<std::size_t> best;
    double best_d = 0.0;
    for (std::size_t j = 0; j < open.size(); ++j) {
      if (taken[j]) continue;
      const double gap = static_cast<double>(i - open[j].last_frame);
      const double lim = std::max(options.max_step_relative * p.f, 1.5 * df) * gap;
      const double d = std::abs(p.f - open[j].r.frequency_Hz.back());
      if (d <= lim && (!best || d < best_d)) {
        best = j;
        best_d = d;
      }
    }
    if (!best) {
      open.push_back({Ridge{}, i});
      taken.push_back(0);
      best = open.size() - 1;
    }
    Track& tr = open[*best];
    taken[*best] = 1;
    tr.last_frame = i;
    tr.r.time_s.push_back(t_mid);
    tr.r.frequency_Hz.push_back(p.f);
    tr.r.amplitude.push_back(p.amp);
    tr.r.rpm.push_back(rpm);
  }
  // Close ridges that missed too many frames.
  for (std::size_t j = open.size(); j-- > 0;) {
    if (i - open[j].last_frame > options.max_gap_frames) {
      closed.push_back(std::move(open[j]));
      open.erase(open.begin() + static_cast<std::ptrdiff_t>(j));
    }
  }
}

// Means, slope s = d ln f / d ln(speed) (least squares, with its standard error) and label of a
// ridge of n >= 1 frames: s ~ +1 "order-K" (K the median f / f_rot), s ~ 0 "structural", s ~ -1
// "roughness" (Eq. (40): f proportional to 1 / v_s); "unknown" over too small a speed range.
void ClassifyRidge(Ridge& r, const RidgeOptions& options) {
  const std::size_t n = r.frequency_Hz.size();
  std::vector<double> lx(n), ly(n);
  for (std::size_t k = 0; k < n; ++k) {
    lx[k] = std::log(r.rpm[k]);
    ly[k] = std::log(r.frequency_Hz[k]);
  }
  r.mean_frequency_Hz = std::accumulate(r.frequency_Hz.begin(), r.frequency_Hz.end(), 0.0) / n;
  r.mean_amplitude = std::accumulate(r.amplitude.begin(), r.amplitude.end(), 0.0) / n;
  const double span =
      *std::max_element(lx.begin(), lx.end()) - *std::min_element(lx.begin(), lx.end());
  const LineFit fit = FitLine(lx, ly);
  if (span < options.min_log_speed_span || !fit.ok) return;
  r.slope = fit.slope;
  r.slope_sigma = n > 2 ? std::sqrt(fit.rss / (n - 2) / fit.sxx) : 0.0;
  if (std::abs(r.slope - 1.0) <= options.slope_tolerance) {
    std::vector<double> ratio(n);
    for (std::size_t k = 0; k < n; ++k) ratio[k] = r.frequency_Hz[k] / (r.rpm[k] / 60.0);
    const double med = MedianOf(ratio);
    const int K = static_cast<int>(std::lround(med));
    // Frame-level frequencies are coarse (Gaussian interpolation on a short frame), so the
    // order test allows 5 times the steady-state tolerance.
    if (K >= 1 && std::abs(med - K) <= 5 * options.orders.tolerance_orders * std::max(1, K)) {
      r.label = "order-" + std::to_string(K);
      r.order = K;
    }
  } else if (std::abs(r.slope) <= options.slope_tolerance) {
    r.label = "structural";
  } else if (std::abs(r.slope + 1.0) <= options.slope_tolerance) {
    r.label = "roughness";
  }
}

}  // namespace

void OrderOptions::Validate() const {
  if (!(tolerance_orders > 0 && tolerance_orders < 0.5)) {
    throw ParameterError("tolerance_orders", tolerance_orders, "orders",
                         "0 < tolerance_orders < 0.5");
  }
  if (!(tolerance_sigmas >= 0))
    throw ParameterError("tolerance_sigmas", tolerance_sigmas, "", ">= 0");
  if (max_order < 1) throw ParameterError("max_order", max_order, "", ">= 1");
}

void LabelSpindleOrders(std::vector<SpectralPeak>& peaks, double spindle_rpm,
                        const OrderOptions& options) {
  options.Validate();
  if (!(std::isfinite(spindle_rpm) && spindle_rpm > 0)) {
    throw ParameterError("spindle_rpm", spindle_rpm, "rpm", "0 < spindle_rpm < inf");
  }
  const double f_rot = spindle_rpm / 60.0;
  for (SpectralPeak& p : peaks) {
    const int K = static_cast<int>(std::lround(p.frequency_Hz / f_rot));
    if (K < 1 || K > options.max_order) continue;
    const double tol =
        std::max(options.tolerance_orders * f_rot, options.tolerance_sigmas * p.frequency_sigma_Hz);
    if (std::abs(p.frequency_Hz - K * f_rot) <= tol) {
      p.label = "order-" + std::to_string(K);
      p.order = K;
    }
  }
}

HarmonicComb DetectHarmonicComb(const std::vector<SpectralPeak>& peaks,
                                const CombOptions& options) {
  HarmonicComb comb;
  comb.orders.assign(peaks.size(), 0);
  if (peaks.size() < options.min_harmonics) {
    comb.message = "fewer peaks (" + std::to_string(peaks.size()) +
                   ") than min_harmonics = " + std::to_string(options.min_harmonics);
    return comb;
  }
  // Candidates from the 12 largest peaks: f_i / K (K = 1..6) and |f_i - f_j|.
  std::vector<std::size_t> idx(peaks.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(),
            [&](std::size_t a, std::size_t b) { return peaks[a].amplitude > peaks[b].amplitude; });
  if (idx.size() > 12) idx.resize(12);
  std::vector<double> cand;
  for (std::size_t a : idx) {
    for (int K = 1; K <= 6; ++K) cand.push_back(peaks[a].frequency_Hz / K);
    for (std::size_t b : idx) {
      if (peaks[b].frequency_Hz > peaks[a].frequency_Hz)
        cand.push_back(peaks[b].frequency_Hz - peaks[a].frequency_Hz);
    }
  }
  CombFit best;
  bool have = false;
  for (double f1 : cand) {
    if (f1 < options.min_fundamental_Hz ||
        (options.max_fundamental_Hz && f1 > *options.max_fundamental_Hz))
      continue;
    const CombFit fit = FitComb(peaks, f1, options.tolerance_orders);
    if (fit.matched < options.min_harmonics || fit.fill < options.min_fill) continue;
    const bool better =
        !have || fit.matched > best.matched ||
        (fit.matched == best.matched && fit.f1 > best.f1 * (1 + 1e-6)) ||
        (fit.matched == best.matched && std::abs(fit.f1 - best.f1) <= best.f1 * 1e-6 &&
         fit.amplitude > best.amplitude);
    if (better) {
      best = fit;
      have = true;
    }
  }
  if (!have) {
    comb.message =
        "no harmonic comb with >= " + std::to_string(options.min_harmonics) + " harmonics";
    return comb;
  }
  comb.found = true;
  comb.fundamental_Hz = best.f1;
  comb.fundamental_sigma_Hz = best.sigma;
  comb.orders = best.orders;
  comb.matched = best.matched;
  return comb;
}

void LabelComb(std::vector<SpectralPeak>& peaks, const HarmonicComb& comb) {
  if (!comb.found) return;
  for (std::size_t i = 0; i < peaks.size() && i < comb.orders.size(); ++i) {
    if (comb.orders[i] > 0) {
      peaks[i].label = "order-" + std::to_string(comb.orders[i]);
      peaks[i].order = comb.orders[i];
    }
  }
}

std::optional<std::size_t> MainRoughnessPeak(const std::vector<SpectralPeak>& peaks,
                                             const Band& band) {
  for (const char* wanted : {"roughness", "unknown"}) {
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < peaks.size(); ++i) {
      if (peaks[i].label != wanted || !band.Contains(peaks[i].frequency_Hz)) continue;
      if (!best || peaks[i].amplitude > peaks[*best].amplitude) best = i;
    }
    if (best) return best;
  }
  return std::nullopt;
}

void SpeedProfile::Validate() const {
  if (rpm.empty()) throw Error("speed profile is empty (0 samples)");
  if (!(dt_s > 0 && std::isfinite(dt_s)))
    throw ParameterError("speed dt_s", dt_s, "s", "0 < dt_s < inf");
  for (std::size_t i = 0; i < rpm.size(); ++i) {
    if (!(std::isfinite(rpm[i]) && rpm[i] > 0)) {
      throw Error("speed profile: sample " + std::to_string(i) + " = " + std::to_string(rpm[i]) +
                  " rpm; expected a finite speed > 0");
    }
  }
}

double SpeedProfile::MeanOver(double t_a, double t_b) const {
  auto at = [&](double t) {
    const double u = (t - t0_s) / dt_s;
    if (u <= 0) return rpm.front();
    const std::size_t i = static_cast<std::size_t>(u);
    if (i + 1 >= rpm.size()) return rpm.back();
    const double fr = u - static_cast<double>(i);
    return rpm[i] * (1 - fr) + rpm[i + 1] * fr;
  };
  // Trapezoid on 17 points: plenty for a speed that changes slowly within a frame.
  double s = 0.0;
  constexpr int kN = 16;
  for (int j = 0; j <= kN; ++j) {
    const double wgt = (j == 0 || j == kN) ? 0.5 : 1.0;
    s += wgt * at(t_a + (t_b - t_a) * j / kN);
  }
  return s / kN;
}

void RidgeOptions::Validate() const {
  spectrogram.Validate();
  orders.Validate();
  if (!(max_step_relative > 0))
    throw ParameterError("max_step_relative", max_step_relative, "", "> 0");
  if (min_frames < 3)
    throw ParameterError("min_frames", static_cast<double>(min_frames), "frames", ">= 3");
  if (!(slope_tolerance > 0 && slope_tolerance < 0.5)) {
    throw ParameterError("slope_tolerance", slope_tolerance, "", "0 < slope_tolerance < 0.5");
  }
}

RunUpResult TrackRunUpRidges(std::span<const double> x, double sample_rate_Hz, double t0_s,
                             const SpeedProfile& speed, const RidgeOptions& options) {
  options.Validate();
  speed.Validate();
  internal::CheckSampleRate(sample_rate_Hz);
  options.band.Validate(0.5 * sample_rate_Hz);
  const double t_end = t0_s + static_cast<double>(x.size()) / sample_rate_Hz;
  const double s_end = speed.t0_s + static_cast<double>(speed.rpm.size() - 1) * speed.dt_s;
  const double slack = std::max(speed.dt_s, 1.0 / sample_rate_Hz);
  if (speed.t0_s > t0_s + slack || s_end < t_end - 2 * slack) {
    throw Error("speed profile covers " + std::to_string(speed.t0_s) + ".." +
                std::to_string(s_end) + " s but the record spans " + std::to_string(t0_s) + ".." +
                std::to_string(t_end) + " s");
  }
  const Spectrogram sg = ComputeSpectrogram(x, sample_rate_Hz, options.spectrogram, t0_s);
  RunUpResult res;
  res.frames = sg.frames();
  res.frame_length_s = static_cast<double>(sg.segment_length) / sample_rate_Hz;
  const double df = sample_rate_Hz / static_cast<double>(sg.nfft);
  const std::size_t nb = sg.bins();
  std::size_t k_lo = 1, k_hi = nb - 2;
  if (options.band.lo_Hz)
    k_lo = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(*options.band.lo_Hz / df)));
  if (options.band.hi_Hz)
    k_hi = std::min(nb - 2, static_cast<std::size_t>(std::floor(*options.band.hi_Hz / df)));
  if (k_hi < k_lo + 2) {
    res.message = "band holds fewer than 3 spectrogram bins (df = " + std::to_string(df) + " Hz)";
    return res;
  }
  const double bins_per_window_bin =
      static_cast<double>(sg.nfft) / static_cast<double>(sg.segment_length);
  std::vector<Track> open, closed;
  for (std::size_t i = 0; i < sg.frames(); ++i) {
    const std::vector<FramePeak> pks =
        FramePeaks(sg.frame(i), k_lo, k_hi, df, bins_per_window_bin, options);
    const double t_mid = sg.time_s[i];
    const double rpm =
        speed.MeanOver(t_mid - 0.5 * res.frame_length_s, t_mid + 0.5 * res.frame_length_s);
    LinkFrame(pks, i, t_mid, rpm, df, options, open, closed);
  }
  for (Track& t : open) closed.push_back(std::move(t));
  for (Track& t : closed) {
    if (t.r.frequency_Hz.size() < options.min_frames) continue;
    ClassifyRidge(t.r, options);
    res.ridges.push_back(std::move(t.r));
  }
  std::sort(res.ridges.begin(), res.ridges.end(),
            [](const Ridge& a, const Ridge& b) { return a.mean_amplitude > b.mean_amplitude; });
  if (res.ridges.empty())
    res.message = "no ridge of >= " + std::to_string(options.min_frames) + " frames";
  return res;
}

}  // namespace roughvib::signal
