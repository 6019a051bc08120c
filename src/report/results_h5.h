// results.h5 of `roughvib analyze`: everything numeric of a campaign analysis (layout:
// data_schema/results.md). Written from the output model (campaign/outputs.h) alone.
#pragma once
#include <string>

#include "campaign/outputs.h"

namespace roughvib::report {

// Throws roughvib::Error naming the path on failure; `path` is then untouched.
void WriteResultsH5(const campaign::CampaignOutputs& o, const std::string& path);
// The same file written directly at `path` (no temporary: for io::StagedFiles, which has one).
void WriteResultsH5File(const campaign::CampaignOutputs& o, const std::string& path);

}  // namespace roughvib::report
