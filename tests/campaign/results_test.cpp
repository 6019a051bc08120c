#include "campaign/results.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "campaign/cache.h"
#include "campaign/outputs.h"
#include "test_results.h"

namespace roughvib::campaign {
namespace {

using fixtures::SteadyRecord;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// The keys a description writes for `target` (nested objects not expanded).
std::set<std::string> Keys(const output::Schema& s, output::Target target) {
  std::set<std::string> k;
  for (const auto& f : s.fields)
    if (f.targets & target) k.insert(f.key);
  return k;
}

// Every field of a description, each output's keys once: the descriptions are built (a key
// described twice for one output throws std::logic_error) and their keys are what summary.json,
// results.h5 and the cache held before the descriptions existed (src/report at 78747b1).
TEST(ResultDescriptions, EachOutputGetsItsFieldsOnce) {
  using output::kCache;
  using output::kSummary;
  using output::kTable;
  const auto& rec = *RecordFields().schema();
  EXPECT_EQ(Keys(rec, kSummary),
            (std::set<std::string>{"file", "format", "channel", "samples", "sample_rate_Hz",
                                   "duration_s", "mode", "spindle_rpm", "filled_from_file",
                                   "warnings", "peaks", "from_cache", "hash",
                                   // issue 27: the channel's unit and quantity beside amplitudes
                                   "unit", "quantity"}));
  EXPECT_EQ(Keys(rec, kCache),
            (std::set<std::string>{
                "file",          "hash",        "format",           "channel",    "unit",
                "mode",          "samples",     "sample_rate_Hz",   "duration_s", "load_N",
                "speed_m_s",     "spindle_rpm", "filled_from_file", "warnings",   "clipped",
                "gauge_range_m", "peaks",       "main_peak",        "message",    "plot",
                "ridges",        "seconds"}));
  EXPECT_EQ(Keys(rec, kTable),
            (std::set<std::string>{"file", "mode", "hash", "sample_rate_Hz", "duration_s",
                                   "spindle_rpm", "samples", "plot", "unit", "quantity"}));
  const auto& op = *OperatingPointFields().schema();
  const std::set<std::string> columns = {"file",
                                         "series",
                                         "load_N",
                                         "speed_m_s",
                                         "main_peak_Hz",
                                         "main_peak_sigma_Hz",
                                         "predicted_closed_form_Hz",
                                         "predicted_sim_Hz",
                                         "residual_Hz",
                                         "predicted_rough_Hz",
                                         "predicted_rough_sigma_Hz",
                                         "predicted_rough_worn_Hz",
                                         "predicted_rough_worn_sigma_Hz"};
  EXPECT_EQ(Keys(op, kTable), columns);
  std::set<std::string> summary = columns;
  summary.insert("mode");
  EXPECT_EQ(Keys(op, kSummary), summary);
  EXPECT_EQ(Keys(op, kCache), std::set<std::string>{});  // operating points are not cached
  EXPECT_EQ(Keys(*SummaryFields().schema(), kSummary),
            (std::set<std::string>{"provenance", "campaign", "truth", "fit", "fit_message",
                                   "fit_sim_corrected", "fit_sim_corrected_iterations",
                                   "leading_fit", "operating_points", "records", "no_peak", "mains",
                                   "structural_lines", "law_checks", "warnings", "simulator",
                                   "rough_ensemble", "cache", "timings"}));
  // Units are stated once, with the field: the rough columns say when they are written.
  for (const auto& f : op.fields) {
    EXPECT_EQ(f.condition, f.key.rfind("predicted_rough", 0) == 0 ? kWhenRough : "") << f.key;
  }
  for (const auto& f : RecordPeakFields().schema()->fields) {
    EXPECT_EQ(f.unit == output::kChannelUnit, f.key == "amplitude") << f.key;
  }
}

// The cache entry is RecordFields() written for the cache: read back, it is the record again,
// every double to the last bit (only what the cache does not hold comes back as its default).
TEST(RecordCache, EntryReadsBackEqual) {
  for (RecordResult r : {SteadyRecord(), fixtures::RunUpRecord(), fixtures::NoPeakRecord()}) {
    const std::string text = RecordFields().Write(r, output::kCache).dump();
    const RecordResult back =
        RecordFields().Read(nlohmann::json::parse(text), output::kCache, "entry");
    r.path.clear();  // not cached: set from the manifest when read
    EXPECT_EQ(RecordFields().Write(back, output::kAny), RecordFields().Write(r, output::kAny))
        << r.file;
    EXPECT_EQ(back.plot.excerpt_m, r.plot.excerpt_m);
    EXPECT_EQ(back.main_peak.has_value(), r.main_peak.has_value());
    if (r.main_peak) {
      EXPECT_EQ(back.main_peak->peak, r.main_peak->peak);
      EXPECT_EQ(back.main_peak->ridge, r.main_peak->ridge);
    }
  }
}

// Through ResultCache on disk: the first Get computes and stores, the second reads it back; an
// entry of the layout before main peaks were indices (a copy of the peak) is not reused.
TEST(RecordCache, ResultCacheStoresAndReusesTheEntry) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "roughvib-record-cache";
  fs::remove_all(dir);
  const ResultCache cache(dir.string(), true);
  int computed = 0;
  auto get = [&](bool* reused) {
    return cache.Get<RecordResult>(
        "entry",
        [&] {
          ++computed;
          return SteadyRecord();
        },
        [](const RecordResult& a) { return RecordFields().Write(a, output::kCache); },
        [](const nlohmann::json& j) { return RecordFields().Read(j, output::kCache, "entry"); },
        reused);
  };
  bool reused = true;
  get(&reused);
  EXPECT_FALSE(reused);
  const RecordResult again = get(&reused);
  EXPECT_TRUE(reused);
  EXPECT_EQ(computed, 1);
  EXPECT_EQ(RecordFields().Write(again, output::kCache),
            RecordFields().Write(SteadyRecord(), output::kCache));
  // The old layout: main_peak a full peak (amplitude, label, ...), no index.
  nlohmann::json old = RecordFields().Write(SteadyRecord(), output::kCache);
  old["main_peak"] = {{"frequency_Hz", 145.25}, {"frequency_sigma_Hz", 0.25},
                      {"jitter_sigma_Hz", 0.2}, {"amplitude", 3e-5},
                      {"snr_dB", 41.5},         {"width_Hz", 0.75},
                      {"label", "unknown"},     {"order", 0}};
  std::ofstream(dir / "entry.json") << old.dump();
  get(&reused);
  EXPECT_FALSE(reused);
  EXPECT_EQ(computed, 2);
  fs::remove_all(dir);
}

TEST(RecordCache, ReadNamesTheEntryAndKey) {
  nlohmann::json j = RecordFields().Write(SteadyRecord(), output::kCache);
  j["peaks"][2].erase("snr_dB");
  try {
    RecordFields().Read(j, output::kCache, "cache entry 0123");
    FAIL() << "accepted a peak without snr_dB";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cache entry 0123.peaks[2].snr_dB: missing"));
  }
}

TEST(RecordResult, MainPeakIsAnIndexNeverAFrequency) {
  const RecordResult r = SteadyRecord();
  // Peaks 1 and 2 have the same frequency: only peak 1 is the main one.
  EXPECT_FALSE(r.IsMainPeak(0));
  EXPECT_TRUE(r.IsMainPeak(1));
  EXPECT_FALSE(r.IsMainPeak(2));
  const RecordResult u = fixtures::RunUpRecord();  // a ridge: no peak is the main one
  EXPECT_FALSE(u.IsMainPeak(0));
  EXPECT_FALSE(fixtures::NoPeakRecord().IsMainPeak(0));
}

// Each stage's status: its names table and its message, the texts summary.json has always had.
TEST(StageStatus, NamesAndMessages) {
  EXPECT_EQ(FitStatus::Fitted().message, "");
  EXPECT_EQ(FitStatus::NoPeaks().outcome, FitOutcome::kNoPeaks);
  EXPECT_EQ(FitStatus::NoPeaks().message,
            "no recording has a roughness-induced peak: nothing to fit");
  EXPECT_EQ(FitStatus::TooFewPoints(1, 2).message, "1 point(s) cannot determine 2 free parameters");
  EXPECT_THAT(FitStatus::NoLawFollowed().message,
              HasSubstr("no line follows the roughness law (frequency rising with load"));
  EXPECT_EQ(FitStatus::Failed("no convergence").message, "fit failed: no convergence");
  EXPECT_EQ(FitOutcomeNames().Joined(),
            "fitted, no_peaks, too_few_points, no_series_follows_law, failed, implausible_inputs");
  EXPECT_EQ(Message(SimulatorStatus::kRan), "");
  EXPECT_EQ(Message(SimulatorStatus::kDisabled),
            "simulator prediction disabled in the manifest (simulate.enabled = false)");
  EXPECT_EQ(Message(SimulatorStatus::kNoFit), "no fitted parameters: no simulator prediction");
  EXPECT_THAT(Message(SimulatorStatus::kNotIdentifiable),
              HasSubstr("the simulator, which needs both, was not run"));
  EXPECT_EQ(SimulatorStatusNames().Joined(), "ran, disabled, no_fit, eps_xi_not_identifiable");
  EXPECT_EQ(Message(RoughStatus::kNotAsked), "");
  EXPECT_EQ(Message(RoughStatus::kRan), "");
  EXPECT_EQ(Message(RoughStatus::kNoFit), "no fitted parameters: no rough-surface ensembles");
  EXPECT_THAT(Message(RoughStatus::kNotIdentifiable),
              HasSubstr("the rough-surface ensembles, which need eps"));
  EXPECT_EQ(FitKindNames().Joined(), "closed_form, sim_corrected");
  EXPECT_EQ(FitTitle(FitKind::kClosedForm), "closed-form fit (Eq. (40))");
  EXPECT_EQ(FitTitle(FitKind::kSimCorrected), "simulator-corrected fit");
}

TEST(LawCheckFields, NotJudgedHasNoSlope) {
  LawCheck lc{"frequency vs load at 16 m/s", 0.9, false, true, "load"};
  EXPECT_TRUE(LawCheckFields().Write(lc, output::kSummary)["dlnf_dlnx"].is_null());
  lc.judged = true;
  EXPECT_EQ(LawCheckFields().Write(lc, output::kSummary)["dlnf_dlnx"], 0.9);
  const StructuralLine l{600, 0.5, {"a.h5", "b.h5", "c.h5"}};
  const nlohmann::json j = StructuralLineFields().Write(l, output::kSummary);
  EXPECT_EQ(j["recordings"], 3);
  EXPECT_EQ(j["frequency_sigma_Hz"], 0.5);
  EXPECT_THAT(j["files"].get<std::vector<std::string>>(), ElementsAre("a.h5", "b.h5", "c.h5"));
}

}  // namespace
}  // namespace roughvib::campaign
