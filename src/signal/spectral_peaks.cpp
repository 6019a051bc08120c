#include "signal/spectral_peaks.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "common/errors.h"
#include "common/format.h"
#include "signal/internal/checks.h"
#include "signal/internal/dtft.h"
#include "signal/internal/leakage.h"
#include "signal/internal/line_scatter.h"

namespace roughvib::signal {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

using internal::DtftSums;
using internal::Sums;

int WindowTerms(WindowType w) {
  switch (w) {
    case WindowType::kRectangular:
      return 1;
    case WindowType::kHann:
    case WindowType::kHamming:
      return 2;
    case WindowType::kBlackmanHarris:
      return 4;
    case WindowType::kFlatTop:
      return 5;
  }
  return 2;
}

// -3 dB full width in bins around bin k: where the amplitude falls below peak / sqrt(2), with
// linear interpolation between bins.
double Width3dB(std::span<const double> amp, std::size_t k, double peak) {
  const double level = peak / std::sqrt(2.0);
  const std::size_t nb = amp.size();
  std::size_t l = k;
  while (l > 0 && amp[l] > level) --l;
  double left = static_cast<double>(l);
  if (amp[l] <= level && l < k) left += (level - amp[l]) / (amp[l + 1] - amp[l]);
  std::size_t r = k;
  while (r + 1 < nb && amp[r] > level) ++r;
  double right = static_cast<double>(r);
  if (amp[r] <= level && r > k) right -= (level - amp[r]) / (amp[r - 1] - amp[r]);
  return right - left;
}

double Median(std::vector<double>& v) {  // reorders v
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
  }
  return m;
}

// Dirichlet-kernel sums over the centred times t = i - c, i = 0..n-1, c = (n - 1) / 2:
// D = sum cos(theta t) = sin(n theta / 2) / sin(theta / 2), D1 = dD/dtheta, D2 = d2D/dtheta2, in
// closed form (O(1), not a pass over the record). Precondition: sin(theta / 2) away from 0, i.e.
// theta not within a few bins of a multiple of 2 pi (callers reject those: cc, ss < n / 8).
struct Kernel {
  double d0 = 0, d1 = 0, d2 = 0;
};
Kernel KernelSums(std::size_t n, double theta) {
  // D = S / V with S = sin(a theta), V = sin(theta / 2), a = n / 2.
  const double a = 0.5 * static_cast<double>(n);
  const double S = std::sin(a * theta), S1 = a * std::cos(a * theta), S2 = -a * a * S;
  const double V = std::sin(0.5 * theta), V1 = 0.5 * std::cos(0.5 * theta), V2 = -0.25 * V;
  Kernel k;
  k.d0 = S / V;
  k.d1 = (S1 * V - S * V1) / (V * V);
  k.d2 = (S2 * V - S * V2) / (V * V) - 2.0 * V1 * (S1 * V - S * V1) / (V * V * V);
  return k;
}

// Exact maximum likelihood for one real sinusoid a cos(w t) + b sin(w t) in white noise: maximise
// the energy of the least-squares fit Q(w) = C^2 / cc + S^2 / ss, C = sum x cos(w t),
// S = sum x sin(w t), cc = sum cos^2 = N/2 + D(2w)/2, ss = N/2 - D(2w)/2 (sum cos sin = 0 for
// centred t). Unlike the periodogram it accounts for the negative-frequency image, whose
// leakage otherwise moves the estimate by up to 2e-4 bin (N = 4096, rectangular window):
// comparable to the Cramer-Rao bound at 30 dB. Newton from `omega`, kept within 0.5 bin.
std::optional<double> RefineRealSinusoidMl(std::span<const double> x, double omega) {
  const std::size_t n = x.size();
  const double N = static_cast<double>(n), c = 0.5 * (N - 1.0);
  const double bin = 2.0 * std::numbers::pi / N;
  const double omega0 = omega;
  for (int it = 0; it < 20; ++it) {
    const DtftSums s = Sums(x, {}, omega, c, true);
    const double C = s.y0.real(), S = -s.y0.imag();
    const double Cp = s.y1.imag(), Sp = s.y1.real();  // C' = -sum t x sin, S' = sum t x cos
    const double Cpp = -s.y2.real(),
                 Spp = s.y2.imag();  // C'' = -sum t^2 x cos, S'' = -sum t^2 x sin
    const Kernel k = KernelSums(n, 2.0 * omega);
    const double cc = 0.5 * (N + k.d0), ss = 0.5 * (N - k.d0);
    if (cc < N / 8 || ss < N / 8) return std::nullopt;  // too close to 0 or Nyquist
    const double ccp = k.d1, ccpp = 2.0 * k.d2, ssp = -k.d1, sspp = -2.0 * k.d2;
    auto part = [](double F, double Fp, double Fpp, double g, double gp, double gpp, double& d1,
                   double& d2) {
      d1 += 2 * F * Fp / g - F * F * gp / (g * g);
      d2 += 2 * (Fp * Fp + F * Fpp) / g - 4 * F * Fp * gp / (g * g) - F * F * gpp / (g * g) +
            2 * F * F * gp * gp / (g * g * g);
    };
    double q1 = 0, q2 = 0;
    part(C, Cp, Cpp, cc, ccp, ccpp, q1, q2);
    part(S, Sp, Spp, ss, ssp, sspp, q1, q2);
    double step = q2 < 0 ? -q1 / q2 : (q1 > 0 ? 0.05 : -0.05) * bin;
    step = std::clamp(step, -0.1 * bin, 0.1 * bin);
    omega += step;
    if (std::abs(omega - omega0) > 0.5 * bin) return std::nullopt;
    if (std::abs(step) < 1e-10 * bin) return omega;
  }
  return std::nullopt;
}

