#include "campaign/outputs.h"

#include <utility>

namespace roughvib::campaign {

namespace {

std::optional<LeadingFitBlock> LeadingFitOf(const CampaignResult& r) {
  const LeadingFit L = ChooseLeadingFit(r);
  if (!L.fit) return std::nullopt;
  return LeadingFitBlock{.which = L.which,
                         .passes = L.passes,
                         .why = L.why,
                         .other = L.other ? std::optional(L.other_which) : std::nullopt,
                         .why_not = L.why_not,
                         .frequency_law = LawOf(*L.fit, r.campaign.slider.mass_kg)};
}

std::optional<RoughEnsembleBlock> RoughEnsembleOf(const CampaignResult& r) {
  const Campaign& c = r.campaign;
  if (!c.simulate.rough) return std::nullopt;
  const CampaignRoughEnsemble& RE = *c.simulate.rough;
  return RoughEnsembleBlock{.status = r.rough_status,
                            .scene = RE.scene_file,
                            .scene_path = RE.scene,
                            .realisations = RE.realisations,
                            .wear_cycles = RE.wear_cycles,
                            .duration_s = RE.duration_s.value_or(c.simulate.duration_s),
                            .smooth_Hz = RE.smooth_Hz,
                            .eps = r.sim_eps,
                            .xi_deg = r.sim_xi_deg,
                            .points = r.rough_run,
                            .failed = r.rough_failed,
                            .reused = r.rough_reused,
                            .impacts = r.rough_impacts};
}

// Every peak of every record, the main one by its index.
std::vector<PeakRow> PeakRows(const std::vector<RecordResult>& records) {
  std::vector<PeakRow> rows;
  for (std::size_t i = 0; i < records.size(); ++i)
    for (std::size_t k = 0; k < records[i].peaks.size(); ++k)
      rows.push_back({i, records[i].peaks[k], records[i].IsMainPeak(k)});
  return rows;
}

}  // namespace

CampaignOutputs BuildOutputs(const CampaignResult& r, nlohmann::json provenance) {
  const Campaign& c = r.campaign;
  provenance["inputs"] = {c.manifest};
  const SimulatorBlock simulator{r.sim_status, c.simulate.phases, c.simulate.duration_s,
                                 c.simulate.tooth_height_m};
  return CampaignOutputs{.provenance = std::move(provenance),
                         .campaign = {c.name, c.manifest, c.surface, c.recordings.size()},
                         .truth = c.truth,
                         .fit = r.fit,
                         .fit_sim_corrected = r.fit_corrected,
                         .fit_status = r.fit_status,
                         .fit_sim_corrected_iterations = r.corrected_iterations,
                         .leading_fit = LeadingFitOf(r),
                         .operating_points = r.points,
                         .records = r.records,
                         .no_peak = r.no_peak,
                         .mains = r.mains,
                         .structural_lines = r.structural_lines,
                         .law_checks = r.law_checks,
                         .warnings = r.warnings,
                         .simulator = simulator,
                         .rough_ensemble = RoughEnsembleOf(r),
                         .cache = {r.reused, r.analysed},
                         .timings = {},
                         .peaks = PeakRows(r.records),
                         .series = r.series};
}

// Names and messages are kept exactly as the inputs gave them, control characters and bidi
// overrides included: JSON escapes the controls (\u001b), summary.json is machine output, and a
// program matching records by file or channel name needs the user's exact text. The terminal,
// report.html and the CSVs show the escaped, cut forms (common/text.h); the campaign name is
// bounded when the manifest is read (kMaxStoredNameBytes, with a warning).
nlohmann::json SummaryJson(const CampaignOutputs& o) {
  return SummaryFields().Write(o, output::kSummary);
}

}  // namespace roughvib::campaign
