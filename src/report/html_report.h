// report.html of `roughvib analyze`: one self-contained file (inline CSS and SVG, no scripts, no
// network), readable in print. Plain-language summary first, then the plots and tables.
#pragma once
#include <string>

#include "campaign/analysis.h"

namespace roughvib::report {

// The page for an analysed campaign; r.summary must hold summary.json's provenance.
std::string RenderHtmlReport(const campaign::CampaignResult& r);

}  // namespace roughvib::report
