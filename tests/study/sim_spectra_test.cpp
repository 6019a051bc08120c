// Section 4.3's trends (issue 5 "Done when"): on the 4 um, 4 deg sawtooth with the corrected
// reading, the |Phidot| peak moves down with friction while the |Xdot| peak moves up.
#include "study/sim_spectra.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/paper_scenes.h"

namespace roughvib::study {
namespace {

// Section 4.3's scene under the corrected reading (sim/paper_scenes.h, as `reproduce` runs it).
sim::Scene Section43(double mu) {
  return sim::Section43Slider(model::Preset("paper-table1-corrected"), mu);
}

TEST(SimulatedSpectra, Section43PeaksMoveWithFriction) {
  // Paper: mu = 0: 10.5 / 9.0 kHz; mu = 0.5: 11.5 / 6 kHz; mu = 1: 12.0 / 3.5 kHz (|Xdot| /
  // |Phidot|). Averaged over 8 sawtooth phases the maxima are stable to a few hundred Hz, so the
  // trends are asserted with margins of 0.5 kHz.
  const SimulatedSpectra a = SimulateSpectra(Section43(0.0));
  const SimulatedSpectra b = SimulateSpectra(Section43(0.5));
  const SimulatedSpectra c = SimulateSpectra(Section43(1.0));
  for (const auto* s : {&a, &b, &c}) {
    ASSERT_TRUE(s->xdot_peak && s->phidot_peak);
    EXPECT_EQ(s->runs, 8);
  }
  RecordProperty("xdot_kHz", std::to_string(a.xdot_peak->frequency_Hz / 1e3) + " " +
                                 std::to_string(b.xdot_peak->frequency_Hz / 1e3) + " " +
                                 std::to_string(c.xdot_peak->frequency_Hz / 1e3));
  RecordProperty("phidot_kHz", std::to_string(a.phidot_peak->frequency_Hz / 1e3) + " " +
                                   std::to_string(b.phidot_peak->frequency_Hz / 1e3) + " " +
                                   std::to_string(c.phidot_peak->frequency_Hz / 1e3));
  EXPECT_GT(a.phidot_peak->frequency_Hz, b.phidot_peak->frequency_Hz + 500);
  EXPECT_GT(b.phidot_peak->frequency_Hz, c.phidot_peak->frequency_Hz + 500);
  EXPECT_GT(b.xdot_peak->frequency_Hz, a.xdot_peak->frequency_Hz + 500);
  // |Phidot| peaks below |Xdot| (paper: "usually lower ... the difference increases with mu").
  EXPECT_LT(a.phidot_peak->frequency_Hz, a.xdot_peak->frequency_Hz);
  // The mu = 0 |Xdot| peak is Table 2's numeric 10.5 kHz within 10%.
  EXPECT_NEAR(a.xdot_peak->frequency_Hz, 10.5e3, 1.05e3);
}

// The two |Phidot| statistics of Sec. 4.4 (issue 15): on a spectrum with a small hump at 7 kHz
// under a large one at 16 kHz, the global maximum is 16 kHz and the largest local peak below
// 9 kHz is 7 kHz; a monotone flank there has no local peak (none, not its edge); a flat top is
// one peak, at its first bin.
TEST(SimulatedSpectra, LargestLocalPeakIsTheHumpNotTheEdgeOrTheGlobalMaximum) {
  signal::SpectrumAverageResult a;
  for (int k = 0; k <= 500; ++k) {
    const double f = 100.0 * k;
    a.frequency_Hz.push_back(f);
    a.mean.push_back(1.0 * std::exp(-std::pow((f - 7000) / 800, 2)) +
                     5.0 * std::exp(-std::pow((f - 16000) / 2000, 2)));
  }
  const auto global = MaximumInBand(a, 1000, 50000, 300);
  ASSERT_TRUE(global);
  EXPECT_EQ(global->frequency_Hz, 16000);
  const auto local = LargestLocalPeakInBand(a, 1000, 9000, 300);
  ASSERT_TRUE(local);
  EXPECT_EQ(local->frequency_Hz, 7000);
  // Between the humps the spectrum only rises towards 16 kHz: no local peak in [10, 15] kHz.
  EXPECT_FALSE(LargestLocalPeakInBand(a, 10000, 15000, 300));
  signal::SpectrumAverageResult flat;
  flat.frequency_Hz = {0, 100, 200, 300, 400, 500};
  flat.mean = {0, 1, 2, 2, 1, 0};
  const auto top = LargestLocalPeakInBand(flat, 0, 500, 0);
  ASSERT_TRUE(top);
  EXPECT_EQ(top->frequency_Hz, 200);
}

// The moving average against its definition, summed bin by bin: the window is 2 half + 1 bins
// with half = floor(smooth_Hz / (2 df)), shrinking at both ends. The running sum rounds
// differently from the direct sum: agreement to 1e-12 relative (values of order 1, 2000 bins).
TEST(SmoothedMean, IsTheMovingAverageOverTheWindowShrinkingAtTheEnds) {
  signal::SpectrumAverageResult a;
  for (int k = 0; k < 2000; ++k) {
    a.frequency_Hz.push_back(10.0 * k);
    a.mean.push_back(1.0 + std::sin(0.37 * k) + 0.5 * std::cos(0.011 * k * k));
  }
  for (const double smooth_Hz : {0.0, 15.0, 45.0, 1500.0}) {
    const long half = static_cast<long>(std::floor(smooth_Hz / 20.0));  // df = 10 Hz
    const std::vector<double> got = SmoothedMean(a, smooth_Hz);
    ASSERT_EQ(got.size(), a.mean.size());
    for (long k = 0; k < 2000; ++k) {
      double sum = 0;
      int n = 0;
      for (long i = std::max(0L, k - half); i <= std::min(1999L, k + half); ++i, ++n)
        sum += a.mean[static_cast<std::size_t>(i)];
      EXPECT_NEAR(got[static_cast<std::size_t>(k)], sum / n, 1e-12)
          << smooth_Hz << " Hz, bin " << k;
    }
  }
  // 45 Hz over 10 Hz bins: 5 bins in the middle, 3 at the first bin.
  EXPECT_NEAR(SmoothedMean(a, 45)[0], (a.mean[0] + a.mean[1] + a.mean[2]) / 3, 1e-15);
}

TEST(SmoothedMean, FewerThanTwoBinsAreLeftAsTheyAre) {
  signal::SpectrumAverageResult a;
  a.frequency_Hz = {100};
  a.mean = {0.3};
  EXPECT_EQ(SmoothedMean(a, 1500), a.mean);
  EXPECT_TRUE(SmoothedMean(signal::SpectrumAverageResult{}, 1500).empty());
}

}  // namespace
}  // namespace roughvib::study
