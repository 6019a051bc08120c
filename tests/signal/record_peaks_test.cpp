#include "signal/record_peaks.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "common/errors.h"
#include "oracle.h"

namespace roughvib::signal {
namespace {

constexpr double kPi = std::numbers::pi;

// A machine record: 30 lines of amplitude 1 between 1 and 2.5 kHz and the first three shaft
// orders of a 1800 rpm spindle (30, 60, 90 Hz) at 0.01, 100x weaker but ~60 dB above the noise
// floor (white noise 1e-3 per sample at 10 kHz, N = 2^16: floor ~ 1e-3 * sqrt(2 / N) per bin).
std::vector<double> MachineRecord(double fs, std::size_t n) {
  std::vector<double> x = testing::WhiteNoise(n, 7, 1e-3);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / fs;
    for (int i = 0; i < 30; ++i) x[k] += std::cos(2 * kPi * (1000.0 + 50.3 * i) * t + i);
    for (int K = 1; K <= 3; ++K) x[k] += 0.01 * std::cos(2 * kPi * 30.0 * K * t + K);
  }
  return x;
}

int CountOrders(const RecordPeaks& r) {
  int n = 0;
  for (const SpectralPeak& p : r.peaks.peaks) {
    if (p.order >= 1 && p.order <= 3) {
      EXPECT_NEAR(p.frequency_Hz, 30.0 * p.order, 1e-3) << p.label;  // ~60 dB: bound ~1e-5 Hz
      ++n;
    }
  }
  return n;
}

TEST(RecordPeaks, LowOrdersAreKeptBesideStrongerLinesWhenTheSpeedIsKnown) {
  const double fs = 10000;
  const std::vector<double> x = MachineRecord(fs, std::size_t{1} << 16);
  RecordPeakOptions o;  // keeps 24 peaks: the 30 strong lines alone exceed that
  RecordSpeed speed;
  speed.rpm = 1800.0;
  const RecordPeaks with_speed = AnalysePeaks(x, fs, 0.0, speed, o);
  EXPECT_EQ(CountOrders(with_speed), 3);
  // Without a speed there is nothing to keep them for: the most prominent 24 are the strong
  // lines (this is what the kept orders change).
  const RecordPeaks without = AnalysePeaks(x, fs, 0.0, RecordSpeed{}, o);
  for (const SpectralPeak& p : without.peaks.peaks) EXPECT_GT(p.frequency_Hz, 900.0);
}

TEST(SpectralPeaks, KeepNearKeepsTheLineNearestEachFrequencyBeyondMaxPeaks) {
  const double fs = 10000;
  const std::vector<double> x = MachineRecord(fs, std::size_t{1} << 16);
  SpectralPeakOptions o;
  o.max_peaks = 5;
  o.keep_near_Hz = {60.0, 4000.0};  // a line, and a frequency where there is none
  o.keep_tolerance_Hz = 0.6;
  const auto r = FindSpectralPeaks(x, fs, o);
  ASSERT_EQ(r.peaks.size(), 6u);
  EXPECT_NEAR(r.peaks[0].frequency_Hz, 60.0, 1e-3);
  for (std::size_t i = 1; i < r.peaks.size(); ++i) EXPECT_GT(r.peaks[i].frequency_Hz, 900.0);
  o.keep_tolerance_Hz = -1;
  EXPECT_THROW(FindSpectralPeaks(x, fs, o), Error);
}

}  // namespace
}  // namespace roughvib::signal
