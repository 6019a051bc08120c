#include "signal/welch.h"

#include <cmath>
#include <numbers>
#include <random>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"
#include "oracle.h"
#include "signal/fft_plan.h"

namespace roughvib::signal {
namespace {

using ::testing::HasSubstr;
using testing::HaveScipy;
using testing::RunScipy;
using testing::WhiteNoise;

std::vector<double> TestRecord(std::size_t n) {
  // Noise + a sinusoid + a slow trend, so that every detrend option matters.
  auto x = WhiteNoise(n, 11);
  for (std::size_t k = 0; k < n; ++k) {
    x[k] += 3.0 * std::sin(2 * std::numbers::pi * 0.1234 * k) + 1e-3 * k + 2.0;
  }
  return x;
}

struct ScipyCase {
  WindowType window;
  const char* window_name;
  Detrend detrend;
  PsdScaling scaling;
  std::size_t seg, overlap, nfft;
};

TEST(Welch, MatchesScipyWelch) {
  if (!HaveScipy()) GTEST_SKIP() << "no /usr/bin/python3 with scipy";
  const auto x = TestRecord(20000);
  const double fs = 2500.0;
  const ScipyCase cases[] = {
      {WindowType::kHann, "hann", Detrend::kConstant, PsdScaling::kDensity, 1024, 512, 0},
      {WindowType::kHamming, "hamming", Detrend::kLinear, PsdScaling::kSpectrum, 1000, 250, 0},
      {WindowType::kBlackmanHarris, "blackmanharris", Detrend::kNone, PsdScaling::kDensity, 777,
       700, 0},
      {WindowType::kFlatTop, "flattop", Detrend::kConstant, PsdScaling::kSpectrum, 512, 0, 2048},
      {WindowType::kRectangular, "boxcar", Detrend::kLinear, PsdScaling::kDensity, 333, 111, 335},
  };
  std::string script;
  std::vector<WelchResult> ours;
  for (const auto& c : cases) {
    WelchOptions o;
    o.window = c.window;
    o.detrend = c.detrend;
    o.scaling = c.scaling;
    o.segment_length = c.seg;
    o.overlap = c.overlap;
    if (c.nfft) o.nfft = c.nfft;  // 0 in the table: scipy's nfft=None
    ours.push_back(ComputeWelch(x, fs, o));
    std::string det = "False";  // built piecewise: g++ 12 -Wrestrict misfires on "'" + s + "'"
    if (c.detrend != Detrend::kNone)
      det.assign(1, '\'').append(DetrendName(c.detrend)).append(1, '\'');
    script += "f, p = ss.welch(x, fs=" + std::to_string(fs) + ", window='" + c.window_name +
              "', nperseg=" + std::to_string(c.seg) + ", noverlap=" + std::to_string(c.overlap) +
              ", nfft=" + (c.nfft ? std::to_string(c.nfft) : std::string("None")) +
              ", detrend=" + det + ", scaling='" + ScalingName(c.scaling) + "')\nout(p)\n";
  }
  const auto ref = RunScipy(x, script);  // one interpreter for all cases (start-up is slow)
  std::size_t at = 0;
  for (std::size_t i = 0; i < std::size(cases); ++i) {
    const auto& c = cases[i];
    const auto& r = ours[i];
    ASSERT_GE(ref.size(), at + r.psd.size()) << c.window_name;
    const std::vector<double> p(ref.begin() + static_cast<std::ptrdiff_t>(at),
                                ref.begin() + static_cast<std::ptrdiff_t>(at + r.psd.size()));
    at += r.psd.size();
    // Same arithmetic up to FFT rounding (FFTW vs pocketfft): 1e-9 relative is the bar;
    // we see ~1e-13.
    EXPECT_LT(testing::MaxRelDiff(r.psd, p), 1e-9) << c.window_name;
    const std::size_t step = c.seg - c.overlap;
    EXPECT_EQ(r.segments, (x.size() - c.overlap) / step) << c.window_name;
  }
  EXPECT_EQ(at, ref.size());
}

TEST(Welch, SinusoidPowerInSpectrumScalingIsHalfTheSquaredAmplitude) {
  const double fs = 1024;
  std::vector<double> x(65536);
  for (std::size_t k = 0; k < x.size(); ++k)
    x[k] = 2.0 * std::cos(2 * std::numbers::pi * 64.0 * k / fs);
  WelchOptions o;
  o.segment_length = 1024;
  o.scaling = PsdScaling::kSpectrum;
  const auto r = ComputeWelch(x, fs, o);
  EXPECT_NEAR(r.psd[64], 2.0, 1e-12);  // A^2 / 2
  EXPECT_NEAR(r.enbw_bins, 1.5, 1e-12);
  EXPECT_NEAR(r.enbw_Hz, 1.5, 1e-12);
}

TEST(Welch, WhiteNoiseDensityIsTwoSigmaSquaredOverFs) {
  const double fs = 200.0, sigma = 0.7;
  const auto x = WhiteNoise(1 << 18, 5, sigma);
  const auto r = ComputeWelch(x, fs, {});
  double mean = 0;
  for (std::size_t k = 1; k + 1 < r.psd.size(); ++k) mean += r.psd[k];
  mean /= static_cast<double>(r.psd.size() - 2);
  // 2049 bins x 127 segments: relative standard error of the mean ~ 1/sqrt(2049 * 127 / 1.06).
  EXPECT_NEAR(mean, 2 * sigma * sigma / fs,
              4 * 2 * sigma * sigma / fs / std::sqrt(2049.0 * 127 / 1.06));
}

TEST(Welch, StreamedChunksEqualOneShot) {
  const auto x = TestRecord(50000);
  WelchOptions o;
  o.segment_length = 1000;
  o.overlap = 600;
  o.detrend = Detrend::kLinear;
  o.confidence_level = 0.9;
  const auto ref = ComputeWelch(x, 1.0, o);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 4; ++trial) {
    WelchAccumulator acc(1.0, o);
    std::size_t pos = 0;
    // Chunks from 1 sample to several segments long, as an HDF5 reader would hand them over.
    std::uniform_int_distribution<std::size_t> len(1, trial == 0 ? 7 : 5000);
    while (pos < x.size()) {
      const std::size_t n = std::min(len(rng), x.size() - pos);
      acc.Add(std::span<const double>(x).subspan(pos, n));
      pos += n;
    }
    const auto r = acc.Result();
    EXPECT_EQ(r.segments, ref.segments);
    EXPECT_EQ(r.samples, x.size());
    EXPECT_LT(testing::MaxRelDiff(r.psd, ref.psd), 1e-12) << "trial " << trial;
    EXPECT_LT(testing::MaxRelDiff(r.upper, ref.upper), 1e-12);
  }
}

TEST(Welch, ThreadCountDoesNotChangeTheResult) {
  const auto x = WhiteNoise(300000, 9);
  WelchOptions a, b;
  a.threads = 1;
  b.threads = 2;
  b.threaded_min_segments = 2;
  const auto ra = ComputeWelch(x, 1.0, a), rb = ComputeWelch(x, 1.0, b);
  EXPECT_LT(testing::MaxRelDiff(ra.psd, rb.psd), 1e-13);
}

TEST(Welch, ConcurrentCallsShareThePlanCacheSafely) {
  // Four threads plan and run sizes they share and sizes of their own at once: the planner
  // runs under the cache's mutex, execution in parallel; every result equals the serial one.
  const auto x = WhiteNoise(40000, 13);
  const std::size_t sizes[] = {512, 1000, 1536, 2000};
  std::vector<WelchResult> serial;
  for (std::size_t L : sizes) {
    WelchOptions o;
    o.segment_length = L;
    o.threads = 1;
    serial.push_back(ComputeWelch(x, 1.0, o));
  }
  FftPlanCache::Instance().Clear();
  std::vector<std::vector<WelchResult>> got(4);
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t) {
    pool.emplace_back([&, t] {
      for (int rep = 0; rep < 3; ++rep) {
        for (std::size_t i = 0; i < 4; ++i) {
          WelchOptions o;
          o.segment_length = sizes[(i + t) % 4];
          o.threads = 1;
          got[t].push_back(ComputeWelch(x, 1.0, o));
        }
      }
    });
  }
  for (auto& th : pool) th.join();
  for (int t = 0; t < 4; ++t) {
    ASSERT_EQ(got[t].size(), 12u);
    for (std::size_t j = 0; j < 12; ++j) {
      const std::size_t i = (j % 4 + t) % 4;
      EXPECT_LT(testing::MaxRelDiff(got[t][j].psd, serial[i].psd), 1e-12)
          << "thread " << t << " size " << sizes[i];
    }
  }
  EXPECT_EQ(FftPlanCache::Instance().size(), 4u);  // one plan per size, however many threads asked
}