// The bins of an amplitude spectrum, with what the stages of FindSpectralPeaks share.
struct PeakContext {
  const SpectralPeakOptions& options;
  double sample_rate_Hz;
  const AmplitudeSpectrum& sp;
  std::span<const double> amp;  // sp.amplitude
  std::size_t nb;               // bins
  double df;                    // bin width [Hz]
  double bins_per_sample;       // nfft / samples (zero padding)
  double N;                     // samples
};

// A local maximum that passed the noise-floor test.
struct Candidate {
  FoundPeak fp;
  std::size_t bin;
  double noise_power;  // mean A_k^2 of the noise around the peak
  double snr_dB;       // 10 log10(A_k^2 / noise_power): SpectralPeak::snr_dB
};

// The white-noise variance per sample under a candidate: mean A_k^2 = 4 sigma^2 ENBW_bins / N
// (one-sided amplitude scaling) -> sigma^2.
double NoiseVariance(const PeakContext& pc, const Candidate& cd) {
  return cd.noise_power * pc.N / (4.0 * pc.sp.window.enbw_bins);
}

// The local maxima `found` (indices from bin k_lo) that stand min_peak_to_noise_dB above the
// local noise floor, the median bin power around the peak (its own lobe excluded) over ln 2.
// Peaks within the main-lobe half width of 0 Hz or Nyquist are dropped.
std::vector<Candidate> ScreenByNoise(const PeakContext& pc, const std::vector<FoundPeak>& found,
                                     std::size_t k_lo) {
  const SpectralPeakOptions& options = pc.options;
  const std::span<const double> amp = pc.amp;
  const std::size_t nb = pc.nb;
  const std::size_t lobe =
      static_cast<std::size_t>(std::ceil(pc.sp.window.mainlobe_3dB_bins * pc.bins_per_sample)) +
      2 * static_cast<std::size_t>(std::ceil(pc.bins_per_sample)) + 4;
  const std::size_t half = std::max<std::size_t>(options.noise_half_width_bins, 4 * lobe);
  const double ln2 = std::log(2.0);
  // Main-lobe half width of a K-term cosine window: K bins (rectangular 1, Hann 2, flat-top 5).
  const std::size_t edge = static_cast<std::size_t>(
      std::ceil(static_cast<double>(WindowTerms(options.spectrum.window)) * pc.bins_per_sample));
  std::vector<Candidate> cands;
  std::vector<double> pw;
  for (const FoundPeak& fp : found) {
    const std::size_t k = fp.index + k_lo;
    if (k < edge || k + edge >= nb) continue;  // inside the main lobe of 0 Hz or Nyquist
    // Broad peaks (resonances wider than the window's lobe) need a wider neighbourhood.
    const std::size_t excl = std::max(lobe, static_cast<std::size_t>(std::ceil(2.0 * fp.width)));
    const std::size_t h = std::max(half, 2 * excl);
    const std::size_t a = k > h ? k - h : 1, b = std::min(nb - 1, k + h);
    // Most local maxima are noise: when more than half the neighbourhood lies above the power at
    // which the peak would just pass, the median does too and the peak fails; counting is cheaper
    // than the median (the same decision, exactly).
    const double pass_limit =
        amp[k] * amp[k] * ln2 / std::pow(10.0, options.min_peak_to_noise_dB / 10.0);
    // The neighbourhood less the peak's lobe: bins [a, l_end) and [r_begin, b].
    const std::size_t l_end = k > excl ? std::max(a, k - excl) : a,
                      r_begin = std::max(k + excl + 1, a);
    std::size_t above = 0;
    for (std::size_t j = a; j < l_end; ++j) above += amp[j] * amp[j] > pass_limit;
    for (std::size_t j = r_begin; j <= b; ++j) above += amp[j] * amp[j] > pass_limit;
    const std::size_t total = (l_end - a) + (r_begin <= b ? b - r_begin + 1 : 0);
    if (2 * above > total + 1) continue;
    pw.clear();
    for (std::size_t j = a; j < l_end; ++j) pw.push_back(amp[j] * amp[j]);
    for (std::size_t j = r_begin; j <= b; ++j) pw.push_back(amp[j] * amp[j]);
    const double noise_power = Median(pw) / ln2;
    if (!(noise_power > 0)) continue;
    const double ratio_dB = 10.0 * std::log10(amp[k] * amp[k] / noise_power);
    if (ratio_dB < options.min_peak_to_noise_dB) continue;
    cands.push_back({fp, k, noise_power, ratio_dB});
  }
  return cands;
}

