// Spectral windows: definitions (periodic, as scipy.signal.get_window(name, n) with sym=False),
// and the numbers that scale a windowed spectrum: coherent gain and equivalent noise bandwidth.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "common/config_fwd.h"

namespace roughvib::signal {

// Cosine-sum windows w[n] = sum_k (-1)^k a_k cos(2 pi k n / N), n = 0..N-1 (periodic). The
// coefficients are scipy's (scipy.signal.windows, v1.10):
//   kHann            a = {0.5, 0.5}
//   kHamming         a = {0.54, 0.46}
//   kBlackmanHarris  a = {0.35875, 0.48829, 0.14128, 0.01168}         (4-term, -92 dB sidelobes)
//   kFlatTop         a = {0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368}
//                    (amplitude error < 0.01 dB anywhere between bins: the window for amplitudes)
enum class WindowType { kRectangular, kHann, kHamming, kBlackmanHarris, kFlatTop };

// "rectangular" (or "boxcar"), "hann", "hamming", "blackmanharris" (or "blackman-harris"),
// "flattop" (or "flat-top"); case-insensitive. Throws roughvib::Error naming the value and the
// accepted names.
WindowType ParseWindow(std::string_view name);
std::string WindowName(WindowType type);
// The canonical names (what config files accept and outputs write).
const config::EnumNames<WindowType>& WindowTypeNames();

enum class WindowSymmetry {
  kPeriodic,   // DFT-even: the N+1-point symmetric window without its last sample (spectral use)
  kSymmetric,  // w[n] = w[N-1-n] (filter design); not used by the spectra here
};

// The n samples of the window. Throws roughvib::Error if n == 0.
std::vector<double> MakeWindow(WindowType type, std::size_t n,
                               WindowSymmetry symmetry = WindowSymmetry::kPeriodic);

// Numbers of one window of length n (periodic unless stated).
struct WindowProperties {
  WindowType type = WindowType::kHann;
  std::size_t length = 0;
  double sum = 0.0;                // S1 = sum w[n]
  double sum_squares = 0.0;        // S2 = sum w[n]^2
  double coherent_gain = 0.0;      // S1 / N: amplitude of a bin-centred sinusoid is |X_k| * 2 / S1
  double enbw_bins = 0.0;          // N S2 / S1^2 (Hann 1.5, rectangular 1, flat-top 3.77)
  double mainlobe_3dB_bins = 0.0;  // -3 dB full width of |W(f)| in bins (Hann 1.44)
  // Variance of the frequency estimate that maximises |DTFT(w x)| relative to the Cramer-Rao
  // bound of a sinusoid in white noise: eta = sum(w^2 t^2) sum(t^2) / sum(w t^2)^2 with t the
  // time from the window centre (derivation in spectral_peaks.cpp). 1 for rectangular, 2.34 for
  // Hann, 1.64 Hamming, 4.66 Blackman-Harris, ~1e4 flat-top (its flat top has no curvature).
  double frequency_variance_factor = 0.0;
};
// Without the samples: sums in closed form (periodic cosine sums are orthogonal, so
// S1 = N a0 and S2 = N (a0^2 + sum_k a_k^2 / 2) exactly for N > 2 (K - 1)); the variance factor
// from a window of min(n, 65536) samples (it converges like 1/N^2).
WindowProperties ComputeWindowProperties(WindowType type, std::size_t n);
// The cosine-sum coefficients a_k listed above.
std::vector<double> WindowCoefficients(WindowType type);
// w[b..e) of the periodic window of length n, written to out[0..e-b) (for fused loops that
// never hold the whole window). Up to n = kExactWindowMax MakeWindow's samples to the last bit
// (scipy's); beyond it, cos(2 pi i / n) from a phasor rotation re-seeded exactly every 32 samples
// and cos(k x) by the Chebyshev recurrence: error < 1e-14, one sincos per 32 samples instead of
// K - 1 cos per sample.
// Precondition: b <= e <= n.
inline constexpr std::size_t kExactWindowMax = 65536;
void WindowSamples(WindowType type, std::size_t n, std::size_t b, std::size_t e, double* out);
WindowProperties ComputeWindowProperties(WindowType type, const std::vector<double>& w);

}  // namespace roughvib::signal
