// The spectral module's inner loops against direct evaluation: the four-phasor DTFT sums, the
// closed-form leakage table and the long-window recurrence.
#include "signal/internal/dtft.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "signal/internal/leakage.h"
#include "signal/window.h"

namespace roughvib::signal {
namespace {

constexpr double kPi = std::numbers::pi;

internal::DtftSums DirectSums(const std::vector<double>& x, const std::vector<double>& w,
                              double omega, double c) {
  internal::DtftSums s;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double t = static_cast<double>(k) - c;
    const std::complex<double> z = (w.empty() ? x[k] : x[k] * w[k]) * std::polar(1.0, -omega * t);
    s.y0 += z;
    s.y1 += t * z;
    s.y2 += t * t * z;
  }
  return s;
}

TEST(DtftSums, MatchDirectEvaluation) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  // Lengths around the lane width (4) and the re-seed interval (1024), a record-sized one.
  for (const std::size_t n : {1ul, 3ul, 5ul, 1023ul, 1024ul, 1027ul, 100003ul}) {
    std::vector<double> x(n);
    for (double& v : x) v = g(rng);
    const std::vector<double> w = MakeWindow(WindowType::kHann, n);
    for (const double omega : {0.0, 1e-3, 0.7, kPi - 1e-3}) {
      for (const double c : {0.0, 0.5 * static_cast<double>(n - 1), -12345.0}) {
        for (const bool windowed : {false, true}) {
          const auto ref = DirectSums(x, windowed ? w : std::vector<double>{}, omega, c);
          const auto got = internal::Sums(
              x, windowed ? std::span<const double>(w) : std::span<const double>{}, omega, c, true);
          const auto y0 =
              internal::Sums(x, windowed ? std::span<const double>(w) : std::span<const double>{},
                             omega, c, false);
          // Rounding of n-term sums of O(1) terms with phasor drift < 1e-13 per term: relative
          // to the sum of |terms| (sqrt(n) sigma for the noise), 1e-12 holds with margin.
          double a0 = 0, a1 = 0, a2 = 0;
          for (std::size_t k = 0; k < n; ++k) {
            const double t = std::abs(static_cast<double>(k) - c), v = std::abs(x[k]);
            a0 += v;
            a1 += t * v;
            a2 += t * t * v;
          }
          EXPECT_LE(std::abs(got.y0 - ref.y0), 1e-12 * a0) << n << " " << omega << " " << c;
          EXPECT_LE(std::abs(got.y1 - ref.y1), 1e-12 * a1) << n << " " << omega << " " << c;
          EXPECT_LE(std::abs(got.y2 - ref.y2), 1e-12 * a2) << n << " " << omega << " " << c;
          EXPECT_EQ(y0.y0, got.y0);  // the same loop, with or without derivatives
          EXPECT_EQ(y0.y1, std::complex<double>{});
        }
      }
    }
  }
}

TEST(LeakageEnvelope, ClosedFormMatchesTheWindowsDtft) {
  // The table (leakage.h): at 1/8-bin nodes d_i, the largest |W(d)| / W(0) over the nodes within
  // half a bin, W the DTFT of the 1024-point window. Reference: W by direct 1024-term sums.
  for (const WindowType type : {WindowType::kRectangular, WindowType::kHann, WindowType::kHamming,
                                WindowType::kBlackmanHarris, WindowType::kFlatTop}) {
    const std::vector<double> w = MakeWindow(type, 1024);
    auto resp = [&](double d) {
      std::complex<double> s;
      for (std::size_t k = 0; k < w.size(); ++k)
        s += w[k] * std::polar(1.0, -2 * kPi * d * static_cast<double>(k) / 1024.0);
      return std::abs(s);
    };
    const double w0 = resp(0.0);
    for (const int node : {0, 3, 4, 8, 12, 18, 24, 61, 320, 1604}) {
      double ref = 0;
      for (int j = node - 4; j <= node + 4; ++j) ref = std::max(ref, resp(std::abs(j) / 8.0) / w0);
      // 1e-13 absolute: the closed form and the direct sum differ by the rounding of 1024 terms.
      EXPECT_NEAR(internal::LeakageEnvelope(type, node / 8.0), ref, 1e-13)
          << WindowName(type) << " d = " << node / 8.0;
    }
  }
}

TEST(Window, LongWindowRecurrenceMatchesCosines) {
  // Beyond kExactWindowMax the samples come from a rotation and the Chebyshev recurrence: within
  // 1e-14 of the cosine formula (the header's promise).
  const std::size_t n = 3 * kExactWindowMax + 17;
  for (const WindowType type :
       {WindowType::kHann, WindowType::kBlackmanHarris, WindowType::kFlatTop}) {
    const std::vector<double> w = MakeWindow(type, n);
    const std::vector<double> a = WindowCoefficients(type);
    double worst = 0;
    for (std::size_t i = 0; i < n; i += 7) {
      double v = a[0], sign = -1;
      for (std::size_t k = 1; k < a.size(); ++k, sign = -sign)
        v += sign * a[k] * std::cos(2 * kPi * static_cast<double>(k * i) / static_cast<double>(n));
      worst = std::max(worst, std::abs(w[i] - v));
    }
    EXPECT_LT(worst, 1e-14) << WindowName(type);
    std::vector<double> part(100);
    WindowSamples(type, n, 5000, 5100, part.data());  // a chunk: the same as the whole window's
    for (std::size_t i = 0; i < 100; ++i) EXPECT_NEAR(part[i], w[5000 + i], 1e-15);
  }
}

}  // namespace
}  // namespace roughvib::signal