// Drops the candidates that a larger one's window sidelobes explain (internal::LeakageMask), the
// 0 Hz and Nyquist bins counting as leaking peaks too.
void RejectLeakage(const PeakContext& pc, std::vector<Candidate>& cands) {
  const std::span<const double> amp = pc.amp;
  std::vector<double> pos, a;
  for (const Candidate& c : cands) {
    pos.push_back(static_cast<double>(c.bin) +
                  internal::InterpolatePeakOffset(amp, c.bin, pc.options.spectrum.window));
    a.push_back(amp[c.bin]);
  }
  // 0 Hz and Nyquist leak too (e.g. the window-weighted mean left after detrending); their
  // bins carry half the one-sided scale, hence the factor 2.
  pos.push_back(0.0);
  a.push_back(2.0 * amp[0]);
  pos.push_back(static_cast<double>(pc.nb - 1));
  a.push_back(2.0 * amp[pc.nb - 1]);
  const auto mask = internal::LeakageMask(pos, a, pc.options.spectrum.window, pc.bins_per_sample,
                                          pc.options.leakage_margin_dB);
  std::vector<Candidate> kept;
  for (std::size_t i = 0; i < cands.size(); ++i)
    if (!mask[i]) kept.push_back(cands[i]);
  cands.swap(kept);
}

// Keeps `max_peaks` candidates taken alternately from two rankings, the largest prominence and
// the highest SNR over the local floor (a candidate's rank is the better of its two; ties: the
// higher SNR), so that both the strongest lines and the most significant ones are reported: a
// 40 dB line at 30 Hz beside lines 100x stronger at kHz, judged against its own floor. Then,
// for each frequency in keep_near_Hz, the best-ranked candidate whose bin is within
// keep_tolerance_Hz plus one bin of it. In bin order.
void KeepBest(const PeakContext& pc, std::vector<Candidate>& cands) {
  const SpectralPeakOptions& o = pc.options;
  if (cands.size() <= o.max_peaks) return;
  const std::size_t P = cands.size();
  std::vector<std::size_t> by_prom(P), by_snr(P), rank(P, P);
  for (std::size_t i = 0; i < P; ++i) by_prom[i] = by_snr[i] = i;
  std::stable_sort(by_prom.begin(), by_prom.end(), [&](std::size_t a, std::size_t b) {
    return cands[a].fp.prominence > cands[b].fp.prominence;
  });
  std::stable_sort(by_snr.begin(), by_snr.end(),
                   [&](std::size_t a, std::size_t b) { return cands[a].snr_dB > cands[b].snr_dB; });
  for (std::size_t r = 0; r < P; ++r) {
    rank[by_prom[r]] = std::min(rank[by_prom[r]], r);
    rank[by_snr[r]] = std::min(rank[by_snr[r]], r);
  }
  std::vector<std::size_t> order(P);
  for (std::size_t i = 0; i < P; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (rank[a] != rank[b]) return rank[a] < rank[b];
    return cands[a].snr_dB > cands[b].snr_dB;
  });
  std::vector<Candidate> sorted;
  for (std::size_t i : order) sorted.push_back(cands[i]);
  cands.swap(sorted);
  std::vector<char> keep(cands.size(), 0);
  for (std::size_t i = 0; i < o.max_peaks; ++i) keep[i] = 1;
  for (const double f : o.keep_near_Hz) {
    for (std::size_t i = 0; i < cands.size(); ++i) {  // the first match is the best ranked
      if (std::abs(static_cast<double>(cands[i].bin) * pc.df - f) <= o.keep_tolerance_Hz + pc.df) {
        keep[i] = 1;
        break;
      }
    }
  }
  std::vector<Candidate> kept;
  for (std::size_t i = 0; i < cands.size(); ++i)
    if (keep[i]) kept.push_back(cands[i]);
  std::stable_sort(kept.begin(), kept.end(),
                   [](const Candidate& p, const Candidate& q) { return p.bin < q.bin; });
  cands.swap(kept);
}

// The frequency of each candidate and the estimator that gave it.
struct Estimates {
  std::vector<double> freq;  // [Hz]
  std::vector<FrequencyEstimator> used_by;
  std::vector<char> tone;         // tone-like (narrow) peak
  std::vector<double> magnitude;  // |windowed DTFT| at freq when Newton gave it, else 0
};

