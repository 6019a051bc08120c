// The frequency series of a campaign and their closed-form fit: every steady recording with a
// main peak is a point; the points at the most common speed make "frequency vs load", the others
// (at their most common load) "frequency vs speed" (the paper's Figs. 14-15), fitted jointly by
// fit::Fit with the manifest's fit spec.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "campaign/manifest.h"
#include "campaign/record.h"
#include "campaign/results.h"
#include "fit/fit.h"

namespace roughvib::campaign {

struct CampaignSeries {
  std::vector<OperatingPointResult> points;  // one per recording, in manifest order
  std::vector<fit::Series> series;           // the non-empty ones of vs load, vs speed
  std::vector<std::string> no_peak;          // "file: reason" of recordings without a main peak
};

CampaignSeries BuildSeries(const Campaign& campaign, const std::vector<RecordResult>& records);

// The closed-form fit of the series, or none with *status saying why (no peaks, too few points);
// a fit that failed is returned with status kFailed and the solver's message.
std::optional<fit::FitResult> FitSeries(const Campaign& campaign,
                                        const std::vector<fit::Series>& series, FitStatus* status);

// Free parameters of the fit spec (free + priors): what the series must determine.
std::size_t FreeParameters(const fit::FitOptions& fit);

}  // namespace roughvib::campaign
