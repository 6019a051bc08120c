// The outputs of `roughvib analyze`, written atomically into CampaignResult::out_dir:
// summary.json (contract keys `fit`, `operating_points` [{file, load_N, speed_m_s, main_peak_Hz,
// main_peak_sigma_Hz, predicted_closed_form_Hz, predicted_sim_Hz, ...}], `warnings`),
// series.csv, peaks.csv, results.h5 (data_schema/results.md) and report.html.
#pragma once
#include "campaign/analysis.h"
#include "campaign/outputs.h"

namespace roughvib::report {

// Writes the five files from the output model (campaign::BuildOutputs) and returns it, its
// timings complete (r.stages, then the outputs', report.html and the total): summary.json is
// campaign::SummaryJson() of it. Throws roughvib::Error naming the file. The five files are
// written as one set (io::StagedFiles): all to temporaries first, then renamed into place, so a
// failure (a full disk) leaves the previous set as it was.
campaign::CampaignOutputs WriteCampaignOutputs(const campaign::CampaignResult& r);

// Refuses an output folder `analyze` must not write into, before any work: a path that exists
// and is not a folder, or a folder holding anything but the outputs, their temporaries and
// cache/ (the campaign folder itself, a folder of recordings: an input named like an output
// would be replaced). Throws roughvib::Error naming the folder and what is in the way.
void CheckOutputFolder(const std::string& out_dir, const campaign::Campaign& campaign);

}  // namespace roughvib::report