// Phase 1 (estimator steps 1-3 of spectral_peaks.h): the bin, its three-point interpolation
// and, for tone-like peaks, the windowed-DTFT maximum of the detrended record xd (window w).
Estimates FirstEstimates(const PeakContext& pc, const std::vector<Candidate>& cands,
                         const std::vector<double>& xd, const std::vector<double>& w) {
  const SpectralPeakOptions& options = pc.options;
  const std::span<const double> amp = pc.amp;
  const std::size_t P = cands.size();
  const double window_width_bins = pc.sp.window.mainlobe_3dB_bins * pc.bins_per_sample;
  Estimates est{std::vector<double>(P),
                std::vector<FrequencyEstimator>(P, FrequencyEstimator::kBin),
                std::vector<char>(P, 0), std::vector<double>(P, 0.0)};
  const bool refine = options.estimator == FrequencyEstimator::kMaximumLikelihood ||
                      options.estimator == FrequencyEstimator::kWindowedDtft;
  for (std::size_t i = 0; i < P; ++i) {
    const std::size_t k = cands[i].bin;
    est.freq[i] = static_cast<double>(k) * pc.df;
    if (options.estimator != FrequencyEstimator::kBin && k > 0 && k + 1 < pc.nb) {
      est.freq[i] += internal::InterpolatePeakOffset(amp, k, options.spectrum.window) * pc.df;
      est.used_by[i] = FrequencyEstimator::kInterpolated;
    }
    // The tone estimators model sinusoids: broad peaks (resonances, bin -3 dB width above 1.5
    // times the window's own) keep the interpolated maximum.
    est.tone[i] = Width3dB(amp, k, amp[k]) <= 1.5 * window_width_bins;
    if (est.tone[i] && refine) {
      // Newton stops once its step is below 1% of the peak's own bound (in bins, from the peak
      // bin's per-sample SNR), at least 1e-9 bin: what is left is immaterial, and each iteration
      // is a pass over the record.
      const double snr = amp[k] * amp[k] / (2.0 * NoiseVariance(pc, cands[i]));
      const double bound_bins =
          FrequencyCrbSigma_Hz(snr, pc.sp.samples, pc.sample_rate_Hz) / (pc.sample_rate_Hz / pc.N);
      const double tol = std::clamp(0.01 * bound_bins, 1e-9, 1e-3);
      if (auto r = RefineDtftPeak(xd, w, pc.sample_rate_Hz, est.freq[i], tol, &est.magnitude[i])) {
        est.freq[i] = *r;
        est.used_by[i] = FrequencyEstimator::kWindowedDtft;
      }
    }
  }
  return est;
}

// The sum of fitted tones over the record (RELAX): tone i is ca_i cos(w t) + cb_i sin(w t) at
// its current frequency, t centred on the record.
class ToneModel {
 public:
  ToneModel(std::size_t tones, double N, double sample_rate_Hz)
      : ca_(tones, 0.0), cb_(tones, 0.0), N_(N), cbar_(0.5 * (N - 1.0)), fs_(sample_rate_Hz) {}
  // Starts the sum: zero over `samples`.
  void Clear(std::size_t samples) { model_.assign(samples, 0.0); }
  // Adds (sign +1) or subtracts (-1) tone i at frequency f_Hz.
  void Add(std::size_t i, double f_Hz, double sign) {
    const double om = kTwoPi * f_Hz / fs_;
    const std::complex<double> rot = std::polar(1.0, om);
    std::complex<double> ph;
    for (std::size_t n = 0; n < model_.size(); ++n) {
      const double t = static_cast<double>(n) - cbar_;
      if (n % 1024 == 0)
        ph = std::polar(1.0, om * t);
      else
        ph *= rot;
      model_[n] += sign * (ca_[i] * ph.real() + cb_[i] * ph.imag());
    }
  }
  // Least-squares amplitudes of tone i at f_Hz in y: C / cc and S / ss (see RefineRealSinusoidMl).
  void FitAmplitudes(std::span<const double> y, std::size_t i, double f_Hz) {
    const double om = kTwoPi * f_Hz / fs_;
    const DtftSums s = Sums(y, {}, om, cbar_, false);
    const Kernel kr = KernelSums(y.size(), 2.0 * om);
    ca_[i] = s.y0.real() / (0.5 * (N_ + kr.d0));
    cb_[i] = -s.y0.imag() / (0.5 * (N_ - kr.d0));
  }
  // resid = x - the sum.
  void Residual(const std::vector<double>& x, std::vector<double>& resid) const {
    for (std::size_t n = 0; n < x.size(); ++n) resid[n] = x[n] - model_[n];
  }

 private:
  std::vector<double> model_;
  std::vector<double> ca_, cb_;
  double N_, cbar_, fs_;
};

