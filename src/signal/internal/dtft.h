// Sums of one DTFT bin at an arbitrary frequency: the inner loop of every refinement in the
// spectral module (windowed-DTFT Newton, RELAX amplitudes, segment phases).
#pragma once
#include <complex>
#include <span>

namespace roughvib::signal::internal {

struct DtftSums {
  std::complex<double> y0, y1, y2;  // sum v e^{-j w t}, sum t v e^{..}, sum t^2 v e^{..}
};

// Sums over k of v_k t_k^p e^{-j omega t_k}, t_k = k - c, v_k = x_k w_k (w_k = 1 for an empty
// w; else w.size() == x.size()), for p = 0 and, when `derivatives`, p = 1, 2 (else y1 = y2 = 0).
// Four interleaved phasors, each advanced by a rotation of 4 omega and re-seeded exactly every
// 1024 samples (drift < 1e-13): four independent chains, not one serial complex product per
// sample (measured: the refinement stage of a 2 s, 400 kHz simulated run 0.107 s -> 0.088 s).
DtftSums Sums(std::span<const double> x, std::span<const double> w, double omega, double c,
              bool derivatives);

}  // namespace roughvib::signal::internal
