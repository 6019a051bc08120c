// Issue 34: the memory budget of a run (sim/limits.h), estimated before it from the scene's
// settings and enforced during it; the impact-rate and wall-time stops. Expected values are
// computed by hand here from the definitions (Eq. (8), malloc's 16-byte blocks), not by the
// functions under test.
#include "sim/limits.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "common/errors.h"
#include "sim/engine.h"

namespace roughvib::sim {
namespace {

constexpr double kGiB = 1u << 30;

// Section 4.2's ball on the idealised surface, Table 1 corrected (m = 4e-5 kg).
Scene Ball() {
  Scene s;
  s.body.kind = BodyKind::kPoint;
  s.body.mass_kg = 4e-5;
  s.contacts.kind = ContactsKind::kSingle;
  s.surface.kind = SurfaceKind::kIdeal;
  s.surface.xi_rad = 4 * M_PI / 180;
  s.load_N = 2;
  s.speed_m_s = 10;
  s.restitution.normal = 0.5;
  s.restitution.tangential = 0.5;
  s.duration_s = 0.01;
  s.output.sample_rate_Hz = 2e6;
  s.output.channels = {"x", "xdot"};
  s.output.impacts = true;
  return s;
}

std::string ErrorOf(const Scene& s, const SimulateOptions& o) {
  try {
    CheckRunLimits(s, o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Limits, SeriesSamplesAndBytes) {
  const Scene s = Ball();
  // t_k = k / 2 MHz for t_k <= 0.01 s: k = 0 .. 20000.
  EXPECT_EQ(SeriesSamples(s), 20001.0);
  SimulateOptions o;
  o.series_copies = 1.5;
  const MemoryEstimate e = EstimateMemory(s, o);
  EXPECT_EQ(e.series_bytes, 20001.0 * 2 * 8);
  EXPECT_EQ(e.copies_bytes, 1.5 * 20001.0 * 2 * 8);
  o.keep_series = false;  // nothing kept, nothing counted
  EXPECT_EQ(EstimateMemory(s, o).series_bytes, 0.0);
}

TEST(Limits, ImpactRecordBytes) {
  const double record = static_cast<double>(sizeof(ImpactRecord));
  // One contact: 4 + 8 + 8 + 8 payload bytes in four blocks, each 8 + payload rounded up to
  // 16, at least 32: 4 x 32 bytes; the record itself 3 times (std::vector's growth).
  EXPECT_EQ(ImpactRecordBytes(1), 4 * 32 + 3 * record);
  // 400 contacts: ceil((1600 + 8) / 16) x 16 = 1616, ceil((3200 + 8) / 16) x 16 = 3216.
  EXPECT_EQ(ImpactRecordBytes(400), 1616 + 3 * 3216 + 3 * record);
}

TEST(Limits, ExpectedImpactsFromEq8) {
  const Scene s = Ball();
  // Eq. (8): f_b = F K_eps / (2 m v_v), K_eps = (1 - eps) / (1 + eps), v_v = v_s tan(xi):
  // 2 x (1/3) / (2 x 4e-5 x 10 tan 4 deg) = 11917.22 Hz (physics notes); x 0.01 s = 119.2.
  const double f_b = 2.0 * (0.5 / 1.5) / (2 * 4e-5 * 10 * std::tan(4 * M_PI / 180));
  const MemoryEstimate e = EstimateMemory(s, {});
  ASSERT_TRUE(e.impact_rate_Hz && e.expected_impacts);
  EXPECT_NEAR(*e.impact_rate_Hz, f_b, 1e-9 * f_b);  // rounding only
  EXPECT_EQ(*e.expected_impacts, std::floor(f_b * 0.01) + 1);
  EXPECT_EQ(e.impact_log_bytes, *e.expected_impacts * ImpactRecordBytes(1));
  EXPECT_EQ(e.total_bytes(), kBaselineBytes + e.series_bytes + e.copies_bytes + e.impact_log_bytes);
  EXPECT_EQ(ErrorOf(s, {}), "");
}

TEST(Limits, NoClosedFormRateOnASawtooth) {
  Scene s = Ball();
  s.surface.kind = SurfaceKind::kSawtooth;
  const MemoryEstimate e = EstimateMemory(s, {});
  EXPECT_FALSE(e.expected_impacts);
  EXPECT_EQ(e.impact_log_bytes, 0.0);  // counted while the run goes instead
}

TEST(Limits, LightBallImpactLogRefusedBeforeTheRun) {
  Scene s = Ball();
  s.body.mass_kg = 1e-12;  // f_b ~ 4.8e11 Hz: capped at numerics.max_impacts = 5e7
  const MemoryEstimate e = EstimateMemory(s, {});
  ASSERT_TRUE(e.expected_impacts);
  EXPECT_EQ(*e.expected_impacts, 5e7);
  const std::string err = ErrorOf(s, {});
  EXPECT_NE(err.find("output.impacts"), std::string::npos) << err;
  EXPECT_NE(err.find("set output.impacts false"), std::string::npos) << err;
  s.output.impacts = false;  // the log off: the same run is within budget
  EXPECT_EQ(ErrorOf(s, {}), "");
}

TEST(Limits, LongSeriesRefusedNamingDuration) {
  Scene s = Ball();
  s.duration_s = 100;  // 2e8 + 1 samples x 2 channels x 8 bytes = 2.98 GiB
  s.output.impacts = false;
  const std::string err = ErrorOf(s, {});
  EXPECT_NE(err.find("duration_s"), std::string::npos) << err;
  EXPECT_NE(err.find("2.98 GiB"), std::string::npos) << err;
  SimulateOptions big;
  big.max_memory_bytes = 4 * kGiB;  // the budget is the option's
  EXPECT_EQ(ErrorOf(s, big), "");
  big.series_copies = 1;  // and the caller's copies count: 5.96 GiB
  EXPECT_NE(ErrorOf(s, big).find("with the copies made after the run"), std::string::npos);
}

TEST(Limits, FixedStepsRefusedNamingTheStep) {
  Scene s = Ball();
  s.duration_s = 1e-3;
  s.numerics.events = EventMethod::kTolerance;
  s.numerics.rk4_step_s = 1e-15;
  EXPECT_EQ(FixedSteps(s), 1e-3 / 1e-15);
  const std::string err = ErrorOf(s, {});
  EXPECT_NE(err.find("numerics.rk4_step_s"), std::string::npos) << err;
  s.numerics.events = EventMethod::kExact;  // exact events and flight take no fixed steps
  EXPECT_EQ(FixedSteps(s), 0.0);
  EXPECT_EQ(ErrorOf(s, {}), "");
}

TEST(Limits, ImpactLogEnforcedDuringTheRun) {
  // A sawtooth has no closed-form impact rate: the log is counted while the run goes. A share
  // of 20 records' bytes above the baseline and the series ends the run at the 21st record.
  Scene s = Ball();
  s.body.mass_kg = 4e-5;
  s.surface.kind = SurfaceKind::kSawtooth;
  s.surface.tooth_height_m = 1e-6;
  s.output.channels = {};
  SimulateOptions o;
  o.max_memory_bytes = kBaselineBytes + 20.5 * ImpactRecordBytes(1);
  try {
    const auto r = Simulate(s, o);
    FAIL() << "ran to " << RegimeName(r.summary.regime) << " with " << r.summary.impacts
           << " impacts";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("output.impacts"), std::string::npos) << m;
    EXPECT_NE(m.find("reached 21 impacts"), std::string::npos) << m;
  }
}

TEST(Limits, ImpactRateProjectionStopsEarly) {
  Scene s = Ball();
  s.body.mass_kg = 1e-12;  // a flight of ~2e-12 s: 5e8 impacts over 1e-3 s, max_impacts 5e7
  s.duration_s = 1e-3;
  s.output.impacts = false;
  s.output.channels = {};
  const auto r = Simulate(s);
  EXPECT_EQ(r.summary.regime, Regime::kImpactBudget) << r.summary.message;
  // The projection starts at max(rate_check_impacts, max_impacts / 1000) = 50 000 impacts.
  EXPECT_EQ(r.summary.impacts, 50'000);
  EXPECT_NE(r.summary.message.find("cannot reach duration_s"), std::string::npos);
}

TEST(Limits, WallTimeBudgetIsARegime) {
  Scene s = Ball();
  s.output.impacts = false;
  SimulateOptions o;
  o.max_wall_s = 1e-12;  // spent at once: the first check, after 256 impacts, stops the run
  s.duration_s = 1.0;    // ~11 900 impacts at Eq. (8)'s rate
  const auto r = Simulate(s, o);
  EXPECT_EQ(r.summary.regime, Regime::kWallBudget) << r.summary.message;
  EXPECT_EQ(r.summary.impacts, 256);
  EXPECT_STREQ(RegimeName(r.summary.regime), "wall-time-budget");
}

}  // namespace
}  // namespace roughvib::sim
