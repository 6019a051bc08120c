#include "signal/average.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"
#include "oracle.h"
#include "signal/spectrum.h"

namespace roughvib::signal {
namespace {

TEST(SpectrumAverager, MeanAndStdMatchNumpy) {
  if (!testing::HaveScipy()) GTEST_SKIP() << "no /usr/bin/python3 with scipy";
  // 30 realisations, as the paper's Fig. 11.
  std::vector<double> all;
  SpectrumAverager avg;
  for (unsigned r = 0; r < 30; ++r) {
    const auto s = ComputeAmplitudeSpectrum(testing::WhiteNoise(512, 50 + r), 1000.0);
    avg.Add(s.frequency_Hz, s.amplitude);
    all.insert(all.end(), s.amplitude.begin(), s.amplitude.end());
  }
  const auto res = avg.Result();
  EXPECT_EQ(res.count, 30u);
  const auto ref =
      testing::RunScipy(all, "a = x.reshape(30, -1)\nout(a.mean(0), a.std(0, ddof=1))");
  const std::size_t nb = res.mean.size();
  ASSERT_EQ(ref.size(), 2 * nb);
  for (std::size_t k = 0; k < nb; ++k) {
    EXPECT_NEAR(res.mean[k], ref[k], 1e-13 * std::max(1.0, ref[k]));
    EXPECT_NEAR(res.std_dev[k], ref[nb + k], 1e-12 * std::max(1.0, ref[nb + k]));
  }
}

TEST(SpectrumAverager, RejectsAnotherAxisAndEmptyResult) {
  SpectrumAverager avg;
  EXPECT_THROW(avg.Result(), Error);
  avg.Add(std::vector<double>{0, 1, 2}, std::vector<double>{1, 1, 1});
  try {
    avg.Add(std::vector<double>{0, 1.5, 3}, std::vector<double>{1, 1, 1});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("spectrum 1: bin 1 is at 1.5"));
  }
  EXPECT_THROW(avg.Add(std::vector<double>{0, 1}, std::vector<double>{1, 1}), Error);
  const auto r = avg.Result();
  EXPECT_EQ(r.count, 1u);
  EXPECT_EQ(r.std_dev[0], 0.0);
}

}  // namespace
}  // namespace roughvib::signal
