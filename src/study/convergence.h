// Error against run time for the simulator's accuracy knobs (the user's standing demand: every
// numerical method shows what accuracy costs).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "sim/engine.h"
#include "sim/scene.h"
#include "study/sim_spectra.h"

namespace roughvib::study {

struct ConvergenceOptions {
  // Penetration tolerances swept with tolerance events (the paper used 1e-8 m).
  std::vector<double> tolerances_m = {1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
  // RK4 steps swept (the paper used 1e-7 s).
  std::vector<double> rk4_steps_s = {1e-6, 1e-7, 1e-8};
  // Wall-time repeats per setting (the minimum is reported: the machine is shared and noisy).
  int repeats = 3;
  // Sawtooth scenes are chaotic (round-off grows tenfold every ten impacts, physics notes): a
  // single trajectory's mean period carries a statistical spread of a few percent, so each
  // setting is run at this many sawtooth phases spread over one tooth, and the mean and its
  // standard error are compared. The idealised surface is deterministic: one run.
  int phases = 8;
  // Quantities that converge on chaotic scenes, where a long run's mean period does not (every
  // setting's trajectory leaves the reference's after some tens of impacts): the times of the
  // first `early_impacts` impacts against the reference run's at the same phase, and the
  // smoothed |Xdot| spectrum's peak (Figs. 6 and 11) of each phase with its standard error.
  int early_impacts = 10;
  SimulatedSpectraOptions spectrum;  // band and smoothing of the |Xdot| peak
};

struct ConvergenceRow {
  std::string setting;  // e.g. "exact flight, events to 1e-8 m"
  sim::FlightMethod flight = sim::FlightMethod::kExact;
  sim::EventMethod events = sim::EventMethod::kExact;
  double step_s = 0;       // RK4 / event-stepping step (0 when not used)
  double tolerance_m = 0;  // penetration tolerance (0 = exact events)
  long impacts = 0;
  std::optional<double> period_s, xdot_E_m_s;
  std::optional<double> period_rel_error, xdot_rel_error;  // against the reference
  // Standard error of the mean over phases, relative (0 for a single deterministic run): an
  // error below about 2 x the combined standard errors is statistically indistinguishable.
  double period_rel_sem = 0, xdot_rel_sem = 0;
  int runs = 1;
  double wall_s = 0;  // minimum over repeats
  double max_penetration_m = 0;
  std::string regime;
  // Largest |t_k - t_k(reference)| over the first early_impacts impacts and the phases [s]
  // (absent for the reference itself or when a run has fewer impacts).
  std::optional<double> early_time_error_s;
  // Mean over phases of each run's smoothed |Xdot| peak [Hz], and its standard error.
  std::optional<double> xdot_peak_Hz;
  double xdot_peak_sem_Hz = 0;
  bool periodic = true;  // every run's impact intervals constant (SimulationSummary)
  std::string note;      // why a column does not fall with the setting, when it does not
};

struct ConvergenceResult {
  std::string reference;  // "closed form, Eq. (8) and (4)" or "finest run (...)"
  std::optional<double> reference_period_s, reference_xdot_E_m_s;
  std::vector<ConvergenceRow> rows;
};

// Runs `scene` at every setting. The reference is the closed form for a single contact on the
// idealised surface (where Eq. (8) is exact), else the exact-flight, exact-event setting (averaged
// over the same phases); early impact times are always compared with the exact-flight,
// exact-event run at the same phase.
ConvergenceResult RunConvergence(const sim::Scene& scene, const ConvergenceOptions& options = {});

}  // namespace roughvib::study
