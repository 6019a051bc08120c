#include "campaign/outputs.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_results.h"

namespace roughvib::campaign {
namespace {

using ::testing::HasSubstr;

// A small analysed campaign by hand: a steady record with its main peak at index 1, a run-up
// whose main peak is a ridge, a record without a peak; one fit; the simulator disabled.
CampaignResult SmallCampaign() {
  CampaignResult r;
  r.campaign.name = "small";
  r.campaign.manifest = "small/campaign.json";
  r.campaign.surface = "SP400";
  r.campaign.slider.mass_kg = 0.002;
  r.campaign.recordings.resize(3);
  r.campaign.simulate.phases = 4;
  r.records = {fixtures::SteadyRecord(), fixtures::RunUpRecord(), fixtures::NoPeakRecord()};
  r.records[1].from_cache = true;
  for (std::size_t i = 0; i < r.records.size(); ++i) {
    OperatingPointResult op;
    op.record = i;
    op.file = r.records[i].file;
    op.mode = r.records[i].mode;
    op.load_N = r.records[i].load_N;
    op.speed_m_s = r.records[i].speed_m_s;
    if (r.records[i].main_peak) {
      op.main_peak_Hz = r.records[i].main_peak->frequency_Hz;
      op.main_peak_sigma_Hz = r.records[i].main_peak->frequency_sigma_Hz;
    }
    r.points.push_back(op);
  }
  r.points[0].series = "frequency vs load at 16 m/s";
  r.points[0].predicted_closed_form_Hz = 144.0;
  r.points[0].residual_Hz = 1.25;
  r.fit = fixtures::ConvergedFit(0.5);
  r.sim_status = SimulatorStatus::kDisabled;
  r.no_peak = {"rec-06-lifted.h5: no peak in the band"};
  r.warnings = {Message(SimulatorStatus::kDisabled)};
  r.law_checks = {{"frequency vs load at 16 m/s", 0, false, true, "load"}};
  r.analysed = 2;
  r.reused = 1;
  r.stages = {{"import", 1.5}};
  return r;
}

const nlohmann::json kProvenance = {{"tool", "roughvib"}, {"command", "analyze small"}};

TEST(BuildOutputs, SummaryHoldsEachBlockWithNullsWhereValuesAreMissing) {
  const CampaignOutputs o = BuildOutputs(SmallCampaign(), kProvenance);
  const nlohmann::json s = SummaryJson(o);
  EXPECT_EQ(s["provenance"]["command"], "analyze small");
  EXPECT_EQ(s["provenance"]["inputs"], nlohmann::json::array({"small/campaign.json"}));
  EXPECT_EQ(s["campaign"], nlohmann::json::parse(R"({"name": "small", "manifest":
      "small/campaign.json", "surface": "SP400", "recordings": 3})"));
  EXPECT_FALSE(s.contains("truth"));    // the manifest has none
  EXPECT_FALSE(s.contains("timings"));  // measured while the outputs are written
  EXPECT_EQ(s["fit_message"], "");
  EXPECT_TRUE(s["fit"].is_object());
  EXPECT_TRUE(s["fit_sim_corrected"].is_null());
  const auto& ops = s["operating_points"];
  ASSERT_EQ(ops.size(), 3u);
  EXPECT_EQ(ops[0]["main_peak_Hz"], 145.25);
  EXPECT_EQ(ops[0]["residual_Hz"], 1.25);
  EXPECT_EQ(ops[1]["mode"], "run-up");
  EXPECT_TRUE(ops[1]["predicted_closed_form_Hz"].is_null());
  EXPECT_TRUE(ops[2]["main_peak_Hz"].is_null());
  EXPECT_TRUE(ops[2]["predicted_rough_Hz"].is_null());  // summary.json always has the key
  EXPECT_FALSE(ops[0].contains("record"));              // the model's link, not an output
  const auto& recs = s["records"];
  EXPECT_EQ(recs[0]["peaks"], 3);  // summary.json counts them; the cache holds them
  EXPECT_EQ(recs[1]["from_cache"], true);
  EXPECT_TRUE(recs[1]["spindle_rpm"].is_null());
  EXPECT_FALSE(recs[0].contains("plot"));
  EXPECT_TRUE(s["law_checks"][0]["dlnf_dlnx"].is_null());
  EXPECT_EQ(s["simulator"]["message"], Message(SimulatorStatus::kDisabled));
  EXPECT_EQ(s["simulator"]["scene"], "two-contact sawtooth (Sec. 4.3)");
  EXPECT_EQ(s["simulator"]["phases"], 4);
  EXPECT_TRUE(s["rough_ensemble"].is_null());  // not asked for
  EXPECT_EQ(s["cache"], nlohmann::json::parse(R"({"reused": 1, "analysed": 2})"));
  EXPECT_FALSE(s.contains("peaks"));  // a table of results.h5, not a summary key
}

TEST(BuildOutputs, PeakTableMarksTheMainPeakByIndex) {
  const CampaignOutputs o = BuildOutputs(SmallCampaign(), kProvenance);
  ASSERT_EQ(o.peaks.size(), 4u);  // 3 of the steady record, 1 of the run-up, none of the third
  EXPECT_EQ(o.peaks[0].record, 0u);
  EXPECT_FALSE(o.peaks[0].main);
  EXPECT_TRUE(o.peaks[1].main);   // the main peak's index
  EXPECT_FALSE(o.peaks[2].main);  // the same frequency, another peak
  EXPECT_EQ(o.peaks[3].record, 1u);
  EXPECT_FALSE(o.peaks[3].main);  // a run-up's main peak is a ridge
  const nlohmann::json row = PeakRowFields().Write(o.peaks[1], output::kTable);
  EXPECT_EQ(row["main"], true);
  EXPECT_EQ(row["frequency_Hz"], 145.25);
  EXPECT_FALSE(row.contains("jitter_sigma_Hz"));
}

TEST(BuildOutputs, LeadingFitAndItsLaw) {
  CampaignResult r = SmallCampaign();
  nlohmann::json s = SummaryJson(BuildOutputs(r, kProvenance));
  const auto& lead = s["leading_fit"];
  EXPECT_EQ(lead["which"], "closed_form");
  EXPECT_EQ(lead["passes"], true);
  EXPECT_TRUE(lead["other"].is_null());
  EXPECT_EQ(lead["rule"], kLeadingFitRule);
  const auto& law = lead["frequency_law"];
  EXPECT_EQ(law["law"], "f = C' F / v_s");
  EXPECT_DOUBLE_EQ(law["c_prime_Hz_m_per_s_per_N"].get<double>(), 0.2 / 0.002);
  EXPECT_DOUBLE_EQ(law["f_m_v_s_per_F_ci95"][1].get<double>(), 0.21);
  r.campaign.slider.mass_kg.reset();  // no mass: no law, but still a leading fit
  s = SummaryJson(BuildOutputs(r, kProvenance));
  EXPECT_TRUE(s["leading_fit"]["frequency_law"].is_null());
  r.fit.reset();
  r.fit_status = FitStatus::TooFewPoints(1, 2);
  s = SummaryJson(BuildOutputs(r, kProvenance));
  EXPECT_TRUE(s["leading_fit"].is_null());
  EXPECT_TRUE(s["fit"].is_null());
  EXPECT_EQ(s["fit_message"], "1 point(s) cannot determine 2 free parameters");
}

TEST(BuildOutputs, RoughEnsembleBlockWhenAskedFor) {
  CampaignResult r = SmallCampaign();
  CampaignRoughEnsemble re;
  re.scene_file = "rough.json";
  re.scene = "/c/rough.json";
  re.realisations = 2;
  r.campaign.simulate.rough = re;
  r.campaign.simulate.duration_s = 0.5;
  r.campaign.truth = {{"kappa", 0.03}};
  r.rough_status = RoughStatus::kNoFit;
  r.rough_run = 3;
  const nlohmann::json s = SummaryJson(BuildOutputs(r, kProvenance));
  const auto& b = s["rough_ensemble"];
  EXPECT_EQ(b["message"], Message(RoughStatus::kNoFit));
  EXPECT_EQ(b["scene"], "rough.json");
  EXPECT_EQ(b["duration_s"], 0.5);  // the simulator's, as the ensembles have none of their own
  EXPECT_EQ(b["points"], 3);
  EXPECT_THAT(b["quantity"].get<std::string>(), HasSubstr("realisation-mean |Xdot|"));
  EXPECT_EQ(s["truth"]["kappa"], 0.03);
}

TEST(BuildOutputs, IsPureAndTimingsAreTheWritersToAdd) {
  const CampaignResult r = SmallCampaign();
  CampaignOutputs a = BuildOutputs(r, kProvenance), b = BuildOutputs(r, kProvenance);
  EXPECT_EQ(SummaryJson(a), SummaryJson(b));
  a.timings = {{"import", 1.5}, {"total", 2.0}};
  const nlohmann::json s = SummaryJson(a);
  ASSERT_EQ(s["timings"].size(), 2u);
  EXPECT_EQ(s["timings"][1], nlohmann::json::parse(R"({"stage": "total", "seconds": 2.0})"));
}

// A binding (the Python module, next) walks the model: every field with its unit and value.
TEST(BuildOutputs, ModelCanBeWalkedFieldByField) {
  const CampaignOutputs o = BuildOutputs(SmallCampaign(), kProvenance);
  std::string units;
  OperatingPointFields().ForEach(o.operating_points[0],
                                 [&](const output::Field& f, const nlohmann::json& v) {
                                   if (f.key == "load_N") {
                                     units = f.unit;
                                     EXPECT_EQ(v, 0.45);
                                   }
                                   if (f.key == "record") {
                                     EXPECT_EQ(v, 0);
                                   }
                                 });
  EXPECT_EQ(units, "N");
  std::string outcome;
  SummaryFields().ForEach(o, [&](const output::Field& f, const nlohmann::json& v) {
    if (f.key == "fit_outcome") outcome = v.get<std::string>();
  });
  EXPECT_EQ(outcome, "fitted");
}

}  // namespace
}  // namespace roughvib::campaign
