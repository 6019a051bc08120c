// Internal: the derivative Ceres' automatic differentiation sees, for tests (Ceres itself is a
// private dependency of roughvib_fit).
#pragma once
#include "fit/frequency_model.h"

namespace roughvib::fit::internal {

// d f / d xi [Hz/rad] of Frequency() evaluated with ceres::Jet.
double JetFrequencyDerivativeXi(ModelKind model, double load_N, double speed_m_s, double mass_kg,
                                double kl, double kr, double eps, double xi_rad);

}  // namespace roughvib::fit::internal