// Phase 2 (kMaximumLikelihood): relaxation over the tone-like peaks marked `refine` (Li &
// Stoica's RELAX, 1996; every windowed-refined tone is in the model): each marked tone is
// refined by the exact real-sinusoid likelihood on the record minus every other fitted tone, two
// sweeps, strongest first. Subtracting the others is what removes the
// rectangular window's leakage from strong neighbours (a 20 dB stronger peak 110 bins away
// biases a plain periodogram maximum by ~1e2 sigma). Leaves every tone in `model`.
void Relax(const PeakContext& pc, const std::vector<Candidate>& cands,
           const std::vector<double>& xd, const std::vector<char>& refine, Estimates& est,
           ToneModel& model) {
  const std::span<const double> amp = pc.amp;
  const std::size_t P = cands.size();
  model.Clear(xd.size());
  for (std::size_t i = 0; i < P; ++i) {
    if (!est.tone[i] || est.used_by[i] != FrequencyEstimator::kWindowedDtft) continue;
    model.FitAmplitudes(xd, i, est.freq[i]);
    model.Add(i, est.freq[i], +1.0);
  }
  std::vector<std::size_t> order(P);
  for (std::size_t i = 0; i < P; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return amp[cands[a].bin] > amp[cands[b].bin]; });
  std::vector<double> resid(xd.size());
  for (int sweep = 0; sweep < 2; ++sweep) {
    for (std::size_t i : order) {
      if (!refine[i]) continue;
      model.Add(i, est.freq[i], -1.0);  // model now holds the other tones
      model.Residual(xd, resid);
      const double start = est.freq[i];
      std::optional<double> r = RefineDtftPeak(resid, {}, pc.sample_rate_Hz, start);
      if (r) {
        if (auto ml = RefineRealSinusoidMl(resid, kTwoPi * *r / pc.sample_rate_Hz))
          r = *ml * pc.sample_rate_Hz / kTwoPi;
      }
      if (r && std::abs(*r - start) <= 0.5 * pc.df) {
        est.freq[i] = *r;
        est.used_by[i] = FrequencyEstimator::kMaximumLikelihood;
      }
      model.FitAmplitudes(resid, i, est.freq[i]);
      model.Add(i, est.freq[i], +1.0);
    }
  }
}

// The reported peak of candidate cd at frequency f (estimator `used`) whose windowed-DTFT
// magnitude there is a_dtft: amplitude, SNR, frequency sigma (sqrt(eta CRB), or a centroid
// estimate for broad peaks), -3 dB width, Q (see spectral_peaks.h).
SpectralPeak MakePeak(const PeakContext& pc, const Candidate& cd, double f, FrequencyEstimator used,
                      bool tone_like, double a_dtft) {
  const AmplitudeSpectrum& sp = pc.sp;
  const std::span<const double> amp = pc.amp;
  const double N = pc.N, df = pc.df;
  const std::size_t k = cd.bin;
  SpectralPeak p;
  p.bin = k;
  p.prominence = cd.fp.prominence;
  p.frequency_Hz = f;
  p.estimator = used;
  p.amplitude = 2.0 * a_dtft / sp.window.sum;
  if (k == 0) p.amplitude *= 0.5;
  if (pc.options.spectrum.quantity == SpectrumQuantity::kVelocityFromDisplacement)
    p.amplitude *= kTwoPi * f;
  const double sigma2 = NoiseVariance(pc, cd);
  p.noise_amplitude = std::sqrt(cd.noise_power);
  // The bound's SNR is per sample (A^2 / (2 sigma^2)); the one reported is the screening's.
  const double snr = p.amplitude * p.amplitude / (2.0 * sigma2);
  p.snr_dB = cd.snr_dB;
  double eta = 1.0;
  if (used == FrequencyEstimator::kWindowedDtft || used == FrequencyEstimator::kInterpolated) {
    eta = sp.window.frequency_variance_factor;
  }
  double sigma_f = std::sqrt(eta) * FrequencyCrbSigma_Hz(snr, sp.samples, pc.sample_rate_Hz);
  if (used == FrequencyEstimator::kBin) sigma_f = std::hypot(sigma_f, df / std::sqrt(12.0));
  p.frequency_sigma_Hz = sigma_f;
  // -3 dB width on the amplitude spectrum around the peak, relative to the larger of the
  // peak bin and the refined amplitude.
  const double width_bins = Width3dB(amp, k, std::max(amp[k], p.amplitude));
  p.width_Hz = width_bins * df;
  if (!tone_like) {
    // A broad peak's centre from ~width_bins bins each at the peak-to-noise ratio rho: the
    // standard error of a centroid, (width / 2) / sqrt(rho * width_bins). An estimate, not
    // a bound.
    const double rho = amp[k] * amp[k] / cd.noise_power;
    p.frequency_sigma_Hz = 0.5 * p.width_Hz / std::sqrt(rho * std::max(1.0, width_bins));
  }
  p.bound_sigma_Hz = p.frequency_sigma_Hz;
  p.q_factor = p.width_Hz > 0 ? p.frequency_Hz / p.width_Hz : 0.0;
  const double window_width_Hz = sp.window.mainlobe_3dB_bins * pc.sample_rate_Hz / N;
  p.resolution_limited = p.width_Hz < 1.2 * window_width_Hz;
  return p;
}

