// results.h5 of `roughvib analyze`: everything numeric of a campaign analysis (layout:
// data_schema/results.md). Written atomically.
#pragma once
#include <string>

namespace roughvib::campaign {
struct CampaignResult;
}

namespace roughvib::report {

// Throws roughvib::Error naming the path on failure; `path` is then untouched.
void WriteResultsH5(const campaign::CampaignResult& r, const std::string& path);
// The same file written directly at `path` (no temporary: for io::StagedFiles, which has one).
void WriteResultsH5File(const campaign::CampaignResult& r, const std::string& path);

}  // namespace roughvib::report
