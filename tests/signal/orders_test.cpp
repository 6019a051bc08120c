#include "signal/orders.h"

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"
#include "oracle.h"

namespace roughvib::signal {
namespace {

constexpr double kPi = std::numbers::pi;

SpectralPeak Peak(double f, double amp, double sigma = 0.01) {
  SpectralPeak p;
  p.frequency_Hz = f;
  p.amplitude = amp;
  p.frequency_sigma_Hz = sigma;
  return p;
}

TEST(SpindleOrders, PeaksNearIntegerOrdersAreLabelled) {
  std::vector<SpectralPeak> peaks{Peak(60.3, 1), Peak(120.1, 1), Peak(145.0, 2), Peak(179.0, 1),
                                  Peak(240.0, 1)};
  LabelSpindleOrders(peaks, 3600.0);  // 60 Hz; tolerance 0.02 orders = 1.2 Hz
  EXPECT_EQ(peaks[0].label, "order-1");
  EXPECT_EQ(peaks[1].label, "order-2");
  EXPECT_EQ(peaks[1].order, 2);
  EXPECT_EQ(peaks[2].label, "unknown");
  EXPECT_EQ(peaks[3].label, "order-3");
  EXPECT_EQ(peaks[4].label, "order-4");
  EXPECT_EQ(*MainRoughnessPeak(peaks), 2u);
  EXPECT_THAT([&] { LabelSpindleOrders(peaks, -5); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("spindle_rpm = -5 rpm")));
}

TEST(SpindleOrders, HarmonicCombIsFoundWithoutASpeed) {
  // Spindle at 5400 rpm (90 Hz, the Maxtor drive of Section 6): orders 1..6 of decreasing
  // amplitude, plus the roughness-induced peak at 145 Hz (Fig. 13).
  const double fs = 5000;
  auto x = testing::WhiteNoise(50000, 12, 0.02);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double t = k / fs;
    for (int K = 1; K <= 6; ++K) x[k] += (0.5 / K) * std::sin(2 * kPi * 90.0 * K * t + K);
    x[k] += 0.8 * std::sin(2 * kPi * 145.0 * t);
  }
  auto r = FindSpectralPeaks(x, fs);
  ASSERT_EQ(r.peaks.size(), 7u);
  const auto comb = DetectHarmonicComb(r.peaks);
  ASSERT_TRUE(comb.found) << comb.message;
  EXPECT_EQ(comb.matched, 6u);
  EXPECT_NEAR(comb.fundamental_Hz, 90.0, 1e-3);
  EXPECT_LT(comb.fundamental_sigma_Hz, 1e-3);
  LabelComb(r.peaks, comb);
  const auto main = MainRoughnessPeak(r.peaks);
  ASSERT_TRUE(main.has_value());
  EXPECT_NEAR(r.peaks[*main].frequency_Hz, 145.0, 1e-3);
  EXPECT_EQ(r.peaks[*main].label, "unknown");
  // With the speed given, the same labels.
  auto r2 = FindSpectralPeaks(x, fs);
  LabelSpindleOrders(r2.peaks, 5400.0);
  for (std::size_t i = 0; i < r.peaks.size(); ++i) EXPECT_EQ(r.peaks[i].label, r2.peaks[i].label);
}

TEST(SpindleOrders, NoCombAmongUnrelatedPeaks) {
  std::vector<SpectralPeak> peaks{Peak(101, 1), Peak(187, 1), Peak(263, 1), Peak(419, 1)};
  EXPECT_FALSE(DetectHarmonicComb(peaks).found);
}

TEST(RunUp, RidgesAreClassifiedBySlope) {
  // Spindle run-up 3000 -> 4500 rpm over 8 s. Components: order 1 (50 -> 75 Hz), order 6
  // (300 -> 450 Hz), a structural resonance at 700 Hz, and the roughness-induced vibration with
  // f = 145 Hz * 3600 rpm / rpm (Eq. (40): f ~ 1 / v_s, v_s ~ rpm): 174 -> 116 Hz. No crossings.
  const double fs = 4096, T = 8.0;
  const std::size_t n = static_cast<std::size_t>(fs * T);
  SpeedProfile sp;
  sp.dt_s = 0.01;
  for (double t = 0; t <= T + 0.02; t += sp.dt_s) sp.rpm.push_back(3000 + 1500 * t / T);
  auto x = testing::WhiteNoise(n, 5, 0.1);
  double ph1 = 0, ph6 = 0, phr = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = k / fs, rpm = 3000 + 1500 * t / T;
    const double f1 = rpm / 60, fr = 145.0 * 3600 / rpm;
    x[k] += std::sin(ph1) + 0.7 * std::sin(ph6) + 0.5 * std::sin(2 * kPi * 700 * t) +
            0.9 * std::sin(phr);
    ph1 += 2 * kPi * f1 / fs;
    ph6 += 2 * kPi * 6 * f1 / fs;
    phr += 2 * kPi * fr / fs;
  }
  RidgeOptions o;
  o.spectrogram.segment_length = 1024;
  const auto res = TrackRunUpRidges(x, fs, 0.0, sp, o);
  ASSERT_GE(res.ridges.size(), 4u) << res.message;
  std::map<std::string, const Ridge*> by_label;
  for (const auto& r : res.ridges)
    if (!by_label.count(r.label)) by_label[r.label] = &r;
  ASSERT_TRUE(by_label.count("order-1"));
  ASSERT_TRUE(by_label.count("order-6"));
  ASSERT_TRUE(by_label.count("structural"));
  ASSERT_TRUE(by_label.count("roughness"));
  EXPECT_NEAR(by_label["order-1"]->slope, 1.0, 0.05);
  EXPECT_NEAR(by_label["order-6"]->slope, 1.0, 0.05);
  EXPECT_NEAR(by_label["structural"]->slope, 0.0, 0.05);
  EXPECT_NEAR(by_label["structural"]->mean_frequency_Hz, 700.0, 1.0);
  EXPECT_NEAR(by_label["roughness"]->slope, -1.0, 0.05);
  // The four strongest ridges are these four (no sidelobe or noise ridges above them).
  std::set<std::string> top;
  for (std::size_t i = 0; i < 4; ++i) top.insert(res.ridges[i].label);
  EXPECT_EQ(top, (std::set<std::string>{"order-1", "order-6", "structural", "roughness"}));
}

TEST(RunUp, SpeedProfileMustCoverTheRecord) {
  SpeedProfile sp;
  sp.dt_s = 0.1;
  sp.rpm = {3000, 3100};
  EXPECT_THAT([&] { TrackRunUpRidges(testing::WhiteNoise(8192, 1), 1024.0, 0.0, sp); },
              ::testing::ThrowsMessage<Error>(
                  ::testing::HasSubstr("speed profile covers 0.000000..0.100000 s")));
  sp.rpm = {3000, -1};
  EXPECT_THAT([&] { TrackRunUpRidges(testing::WhiteNoise(8192, 1), 1024.0, 0.0, sp); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("sample 1 = -1")));
}

}  // namespace
}  // namespace roughvib::signal
