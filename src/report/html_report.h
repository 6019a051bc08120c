// report.html of `roughvib analyze`: one self-contained file (inline CSS and SVG, no scripts, no
// network), readable in print. Plain-language summary first, then the plots and tables.
#pragma once
#include <string>

#include "campaign/analysis.h"
#include "campaign/outputs.h"

namespace roughvib::report {

// The page for an analysed campaign: the analysis `r` (its plot data, fits and settings) and its
// output model `o` (campaign::BuildOutputs: provenance, timings so far).
std::string RenderHtmlReport(const campaign::CampaignResult& r, const campaign::CampaignOutputs& o);

}  // namespace roughvib::report
