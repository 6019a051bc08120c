#include "signal/spectrum.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"
#include "common/parallel.h"
#include "oracle.h"
#include "signal/fft_plan.h"

namespace roughvib::signal {
namespace {

using ::testing::HasSubstr;
using testing::HaveScipy;
using testing::RunScipy;

std::vector<double> Sine(std::size_t n, double fs, double f, double a, double phase = 0.3) {
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k)
    x[k] = a * std::cos(2 * std::numbers::pi * f * k / fs + phase);
  return x;
}

TEST(AmplitudeSpectrum, BinCentredSinusoidReadsItsAmplitudeForEveryWindow) {
  const double fs = 1000, a = 2.5;
  const std::size_t n = 1000;
  const auto x = Sine(n, fs, 125.0, a);  // exactly bin 125
  for (auto w : {WindowType::kRectangular, WindowType::kHann, WindowType::kHamming,
                 WindowType::kBlackmanHarris, WindowType::kFlatTop}) {
    AmplitudeSpectrumOptions o;
    o.window = w;
    const auto s = ComputeAmplitudeSpectrum(x, fs, o);
    ASSERT_EQ(s.amplitude.size(), n / 2 + 1);
    EXPECT_NEAR(s.df_Hz, 1.0, 1e-15);
    EXPECT_NEAR(s.frequency_Hz[125], 125.0, 1e-12);
    // Exact to rounding: the window's coherent gain is divided out.
    EXPECT_NEAR(s.amplitude[125], a, 1e-12) << WindowName(w);
  }
}

TEST(AmplitudeSpectrum, FlatTopReadsOffBinAmplitudeWithin0p1Percent) {
  // The flat-top window's scalloping loss is below 0.01 dB (0.12%) anywhere between bins.
  const double fs = 4096, a = 1.0;
  AmplitudeSpectrumOptions o;
  o.window = WindowType::kFlatTop;
  for (double off : {0.0, 0.17, 0.33, 0.5}) {
    const auto s = ComputeAmplitudeSpectrum(Sine(4096, fs, 500.0 + off, a), fs, o);
    double mx = 0;
    for (double v : s.amplitude) mx = std::max(mx, v);
    EXPECT_NEAR(mx, a, 1.2e-3 * a) << "offset " << off;
  }
}

TEST(AmplitudeSpectrum, DcAndNyquistAreNotDoubled) {
  const std::size_t n = 64;
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = 3.0 + ((k % 2) ? -1.0 : 1.0) * 0.5;
  AmplitudeSpectrumOptions o;
  o.window = WindowType::kRectangular;
  o.detrend = Detrend::kNone;
  const auto s = ComputeAmplitudeSpectrum(x, 64.0, o);
  EXPECT_NEAR(s.amplitude.front(), 3.0, 1e-12);
  EXPECT_NEAR(s.amplitude.back(), 0.5, 1e-12);
}

TEST(AmplitudeSpectrum, MatchesNumpyRfft) {
  if (!HaveScipy()) GTEST_SKIP() << "no /usr/bin/python3 with scipy";
  const auto x = testing::WhiteNoise(3000, 7);
  AmplitudeSpectrumOptions o;
  o.detrend = Detrend::kNone;
  const auto s = ComputeAmplitudeSpectrum(x, 1.0, o);
  const auto ref = RunScipy(x, R"(w = ss.get_window('hann', x.size)
a = np.abs(np.fft.rfft(x * w)) * 2 / w.sum(); a[0] /= 2; a[-1] /= 2 if x.size % 2 == 0 else 1
out(a))");
  ASSERT_EQ(ref.size(), s.amplitude.size());
  EXPECT_LT(testing::MaxRelDiff(s.amplitude, ref), 1e-11);
}

TEST(AmplitudeSpectrum, ZeroPaddingKeepsAmplitudeScale) {
  const double fs = 1000;
  const auto x = Sine(1000, fs, 100.0, 1.5);
  AmplitudeSpectrumOptions o;
  o.nfft = 4000;
  const auto s = ComputeAmplitudeSpectrum(x, fs, o);
  EXPECT_NEAR(s.df_Hz, 0.25, 1e-15);
  EXPECT_NEAR(s.amplitude[400], 1.5, 1e-12);
}

TEST(AmplitudeSpectrum, VelocityIsTwoPiFTimesDisplacement) {
  // x = A cos(2 pi f t): xdot has amplitude 2 pi f A.
  const double fs = 10000, f = 145.0, a = 20e-6;
  const auto x = Sine(10000, fs, f, a);
  AmplitudeSpectrumOptions o;
  o.quantity = SpectrumQuantity::kVelocityFromDisplacement;
  const auto s = ComputeAmplitudeSpectrum(x, fs, o);
  const double v = 2 * std::numbers::pi * f * a;
  EXPECT_NEAR(s.amplitude[145], v, 1e-10 * v);
  EXPECT_EQ(s.amplitude[0], 0.0);
}

TEST(AmplitudeSpectrum, ThreadedLongRecordEqualsSingleThreaded) {
  const auto x = testing::WhiteNoise(1 << 19, 3);
  AmplitudeSpectrumOptions o1, o2;
  o1.threads = 1;
  o2.threads = 2;
  o2.threaded_min_samples = 1;
  const auto a = ComputeAmplitudeSpectrum(x, 1.0, o1), b = ComputeAmplitudeSpectrum(x, 1.0, o2);
  EXPECT_LT(testing::MaxRelDiff(a.amplitude, b.amplitude), 1e-9);
}

TEST(AmplitudeSpectrum, ThreadsBelowOneAreBadInput) {
  // Absent means all cores (roughvib::ThreadCount, tests/common/parallel_test.cpp); 0 is not
  // "automatic".
  AmplitudeSpectrumOptions o;
  o.threads = 0;
  EXPECT_THROW(o.Validate(), Error);
}

TEST(AmplitudeSpectrum, PlansAreReusedPerSize) {
  const auto x = testing::WhiteNoise(1234, 1);
  ComputeAmplitudeSpectrum(x, 1.0);
  const std::size_t made = FftPlanCache::Instance().plans_created();
  for (int i = 0; i < 5; ++i) ComputeAmplitudeSpectrum(x, 1.0);
  EXPECT_EQ(FftPlanCache::Instance().plans_created(), made);
}

// Wisdom only changes how a plan is found, never the transform (the CLI keeps it between runs,
// src/cli/fft_wisdom.cpp): the same bits before, after importing it, and after FFTW rejects text.
TEST(FftPlanCache, WisdomIsAcceptedOrDroppedAndNeverChangesTheTransform) {
  const auto x = testing::WhiteNoise(30000, 7);
  const auto before = ComputeAmplitudeSpectrum(x, 1.0);
  const std::string wisdom = FftPlanCache::Instance().ExportWisdom();
  ASSERT_NE(wisdom.find("fftw_wisdom"), std::string::npos) << wisdom;

  FftPlanCache::Instance().SetWisdom("(not wisdom");
  ComputeAmplitudeSpectrum(testing::WhiteNoise(30001, 7), 1.0);  // a new size: a planner call
  EXPECT_FALSE(FftPlanCache::Instance().wisdom_accepted());

  FftPlanCache::Instance().Clear();
  FftPlanCache::Instance().SetWisdom(wisdom);
  const auto after = ComputeAmplitudeSpectrum(x, 1.0);
  EXPECT_TRUE(FftPlanCache::Instance().wisdom_accepted());
  ASSERT_EQ(after.amplitude.size(), before.amplitude.size());
  for (std::size_t k = 0; k < after.amplitude.size(); ++k)
    ASSERT_EQ(after.amplitude[k], before.amplitude[k]) << k;
}

void ExpectError(const std::vector<double>& x, double fs, const std::string& text,
                 AmplitudeSpectrumOptions o = {}) {
  try {
    ComputeAmplitudeSpectrum(x, fs, o);
    FAIL() << "no throw, expected: " << text;
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(text));
  }
}

