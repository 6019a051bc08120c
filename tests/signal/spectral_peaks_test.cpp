#include "signal/spectral_peaks.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"
#include "oracle.h"

namespace roughvib::signal {
namespace {

constexpr double kPi = std::numbers::pi;

// Monte-Carlo statistics of the strongest peak's frequency for a tone A cos(2 pi f0 t + phi)
// in white noise at SNR = A^2 / (2 sigma^2), fs = N (bins of 1 Hz).
struct Stats {
  double bias_bins = 0, rmse_bins = 0, mean_sigma_bins = 0, amp_rms_rel = 0, amp_bias_rel = 0;
  int found = 0;
};

Stats MonteCarlo(const SpectralPeakOptions& opt, std::size_t n, double snr_dB, double offset,
                 int realisations, unsigned seed) {
  const double fs = static_cast<double>(n), A = 1.0;
  const double sigma = A / std::sqrt(2.0 * std::pow(10.0, snr_dB / 10.0));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  std::uniform_real_distribution<double> ph(0.0, 2 * kPi);
  Stats s;
  double se = 0, se2 = 0, ss = 0, ae = 0, ae2 = 0;
  std::vector<double> x(n);
  for (int r = 0; r < realisations; ++r) {
    const double f0 = 0.2371 * fs + offset + 0.0;  // well away from DC and Nyquist
    const double p = ph(rng);
    for (std::size_t k = 0; k < n; ++k) x[k] = A * std::cos(2 * kPi * f0 * k / fs + p) + g(rng);
    const auto res = FindSpectralPeaks(x, fs, opt);
    if (res.peaks.empty()) continue;
    const SpectralPeak* best = &res.peaks[0];
    for (const auto& q : res.peaks)
      if (q.amplitude > best->amplitude) best = &q;
    ++s.found;
    const double e = best->frequency_Hz - f0;
    se += e;
    se2 += e * e;
    ss += best->frequency_sigma_Hz;
    const double ea = (best->amplitude - A) / A;
    ae += ea;
    ae2 += ea * ea;
  }
  s.bias_bins = se / s.found;
  s.rmse_bins = std::sqrt(se2 / s.found);
  s.mean_sigma_bins = ss / s.found;
  s.amp_bias_rel = ae / s.found;
  s.amp_rms_rel = std::sqrt(ae2 / s.found);
  return s;
}

double CrbBins(std::size_t n, double snr_dB) {
  return FrequencyCrbSigma_Hz(std::pow(10.0, snr_dB / 10.0), n, static_cast<double>(n));
}

// The bar: bias < 0.01 bin and RMSE <= 1.5 sqrt(CRB) for SNR >= 20 dB, N >= 4096, over
// >= 200 realisations. Default estimator (maximum likelihood after Hann interpolation).
TEST(SpectralPeaks, MaximumLikelihoodReachesTheCramerRaoBound) {
  const std::size_t n = 4096;
  SpectralPeakOptions opt;  // Hann, kMaximumLikelihood
  for (double snr : {20.0, 30.0}) {
    for (double off :
         snr == 20.0 ? std::vector<double>{0.0, 0.27, 0.5} : std::vector<double>{0.27}) {
      const Stats s =
          MonteCarlo(opt, n, snr, off, 200, 1000 + static_cast<unsigned>(off * 100 + snr));
      const double crb = CrbBins(n, snr);
      EXPECT_EQ(s.found, 200);
      EXPECT_LT(std::abs(s.bias_bins), 0.01) << "snr " << snr << " offset " << off;
      // RMSE / sqrt(CRB): ideal 1; Monte-Carlo scatter of an RMSE from 200 draws is ~5%.
      EXPECT_LT(s.rmse_bins, 1.5 * crb) << "snr " << snr << " offset " << off;
      EXPECT_LT(s.rmse_bins, 1.15 * crb) << "snr " << snr << " offset " << off;
      // The reported sigma is the bound at the estimated SNR: within 20% of the actual RMSE.
      EXPECT_NEAR(s.mean_sigma_bins / s.rmse_bins, 1.0, 0.2) << "snr " << snr << " offset " << off;
    }
  }
}

TEST(SpectralPeaks, WeakToneNextToAStrongOneStillReachesTheBound) {
  // A tone 20 dB weaker than a neighbour 110 bins away (SNR of the weak one 20 dB): the
  // rectangular-window leakage of the strong tone would bias a plain periodogram maximum by
  // ~0.01 bin; the relaxation fit removes it.
  const std::size_t n = 4096;
  const double fs = static_cast<double>(n), sigma = 0.1 / std::sqrt(2.0 * 100.0);
  std::mt19937_64 rng(41);
  std::normal_distribution<double> g(0.0, sigma);
  double se = 0, se2 = 0;
  const int R = 100;
  int false_alarms = 0;
  std::vector<double> x(n);
  for (int r = 0; r < R; ++r) {
    const double fw = 800.37, fstrong = 910.81;
    for (std::size_t k = 0; k < n; ++k) {
      x[k] = 0.1 * std::cos(2 * kPi * fw * k / fs + r) +
             std::cos(2 * kPi * fstrong * k / fs + 2 * r) + g(rng);
    }
    const auto res = FindSpectralPeaks(x, fs);
    ASSERT_GE(res.peaks.size(), 2u);
    const SpectralPeak* weak = &res.peaks[0];
    for (const auto& p : res.peaks)
      if (std::abs(p.frequency_Hz - fw) < std::abs(weak->frequency_Hz - fw)) weak = &p;
    // ML unless the phase-coherence test raised a false alarm (probability 1e-3 per record:
    // realisation 2 has p = 2.4e-4), which keeps the windowed estimate.
    if (weak->coherence_p && *weak->coherence_p < 1e-3) {
      ++false_alarms;
      EXPECT_EQ(weak->estimator, FrequencyEstimator::kWindowedDtft);
    } else {
      EXPECT_EQ(weak->estimator, FrequencyEstimator::kMaximumLikelihood) << r;
    }
    // (Rarely a noise bin passes the 12 dB test elsewhere: realisation 67 has one at 485 Hz.)
    const double e = weak->frequency_Hz - fw;
    se += e;
    se2 += e * e;
  }
  const double crb = CrbBins(n, 20.0);
  EXPECT_LT(std::abs(se / R), 0.01);
  EXPECT_LT(std::sqrt(se2 / R), 1.5 * crb);
  EXPECT_LE(false_alarms, 2);  // Binomial(100, 1e-3): P(>= 3) = 1.6e-4
}

TEST(SpectralPeaks, WindowedDtftRefinementCostsTheWindowsVarianceFactor) {
  // Maximising |DTFT(w x)| is unbiased too but has variance eta * CRB (Hann: eta = 2.34, RMSE
  // 1.53 sqrt(CRB)): the reason the default refines on the rectangular-window periodogram.
  const std::size_t n = 4096;
  SpectralPeakOptions opt;
  opt.estimator = FrequencyEstimator::kWindowedDtft;
  const Stats s = MonteCarlo(opt, n, 20.0, 0.3, 200, 77);
  const double ratio = s.rmse_bins / CrbBins(n, 20.0);
  EXPECT_LT(std::abs(s.bias_bins), 0.01);
  EXPECT_NEAR(ratio, std::sqrt(2.3428), 0.15);
  EXPECT_NEAR(s.mean_sigma_bins / s.rmse_bins, 1.0, 0.2);
}

TEST(SpectralPeaks, InterpolationBiasOnANoiselessTone) {
  // The documented worst-case biases of the three-point interpolation (spectral_peaks.h).
  const std::size_t n = 4096;
  const std::pair<WindowType, double> limits[] = {{WindowType::kHann, 0.02},
                                                  {WindowType::kHamming, 0.02},
                                                  {WindowType::kBlackmanHarris, 0.005},
                                                  {WindowType::kFlatTop, 0.15},
                                                  {WindowType::kRectangular, 0.25}};
  std::vector<double> x(n);
  for (const auto& [w, limit] : limits) {
    SpectralPeakOptions opt;
    opt.spectrum.window = w;
    opt.estimator = FrequencyEstimator::kInterpolated;
    double worst = 0;
    for (double off = 0.0; off <= 0.5; off += 0.05) {
      const double f0 = 1000.0 + off;
      for (std::size_t k = 0; k < n; ++k) x[k] = std::cos(2 * kPi * f0 * k / n + 0.4);
      const auto r = FindSpectralPeaks(x, static_cast<double>(n), opt);
      ASSERT_FALSE(r.peaks.empty()) << WindowName(w);
      const SpectralPeak* best = &r.peaks[0];
      for (const auto& q : r.peaks)
        if (q.amplitude > best->amplitude) best = &q;
      worst = std::max(worst, std::abs(best->frequency_Hz - f0));
    }
    EXPECT_LT(worst, limit) << WindowName(w);
    RecordProperty("interp_bias_" + WindowName(w), std::to_string(worst));
  }
}

TEST(SpectralPeaks, FlatTopAmplitudeWithinOnePercent) {
  const std::size_t n = 4096;
  SpectralPeakOptions opt;
  opt.spectrum.window = WindowType::kFlatTop;
  for (double off : {0.0, 0.25, 0.5}) {
    const Stats s = MonteCarlo(opt, n, 20.0, off, 200, 500 + static_cast<unsigned>(off * 10));
    EXPECT_EQ(s.found, 200);
    EXPECT_LT(std::abs(s.amp_bias_rel), 0.002) << off;  // noise-limited: rel. sd ~ 0.3%
    EXPECT_LT(s.amp_rms_rel, 0.01) << off;
  }
  // Without refinement the bin itself reads within the flat-top's 0.01 dB scalloping.
  opt.estimator = FrequencyEstimator::kBin;
  const Stats b = MonteCarlo(opt, n, 40.0, 0.5, 20, 9);
  EXPECT_LT(std::abs(b.amp_bias_rel), 0.002);
}

TEST(SpectralPeaks, DampedResonanceHasLorentzianWidthAndQ) {
  // x = exp(-a t) sin(2 pi f0 t): |X(f)| ~ 1/|a + 2 pi j (f - f0)|, -3 dB full width a / pi.
  const double fs = 10000, f0 = 1000, q = 100, width = f0 / q, a = kPi * width;
  std::vector<double> x(100000);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double t = k / fs;
    x[k] = std::exp(-a * t) * std::sin(2 * kPi * f0 * t);
  }
  SpectralPeakOptions opt;
  opt.spectrum.window = WindowType::kRectangular;
  const auto r = FindSpectralPeaks(x, fs, opt);
  ASSERT_FALSE(r.peaks.empty());
  const SpectralPeak* best = &r.peaks[0];
  for (const auto& p : r.peaks)
    if (p.amplitude > best->amplitude) best = &p;
  // A broad peak is located by interpolation, not by the tone estimators: the maximum of |X| is
  // at sqrt(f0^2 - (a / 2 pi)^2) = 999.9875 Hz (continuous time); the sampled record's
  // periodogram peaks at 999.9894 Hz (computed with numpy on a 1e-4 Hz grid).
  EXPECT_NEAR(best->frequency_Hz, 999.9894, 0.002);
  EXPECT_EQ(best->estimator, FrequencyEstimator::kInterpolated);
  EXPECT_NEAR(best->width_Hz, width, 0.02 * width);
  EXPECT_NEAR(best->q_factor, q, 0.02 * q);
  EXPECT_FALSE(best->resolution_limited);
}

TEST(SpectralPeaks, PureNoiseHasNoPeakAndSaysSo) {
  const auto x = testing::WhiteNoise(8192, 31);
  const auto r = FindSpectralPeaks(x, 1000.0);
  EXPECT_TRUE(r.peaks.empty());
  EXPECT_THAT(r.message, ::testing::HasSubstr("no peak above the thresholds"));
}

TEST(SpectralPeaks, SidelobesOfAStrongPeakAreNotPeaks) {
  // Noise 100 dB below the tone; zero-padded 4x, so that Hann's sidelobes (-31 dB and down)
  // are resolved into local maxima far above the noise.
  const std::size_t n = 8192;
  std::vector<double> x = testing::WhiteNoise(n, 2, 1e-5);
  for (std::size_t k = 0; k < n; ++k) x[k] += std::cos(2 * kPi * 1234.4 * k / n);
  SpectralPeakOptions opt;
  opt.spectrum.nfft = 4 * n;
  auto r = FindSpectralPeaks(x, static_cast<double>(n), opt);
  ASSERT_EQ(r.peaks.size(), 1u);
  EXPECT_NEAR(r.peaks[0].frequency_Hz, 1234.4, 1e-6);
  EXPECT_EQ(r.peaks[0].estimator, FrequencyEstimator::kMaximumLikelihood);
  opt.reject_leakage = false;
  r = FindSpectralPeaks(x, static_cast<double>(n), opt);
  EXPECT_GT(r.peaks.size(), 5u);
}

TEST(SpectralPeaks, BandAndThresholdsSelect) {
  const double fs = 2000;
  std::vector<double> x = testing::WhiteNoise(20000, 3, 0.01);
  for (std::size_t k = 0; k < x.size(); ++k) {
    x[k] += std::sin(2 * kPi * 145.0 * k / fs) + 0.3 * std::sin(2 * kPi * 600.0 * k / fs);
  }
  SpectralPeakOptions opt;
  auto r = FindSpectralPeaks(x, fs, opt);
  ASSERT_EQ(r.peaks.size(), 2u);
  EXPECT_NEAR(r.peaks[0].frequency_Hz, 145.0, 1e-3);
  EXPECT_NEAR(r.peaks[0].amplitude, 1.0, 1e-3);
  EXPECT_NEAR(r.peaks[1].amplitude, 0.3, 1e-3);
  opt.band.lo_Hz = 300;
  opt.band.hi_Hz = 1000;
  r = FindSpectralPeaks(x, fs, opt);
  ASSERT_EQ(r.peaks.size(), 1u);
  EXPECT_NEAR(r.peaks[0].frequency_Hz, 600.0, 1e-3);
  opt.band = {};
  opt.find.prominence.min = 0.5;
  r = FindSpectralPeaks(x, fs, opt);
  ASSERT_EQ(r.peaks.size(), 1u);
  opt.find.prominence.min = 5.0;
  r = FindSpectralPeaks(x, fs, opt);
  EXPECT_TRUE(r.peaks.empty());
  EXPECT_THAT(r.message, ::testing::HasSubstr("prominence >= 5"));
}

TEST(SpectralPeaks, BandOutsideNyquistIsAnError) {
  SpectralPeakOptions opt;
  opt.band.lo_Hz = 100;
  opt.band.hi_Hz = 600;
  EXPECT_THAT([&] { FindSpectralPeaks(testing::WhiteNoise(1000, 1), 1000.0, opt); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr(
                  "band = 100:600 Hz: upper edge is above the Nyquist frequency 500 Hz")));
  opt.band.lo_Hz = 300;
  opt.band.hi_Hz = 200;
  EXPECT_THAT([&] { FindSpectralPeaks(testing::WhiteNoise(1000, 1), 1000.0, opt); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("expected lower < upper edge")));
}

}  // namespace
}  // namespace roughvib::signal
