// The canonical record's channel helpers (io/record.h): quantities from the unit table, and the
// analysis channel chosen by them.
#include "io/record.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_util.h"

namespace roughvib::io {
namespace {

Channel Ch(const std::string& name, const std::string& unit, const std::string& original = "") {
  Channel c;
  c.name = name;
  c.unit = unit;
  c.original_unit = original.empty() ? unit : original;
  c.samples = {1, 2, 1, 3};
  c.dt_s = 1e-3;
  return c;
}

TEST(Channel, QuantityComesFromTheUnitTable) {
  EXPECT_EQ(Ch("tach", "1/s", "rpm").quantity(), Quantity::kRotationSpeed);
  EXPECT_EQ(Ch("gap", "m", "um").quantity(), Quantity::kDisplacement);
  EXPECT_EQ(Ch("a", "m/s^2", "g").quantity(), Quantity::kAcceleration);
  EXPECT_EQ(Ch("x", "").quantity(), std::nullopt);
  EXPECT_EQ(Ch("x", "furlong").quantity(), std::nullopt);  // kept as written, not in the table
}

TEST(ChooseAnalysisChannel, NeverATachometerByItsQuantity) {
  Record r;
  r.source_file = "rig.h5";
  r.channels = {Ch("speed", "1/s", "RPM"), Ch("shaft", "1/s", "Hz"), Ch("volts", "V")};
  // Every per-time unit is a rotation speed: "RPM" and "Hz" as well as "rpm".
  EXPECT_EQ(ChooseAnalysisChannel(r, "", "rig.h5", "").channel->name, "volts");
  // A record written by another tool: the file's "rpm" with no SI unit beside it.
  r.channels = {Ch("n", "", "rpm"), Ch("gap", "", "")};
  EXPECT_EQ(ChooseAnalysisChannel(r, "", "rig.h5", "").channel->name, "gap");
  r.channels = {Ch("n", "1/s", "1/min")};
  test::ExpectError([&] { ChooseAnalysisChannel(r, "", "rig.h5", "pass --channel NAME"); },
                    "rig.h5: which channel\\? none of the channels \\(\"n\"\\) is a vibration "
                    "signal .*; pass --channel NAME");
}

// A square pulse train: `high` for the first `duty` of each period of `period` samples, else low;
// n samples. Rows of a DAQ's tachometer.
std::vector<double> Pulses(std::size_t n, std::size_t period, double duty, double low,
                           double high) {
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k)
    x[k] = static_cast<double>(k % period) < duty * static_cast<double>(period) ? high : low;
  return x;
}

std::vector<double> Sine(std::size_t n, double cycles_per_sample, double amplitude) {
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k)
    x[k] = amplitude * std::sin(2 * 3.14159265358979 * cycles_per_sample * static_cast<double>(k));
  return x;
}

Channel With(Channel c, std::vector<double> samples) {
  c.samples = std::move(samples);
  return c;
}

TEST(NamedLikeTachometer, WordsInAnyCase) {
  for (const char* n : {"tach", "Tach 1", "TACHO", "tach1", "Tachometer", "rpm", "motor_rpm",
                        "Keyphasor", "once-per-rev", "OncePerRev", "1/rev", "Trigger", "encoder A"})
    EXPECT_TRUE(NamedLikeTachometer(n)) << n;
  // Whole words only: "attach" holds "tach", "triggered" is not "trigger".
  for (const char* n : {"attach", "accel", "Ch 1", "revision", "stachel", "triggered", "per"})
    EXPECT_FALSE(NamedLikeTachometer(n)) << n;
}

TEST(FindStateLevels, PulseTrainIsTwoLevelSineIsNot) {
  const StateLevels p = FindStateLevels(Pulses(1000, 50, 0.1, 0.2, 4.8));
  EXPECT_TRUE(p.two_level);
  // The mean of the samples in the modal bin: the levels of a clean train.
  EXPECT_NEAR(p.low, 0.2, 1e-12);  // a mean of 900 equal values: rounding only
  EXPECT_NEAR(p.high, 4.8, 1e-12);
  EXPECT_EQ(p.high_count, 100u);  // 5 of every 50 samples
  // A sine has 41 % of its samples within 20 % of its range's ends: 2/pi asin(0.6) = 0.41 lie
  // inside |x| < 0.6 A, so 0.59 outside; not 90 %.
  const StateLevels s = FindStateLevels(Sine(1000, 0.0123, 1.0));
  EXPECT_FALSE(s.two_level);
  EXPECT_NEAR(s.fraction_near, 1 - 2 / 3.14159265358979 * std::asin(0.6), 0.03);  // 1000 samples
  EXPECT_FALSE(FindStateLevels(std::vector<double>(10, 3.0)).two_level);          // constant
  EXPECT_FALSE(FindStateLevels({}).two_level);
  EXPECT_FALSE(FindStateLevels(std::vector<double>{0, 5, std::nan(""), 0, 5}).two_level);
}