// Step 4 (internal/line_scatter.h): each peak's coherence and scatter over the segments, and
// its final sigma. A neighbour of at least a tenth of the peak's amplitude within 3 segment bins
// is not resolved in the segments: their beat makes the line look incoherent and wandering. The
// sigma then still takes the scatter (never smaller than what the record shows), but the line
// is not called drifting, and scatter_note says why.
void MeasureStability(const PeakContext& pc, const std::vector<Candidate>& cands,
                      const std::vector<double>& xd, std::vector<SpectralPeak>& peaks) {
  const SpectralPeakOptions& o = pc.options;
  const internal::SegmentSpectra seg =
      internal::MakeSegmentSpectra(xd, pc.sample_rate_Hz, o.scatter_segments, o.spectrum.window);
  const double seg_bin_Hz = pc.sample_rate_Hz / static_cast<double>(seg.length);
  for (std::size_t i = 0; i < peaks.size(); ++i) {
    SpectralPeak& p = peaks[i];
    std::string unresolved;
    for (std::size_t j = 0; j < peaks.size() && unresolved.empty(); ++j) {
      if (j != i && peaks[j].amplitude >= 0.1 * p.amplitude &&
          std::abs(peaks[j].frequency_Hz - p.frequency_Hz) < 3 * seg_bin_Hz) {
        unresolved =
            "a line at " + FormatNumber(peaks[j].frequency_Hz, 8) +
            " Hz is within 3 segment bins: the scatter includes their beat; not called drifting";
      }
    }
    const internal::LineScatter ls =
        internal::MeasureLineScatter(xd, pc.sample_rate_Hz, seg, p.frequency_Hz,
                                     NoiseVariance(pc, cands[i]), unresolved.empty() ? 1.5 : 3.0);
    if (!ls.measured) {
      p.scatter_note = ls.why_not;
      continue;
    }
    p.scatter_note = unresolved;
    p.scatter_sigma_Hz = ls.scatter_sigma_Hz;
    p.coherence_p = ls.coherence_p;
    p.drift_Hz_per_s = ls.drift_Hz_per_s;
    if (ls.coherence_p < o.coherence_p) {
      p.frequency_sigma_Hz = std::max(p.bound_sigma_Hz, ls.scatter_sigma_Hz);
      p.drifting = unresolved.empty() && ls.scatter_sigma_Hz > o.drift_factor * p.bound_sigma_Hz;
    }
  }
}

}  // namespace

namespace internal {

double InterpolatePeakOffset(std::span<const double> a, std::size_t k, WindowType window) {
  if (k == 0 || k + 1 >= a.size()) return 0.0;
  double l = a[k - 1], m = a[k], r = a[k + 1];
  const bool log_domain = window == WindowType::kHann || window == WindowType::kHamming ||
                          window == WindowType::kBlackmanHarris;
  if (log_domain) {
    if (l <= 0 || m <= 0 || r <= 0) return 0.0;
    l = std::log(l);
    m = std::log(m);
    r = std::log(r);
  }
  const double den = l - 2.0 * m + r;
  if (!(den < 0)) return 0.0;
  return std::clamp(0.5 * (l - r) / den, -0.5, 0.5);
}

}  // namespace internal

std::string EstimatorName(FrequencyEstimator e) {
  switch (e) {
    case FrequencyEstimator::kBin:
      return "bin";
    case FrequencyEstimator::kInterpolated:
      return "interpolated";
    case FrequencyEstimator::kWindowedDtft:
      return "windowed-dtft";
    case FrequencyEstimator::kMaximumLikelihood:
      return "maximum-likelihood";
  }
  return "bin";
}

void Band::Validate(double nyquist_Hz) const {
  auto fmt = [](double v) { return FormatNumber(v, 10); };
  const std::string band = "band = " + (lo_Hz ? fmt(*lo_Hz) : std::string("0")) + ":" +
                           (hi_Hz ? fmt(*hi_Hz) : std::string("Nyquist")) + " Hz";
  if (lo_Hz && !(std::isfinite(*lo_Hz) && *lo_Hz >= 0.0)) {
    throw Error(band + ": lower edge must be >= 0 Hz");
  }
  if (lo_Hz && *lo_Hz >= nyquist_Hz) {
    throw Error(band + ": lower edge is at or above the Nyquist frequency " + fmt(nyquist_Hz) +
                " Hz");
  }
  if (hi_Hz && !(std::isfinite(*hi_Hz) && *hi_Hz <= nyquist_Hz * (1.0 + 1e-12))) {
    throw Error(band + ": upper edge is above the Nyquist frequency " + fmt(nyquist_Hz) + " Hz");
  }
  if (lo_Hz && hi_Hz && !(*lo_Hz < *hi_Hz)) throw Error(band + ": expected lower < upper edge");
}