TEST(AmplitudeSpectrum, BadInputErrorsNameTheValue) {
  ExpectError({}, 1.0, "record is empty (0 samples)");
  ExpectError({1, 2, 3}, 1.0, "record has 3 samples; expected at least 4");
  auto x = testing::WhiteNoise(100, 1);
  x[42] = std::numeric_limits<double>::quiet_NaN();
  ExpectError(x, 1.0, "sample 42 = nan");
  x[42] = -std::numeric_limits<double>::quiet_NaN();  // e.g. 0.0 / 0.0 on x86: no sign shown
  ExpectError(x, 1.0, "sample 42 = nan;");
  x[42] = std::numeric_limits<double>::infinity();
  ExpectError(x, 1.0, "sample 42 = inf");
  x[42] = -std::numeric_limits<double>::infinity();
  ExpectError(x, 1.0, "sample 42 = -inf;");
  ExpectError(std::vector<double>(100, 2.5), 1.0,
              "record is constant (every one of its 100 samples = 2.5)");
  ExpectError(testing::WhiteNoise(100, 1), 0.0,
              "sample_rate_Hz = 0 Hz is outside the allowed range");
  AmplitudeSpectrumOptions o;
  o.nfft = 50;
  ExpectError(testing::WhiteNoise(100, 1), 1.0,
              "nfft = 50 is shorter than the record (100 samples)", o);
}

}  // namespace
}  // namespace roughvib::signal
