#include "signal/spectrogram.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"
#include "oracle.h"

namespace roughvib::signal {
namespace {

TEST(Spectrogram, SteadySinusoidReadsItsAmplitudeInEveryFrame) {
  const double fs = 1024;
  std::vector<double> x(8192);
  for (std::size_t k = 0; k < x.size(); ++k)
    x[k] = 0.8 * std::sin(2 * std::numbers::pi * 100.0 * k / fs);
  SpectrogramOptions o;
  o.segment_length = 256;
  const auto s = ComputeSpectrogram(x, fs, o, 1.0);
  EXPECT_EQ(s.frames(), (8192 - 256) / 64 + 1);
  EXPECT_NEAR(s.time_s[0], 1.0 + 128.0 / fs, 1e-12);
  const std::size_t k = 25;  // 100 Hz at 4 Hz bins
  for (std::size_t i = 0; i < s.frames(); ++i) EXPECT_NEAR(s.at(i, k), 0.8, 1e-12);
}

TEST(Spectrogram, MatchesScipySpectrogramMagnitude) {
  if (!testing::HaveScipy()) GTEST_SKIP() << "no /usr/bin/python3 with scipy";
  const auto x = testing::WhiteNoise(5000, 8);
  SpectrogramOptions o;
  o.segment_length = 500;
  o.overlap = 100;
  const auto s = ComputeSpectrogram(x, 10.0, o);
  // scipy 'magnitude' mode scales by 1/sum(w) without the one-sided doubling: ours is twice it
  // (except at DC and Nyquist).
  const auto ref = testing::RunScipy(
      x,
      R"(f, t, S = ss.spectrogram(x, fs=10.0, window='hann', nperseg=500, noverlap=100, mode='magnitude', scaling='spectrum')
out(t, S.T[:, 1:-1] * 2))");
  ASSERT_EQ(ref.size(), s.frames() + s.frames() * (s.bins() - 2));
  for (std::size_t i = 0; i < s.frames(); ++i) {
    EXPECT_NEAR(s.time_s[i], ref[i], 1e-12);
    for (std::size_t k = 1; k + 1 < s.bins(); ++k) {
      const double r = ref[s.frames() + i * (s.bins() - 2) + (k - 1)];
      EXPECT_NEAR(s.at(i, k), r, 1e-10 * std::max(r, 1e-3));
    }
  }
}

TEST(Spectrogram, SegmentLongerThanRecordIsAnError) {
  SpectrogramOptions o;
  o.segment_length = 2048;
  try {
    ComputeSpectrogram(testing::WhiteNoise(1000, 1), 1.0, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(),
                ::testing::HasSubstr(
                    "segment_length = 2048 samples is longer than the record (1000 samples)"));
  }
}

}  // namespace
}  // namespace roughvib::signal