void SpectralPeakOptions::Validate() const {
  spectrum.Validate();
  find.Validate();
  if (!std::isfinite(min_peak_to_noise_dB)) {
    throw ParameterError("min_peak_to_noise_dB", min_peak_to_noise_dB, "dB", "finite");
  }
  if (ml_max_samples < 16)
    throw ParameterError("ml_max_samples", static_cast<double>(ml_max_samples), "samples", ">= 16");
  if (max_peaks == 0) throw ParameterError("max_peaks", 0, "", ">= 1");
  for (const double f : keep_near_Hz) {
    if (!(std::isfinite(f) && f >= 0))
      throw ParameterError("keep_near_Hz", f, "Hz", ">= 0 and finite");
  }
  if (!(std::isfinite(keep_tolerance_Hz) && keep_tolerance_Hz >= 0)) {
    throw ParameterError("keep_tolerance_Hz", keep_tolerance_Hz, "Hz", ">= 0 and finite");
  }
  if (scatter_segments != 0 && (scatter_segments < 4 || scatter_segments > 64)) {
    throw ParameterError("scatter_segments", static_cast<double>(scatter_segments), "",
                         "0 (off) or 4..64");
  }
  if (!(coherence_p > 0 && coherence_p < 1))
    throw ParameterError("coherence_p", coherence_p, "", "0 < p < 1");
  if (!(drift_factor >= 1 && std::isfinite(drift_factor))) {
    throw ParameterError("drift_factor", drift_factor, "", ">= 1 and finite");
  }
  if (noise_half_width_bins < 8) {
    throw ParameterError("noise_half_width_bins", static_cast<double>(noise_half_width_bins),
                         "bins", ">= 8");
  }
}

double FrequencyCrbSigma_Hz(double snr, std::size_t n, double sample_rate_Hz) {
  const double N = static_cast<double>(n);
  // Kay, Fundamentals of Statistical Signal Processing I (1993), Example 3.14 (real sinusoid).
  return sample_rate_Hz / kTwoPi * std::sqrt(12.0 / (snr * N * (N * N - 1.0)));
}

std::optional<double> RefineDtftPeak(std::span<const double> x, std::span<const double> window,
                                     double sample_rate_Hz, double f_start_Hz,
                                     double tolerance_bins, double* magnitude) {
  const std::size_t n = x.size();
  const double c = 0.5 * static_cast<double>(n - 1);
  const double bin_omega = kTwoPi / static_cast<double>(n);
  const double omega0 = kTwoPi * f_start_Hz / sample_rate_Hz;
  double omega = omega0;
  for (int it = 0; it < 30; ++it) {
    const DtftSums s = Sums(x, window, omega, c, true);
    // J = |Y|^2, Y' = -j Y1, Y'' = -Y2: J' = 2 Im(conj(Y0) Y1), J'' = 2 (|Y1|^2 - Re(conj(Y0) Y2)).
    const double d1 = 2.0 * std::imag(std::conj(s.y0) * s.y1);
    const double d2 = 2.0 * (std::norm(s.y1) - std::real(std::conj(s.y0) * s.y2));
    double step;
    if (d2 < 0) {
      step = -d1 / d2;
    } else {
      step = (d1 > 0 ? 1.0 : -1.0) * 0.1 * bin_omega;  // not concave here: climb
    }
    step = std::clamp(step, -0.25 * bin_omega, 0.25 * bin_omega);
    omega += step;
    if (std::abs(omega - omega0) > bin_omega) return std::nullopt;
    if (std::abs(step) < tolerance_bins * bin_omega) {
      // |Y| where the last sums were taken, a step below tolerance away: its change over that
      // step is second order in it.
      if (magnitude) *magnitude = std::abs(s.y0);
      return omega * sample_rate_Hz / kTwoPi;
    }
  }
  return std::nullopt;
}

