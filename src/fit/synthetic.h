// Synthetic series from the model with known parameters and noise: the shipped examples
// (examples/series/) and the validation tests. Reproducible: std::mt19937_64 seeded with `seed`
// and std::normal_distribution (libstdc++'s, fixed on Debian 12).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "fit/frequency_model.h"
#include "fit/series.h"

namespace roughvib::fit {

struct SyntheticOptions {
  ModelKind model = ModelKind::kEq40;
  // True parameters (user units).
  double eps = 0.1, xi_deg = 2.0, scale = 1.0;
  Slider slider;  // mass_kg, kl, kr required
  // Operating points: every load at every speed.
  std::vector<double> loads_N, speeds_m_s;
  double frequency_sigma_Hz = 1.0;  // Gaussian noise added to the model frequency, > 0
  double relative_sigma = 0.0;      // plus this fraction of the frequency (combined in quadrature)
  double load_sigma_N = 0.0;        // > 0: observed load = true + noise, sigma stated per point
  double speed_sigma_m_s = 0.0;     // > 0: likewise for the speed
  std::uint64_t seed = 1;
  std::string name = "synthetic";
  std::string surface;

  void Validate() const;  // throws roughvib::Error naming the field
};

// The true operating points, model frequencies plus noise, and a comment stating the truth and
// the noise, so the file says it is synthetic.
Series MakeSyntheticSeries(const SyntheticOptions& o);

}  // namespace roughvib::fit
