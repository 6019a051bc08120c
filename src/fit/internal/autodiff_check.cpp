#include "fit/internal/autodiff_check.h"

#include <ceres/jet.h>

namespace roughvib::fit::internal {

double JetFrequencyDerivativeXi(ModelKind model, double load_N, double speed_m_s, double mass_kg,
                                double kl, double kr, double eps, double xi_rad) {
  using J = ceres::Jet<double, 1>;
  const J f = Frequency<J>(model, J(load_N), J(speed_m_s), mass_kg, kl, J(kr), J(eps), J(xi_rad, 0),
                           J(1.0));
  return f.v[0];
}

}  // namespace roughvib::fit::internal
