// Amplitude spectra of simulated velocities, averaged over realisations (paper Figs. 6 and 11):
// the two-contact sawtooth runs are chaotic (physics notes), so spectra are compared averaged
// over sawtooth phases, never as single trajectories.
#pragma once
#include <optional>
#include <vector>

#include "signal/average.h"
#include "sim/scene.h"

namespace roughvib::study {

struct SimulatedSpectraOptions {
  int phases = 8;             // runs at sawtooth phases k lambda / phases (ideal surface: 1 run)
  double band_lo_Hz = 1000;   // the peaks are searched in [band_lo_Hz, band_hi_Hz]: below,
  double band_hi_Hz = 50000;  // the run's finite length; above, nothing in Figs. 6 and 11
  // The maxima are read on the mean spectrum smoothed by a moving average of this width: the
  // chaotic runs have broad humps (the paper's peaks, read by eye) with narrow lines on top
  // (e.g. the bouncing line in |Phidot| under friction), and an unsmoothed maximum would pick a
  // line over the hump. 0 = no smoothing.
  double smooth_Hz = 1500;
};

struct SpectrumMaximum {
  double frequency_Hz = 0;
  double amplitude = 0;  // of the mean spectrum: m/s for |Xdot|, rad/s for |Phidot|
};

struct SimulatedSpectra {
  signal::SpectrumAverageResult xdot, phidot;             // mean and spread per bin over the runs
  std::optional<SpectrumMaximum> xdot_peak, phidot_peak;  // maximum of the mean in the band
  int runs = 0;
  long impacts = 0;
  double wall_s = 0;
};

// Simulates `scene` (its duration and output rate) at each phase and averages the Hann-windowed
// amplitude spectra of xdot and phidot (the slider only; a point body leaves phidot empty).
// Throws roughvib::Error if a run ends in a regime other than bouncing (naming it).
SimulatedSpectra SimulateSpectra(const sim::Scene& scene,
                                 const SimulatedSpectraOptions& options = {});

// `a.mean` smoothed by the moving average of width smooth_Hz (as above): the mean over bins
// [k - half, k + half], half = floor(smooth_Hz / (2 df)), the window shrinking at the spectrum's
// ends (below 2 df: one bin). The maxima below and the ensembles' peak widths are read on it.
// Fewer than two bins: a.mean.
std::vector<double> SmoothedMean(const signal::SpectrumAverageResult& a, double smooth_Hz);

// The maximum of `a.mean` in [lo, hi] after the moving average of width smooth_Hz (as above).
std::optional<SpectrumMaximum> MaximumInBand(const signal::SpectrumAverageResult& a, double lo_Hz,
                                             double hi_Hz, double smooth_Hz);

// The largest local peak of the smoothed `a.mean` (a bin above both neighbours, not the band's
// edge) in [lo, hi]: the paper's Sections 4.3-4.4 read the |Phidot| peak as the rocking hump
// below the |Xdot| peak (e.g. 6.9 kHz under 10.3 kHz in Fig. 11), which is not the spectrum's
// global maximum when a higher hump is larger. None when the smoothed mean has no local peak
// there (a plateau or a monotone flank).
std::optional<SpectrumMaximum> LargestLocalPeakInBand(const signal::SpectrumAverageResult& a,
                                                      double lo_Hz, double hi_Hz, double smooth_Hz);

}  // namespace roughvib::study
