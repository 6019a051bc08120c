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
#include "fit/fit.h"

namespace roughvib::campaign {

struct OperatingPointResult {
  std::size_t record = 0;    // index into CampaignResult::records
  std::string file, series;  // series "" = not in the fit
  double load_N = 0, speed_m_s = 0;
  std::optional<double> main_peak_Hz, main_peak_sigma_Hz;
  std::optional<double> predicted_closed_form_Hz, predicted_sim_Hz;
  std::optional<double> residual_Hz;  // measured - closed form
  // Rough-surface ensembles (simulate.rough): the realisation-mean |Xdot| maximum, initial and
  // after the run-in wear cycles, each with the standard error of the per-realisation maxima.
  std::optional<double> predicted_rough_Hz, predicted_rough_sigma_Hz;
  std::optional<double> predicted_rough_worn_Hz, predicted_rough_worn_sigma_Hz;
};

struct CampaignSeries {
  std::vector<OperatingPointResult> points;  // one per recording, in manifest order
  std::vector<fit::Series> series;           // the non-empty ones of vs load, vs speed
  std::vector<std::string> no_peak;          // "file: reason" of recordings without a main peak
};

CampaignSeries BuildSeries(const Campaign& campaign, const std::vector<RecordResult>& records);

// The closed-form fit of the series, or none with *message saying why (too few points, or the fit
// failed: then the failed result is returned with its message).
std::optional<fit::FitResult> FitSeries(const Campaign& campaign,
                                        const std::vector<fit::Series>& series,
                                        std::string* message);

// Free parameters of the fit spec (free + priors): what the series must determine.
std::size_t FreeParameters(const fit::FitOptions& fit);

}  // namespace roughvib::campaign
