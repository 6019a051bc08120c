// The loop over sawtooth phases (sim/phases.h): where the runs are, and what each rule for a
// failed run does. An impact budget between the phases' impact counts makes some phases fail
// and others not, deterministically (the runs are deterministic; only their phases differ).
#include "sim/phases.h"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"

namespace roughvib::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kScene =
    std::string(ROUGHVIB_SOURCE_DIR) + "/examples/scenes/slider-sawtooth-corrected.json";

// Section 4.3's slider, 2 ms (38-40 impacts depending on the phase), at most 39 impacts: the
// phases with 39 or more end in regime impact-budget.
Scene Budgeted() {
  return ReadScene(kScene, {"duration_s=0.002", "numerics.max_impacts=39", "output.impacts=false"});
}

double Lambda(const Scene& s) { return s.surface.tooth_height_m / std::tan(s.surface.xi_rad); }

// The regime of each of 8 phases, each run on its own.
std::vector<Regime> Reference(const Scene& scene) {
  std::vector<Regime> out;
  Scene s = scene;
  for (int k = 0; k < 8; ++k) {
    s.surface.phase_m = scene.surface.phase_m + Lambda(scene) * k / 8;
    out.push_back(Simulate(s).summary.regime);
  }
  return out;
}

TEST(Phases, RunsAreSpreadOverOneToothFromTheScenesPhase) {
  Scene s = Budgeted();
  s.numerics.max_impacts = 1000;
  s.surface.phase_m = 1e-6;
  PhaseOptions o;
  o.phases = 5;
  std::vector<double> at;
  const PhasesSummary sum = RunPhases(s, o, [&](const PhaseRun& r) {
    EXPECT_EQ(r.index, static_cast<int>(at.size()));
    at.push_back(r.phase_m);
  });
  ASSERT_EQ(at.size(), 5u);
  EXPECT_EQ(sum.runs, 5);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(at[static_cast<std::size_t>(k)], 1e-6 + Lambda(s) * k / 5);
}

TEST(Phases, AnIdealSurfaceRunsOnce) {
  const Scene s = ReadScene(std::string(ROUGHVIB_SOURCE_DIR) + "/examples/scenes/ball-ideal.json",
                            {"duration_s=0.001"});
  PhaseOptions o;
  o.phases = 8;
  int calls = 0;
  EXPECT_EQ(RunPhases(s, o, [&](const PhaseRun&) { ++calls; }).runs, 1);
  EXPECT_EQ(calls, 1);
}

TEST(Phases, SkipLeavesOutTheFailedPhasesAndSaysWhy) {
  const Scene s = Budgeted();
  const std::vector<Regime> ref = Reference(s);
  std::vector<int> bouncing;
  int last_failed = -1;
  for (int k = 0; k < 8; ++k)
    if (ref[static_cast<std::size_t>(k)] == Regime::kBouncing)
      bouncing.push_back(k);
    else
      last_failed = k;
  // The premise: some phases fail, some do not.
  ASSERT_FALSE(bouncing.empty());
  ASSERT_GE(last_failed, 0);
  PhaseOptions o;
  o.failed = FailedPhase::kSkip;
  std::vector<int> kept;
  const PhasesSummary sum = RunPhases(s, o, [&](const PhaseRun& r) {
    EXPECT_TRUE(r.bouncing());
    kept.push_back(r.index);
  });
  EXPECT_EQ(kept, bouncing);
  EXPECT_EQ(sum.runs, 8);
  EXPECT_EQ(sum.skipped, 8 - static_cast<int>(bouncing.size()));
  EXPECT_THAT(sum.skip_message, StartsWith("run at phase " + std::to_string(last_failed) +
                                           " ended in regime impact-budget (numerics.max_impacts"));
}

TEST(Phases, StopThrowsAtTheFirstFailedPhaseNamingIt) {
  const Scene s = Budgeted();
  const std::vector<Regime> ref = Reference(s);
  int first_failed = 0;
  while (ref[static_cast<std::size_t>(first_failed)] == Regime::kBouncing) ++first_failed;
  PhaseOptions o;
  o.failed = FailedPhase::kStop;
  o.stop_note = "no spectrum";
  int calls = 0;
  try {
    RunPhases(s, o, [&](const PhaseRun&) { ++calls; });
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_THAT(m, StartsWith(kScene + ": run at sawtooth phase " +
                              std::to_string(Lambda(s) * first_failed / 8) +
                              " m ended in regime impact-budget ("));
    EXPECT_THAT(m, ::testing::EndsWith("); no spectrum"));
  }
  EXPECT_EQ(calls, first_failed);  // the phases before it were handed on
}

TEST(Phases, RecordHandsOnEveryRunWithItsRegime) {
  const Scene s = Budgeted();
  const std::vector<Regime> ref = Reference(s);
  PhaseOptions o;
  o.failed = FailedPhase::kRecord;
  std::vector<Regime> got;
  const PhasesSummary sum =
      RunPhases(s, o, [&](const PhaseRun& r) { got.push_back(r.result.summary.regime); });
  EXPECT_EQ(got, ref);
  EXPECT_EQ(sum.skipped, 0);
  EXPECT_EQ(sum.skip_message, "");
}

TEST(Phases, RepeatsRunEachPhaseAgainAndKeepTheFastest) {
  Scene s = Budgeted();
  s.numerics.max_impacts = 1000;
  PhaseOptions o;
  o.phases = 2;
  o.repeats = 3;
  int calls = 0;
  RunPhases(s, o, [&](const PhaseRun& r) {
    ++calls;
    EXPECT_LE(r.fastest_wall_s, r.result.summary.wall_s);
    EXPECT_GT(r.result.summary.impacts, 30);
  });
  EXPECT_EQ(calls, 2);
}

TEST(Phases, RuleNames) {
  EXPECT_EQ(FailedPhaseNames().Joined(), "skip, stop, record");
  EXPECT_EQ(FailedPhaseNames().Parse("record", "rule"), FailedPhase::kRecord);
}

}  // namespace
}  // namespace roughvib::sim
