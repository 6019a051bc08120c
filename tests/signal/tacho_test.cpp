// Pulse train to rpm (signal/tacho.h) against pulse trains built here from a known speed law:
// the pulse times are solved from the law in closed form, independently of TachoRpm.
#include "signal/tacho.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "common/errors.h"

namespace roughvib::signal {
namespace {

constexpr double kFs = 50000.0;  // a DAQ's tachometer input [Hz]

// A pulse train 0 -> 5 V whose rising edges are linear ramps of `rise_s`, centred on the pulse
// times `edges` (the mid-level crossings), each pulse `width_s` long (measured between the two
// ramps' centres). Sample k at t = k / fs.
std::vector<double> Train(const std::vector<double>& edges, double width_s, double rise_s,
                          double duration_s) {
  const auto n = static_cast<std::size_t>(duration_s * kFs);
  std::vector<double> x(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / kFs;
    for (double e : edges) {
      if (t < e - rise_s || t > e + width_s + rise_s) continue;
      // Up-ramp centred on e, down-ramp centred on e + width: level in [0, 1].
      const double up = std::clamp((t - e) / rise_s + 0.5, 0.0, 1.0);
      const double down = std::clamp((e + width_s - t) / rise_s + 0.5, 0.0, 1.0);
      x[k] = 5.0 * std::min(up, down);
    }
  }
  return x;
}

// Constant speed 3594 rpm, once per revolution: with ramps spanning 2.5 samples the two samples
// around each crossing lie on the ramp, so linear interpolation gives the crossing exactly and
// the speed to rounding (1e-9 relative covers the sums of ~120 periods in double).
TEST(TachoRpm, ConstantSpeedExact) {
  const double rpm = 3594, T = 60.0 / rpm, duration = 2.0;
  std::vector<double> edges;
  for (double e = 0.3 * T; e < duration - 0.5 * T; e += T) edges.push_back(e);
  const auto x = Train(edges, 0.2 * T, 2.5 / kFs, duration);
  const TachoResult r = TachoRpm(x, kFs, 0.0);
  EXPECT_EQ(r.message, "");
  ASSERT_EQ(r.pulses(), edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) EXPECT_NEAR(r.pulse_times_s[i], edges[i], 1e-9);
  ASSERT_TRUE(r.mean_rpm);
  EXPECT_NEAR(*r.mean_rpm / rpm, 1.0, 1e-9);
  EXPECT_NEAR(*r.min_rpm / rpm, 1.0, 1e-9);
  EXPECT_NEAR(*r.max_rpm / rpm, 1.0, 1e-9);
  // The levels: means of the modal bins (0.05 V wide), which may hold a sample of each of the
  // two ramps beside the ~167 high samples per revolution (20 % of 835): off by <= 0.05 V x
  // 2 / 167 = 6e-4 V.
  EXPECT_NEAR(r.low_level, 0.0, 1e-3);
  EXPECT_NEAR(r.high_level, 5.0, 1e-3);
  // t0 shifts every time.
  const TachoResult s = TachoRpm(x, kFs, 10.0);
  EXPECT_NEAR(s.pulse_times_s[0], edges[0] + 10.0, 1e-9);
}

// Run-up 600 -> 3000 rpm in 4 s (rpm(t) = 600 + 600 t), 4 pulses per revolution, hard edges.
// Revolutions theta(t) = (600 t + 300 t^2) / 60; pulse j where 4 theta = j. For a linear law the
// mean speed over a period is the speed at its midpoint, so the only error is the crossing time:
// a hard step is interpolated half-way between its samples, <= 0.5 / fs off at each end, so a
// period is off by <= 1 / fs and rpm_i by <= rpm_i (1 / fs) / period_i.
TEST(TachoRpm, RunUpFollowsTheSpeedLaw) {
  const double ppr = 4, duration = 4.0;
  auto theta = [](double t) { return (600 * t + 300 * t * t) / 60; };
  auto rpm_at = [](double t) { return 600 + 600 * t; };
  std::vector<double> x(static_cast<std::size_t>(duration * kFs));
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double p = ppr * theta(static_cast<double>(k) / kFs);
    x[k] = p - std::floor(p) < 0.3 ? 5.0 : 0.0;  // high for 30 % of each pulse period
  }
  // The pulse times: the roots of 4 theta(t) = j, t = (-600 + sqrt(600^2 + 4 300 60 j / 4)) / 600.
  std::vector<double> truth;
  for (int j = 1;; ++j) {
    const double t = (-600 + std::sqrt(600.0 * 600 + 4 * 300 * 60.0 * j / ppr)) / (2 * 300);
    if (t >= duration) break;
    truth.push_back(t);
  }
  TachoOptions o;
  o.pulses_per_rev = ppr;
  const TachoResult r = TachoRpm(x, kFs, 0.0, o);
  EXPECT_EQ(r.message, "");
  ASSERT_EQ(r.pulses(), truth.size());  // the pulse at t = 0 is no rising edge: not counted
  for (std::size_t i = 0; i < truth.size(); ++i)
    EXPECT_NEAR(r.pulse_times_s[i], truth[i], 0.5 / kFs + 1e-12) << i;
  for (std::size_t i = 0; i + 1 < truth.size(); ++i) {
    const double period = truth[i + 1] - truth[i];
    EXPECT_NEAR(r.midpoint_rpm[i], rpm_at(0.5 * (truth[i] + truth[i + 1])),
                r.midpoint_rpm[i] * (1 / kFs) / period + 1e-9)
        << i;
  }
  ASSERT_TRUE(r.profile);
  EXPECT_GT(*r.max_rpm / *r.min_rpm, 4.0);  // 2950 / 675 (the first and last midpoints)
  // The grid: linear between midpoints of a linear law is the law, to the same bound (at the
  // grid's fastest speed, 3000 rpm, 4 ppr: period 5 ms, bound 0.4 %).
  const SpeedProfile& p = *r.profile;
  for (std::size_t k = 0; k < p.rpm.size(); k += 7) {
    const double t = p.t0_s + static_cast<double>(k) * p.dt_s;
    EXPECT_NEAR(p.rpm[k] / rpm_at(t), 1.0, 0.004) << t;
  }
  EXPECT_NEAR(p.t0_s, r.midpoint_time_s.front(), 1e-12);
  EXPECT_LE(p.t0_s + static_cast<double>(p.rpm.size() - 1) * p.dt_s,
            r.midpoint_time_s.back() + 1e-9);
}

// Gaussian noise of 5 % of the pulse height on both levels. Ramps of 100 us (5 samples): slope
// 5 V / 100 us, so a crossing moves by sigma / slope = 0.25 V / 5e4 V/s = 5 us (sigma). The
// mean speed depends on the first and last crossings only: over ~1.97 s, a relative sigma of
// sqrt(2) 5 us / 1.97 s = 3.6e-6; 1e-4 is ~28 sigma. No pulse is counted twice: falling back
// into the low band from the high one takes 3 V = 12 sigma.
TEST(TachoRpm, NoiseOnTheLevels) {
  const double rpm = 3594, T = 60.0 / rpm, duration = 2.0;
  std::vector<double> edges;
  for (double e = 0.3 * T; e < duration - 0.5 * T; e += T) edges.push_back(e);
  auto x = Train(edges, 0.2 * T, 100e-6, duration);
  std::mt19937 rng(27);
  std::normal_distribution<double> noise(0.0, 0.25);
  for (double& v : x) v += noise(rng);
  const TachoResult r = TachoRpm(x, kFs, 0.0);
  EXPECT_EQ(r.message, "");
  ASSERT_EQ(r.pulses(), edges.size());
  EXPECT_NEAR(*r.mean_rpm / rpm, 1.0, 1e-4);
  // Levels: the modal bins' means, within a bin width of the true levels (the samples span
  // about -1.2 to 6.2 V at +-4.8 sigma: 0.074 V bins).
  EXPECT_NEAR(r.low_level, 0.0, 0.075);
  EXPECT_NEAR(r.high_level, 5.0, 0.075);
  // Each period from two crossings: sqrt(2) 5 us over 16.7 ms = 4e-4 sigma; 5 sigma.
  EXPECT_NEAR(*r.min_rpm / rpm, 1.0, 2e-3);
  EXPECT_NEAR(*r.max_rpm / rpm, 1.0, 2e-3);
}

TEST(TachoRpm, MessagesWhenNoSpeed) {
  std::vector<double> sine(20000);
  for (std::size_t k = 0; k < sine.size(); ++k) sine[k] = std::sin(0.01 * static_cast<double>(k));
  const TachoResult s = TachoRpm(sine, kFs, 0);
  EXPECT_FALSE(s.profile);
  EXPECT_NE(s.message.find("not a two-level pulse train"), std::string::npos) << s.message;
  // Two pulses: one period is no speed profile; the message says so.
  const auto two = Train({0.01, 0.03}, 0.005, 2.5 / kFs, 0.05);
  const TachoResult t = TachoRpm(two, kFs, 0);
  EXPECT_EQ(t.pulses(), 2u);
  EXPECT_FALSE(t.mean_rpm);
  EXPECT_EQ(t.message,
            "2 pulses in the record: a speed needs at least 3 (2 periods); record longer");
  TachoOptions bad;
  bad.pulses_per_rev = 0;
  EXPECT_THROW(TachoRpm(two, kFs, 0, bad), Error);
  EXPECT_THROW(TachoRpm(two, 0, 0), Error);
}

}  // namespace
}  // namespace roughvib::signal
