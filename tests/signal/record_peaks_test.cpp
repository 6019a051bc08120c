#include "signal/record_peaks.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"
#include "common/format.h"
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
  // 30 and 90 Hz (as strong, 200 bins away) are not kept, so not fitted: their rectangular-window
  // leakage moves the ML estimate by ~0.01 bin (0.15 Hz bins; 1.2e-3 Hz measured).
  EXPECT_NEAR(r.peaks[0].frequency_Hz, 60.0, 3e-3);
  for (std::size_t i = 1; i < r.peaks.size(); ++i) EXPECT_GT(r.peaks[i].frequency_Hz, 900.0);
  o.keep_tolerance_Hz = -1;
  EXPECT_THROW(FindSpectralPeaks(x, fs, o), Error);
}

}  // namespace
}  // namespace roughvib::signal

namespace roughvib::signal {
namespace {

// Step 4 on stationary tones: the phase-coherence test passes (false-alarm probability 1e-3 by
// construction), so the sigma stays the bound. 200 records at 20 dB per-sample SNR; the count of
// false alarms is Binomial(200, 1e-3): P(>= 3) = 1e-3, so at most 2.
TEST(LineStability, StationaryTonesKeepTheBound) {
  const double fs = 10000;
  const std::size_t n = 1 << 15;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int not_coherent = 0;
  std::vector<double> x(n);
  for (int r = 0; r < 200; ++r) {
    const double f0 = 1234.5 + u(rng), ph = 6.28 * u(rng);
    for (std::size_t k = 0; k < n; ++k) x[k] = std::cos(2 * kPi * f0 * k / fs + ph) + g(rng);
    const auto res = FindSpectralPeaks(x, fs, {});
    ASSERT_FALSE(res.peaks.empty());
    const SpectralPeak& p = *std::max_element(
        res.peaks.begin(), res.peaks.end(),
        [](const SpectralPeak& a, const SpectralPeak& b) { return a.amplitude < b.amplitude; });
    ASSERT_TRUE(p.coherence_p.has_value()) << p.scatter_note;
    if (*p.coherence_p < 1e-3)
      ++not_coherent;
    else
      EXPECT_EQ(p.frequency_sigma_Hz, p.bound_sigma_Hz);
    EXPECT_FALSE(p.drifting && *p.coherence_p >= 1e-3);
  }
  EXPECT_LE(not_coherent, 2);
}

// A line whose frequency rises linearly by 0.2 Hz over 3.3 s (a shaft speeding up by 0.02%):
// not coherent, drifting, at the rate put in (the segment frequencies are the instantaneous
// frequency at the segment centres, up to noise: 3% of the rate here), and its sigma the scatter.
TEST(LineStability, ALinearDriftIsDriftingAtItsRate) {
  const double fs = 10000, rate_Hz_s = 0.2 / 3.2768, f0 = 1000.3;
  const std::size_t n = 1 << 15;
  std::vector<double> x = testing::WhiteNoise(n, 11, 0.01);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = k / fs;
    x[k] += std::cos(2 * kPi * (f0 * t + 0.5 * rate_Hz_s * t * t));
  }
  const auto res = FindSpectralPeaks(x, fs, {});
  ASSERT_EQ(res.peaks.size(), 1u);
  const SpectralPeak& p = res.peaks[0];
  ASSERT_TRUE(p.coherence_p.has_value()) << p.scatter_note;
  EXPECT_LT(*p.coherence_p, 1e-6);
  EXPECT_TRUE(p.drifting);
  EXPECT_NEAR(p.drift_Hz_per_s, rate_Hz_s, 0.03 * rate_Hz_s);
  EXPECT_EQ(p.frequency_sigma_Hz, *p.scatter_sigma_Hz);
  EXPECT_GT(p.frequency_sigma_Hz, 3 * p.bound_sigma_Hz);
}

// Two lines closer than 3 segment bins (8 segments of 4096 samples at 10 kHz: 2.44 Hz bins)
// cannot be told apart in the segments: their beat looks like wander. The sigma takes it (never
// below what the record shows), the lines are not called drifting, and the note says why.
TEST(LineStability, UnresolvedNeighboursAreNotCalledDrifting) {
  const double fs = 10000;
  const std::size_t n = 1 << 15;
  std::vector<double> x = testing::WhiteNoise(n, 12, 0.01);
  for (std::size_t k = 0; k < n; ++k)
    x[k] += std::cos(2 * kPi * 1000.0 * k / fs) + 0.5 * std::cos(2 * kPi * 1005.0 * k / fs);
  const auto res = FindSpectralPeaks(x, fs, {});
  ASSERT_EQ(res.peaks.size(), 2u);
  for (const SpectralPeak& p : res.peaks) {
    EXPECT_FALSE(p.drifting);
    EXPECT_THAT(p.scatter_note, ::testing::HasSubstr("within 3 segment bins"));
    EXPECT_GE(p.frequency_sigma_Hz, p.bound_sigma_Hz);
    EXPECT_NEAR(p.frequency_Hz, p.frequency_Hz < 1002 ? 1000.0 : 1005.0, 1e-3);
  }
}

}  // namespace
}  // namespace roughvib::signal

