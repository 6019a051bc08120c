// The outputs of `roughvib analyze`, written atomically into CampaignResult::out_dir:
// summary.json (contract keys `fit`, `operating_points` [{file, load_N, speed_m_s, main_peak_Hz,
// main_peak_sigma_Hz, predicted_closed_form_Hz, predicted_sim_Hz, ...}], `warnings`),
// series.csv, peaks.csv, results.h5 (data_schema/results.md) and report.html.
#pragma once
#include "campaign/analysis.h"

namespace roughvib::report {

// Writes the five files and sets r.summary (summary.json as written); appends the output stages
// to r.stages (their timings go into summary.json). Throws roughvib::Error naming the file.
void WriteCampaignOutputs(campaign::CampaignResult& r);

}  // namespace roughvib::report
