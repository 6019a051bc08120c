// `roughvib analyze CAMPAIGN`: a rig campaign end to end.
//  1. every recording imported (in parallel, `analysis.threads` at once), saying per file what
//     was read and what its metadata filled in (record.h);
//  2. its peaks by the one record analysis (signal/record_peaks.h, as `roughvib peaks`): spindle
//     orders, run-up ridges, the main roughness-induced peak with its uncertainty; recordings
//     without one listed with the reason;
//  3. campaign-level labels (lines.h): lines constant across loads and speeds are structural and
//     never the main peak; the main peaks checked against the roughness law's signs;
//     frequency-vs-load and frequency-vs-speed series, fitted jointly (series.h) unless no series
//     follows the law;
//  4. predictions at every operating point: closed form, simulator and simulator-corrected fit,
//     rough-surface ensembles on request (predictions.h).
// Results of steps 1-2 and 4 are cached in OUT/cache/ (cache.h): a re-run reuses them and says
// so; a changed file is re-analysed. report::WriteCampaignOutputs writes the outputs.
#pragma once
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/lines.h"
#include "campaign/manifest.h"
#include "campaign/record.h"
#include "campaign/results.h"
#include "campaign/series.h"
#include "common/progress.h"
#include "fit/fit.h"

namespace roughvib::campaign {

struct AnalyzeOptions {
  std::string out_dir;  // "" = CAMPAIGN/analysis
  bool use_cache = true;
  Progress* progress = nullptr;  // a line per recording and ensemble (null: silent)
  std::string command;           // provenance
  CampaignImport
      read_flags;  // `roughvib analyze` reading flags, over the manifest's (every recording)
};

// Where `analyze` writes: options.out_dir, else CAMPAIGN/analysis.
std::string OutputFolder(const Campaign& campaign, const AnalyzeOptions& options);

struct CampaignResult {
  Campaign campaign;
  std::vector<RecordResult> records;
  std::vector<OperatingPointResult> points;
  std::optional<MainsFamily> mains;              // lines.h: k x 50 Hz or k x 60 Hz, if any
  std::vector<StructuralLine> structural_lines;  // lines.h: constant across loads and speeds
  std::vector<LawCheck> law_checks;              // lines.h: the main peaks against the law's signs
  std::vector<fit::Series> series;
  std::optional<fit::FitResult> fit;  // absent when too few peaks to fit
  FitStatus fit_status;               // how it ended, with summary.json's fit_message
  // The closed form refitted to the frequencies divided by the simulator's departure from it at
  // each point (iterated; predictions.h): kappa as the simulator would have it.
  std::optional<fit::FitResult> fit_corrected;
  int corrected_iterations = 0;
  std::size_t corrected_dropped = 0;                   // fitted points without a simulated peak
  SimulatorStatus sim_status = SimulatorStatus::kRan;  // Message(): why it did not run
  RoughStatus rough_status = RoughStatus::kNotAsked;   // Message(): why it did not run (asked)
  double sim_eps = 0,
         sim_xi_deg = 0;  // what the simulators ran with (the corrected fit's, once made)
  std::size_t rough_run = 0, rough_reused = 0, rough_failed = 0;  // operating points
  long rough_impacts = 0;
  std::vector<std::string> warnings;
  std::vector<std::string> no_peak;  // "file: reason"
  std::size_t reused = 0, analysed = 0;
  std::vector<StageTime> stages;
  std::string out_dir;                            // outputs and cache/ go here
  std::string command;                            // provenance (AnalyzeOptions::command)
  std::chrono::steady_clock::time_point started;  // for the "total" stage
};

// Runs steps 1-4 (report::WriteCampaignOutputs writes the outputs). Throws roughvib::Error for bad
// input (manifest, recordings, conflicts), naming the file.
CampaignResult AnalyzeCampaign(const Campaign& campaign, const AnalyzeOptions& options);

// The fit a campaign leads with: the report's first answer, the terminal's, summary.json's
// "leading_fit". One rule, stated in `kLeadingFitRule`: a fit passes when it converged and its
// chi-square p-value is at least kFitPassP. The simulator-corrected fit leads when it passes (it
// removes the closed form's bias against the simulated bounce, paper Table 2); else the
// closed-form fit when it passes; when neither passes, the one with the larger p-value, said to
// fail its test. A corrected fit that fails while the closed form passes is never presented as
// a correction of it.
constexpr double kFitPassP = 0.01;
inline constexpr const char* kLeadingFitRule =
    "a fit passes when it converged with chi-square p >= 0.01; the simulator-corrected fit leads "
    "when it passes, "
    "else the closed-form fit when it passes, else the one with the larger p (marked as failing)";
struct LeadingFit {
  const fit::FitResult* fit = nullptr;         // nullptr: no converged fit
  const fit::FitResult* other = nullptr;       // the other converged fit, if any
  FitKind which = FitKind::kClosedForm;        // which one `fit` is
  FitKind other_which = FitKind::kClosedForm;  // which one `other` is (when there is one)
  bool passes = false, other_passes = false;   // `fit`, `other` pass their goodness-of-fit tests
  std::string why, why_not;                    // why `fit` leads; why `other` does not
};
LeadingFit ChooseLeadingFit(const CampaignResult& R);
// A fit's frequency law (FrequencyLaw, results.h), from the number its series pin,
// C = f m v_s / F (fit::FitResult::pinned, the first series'), divided by the slider's mass.
// None without a pinned number with an interval, or without the mass. For the simulator-corrected
// fit the law holds for the frequencies divided by the simulator's departure from Eq. (40).
std::optional<FrequencyLaw> LawOf(const fit::FitResult& f, std::optional<double> mass_kg);

}  // namespace roughvib::campaign
