// Predictions at every operating point from the fitted parameters (step 4 of `analyze`):
//  - the closed form (the fit's model) at the fitted kappa;
//  - the simulator: Section 4.3's two-contact sawtooth at the fitted eps and xi, its x measured
//    like the record (zero at its mean, clipped to the recording's gauge range), the main peak
//    averaged over simulate.phases sawtooth phases (the runs are chaotic, physics notes); and
//    the simulator-corrected fit: the simulator departs from the closed form (Table 2: up to
//    20%), so kappa fitted with Eq. (40) to simulator-like data is biased. Fixed point: with
//    c_i = f_sim_i / f_closed_i at the current parameters, fit the closed form to f_i / c_i
//    (sigma_i / c_i, plus the simulator's own phase scatter), re-simulate, until kappa moves by
//    < 0.1% (at most simulate.corrected_iterations rounds);
//  - when the manifest asks (simulate.rough), Section 4.4's rough-surface ensembles at the same eps
//    and xi (manifest.h, CampaignRoughEnsemble).
// A point whose runs fail keeps no prediction and gets a warning naming it.
#pragma once
#include <optional>
#include <string>

#include "campaign/analysis.h"
#include "campaign/cache.h"

namespace roughvib::campaign {

// What the predictions run with: the fit's eps, xi, k_r and scale, and whether eps and xi are
// both known (fixed, or identifiable).
struct FittedParameters {
  double eps = 0, xi_deg = 0, kr = 0, scale = 1;
  bool eps_known = false, xi_known = false;
};
FittedParameters ReadFit(const Campaign& campaign, const fit::FitResult& fit);

// Closed-form frequencies and residuals at every point (needs the fit's kappa).
void PredictClosedForm(const Campaign& campaign, const fit::FitResult& fit,
                       const FittedParameters& p, std::vector<OperatingPointResult>& points);

// The simulator's predictions and the simulator-corrected fit, into r (predicted_sim_Hz,
// fit_corrected, corrected_iterations, sim_eps / sim_xi_deg, warnings). `reused`: point runs
// taken from the cache.
void PredictWithSimulator(CampaignResult& r, const FittedParameters& p, const ResultCache& cache,
                          std::size_t* reused);

// The rough-surface ensembles' predictions at every point, into r (predicted_rough_*, the
// rough_* counters, warnings).
void PredictWithRoughEnsembles(CampaignResult& r, const ResultCache& cache,
                               const ProgressReporter& progress);

}  // namespace roughvib::campaign