// The lab's CSV `time [s],accel [m/s^2],tach [rpm]`: the rpm column is the tachometer by its unit
// and the acceleration is analysed with no warning (the only candidate, stored first).
TEST(FindTachometer, RpmColumnByItsUnit) {
  Record r;
  r.channels = {With(Ch("accel", "m/s^2"), Sine(100, 0.05, 1)),
                With(Ch("tach", "1/s", "rpm"), std::vector<double>(100, 59.9))};
  const auto t = FindTachometer(r);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->channel->name, "tach");
  EXPECT_EQ(t->kind, TachometerKind::kRotationSpeed);
  EXPECT_EQ(t->reason, "unit rpm");
  const ChannelChoice c = ChooseAnalysisChannel(r, "", "lab.csv", "pass --channel NAME");
  EXPECT_EQ(c.channel->name, "accel");
  EXPECT_EQ(c.warning, "");
  ASSERT_EQ(c.skipped.size(), 1u);
  EXPECT_EQ(c.skipped[0].second, "tachometer: unit rpm");
}

// The MAT file whose first struct is the tachometer, a pulse train in V: skipped, and said so.
TEST(FindTachometer, PulseChannelStoredFirstIsSkippedWithAWarning) {
  Record r;
  r.channels = {With(Ch("tach", "V"), Pulses(2000, 100, 0.2, 0, 5)),
                With(Ch("accel", "m/s^2"), Sine(2000, 0.031, 2))};
  const auto t = FindTachometer(r);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->channel->name, "tach");
  EXPECT_EQ(t->kind, TachometerKind::kPulseTrain);
  const ChannelChoice c = ChooseAnalysisChannel(r, "", "lab.mat", "pass --channel NAME");
  EXPECT_EQ(c.channel->name, "accel");
  EXPECT_EQ(c.warning,
            "analysed channel \"accel\" (the only acceleration channel), skipped \"tach\" "
            "(tachometer: named like a tachometer, a two-level pulse train); pass --channel NAME "
            "to pick another");
  // Named by rpm_channel: the same pulse train, found first by that rule.
  r.operating_point.rpm_channel = "tach";
  EXPECT_EQ(FindTachometer(r)->reason, "named by rpm_channel, a pulse train");
}

// No unit at all: a pulse train named tach, or positive speeds named rpm. A sine named
// "trigger" is a vibration (it crosses zero and is not two-level).
TEST(FindTachometer, UnitlessByNameAndSamples) {
  Record r;
  r.channels = {With(Ch("Ch 1", ""), Sine(2000, 0.031, 2)),
                With(Ch("Tach", ""), Pulses(2000, 100, 0.05, 0.1, 9.9))};
  ASSERT_TRUE(FindTachometer(r));
  EXPECT_EQ(FindTachometer(r)->kind, TachometerKind::kPulseTrain);
  EXPECT_EQ(ChooseAnalysisChannel(r, "", "x", "").channel->name, "Ch 1");
  r.channels[1] = With(Ch("RPM", ""), {3590, 3600, 3610, 3600});
  ASSERT_TRUE(FindTachometer(r));
  EXPECT_EQ(FindTachometer(r)->kind, TachometerKind::kRotationSpeed);
  EXPECT_EQ(ChooseAnalysisChannel(r, "", "x", "").channel->name, "Ch 1");
  r.channels[1] = With(Ch("trigger", ""), Sine(2000, 0.017, 1));
  EXPECT_FALSE(FindTachometer(r));
  // Two candidates now: the first is analysed, and the warning says so.
  const ChannelChoice c = ChooseAnalysisChannel(r, "", "x", "pass --channel NAME");
  EXPECT_EQ(c.channel->name, "Ch 1");
  EXPECT_NE(c.warning.find("skipped \"trigger\" (stored after it)"), std::string::npos)
      << c.warning;
}

// Counters and timers (by name, or integer samples that only grow, wraps allowed) and constant
// channels are never the vibration.
TEST(ChooseAnalysisChannel, NeverACounterTimerOrConstant) {
  std::vector<double> ramp(3000);
  for (std::size_t k = 0; k < ramp.size(); ++k) ramp[k] = static_cast<double>(k % 2000);  // wraps
  Record r;
  r.channels = {With(Ch("ch0", ""), ramp), With(Ch("Counter", ""), Sine(3000, 0.01, 5)),
                With(Ch("offset", "V"), std::vector<double>(3000, 1.5)),
                With(Ch("Sample No", ""), Sine(3000, 0.02, 5)),
                With(Ch("vib", "V"), Sine(3000, 0.031, 0.5))};
  const ChannelChoice c = ChooseAnalysisChannel(r, "", "daq.tdms", "pass --channel NAME");
  EXPECT_EQ(c.channel->name, "vib");
  ASSERT_EQ(c.skipped.size(), 4u);
  EXPECT_EQ(c.skipped[0].second, "counter or timer (integer samples that only grow)");
  EXPECT_EQ(c.skipped[1].second, "counter or timer (its name)");
  EXPECT_EQ(c.skipped[2].second, "constant");
  EXPECT_EQ(c.skipped[3].second, "counter or timer (its name)");
  EXPECT_NE(c.warning.find("analysed channel \"vib\""), std::string::npos) << c.warning;
  // A quantised vibration in integer ADC counts rises and falls: not a counter.
  std::vector<double> counts(3000);
  for (std::size_t k = 0; k < counts.size(); ++k) counts[k] = std::round(100 * std::sin(0.1 * k));
  r.channels = {With(Ch("adc", ""), counts)};
  EXPECT_EQ(ChooseAnalysisChannel(r, "", "x", "").channel->name, "adc");
  r.channels = {With(Ch("ch0", ""), ramp)};
  test::ExpectError([&] { ChooseAnalysisChannel(r, "", "x", "pass --channel NAME"); },
                    "none of the channels .* is a vibration signal .*counter");
}

}  // namespace
}  // namespace roughvib::io