SpectralPeaksResult FindSpectralPeaks(std::span<const double> x, double sample_rate_Hz,
                                      const SpectralPeakOptions& options) {
  options.Validate();
  internal::CheckSampleRate(sample_rate_Hz);
  options.band.Validate(0.5 * sample_rate_Hz);
  SpectralPeaksResult result;
  result.spectrum = ComputeAmplitudeSpectrum(x, sample_rate_Hz, options.spectrum);
  const AmplitudeSpectrum& sp = result.spectrum;
  const PeakContext pc{options,
                       sample_rate_Hz,
                       sp,
                       std::span<const double>(sp.amplitude),
                       sp.amplitude.size(),
                       sp.df_Hz,
                       static_cast<double>(sp.nfft) / static_cast<double>(sp.samples),
                       static_cast<double>(sp.samples)};
  const std::size_t nb = pc.nb;
  const double df = pc.df;

  // The band as bin indices (find_peaks never reports the first or last sample of its input).
  std::size_t k_lo = 0, k_hi = nb - 1;
  if (options.band.lo_Hz) k_lo = static_cast<std::size_t>(std::ceil(*options.band.lo_Hz / df));
  if (options.band.hi_Hz)
    k_hi = std::min(nb - 1, static_cast<std::size_t>(std::floor(*options.band.hi_Hz / df)));
  if (k_hi < k_lo + 2) {
    result.message = "band holds fewer than 3 bins (df = " + FormatNumber(df) + " Hz): no peak";
    return result;
  }
  const std::vector<FoundPeak> found =
      FindPeaks(pc.amp.subspan(k_lo, k_hi - k_lo + 1), options.find);

  // Detrended copy of the record and the analysis window for the DTFT refinements.
  std::vector<double> xd(x.begin(), x.end());
  RemoveTrend(xd, options.spectrum.detrend);
  const std::vector<double> w = MakeWindow(options.spectrum.window, x.size());

  std::vector<Candidate> cands = ScreenByNoise(pc, found, k_lo);
  if (options.reject_leakage && cands.size() > 1) RejectLeakage(pc, cands);
  KeepBest(pc, cands);
  if (cands.empty()) {
    result.message =
        "no peak above the thresholds (peak-to-noise >= " +
        FormatNumber(options.min_peak_to_noise_dB) + " dB" +
        (options.find.prominence.min
             ? ", prominence >= " + FormatNumber(*options.find.prominence.min)
             : "") +
        (options.find.height.min ? ", height >= " + FormatNumber(*options.find.height.min) : "") +
        ") in " + FormatNumber(sp.frequency_Hz[k_lo]) + ".." + FormatNumber(sp.frequency_Hz[k_hi]) +
        " Hz";
    return result;
  }

  const std::size_t P = cands.size();
  Estimates est = FirstEstimates(pc, cands, xd, w);
  for (std::size_t i = 0; i < P; ++i) {
    // Amplitude from the windowed DTFT at f (no scalloping loss): Newton's last sums, else a pass.
    const double a_dtft =
        est.magnitude[i] > 0
            ? est.magnitude[i]
            : std::abs(Sums(xd, w, kTwoPi * est.freq[i] / sample_rate_Hz, 0.0, false).y0);
    result.peaks.push_back(
        MakePeak(pc, cands[i], est.freq[i], est.used_by[i], est.tone[i], a_dtft));
  }
  if (options.scatter_segments > 0 && sp.samples >= 16 * options.scatter_segments) {
    MeasureStability(pc, cands, xd, result.peaks);
  }
  // Step 3's maximum likelihood, for the tone-like lines whose bound is their uncertainty: those
  // coherent over the record, or not tested. A line that wanders keeps the windowed-DTFT
  // estimate: its scatter is its sigma, beside which the ML's smaller variance is immaterial
  // (LineStability.MaximumLikelihoodChangesNothingOnAWanderingLine: the two differ by 0.3
  // sigma), and RELAX costs ~35 passes over the record per line refined.
  if (options.estimator != FrequencyEstimator::kMaximumLikelihood ||
      sp.samples > options.ml_max_samples) {
    return result;
  }
  std::vector<char> refine(P, 0);
  bool any = false;
  for (std::size_t i = 0; i < P; ++i) {
    const SpectralPeak& p = result.peaks[i];
    refine[i] = est.tone[i] && est.used_by[i] == FrequencyEstimator::kWindowedDtft &&
                !(p.coherence_p && *p.coherence_p < options.coherence_p);
    any = any || refine[i];
  }
  if (!any) return result;
  ToneModel model(P, pc.N, sample_rate_Hz);
  Relax(pc, cands, xd, refine, est, model);
  std::vector<double> resid(xd.size());
  for (std::size_t i = 0; i < P; ++i) {
    if (!refine[i] || est.used_by[i] != FrequencyEstimator::kMaximumLikelihood) continue;
    // The amplitude of the record less the other fitted tones.
    const double f = est.freq[i];
    model.Add(i, f, -1.0);
    model.Residual(xd, resid);
    model.Add(i, f, +1.0);
    const double a_dtft = std::abs(Sums(resid, w, kTwoPi * f / sample_rate_Hz, 0.0, false).y0);
    SpectralPeak p = MakePeak(pc, cands[i], f, est.used_by[i], est.tone[i], a_dtft);
    const SpectralPeak& old = result.peaks[i];
    p.scatter_sigma_Hz = old.scatter_sigma_Hz;
    p.coherence_p = old.coherence_p;
    p.scatter_note = old.scatter_note;
    p.drift_Hz_per_s = old.drift_Hz_per_s;
    result.peaks[i] = std::move(p);  // coherent (or untested): its sigma is the bound
  }
  return result;
}

}  // namespace roughvib::signal