namespace roughvib::signal {
namespace {

// Where the exact maximum likelihood changes the answer and where it does not. On a stationary
// tone it reaches the bound, 1.53x below the windowed DTFT's RMSE (SpectralPeaks.
// MaximumLikelihoodReachesTheCramerRaoBound, WindowedDtftRefinementCostsTheWindowsVarianceFactor).
// On a wandering line (frequency modulated by a slow random walk) the two are estimates of a
// moving frequency's mean that differ by a fraction of the line's sigma, the scatter (0.31 sigma
// here): FindSpectralPeaks then keeps the windowed estimate and spends no RELAX passes on it.
TEST(LineStability, MaximumLikelihoodChangesNothingOnAWanderingLine) {
  const double fs = 10000;
  const std::size_t n = 1 << 16;
  std::vector<double> x = testing::WhiteNoise(n, 21, 0.05);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  double f = 1500.0, phase = 0.0, walk = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k % 512 == 0) walk += 0.004 * g(rng);
    phase += 2 * kPi * (f + walk) / fs;
    x[k] += std::cos(phase);
  }
  SpectralPeakOptions ml;
  SpectralPeakOptions windowed;
  windowed.estimator = FrequencyEstimator::kWindowedDtft;
  auto strongest = [](const SpectralPeaksResult& r) {
    return *std::max_element(
        r.peaks.begin(), r.peaks.end(),
        [](const SpectralPeak& u, const SpectralPeak& v) { return u.amplitude < v.amplitude; });
  };
  const auto a = FindSpectralPeaks(x, fs, ml), b = FindSpectralPeaks(x, fs, windowed);
  ASSERT_FALSE(a.peaks.empty());
  ASSERT_FALSE(b.peaks.empty());
  const SpectralPeak p = strongest(a);
  ASSERT_TRUE(p.coherence_p.has_value());
  EXPECT_LT(*p.coherence_p, 1e-3);
  EXPECT_EQ(p.estimator, FrequencyEstimator::kWindowedDtft);  // not refined further
  EXPECT_EQ(p.frequency_Hz, strongest(b).frequency_Hz);
  // What RELAX gives (forced on by switching the stability test off) is within half a sigma.
  SpectralPeakOptions forced;
  forced.scatter_segments = 0;
  const SpectralPeak q = strongest(FindSpectralPeaks(x, fs, forced));
  EXPECT_EQ(q.estimator, FrequencyEstimator::kMaximumLikelihood);
  EXPECT_LT(std::abs(q.frequency_Hz - p.frequency_Hz), 0.5 * p.frequency_sigma_Hz)
      << q.frequency_Hz << " vs " << p.frequency_Hz << " +- " << p.frequency_sigma_Hz;
}

