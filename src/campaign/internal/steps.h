// Steps of campaign::AnalyzeCampaign (analysis.h) for benches and tests that run them without
// importing files: not part of the library's interface (the CLI and report use AnalyzeCampaign).
#pragma once

#include "campaign/analysis.h"

namespace roughvib::campaign::internal {

// Step 3 on R.campaign and R.records (analysed recordings): record lengths checked, mains and
// structural lines labelled (lines.h), the series built and checked against the law's signs,
// Eq. (40)'s plausibility judged and the series fitted (series.h); fills R.mains,
// R.structural_lines, R.points, R.series, R.no_peak, R.law_checks, R.fit, R.fit_status,
// R.warnings and R.stages.
void FitFrequencySeries(CampaignResult& R);

// The warnings AnalyzeCampaign adds last, from the records and the fits (clipping, a band past
// Nyquist, recordings without a peak, the fits' own, the leading-fit choice), into R.warnings.
void WarnAboutRecordsAndFit(CampaignResult& R);

}  // namespace roughvib::campaign::internal
