// The stage statuses' names and messages (results.h): each enum's table and its texts together.
// The texts are summary.json's fit_message, simulator.message and rough_ensemble.message.
#include "campaign/results.h"

#include "io/units.h"

namespace roughvib::campaign {

std::string ChannelQuantity(const std::string& unit) {
  const std::optional<io::Quantity> q = io::QuantityOf(unit);
  if (!q || *q == io::Quantity::kVoltage || *q == io::Quantity::kRatio) return kNoStatedQuantity;
  return std::string(io::QuantityName(*q));
}

const config::EnumNames<FitOutcome>& FitOutcomeNames() {
  static const config::EnumNames<FitOutcome> n{
      {FitOutcome::kFitted, "fitted"},
      {FitOutcome::kNoPeaks, "no_peaks"},
      {FitOutcome::kTooFewPoints, "too_few_points"},
      {FitOutcome::kNoLawFollowed, "no_series_follows_law"},
      {FitOutcome::kFailed, "failed"},
      {FitOutcome::kImplausible, "implausible_inputs"}};
  return n;
}

FitStatus FitStatus::NoPeaks() {
  return {FitOutcome::kNoPeaks, "no recording has a roughness-induced peak: nothing to fit"};
}

FitStatus FitStatus::TooFewPoints(std::size_t points, std::size_t free_parameters) {
  return {FitOutcome::kTooFewPoints, std::to_string(points) + " point(s) cannot determine " +
                                         std::to_string(free_parameters) + " free parameters"};
}

FitStatus FitStatus::NoLawFollowed() {
  return {FitOutcome::kNoLawFollowed,
          "no line follows the roughness law (frequency rising with load, falling with speed) in "
          "any series: not fitted"};
}

FitStatus FitStatus::Implausible(const std::string& reason) {
  return {FitOutcome::kImplausible, "not fitted: " + reason};
}

FitStatus FitStatus::Failed(const std::string& reason) {
  return {FitOutcome::kFailed, "fit failed: " + reason};
}

const config::EnumNames<SimulatorStatus>& SimulatorStatusNames() {
  static const config::EnumNames<SimulatorStatus> n{
      {SimulatorStatus::kRan, "ran"},
      {SimulatorStatus::kDisabled, "disabled"},
      {SimulatorStatus::kNoFit, "no_fit"},
      {SimulatorStatus::kNotIdentifiable, "eps_xi_not_identifiable"}};
  return n;
}

std::string Message(SimulatorStatus s) {
  switch (s) {
    case SimulatorStatus::kRan:
      return "";
    case SimulatorStatus::kDisabled:
      return "simulator prediction disabled in the manifest (simulate.enabled = false)";
    case SimulatorStatus::kNoFit:
      return "no fitted parameters: no simulator prediction";
    case SimulatorStatus::kNotIdentifiable:
      return "eps and xi are not separately identifiable from the frequencies (fix or give a "
             "prior to one): the simulator, which needs both, was not run";
  }
  return "";
}

const config::EnumNames<RoughStatus>& RoughStatusNames() {
  static const config::EnumNames<RoughStatus> n{
      {RoughStatus::kNotAsked, "not_asked"},
      {RoughStatus::kRan, "ran"},
      {RoughStatus::kNoFit, "no_fit"},
      {RoughStatus::kNotIdentifiable, "eps_xi_not_identifiable"}};
  return n;
}

std::string Message(RoughStatus s) {
  switch (s) {
    case RoughStatus::kNotAsked:
    case RoughStatus::kRan:
      return "";
    case RoughStatus::kNoFit:
      return "no fitted parameters: no rough-surface ensembles";
    case RoughStatus::kNotIdentifiable:
      return "eps and xi are not separately identifiable from the frequencies: the rough-surface "
             "ensembles, which need eps (and xi for their initial state), were not run";
  }
  return "";
}

const config::EnumNames<FitKind>& FitKindNames() {
  static const config::EnumNames<FitKind> n{{FitKind::kClosedForm, "closed_form"},
                                            {FitKind::kSimCorrected, "sim_corrected"}};
  return n;
}

std::string FitTitle(FitKind k) {
  return k == FitKind::kSimCorrected ? "simulator-corrected fit" : "closed-form fit (Eq. (40))";
}

}  // namespace roughvib::campaign
