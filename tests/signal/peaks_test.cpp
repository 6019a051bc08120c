#include "signal/peaks.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"
#include "oracle.h"

namespace roughvib::signal {
namespace {

// Fixed data with plateaus, ties of height, nested peaks and noise.
std::vector<double> FixedData() {
  auto x = testing::WhiteNoise(600, 21, 0.3);
  for (std::size_t k = 0; k < x.size(); ++k) {
    x[k] +=
        std::sin(2 * std::numbers::pi * k / 50.0) + 0.5 * std::sin(2 * std::numbers::pi * k / 7.0);
    x[k] = std::round(x[k] * 20) / 20;  // quantised: plateaus and equal heights occur
  }
  return x;
}

struct Case {
  std::string kwargs;
  FindPeaksOptions options;
};

TEST(FindPeaks, MatchesScipyFindPeaks) {
  if (!testing::HaveScipy()) GTEST_SKIP() << "no /usr/bin/python3 with scipy";
  const auto x = FixedData();
  std::vector<Case> cases;
  cases.push_back({"", {}});
  {
    FindPeaksOptions o;
    o.height.min = 0.5;
    cases.push_back({"height=0.5", o});
  }
  {
    FindPeaksOptions o;
    o.height.min = 0.2;
    o.height.max = 1.2;
    o.prominence.min = 0.4;
    cases.push_back({"height=(0.2, 1.2), prominence=0.4", o});
  }
  {
    FindPeaksOptions o;
    o.distance = 12.5;
    cases.push_back({"distance=12.5", o});
  }
  {
    FindPeaksOptions o;
    o.prominence.min = 0.3;
    o.wlen = 40;
    o.width.min = 2.0;
    o.width.max = 9.0;
    cases.push_back({"prominence=0.3, wlen=40, width=(2, 9)", o});
  }
  {
    FindPeaksOptions o;
    o.threshold.min = 0.05;
    o.prominence.min = 0.1;
    o.rel_height = 0.8;
    o.width.min = 0.0;
    cases.push_back({"threshold=0.05, prominence=0.1, rel_height=0.8, width=0", o});
  }
  std::string script;
  for (const Case& c : cases) {
    script += "p, d = ss.find_peaks(x, " + c.kwargs +
              ")\npr, lb, rb = ss.peak_prominences(x, p, wlen=" +
              (c.options.wlen ? std::to_string(*c.options.wlen) : "None") +
              ")\nw, wh, li, ri = ss.peak_widths(x, p, rel_height=" +
              std::to_string(c.options.rel_height) +
              ", prominence_data=(pr, lb, rb))\nout(len(p), p, pr, lb, rb, w, li, ri)\n";
  }
  const auto all = testing::RunScipy(x, script);
  std::size_t at = 0;
  for (const Case& c : cases) {
    const auto peaks = FindPeaks(x, c.options);
    ASSERT_LT(at, all.size()) << c.kwargs;
    const std::size_t n = static_cast<std::size_t>(all[at]);
    ASSERT_LE(at + 1 + 7 * n, all.size()) << c.kwargs;
    const std::vector<double> ref(all.begin() + static_cast<std::ptrdiff_t>(at),
                                  all.begin() + static_cast<std::ptrdiff_t>(at + 1 + 7 * n));
    at += 1 + 7 * n;
    ASSERT_EQ(peaks.size(), n) << c.kwargs;
    ASSERT_GT(n, 3u) << c.kwargs;  // a case that selects nothing would test nothing
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(peaks[i].index, static_cast<std::size_t>(ref[1 + i])) << c.kwargs;
      EXPECT_NEAR(peaks[i].prominence, ref[1 + n + i], 1e-12) << c.kwargs;
      EXPECT_EQ(peaks[i].left_base, static_cast<std::size_t>(ref[1 + 2 * n + i])) << c.kwargs;
      EXPECT_EQ(peaks[i].right_base, static_cast<std::size_t>(ref[1 + 3 * n + i])) << c.kwargs;
      EXPECT_NEAR(peaks[i].width, ref[1 + 4 * n + i], 1e-9) << c.kwargs;
      EXPECT_NEAR(peaks[i].left_ips, ref[1 + 5 * n + i], 1e-9) << c.kwargs;
      EXPECT_NEAR(peaks[i].right_ips, ref[1 + 6 * n + i], 1e-9) << c.kwargs;
    }
  }
}

TEST(FindPeaks, PlateauMiddleAndEdgesAreNotPeaks) {
  const std::vector<double> x{3, 1, 2, 2, 2, 2, 1, 0, 5};
  const auto p = FindPeaks(x);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].index, 3u);  // (2 + 5) / 2
  EXPECT_EQ(p[0].plateau_size, 4u);
}

TEST(FindPeaks, InvalidConditionsAreNamed) {
  FindPeaksOptions o;
  o.distance = 0.5;
  EXPECT_THAT(
      [&] {
        FindPeaks(std::vector<double>{1, 2, 1}, o);
      },
      ::testing::ThrowsMessage<Error>(::testing::HasSubstr("distance = 0.5 samples")));
  o.distance.reset();
  o.prominence.min = 2;
  o.prominence.max = 1;
  EXPECT_THAT(
      [&] {
        FindPeaks(std::vector<double>{1, 2, 1}, o);
      },
      ::testing::ThrowsMessage<Error>(::testing::HasSubstr("prominence: min = 2")));
}

}  // namespace
}  // namespace roughvib::signal

namespace roughvib::signal {
namespace {

// Prominences over the whole sequence are found by monotonic-stack sweeps, not by walking from
// every peak: the same bases as scipy's walk, ties included. A falling spectrum-like sequence
// (the walks' worst case) quantised to 0.1 so that equal minima are common.
TEST(FindPeaks, ProminenceBasesMatchScipyWithTiesOnAFallingSequence) {
  if (!testing::HaveScipy()) GTEST_SKIP() << "no /usr/bin/python3 with scipy";
  std::vector<double> x(3000);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = std::round(10.0 * (30.0 / (1.0 + 0.01 * i) + 3.0 * u(rng))) / 10.0;
  const auto peaks = FindPeaks(x, {});
  const auto ref =
      testing::RunScipy(x,
                        "p, d = ss.find_peaks(x)\npr, lb, rb = ss.peak_prominences(x, p)\n"
                        "out(len(p), p, pr, lb, rb)\n");
  const std::size_t n = static_cast<std::size_t>(ref[0]);
  ASSERT_EQ(peaks.size(), n);
  ASSERT_GT(n, 500u);
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(peaks[i].index, static_cast<std::size_t>(ref[1 + i]));
    EXPECT_EQ(peaks[i].prominence, ref[1 + n + i]);  // the same two samples subtracted
    EXPECT_EQ(peaks[i].left_base, static_cast<std::size_t>(ref[1 + 2 * n + i])) << i;
    EXPECT_EQ(peaks[i].right_base, static_cast<std::size_t>(ref[1 + 3 * n + i])) << i;
  }
}

}  // namespace
}  // namespace roughvib::signal
