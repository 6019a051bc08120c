// Rejection of spectral-leakage "peaks": the sidelobes of a strong peak are local maxima of the
// windowed spectrum and would be reported as peaks whenever the noise floor lies below them.
#pragma once
#include <cstddef>
#include <vector>

#include "signal/window.h"

namespace roughvib::signal::internal {

// Sidelobe envelope of the window: max |W(u)| / |W(0)| over u in [d - 0.5, d + 0.5] window bins
// (0 <= d; beyond the table, 256 bins, the last value).
double LeakageEnvelope(WindowType window, double d_bins);

// For peaks at fractional bin positions `pos` (in spectrum bins; `bins_per_window_bin` =
// nfft / N for zero-padded spectra) with amplitudes `amp`: true for each peak that a larger
// one's leakage explains, i.e. amp <= margin * larger_amp * envelope(distance).
std::vector<char> LeakageMask(const std::vector<double>& pos, const std::vector<double>& amp,
                              WindowType window, double bins_per_window_bin,
                              double margin_dB = 6.0);

}  // namespace roughvib::signal::internal
