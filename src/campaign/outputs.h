// The outputs of `roughvib analyze` as typed data: summary.json's content, block by block, and
// the tables results.h5 adds, made by one pure function from the analysis (BuildOutputs). Each
// block has its one description beside it (common/output.h; the structs they hold are described
// in results.h). report/ only serialises this model: summary.json is SummaryJson(), results.h5
// writes the same descriptions' tables, report.html reads its provenance and timings here.
// Nothing is read back out of a file another writer wrote.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/analysis.h"
#include "campaign/results.h"
#include "common/output.h"
#include "fit/fit.h"

namespace roughvib::campaign {

// What was analysed.
struct CampaignBlock {
  std::string name, manifest, surface;
  std::size_t recordings = 0;
};
inline const output::Description<CampaignBlock>& CampaignBlockFields() {
  static const auto d =
      output::Description<CampaignBlock>("campaign", "What was analysed.", output::kSummary)
          .Add("name", &CampaignBlock::name, output::Doc("The campaign's name."))
          .Add("manifest", &CampaignBlock::manifest, output::Doc("Path of campaign.json."))
          .Add("surface", &CampaignBlock::surface,
               output::Doc("The surface named in the manifest."))
          .Add("recordings", &CampaignBlock::recordings,
               output::Doc("How many recordings it lists."));
  return d;
}

// Which of the two fits leads (ChooseLeadingFit's rule, kLeadingFitRule) and its law.
struct LeadingFitBlock {
  FitKind which = FitKind::kClosedForm;
  bool passes = false;
  std::string why;
  std::optional<FitKind> other;  // the other converged fit, if any
  std::string why_not;
  std::optional<FrequencyLaw> frequency_law;  // LawOf(the leading fit)
};
inline const output::Description<LeadingFitBlock>& LeadingFitFields() {
  static const auto d =
      output::Description<LeadingFitBlock>(
          "leading fit", "The fit the campaign leads with, and why.", output::kSummary)
          .Add("which", &LeadingFitBlock::which, FitKindNames(), output::Doc("The leading fit."))
          .Add("passes", &LeadingFitBlock::passes,
               output::Doc("It passes its goodness-of-fit test."))
          .Add("why", &LeadingFitBlock::why, output::Doc("Why it leads."))
          .Add("other", &LeadingFitBlock::other, FitKindNames(),
               output::Doc("The other converged fit (null: none)."))
          .Add("why_not", &LeadingFitBlock::why_not, output::Doc("Why the other does not lead."))
          .Computed(
              "rule", [](const LeadingFitBlock&) { return std::string(kLeadingFitRule); },
              output::Doc("The rule that chose."))
          .Add("frequency_law", &LeadingFitBlock::frequency_law, FrequencyLawFields(),
               output::Doc(
                   "Its frequency law (null: no pinned number with an interval, or no mass)."));
  return d;
}

// The sawtooth simulator's predictions: how they ended and what they ran.
struct SimulatorBlock {
  SimulatorStatus status = SimulatorStatus::kRan;
  int phases = 0;
  double duration_s = 0, tooth_height_m = 0;
};
inline const output::Description<SimulatorBlock>& SimulatorBlockFields() {
  static const auto d =
      output::Description<SimulatorBlock>(
          "simulator", "The simulator's predictions at the fitted parameters.", output::kSummary)
          .Add("status", &SimulatorBlock::status, SimulatorStatusNames(),
               output::Doc("How they ended.", output::kModelOnly))
          .Computed(
              "message", [](const SimulatorBlock& b) { return Message(b.status); },
              output::Doc("Why the simulator did not run (\"\": it ran)."))
          .Computed(
              "scene",
              [](const SimulatorBlock&) { return std::string("two-contact sawtooth (Sec. 4.3)"); },
              output::Doc("The scene simulated."))
          .Add("phases", &SimulatorBlock::phases,
               output::Doc("Sawtooth phases averaged per point."))
          .Add("duration_s", &SimulatorBlock::duration_s, output::Doc("Per run.").Unit("s"))
          .Add("tooth_height_m", &SimulatorBlock::tooth_height_m,
               output::Doc("Tooth height H of the sawtooth.").Unit("m"));
  return d;
}

// The rough-surface ensembles (simulate.rough): what they ran with and how they ended.
struct RoughEnsembleBlock {
  RoughStatus status = RoughStatus::kNotAsked;
  std::string scene, scene_path;
  int realisations = 0, wear_cycles = 0;
  double duration_s = 0, smooth_Hz = 0;
  double eps = 0, xi_deg = 0;  // what they ran with (the corrected fit's, once made)
  std::size_t points = 0, failed = 0, reused = 0;
  long impacts = 0;
};
inline const output::Description<RoughEnsembleBlock>& RoughEnsembleFields() {
  static const auto d =
      output::Description<RoughEnsembleBlock>(
          "rough ensemble", "The rough-surface ensembles at the fitted parameters.",
          output::kSummary)
          .Add("status", &RoughEnsembleBlock::status, RoughStatusNames(),
               output::Doc("How they ended.", output::kModelOnly))
          .Computed(
              "message", [](const RoughEnsembleBlock& b) { return Message(b.status); },
              output::Doc("Why they did not run (\"\": they ran)."))
          .Add("scene", &RoughEnsembleBlock::scene,
               output::Doc("The scene file, as the manifest names it."))
          .Add("scene_path", &RoughEnsembleBlock::scene_path, output::Doc("Its resolved path."))
          .Add("realisations", &RoughEnsembleBlock::realisations,
               output::Doc("Realisations per point."))
          .Add("wear_cycles", &RoughEnsembleBlock::wear_cycles,
               output::Doc("Run-in wear cycles per realisation."))
          .Add("duration_s", &RoughEnsembleBlock::duration_s, output::Doc("Per run.").Unit("s"))
          .Add("smooth_Hz", &RoughEnsembleBlock::smooth_Hz,
               output::Doc("Moving average over the mean spectrum before its maximum.").Unit("Hz"))
          .Add("eps", &RoughEnsembleBlock::eps, output::Doc("The restitution they ran with."))
          .Add("xi_deg", &RoughEnsembleBlock::xi_deg,
               output::Doc("The sawtooth angle they ran with.").Unit("deg"))
          .Computed(
              "quantity",
              [](const RoughEnsembleBlock&) {
                return std::string(
                    "maximum of the realisation-mean |Xdot| spectrum in the analysis band "
                    "(Fig. 11)");
              },
              output::Doc("What predicted_rough_Hz is."))
          .Add("points", &RoughEnsembleBlock::points, output::Doc("Operating points run."))
          .Add("failed", &RoughEnsembleBlock::failed, output::Doc("Of them, without a prediction."))
          .Add("reused", &RoughEnsembleBlock::reused, output::Doc("Of them, from the cache."))
          .Add("impacts", &RoughEnsembleBlock::impacts, output::Doc("Impacts simulated in all."));
  return d;
}

struct CacheBlock {
  std::size_t reused = 0, analysed = 0;
};
inline const output::Description<CacheBlock>& CacheBlockFields() {
  static const auto d =
      output::Description<CacheBlock>("cache", "Recordings taken from the cache, and analysed.",
                                      output::kSummary)
          .Add("reused", &CacheBlock::reused, output::Doc("Recordings taken from the cache."))
          .Add("analysed", &CacheBlock::analysed, output::Doc("Recordings analysed."));
  return d;
}

// A row of results.h5's /peaks (and peaks.csv): a peak of a record, and whether it is the
// record's main peak (RecordResult::IsMainPeak, by index).
struct PeakRow {
  std::size_t record = 0;  // index into CampaignOutputs::records
  RecordPeak peak;
  bool main = false;
};
inline const output::Description<PeakRow>& PeakRowFields() {
  static const auto d =
      output::Description<PeakRow>(
          "peak row", "Every spectral peak of every record, naming its record.", output::kTable)
          .Add("record", &PeakRow::record, output::Doc("Row of /operating_points and /records."))
          .Include(&PeakRow::peak, RecordPeakFields())
          .Add("main", &PeakRow::main,
               output::Doc("1 for the record's main roughness-induced peak."));
  return d;
}

struct CampaignOutputs {
  nlohmann::json provenance;  // common/provenance.h, with "inputs": [the manifest]
  CampaignBlock campaign;
  nlohmann::json truth;  // the manifest's `truth` (synthetic campaigns); null: none
  std::optional<fit::FitResult> fit, fit_sim_corrected;
  FitStatus fit_status;
  int fit_sim_corrected_iterations = 0;
  std::optional<LeadingFitBlock> leading_fit;  // none: no converged fit
  std::vector<OperatingPointResult> operating_points;
  std::vector<RecordResult> records;
  std::vector<std::string> no_peak;  // "file: reason"
  std::optional<MainsFamily> mains;  // none: no mains family
  std::vector<StructuralLine> structural_lines;
  std::vector<LawCheck> law_checks;
  std::vector<std::string> warnings;
  SimulatorBlock simulator;
  std::optional<RoughEnsembleBlock> rough_ensemble;  // none: the manifest asks for none
  CacheBlock cache;
  // Every stage, then the outputs' own: empty until report::WriteCampaignOutputs measured them
  // (results.h5's @summary_json is written before, so it has no timings).
  std::vector<StageTime> timings;
  // The tables beside the summary: results.h5's /peaks and peaks.csv; series.csv's points.
  std::vector<PeakRow> peaks;
  std::vector<fit::Series> series;  // the frequency series (series.csv when there is no fit)
};
inline const output::Description<CampaignOutputs>& SummaryFields() {
  auto fit_json = [](const std::optional<fit::FitResult>& f) {
    return f ? f->ToJson() : nlohmann::json(nullptr);
  };
  static const auto d =
      output::Description<CampaignOutputs>(
          "summary.json", "The campaign analysis, as `analyze --json` prints it.", output::kSummary)
          .Add("provenance", &CampaignOutputs::provenance,
               output::Doc(
                   "What made it: tool, version, git, build_type, command, date_utc, inputs."))
          .Add("campaign", &CampaignOutputs::campaign, CampaignBlockFields(),
               output::Doc("What was analysed."))
          .Add("truth", &CampaignOutputs::truth,
               output::Doc("The manifest's truth block (synthetic campaigns), as written.")
                   .OmitEmpty())
          .Computed(
              "fit", [fit_json](const CampaignOutputs& o) { return fit_json(o.fit); },
              output::Doc(
                  "The closed-form fit as `roughvib fit --json` prints it (null: not fitted)."))
          .Computed(
              "fit_message", [](const CampaignOutputs& o) { return o.fit_status.message; },
              output::Doc("Why it was not fitted, or failed (\"\": fitted)."))
          .Computed(
              "fit_outcome",
              [](const CampaignOutputs& o) {
                return std::string(FitOutcomeNames().Name(o.fit_status.outcome));
              },
              output::Doc("How it ended.", output::kModelOnly))
          .Computed(
              "fit_sim_corrected",
              [fit_json](const CampaignOutputs& o) { return fit_json(o.fit_sim_corrected); },
              output::Doc("The simulator-corrected fit (null: not made)."))
          .Add("fit_sim_corrected_iterations", &CampaignOutputs::fit_sim_corrected_iterations,
               output::Doc("Its rounds."))
          .Add("leading_fit", &CampaignOutputs::leading_fit, LeadingFitFields(),
               output::Doc("The fit shown first (null: no converged fit)."))
          .Add("operating_points", &CampaignOutputs::operating_points, OperatingPointFields(),
               output::Doc("One per recording, in manifest order."))
          .Add("records", &CampaignOutputs::records, RecordFields(),
               output::Doc("One per recording: what was read."))
          .Add("no_peak", &CampaignOutputs::no_peak,
               output::Doc("\"file: reason\" of the recordings without a main peak."))
          .Add("mains", &CampaignOutputs::mains, MainsFamilyFields(),
               output::Doc("The mains family (null: none): never the main peak."))
          .Add("structural_lines", &CampaignOutputs::structural_lines, StructuralLineFields(),
               output::Doc("Lines constant across loads and speeds: never the main peak."))
          .Add("law_checks", &CampaignOutputs::law_checks, LawCheckFields(),
               output::Doc("Each series' main peaks against the signs of Eq. (40)."))
          .Add("warnings", &CampaignOutputs::warnings,
               output::Doc("Everything the analysis warned about."))
          .Add("simulator", &CampaignOutputs::simulator, SimulatorBlockFields(),
               output::Doc("The sawtooth simulator's predictions."))
          .Add("rough_ensemble", &CampaignOutputs::rough_ensemble, RoughEnsembleFields(),
               output::Doc("The rough-surface ensembles (null: not asked for)."))
          .Add("cache", &CampaignOutputs::cache, CacheBlockFields(),
               output::Doc("The cache's use."))
          .Add("timings", &CampaignOutputs::timings, StageTimeFields(),
               output::Doc("Wall time per stage: the analysis', the outputs', report.html, total.")
                   .OmitEmpty())
          .Add("peaks", &CampaignOutputs::peaks, PeakRowFields(),
               output::Doc("results.h5's /peaks.", output::kTable));
  return d;
}

// The model of `analyze`'s outputs from its result: a pure function of `r` and `provenance`
// (common/provenance.h's, for the command that ran; "inputs" is added here). Timings are left
// empty (the outputs' own are measured while writing them).
CampaignOutputs BuildOutputs(const CampaignResult& r, nlohmann::json provenance);

// summary.json as written (and printed by `analyze --json`).
nlohmann::json SummaryJson(const CampaignOutputs& o);

}  // namespace roughvib::campaign
