// Section 4.4's study (Figs. 9-11): independent realisations of the rough slider and counter
// surface, each run once on its initial shape and then through Eq. (39)'s run-in wear cycles;
// the amplitude spectra of xdot and phidot averaged over realisations (mean and +-1 sigma per
// bin) for the initial and the worn shapes, with peak statistics.
//
// Determinism: realisation r uses the slider DeriveSeed(seed, r, 0) and counter surface
// DeriveSeed(seed, r, 1) (sim/profile.h), and for r > 0 a surface phase from DeriveSeed(seed,
// r, 2); results are stored by r and averaged in r order, so they are identical for any number
// of threads.
//
// Wear: after cycle c, Eq. (39) (sim/wear.h) wears the slider; cycle c + 1 runs the next stretch
// of the same counter surface (phase advanced by v_s T_sim) from the same initial state. The
// first cycle from which the shape is steady (sim/wear.h's criterion) for every later cycle is
// the steady cycle; if the last cycle fails it, the run is "not steady" within the budget.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/progress.h"

#include "signal/average.h"
#include "sim/scene.h"
#include "study/sim_spectra.h"

namespace roughvib::study {

struct RoughEnsembleOptions {
  int realisations = 30;
  std::optional<int> wear_cycles;  // absent: the scene's wear.cycles
  std::optional<int> threads;      // absent: the hardware's
  Progress* progress = nullptr;    // realisations done (null: silent)
  double band_lo_Hz = 1000;        // peak search band and smoothing as SimulatedSpectraOptions
  double band_hi_Hz = 50000;
  double smooth_Hz = 1500;
  bool history = true;  // keep realisation 0's shape and W_i per cycle (Figs. 9, 10)
  // Bootstrap resamples (of the realisations, with replacement) for the standard errors of the
  // mean spectra's maxima; 0 = none. Deterministic (fixed generator seed).
  int bootstrap = 200;
};

struct PeakStatistics {  // of the per-realisation maxima (smoothed like the mean's)
  double mean_Hz = 0, std_Hz = 0, mean_amplitude = 0, std_amplitude = 0;
};

struct ShapeSpectra {
  signal::SpectrumAverageResult xdot, phidot;             // mean and +-1 sigma per bin
  std::optional<SpectrumMaximum> xdot_peak, phidot_peak;  // global maxima of the smoothed means
  // The largest local peak of the smoothed mean |Phidot| below 0.9 x the |Xdot| peak's frequency
  // (LargestLocalPeakInBand): the rocking hump, as the paper reads its 6.9 kHz (none when that
  // range holds no local peak).
  std::optional<SpectrumMaximum> phidot_local_peak_below_xdot;
  double xdot_halfwidth_Hz = 0, phidot_halfwidth_Hz = 0;  // full width at half maximum there
  // Bootstrap standard errors of xdot_peak / phidot_peak's frequencies: the std of the maximum of
  // the mean over resampled realisation sets (0 with one realisation or bootstrap = 0). The
  // maximum of a broad hump moves much more between realisation sets than the spread of the
  // per-realisation maxima / sqrt(n) suggests (bench/campaign_bench.py part 3).
  double xdot_peak_sigma_Hz = 0, phidot_peak_sigma_Hz = 0;
  PeakStatistics xdot_stats, phidot_stats;
  long impacts = 0;
  long max_concurrent_contacts = 0;
};

struct WearCycle {
  int cycle = 0;  // 0 = the initial run
  long impacts = 0;
  std::vector<double> energy_J;  // W_i during this cycle
  std::vector<double> shape_m;   // slider heights after this cycle's wear
  double detrended_rms_m = 0;    // the steady-shape criterion's value
  double radius_m = 0;           // fitted local radius after this cycle's wear
};

struct RealisationSummary {
  int index = 0;
  std::uint64_t slider_seed = 0, counter_seed = 0;
  double phase_m = 0;
  long impacts = 0;                 // all cycles
  std::optional<int> steady_cycle;  // absent: not steady within the cycle budget
  double radius_initial_m = 0, radius_worn_m = 0;
  double edge_to_middle_wear = 0;  // mean total recession at i < N/4 or i >= 3N/4 over the middle's
  double wall_s = 0;
  double cpu_s = 0;  // CPU time of the thread that ran it
};

struct RoughEnsembleResult {
  ShapeSpectra initial, worn;
  std::vector<RealisationSummary> realisations;
  std::vector<WearCycle> history;  // realisation 0
  nlohmann::json profiles;         // realisation 0's achieved profile statistics
  int wear_cycles = 0;
  int steady = 0;  // realisations that reached a steady shape
  int threads = 0;
  double wall_s = 0;      // elapsed
  double run_wall_s = 0;  // sum of the simulations' wall times
  double cpu_s = 0;       // sum of the realisations' thread CPU times
  long impacts = 0;
  long runs = 0;  // simulations of duration_s
};

// Throws roughvib::RunFailed naming the realisation and cycle if a run ends in a regime other
// than bouncing, and roughvib::Error for a scene that is not rough.
RoughEnsembleResult RunRoughEnsemble(const sim::Scene& scene, const RoughEnsembleOptions& options);

// Summary (the `ensemble --json` contract: initial/worn with xdot_peak_Hz, xdot_peak_m_s,
// phidot_peak_Hz, phidot_peak_rad_s; wall_s, realisations, wear_cycles; beside them
// xdot_peak_sigma_Hz and phidot_peak_sigma_Hz, the bootstrap standard errors); `full` adds the
// spectra per bin and the wear history.
nlohmann::json ToJson(const RoughEnsembleResult& r, bool full);

}  // namespace roughvib::study