TEST(Welch, ConfidenceBoundsAreMatlabsChiSquare) {
  if (!HaveScipy()) GTEST_SKIP() << "no /usr/bin/python3 with scipy";
  const auto x = WhiteNoise(40000, 2);
  WelchOptions o;
  o.segment_length = 2000;
  o.confidence_level = 0.95;
  const auto r = ComputeWelch(x, 1.0, o);
  EXPECT_DOUBLE_EQ(r.dof, 2.0 * r.segments);
  // MATLAB pwelch: Pxx * nu ./ chi2inv([(1+p)/2, (1-p)/2], nu), nu = 2K.
  const auto ref = RunScipy({}, "nu = " + std::to_string(r.dof) +
                                    "\nimport scipy.stats as st\nout(nu / st.chi2.ppf(0.975, nu), "
                                    "nu / st.chi2.ppf(0.025, nu))");
  ASSERT_EQ(ref.size(), 2u);
  for (std::size_t k : {std::size_t{1}, std::size_t{100}, std::size_t{1000}}) {
    EXPECT_NEAR(r.lower[k] / r.psd[k], ref[0], 1e-10);
    EXPECT_NEAR(r.upper[k] / r.psd[k], ref[1], 1e-10);
  }
}

TEST(Welch, OverlapCorrectedBoundsCoverTheTruePsd) {
  // White noise: the true density is 2 sigma^2 / fs in every bin. With 50% Hann overlap the
  // segments are correlated (rho(L/2) = 1/6), so nu = 2K overestimates the stability; Welch's
  // correction gives bounds whose coverage is the nominal 90%.
  const std::size_t bins_total = 20 * 255;
  std::size_t inside = 0, inside_naive = 0;
  for (unsigned seed = 0; seed < 20; ++seed) {
    const auto x = WhiteNoise(512 * 8, 100 + seed);
    WelchOptions o;
    o.segment_length = 512;
    o.confidence_level = 0.9;
    o.confidence_dof = ConfidenceDof::kOverlapCorrected;
    const auto r = ComputeWelch(x, 1.0, o);
    o.confidence_dof = ConfidenceDof::kSegments;
    const auto n = ComputeWelch(x, 1.0, o);
    for (std::size_t k = 1; k < 256; ++k) {
      inside += r.lower[k] <= 2.0 && 2.0 <= r.upper[k];
      inside_naive += n.lower[k] <= 2.0 && 2.0 <= n.upper[k];
    }
  }
  const double cov = static_cast<double>(inside) / bins_total;
  // Binomial standard error sqrt(0.9 * 0.1 / 5100) = 0.0042; bins are nearly independent.
  EXPECT_NEAR(cov, 0.90, 0.02);
  EXPECT_LT(static_cast<double>(inside_naive) / bins_total, cov);
  const auto w = MakeWindow(WindowType::kHann, 512);
  EXPECT_NEAR(WelchDof(w, 256, 15, ConfidenceDof::kOverlapCorrected),
              30.0 / (1 + 2 * (1 - 1.0 / 15) / 36.0), 1e-3);
}

