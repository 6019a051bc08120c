#include "signal/window.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"
#include "oracle.h"

namespace roughvib::signal {
namespace {

using testing::HaveScipy;
using testing::RunScipy;

TEST(Window, MatchesScipyPeriodicWindows) {
  if (!HaveScipy()) GTEST_SKIP() << "no /usr/bin/python3 with scipy";
  const std::size_t n = 257;  // odd and even lengths behave alike for periodic windows
  const std::pair<WindowType, const char*> cases[] = {
      {WindowType::kRectangular, "boxcar"},
      {WindowType::kHann, "hann"},
      {WindowType::kHamming, "hamming"},
      {WindowType::kBlackmanHarris, "blackmanharris"},
      {WindowType::kFlatTop, "flattop"}};
  std::string script;
  for (const auto& [type, name] : cases) {
    script += std::string("out(ss.get_window('") + name + "', " + std::to_string(n) + "))\n";
  }
  const auto ref = RunScipy({}, script);
  ASSERT_EQ(ref.size(), n * std::size(cases));
  std::size_t at = 0;
  for (const auto& [type, name] : cases) {
    const auto w = MakeWindow(type, n);
    for (std::size_t i = 0; i < n; ++i)
      EXPECT_NEAR(w[i], ref[at + i], 1e-15) << name << " sample " << i;
    at += n;
  }
}

TEST(Window, SymmetricIsSymmetric) {
  const auto w = MakeWindow(WindowType::kHann, 11, WindowSymmetry::kSymmetric);
  for (std::size_t i = 0; i < 11; ++i) EXPECT_NEAR(w[i], w[10 - i], 1e-15);
  EXPECT_NEAR(w[5], 1.0, 1e-15);
}

TEST(Window, CoherentGainAndEnbwAreTheTextbookValues) {
  // Harris (1978), Table 1: Hann CG 0.5, ENBW 1.5 bins; Hamming 0.54, 1.36; 4-term
  // Blackman-Harris 0.36, 2.00; flat-top ENBW 3.77 (scipy's coefficients).
  const std::size_t n = 4096;
  auto p = ComputeWindowProperties(WindowType::kHann, n);
  EXPECT_NEAR(p.coherent_gain, 0.5, 1e-12);
  EXPECT_NEAR(p.enbw_bins, 1.5, 1e-12);
  EXPECT_NEAR(p.mainlobe_3dB_bins, 1.44, 0.01);
  EXPECT_NEAR(p.frequency_variance_factor, 2.3428, 1e-3);
  p = ComputeWindowProperties(WindowType::kHamming, n);
  EXPECT_NEAR(p.coherent_gain, 0.54, 1e-12);
  EXPECT_NEAR(p.enbw_bins, 1.3628, 1e-3);
  p = ComputeWindowProperties(WindowType::kBlackmanHarris, n);
  EXPECT_NEAR(p.coherent_gain, 0.35875, 1e-12);
  EXPECT_NEAR(p.enbw_bins, 2.0044, 1e-3);
  p = ComputeWindowProperties(WindowType::kFlatTop, n);
  EXPECT_NEAR(p.enbw_bins, 3.77, 0.01);
  p = ComputeWindowProperties(WindowType::kRectangular, n);
  EXPECT_DOUBLE_EQ(p.enbw_bins, 1.0);
  EXPECT_DOUBLE_EQ(p.frequency_variance_factor, 1.0);
}

TEST(Window, ParseNamesAndRejectsUnknown) {
  EXPECT_EQ(ParseWindow("Hann"), WindowType::kHann);
  EXPECT_EQ(ParseWindow("flat-top"), WindowType::kFlatTop);
  EXPECT_EQ(ParseWindow("boxcar"), WindowType::kRectangular);
  for (auto t : {WindowType::kRectangular, WindowType::kHann, WindowType::kHamming,
                 WindowType::kBlackmanHarris, WindowType::kFlatTop}) {
    EXPECT_EQ(ParseWindow(WindowName(t)), t);
  }
  try {
    ParseWindow("kaiser");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("window = \"kaiser\" is not a known window"));
  }
  EXPECT_THROW(MakeWindow(WindowType::kHann, 0), Error);
}

}  // namespace
}  // namespace roughvib::signal
