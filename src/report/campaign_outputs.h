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
// committed as one set (io::StagedFolder): written and fsynced into a new generation of the
// folder beside it, then switched into place with one rename, so a failure (a full disk) or a
// signal leaves the previous set whole, and a reader sees all old or all new files. Run it under
// an io::OutputFolderLock held since the analysis began (it writes cache/ in the same folder).
campaign::CampaignOutputs WriteCampaignOutputs(const campaign::CampaignResult& r);

// Refuses an output folder `analyze` must not write into, before any work: a path that exists
// and is not a folder, or a folder holding one of the campaign's inputs (campaign.json, a
// recording: the campaign folder itself; a recording named like an output would be replaced).
// Other files in it are kept (WriteCampaignOutputs carries them over). Throws roughvib::Error
// naming the folder and what is in the way.
void CheckOutputFolder(const std::string& out_dir, const campaign::Campaign& campaign);

}  // namespace roughvib::report