TEST(Welch, VelocityMultipliesByTwoPiFSquared) {
  const auto x = WhiteNoise(8192, 4);
  WelchOptions o;
  const auto d = ComputeWelch(x, 1000.0, o);
  o.quantity = SpectrumQuantity::kVelocityFromDisplacement;
  const auto v = ComputeWelch(x, 1000.0, o);
  for (std::size_t k : {std::size_t{1}, std::size_t{500}, std::size_t{2048}}) {
    const double w = 2 * std::numbers::pi * d.frequency_Hz[k];
    EXPECT_NEAR(v.psd[k], d.psd[k] * w * w, 1e-12 * v.psd[k]);
  }
}

void ExpectWelchError(const std::vector<double>& x, const WelchOptions& o,
                      const std::string& text) {
  try {
    ComputeWelch(x, 1.0, o);
    FAIL() << "no throw, expected: " << text;
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(text));
  }
}

TEST(Welch, BadInputErrorsNameTheValue) {
  WelchOptions o;
  o.segment_length = 8192;
  ExpectWelchError(WhiteNoise(4096, 1), o,
                   "segment_length = 8192 samples is longer than the record (4096 samples)");
  ExpectWelchError({}, o, "record is empty (0 samples)");
  o.segment_length = 256;
  o.overlap = 256;
  ExpectWelchError(WhiteNoise(4096, 1), o,
                   "overlap = 256 samples must be smaller than segment_length = 256");
  o.overlap.reset();
  o.confidence_level = 1.5;
  ExpectWelchError(WhiteNoise(4096, 1), o, "confidence_level = 1.5 is outside the allowed range");
  o.confidence_level.reset();
  ExpectWelchError(std::vector<double>(4096, -1.0), o, "record is constant");
  auto x = WhiteNoise(4096, 1);
  x[3000] = std::nan("");
  ExpectWelchError(x, o, "sample 3000 = nan");
  // Streamed: the index is global.
  WelchAccumulator acc(1.0, o);
  acc.Add(std::span<const double>(x).subspan(0, 2000));
  try {
    acc.Add(std::span<const double>(x).subspan(2000));
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("sample 3000 = nan"));
  }
}

}  // namespace
}  // namespace roughvib::signal