// The rpm channel's unit read through the unit table: SI 1/s (what importers store) is x 60; a
// record written elsewhere in rpm, Hz or kHz is converted by its factor; no unit means rpm.
TEST(RecordSpindleSpeed, RpmChannelConvertedByItsUnit) {
  auto speed = [](const std::string& unit, double value) {
    io::Record r;
    io::Channel c;
    c.name = "tach";
    c.unit = unit;
    c.samples = {value, value};
    c.dt_s = 0.01;
    r.channels.push_back(c);
    r.operating_point.rpm_channel = "tach";
    return *RecordSpindleSpeed(r, std::nullopt).rpm;
  };
  EXPECT_EQ(speed("1/s", 30), 1800);
  EXPECT_EQ(speed("rpm", 1800), 1800);  // 60 x (1/60): exactly 1 in binary
  EXPECT_EQ(speed("Hz", 30), 1800);
  EXPECT_EQ(speed("kHz", 0.03), 60.0 * 1e3 * 0.03);
  EXPECT_EQ(speed("", 1800), 1800);
  EXPECT_EQ(speed("V", 1800), 1800);  // not a rotation speed: taken as rpm, as before
}

// A pulse-train tachometer found by its name and converted (signal/tacho.h), stated in `filled`;
// a given speed wins, with a warning beyond 2 %.
TEST(RecordSpindleSpeed, PulseTrainTachometerFoundAndStated) {
  // 2 pulses/rev at 1800 rpm: a pulse every 1/60 s, 10 kHz: every 166.67 samples; 1 s.
  const double fs = 10000, ppr = 2, rpm = 1800, period_s = 60 / (rpm * ppr);
  io::Record r;
  io::Channel tach;
  tach.name = "Tach";
  tach.unit = "V";
  tach.dt_s = 1 / fs;
  for (std::size_t k = 0; k < 10000; ++k) {
    const double ph = std::fmod(static_cast<double>(k) / fs, period_s) / period_s;
    tach.samples.push_back(ph > 0.5 && ph < 0.6 ? 5.0 : 0.0);
  }
  io::Channel acc;
  acc.name = "acc";
  acc.unit = "m/s^2";
  acc.dt_s = 1 / fs;
  acc.samples.assign(10000, 0.0);
  acc.samples[3] = 1;
  r.channels = {tach, acc};
  r.operating_point.pulses_per_rev = ppr;
  const RecordSpeed s = RecordSpindleSpeed(r, std::nullopt, "lab.mat");
  ASSERT_TRUE(s.rpm);
  // Hard edges: each crossing within half a sample, the mean over 59 periods (0.983 s) within
  // 1e-4 s / 0.983 s = 1e-4 relative.
  EXPECT_NEAR(*s.rpm / rpm, 1.0, 1e-4);
  EXPECT_EQ(s.filled, "spindle_rpm = " + FormatNumber(*s.rpm) +
                          " rpm from channel \"Tach\" (pulse train, 2 pulses/rev, 60 pulses)");
  EXPECT_TRUE(s.warnings.empty());
  const RecordSpeed near = RecordSpindleSpeed(r, 1800 * 1.01, "lab.mat");
  EXPECT_EQ(*near.rpm, 1800 * 1.01);
  EXPECT_TRUE(near.warnings.empty());  // 1 % apart
  const RecordSpeed far = RecordSpindleSpeed(r, 1800 * 1.05, "lab.mat");
  EXPECT_EQ(*far.rpm, 1800 * 1.05);  // the given value wins
  ASSERT_EQ(far.warnings.size(), 1u);
  EXPECT_NE(far.warnings[0].find("lab.mat: spindle_rpm = 1890 rpm as given, but the tachometer"),
            std::string::npos)
      << far.warnings[0];
  EXPECT_NE(far.warnings[0].find("check pulses_per_rev"), std::string::npos);
  // pulses_per_rev left out: 1, so twice the speed (the warning's hint).
  r.operating_point.pulses_per_rev.reset();
  EXPECT_NEAR(*RecordSpindleSpeed(r, std::nullopt).rpm / (2 * rpm), 1.0, 1e-4);
}

}  // namespace
}  // namespace roughvib::signal
