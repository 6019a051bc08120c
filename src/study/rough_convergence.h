// Error against run time on a rough scene (Section 4.4): the Fig. 11 peak frequencies and heights
// of the ensemble-mean spectra for the exact event search (the reference) and the paper's
// fixed-step method at several steps and penetration tolerances, on the same realisations
// (initial shapes, no wear: only the event location differs). The runs are chaotic, so single
// trajectories cannot be compared: the error is that of the ensemble-mean spectrum's peaks, shown
// beside the statistical standard error of the reference's peak (std of the realisations' peaks
// / sqrt n), below which no setting can be told apart from the reference.
#pragma once
#include <string>
#include <vector>

#include "sim/scene.h"

namespace roughvib::study {

struct RoughConvergenceOptions {
  int realisations = 4;  // per setting
};

struct RoughConvergenceRow {
  std::string setting;                 // e.g. "fixed step, paper (0.1 us, 0.01 um)"
  double step_s = 0, tolerance_m = 0;  // 0: not used (exact events)
  double wall_s = 0;
  long impacts = 0;
  // Peaks of the ensemble-mean initial spectra (NaN when none in the band) and their relative
  // errors against the reference row (the first).
  double xdot_peak_Hz = 0, xdot_peak_m_s = 0, phidot_peak_Hz = 0, phidot_peak_rad_s = 0;
  double xdot_peak_Hz_rel_error = 0, xdot_peak_m_s_rel_error = 0;
  double phidot_peak_Hz_rel_error = 0, phidot_peak_rad_s_rel_error = 0;
};

struct RoughConvergenceResult {
  int realisations = 0;
  std::vector<RoughConvergenceRow> rows;  // rows[0]: exact events, the reference
  // The reference's statistical error relative to its peak: sem / peak.
  double xdot_peak_Hz_rel_sem = 0, xdot_peak_m_s_rel_sem = 0;
  double phidot_peak_Hz_rel_sem = 0, phidot_peak_rad_s_rel_sem = 0;
};

// Throws roughvib::Error for a scene that is not rough; roughvib::RunFailed if a run leaves the
// bouncing regime.
RoughConvergenceResult RunRoughConvergence(const sim::Scene& scene,
                                           const RoughConvergenceOptions& options = {});

}  // namespace roughvib::study
