// The closed-form frequencies the fits use, templated on the scalar type so that Ceres can
// differentiate them automatically (ceres::Jet). They are written in exactly the operation order of
// model::SolveClosedForm (tests/fit/frequency_model_test.cpp checks agreement to ~1e-14 relative).
//   Eq. (8)  f_b = F / (2 m xdot_E),  xdot_E = v_s tan(xi) / K_eps   (one contact)
//   Eq. (28) f_c = f_b K_lr                                              (bouncing with rocking)
//   Eq. (40) f_m = f_c / 2                                               (as measured, Sec. 6)
// eps and xi enter only through kappa = tan(xi) / K_eps = xdot_E / v_s, so every model is
//   f = scale * K_lr^a * F / (c m v_s kappa),  (a, c) = (0, 2), (1, 2), (1, 4) for Eqs. (8), (28),
//   (40).
#pragma once
#include <cmath>
#include <string>
#include <string_view>

#include "model/laws.h"

namespace roughvib::fit {

enum class ModelKind { kEq8, kEq28, kEq40 };

// "eq8" | "eq28" | "eq40"
const char* ModelName(ModelKind m);
// Throws roughvib::Error listing the known names.
ModelKind ParseModelName(std::string_view name);
// The paper's equation the model is: "Eq. (8)" | "Eq. (28)" | "Eq. (40)".
const char* ModelEquation(ModelKind m);

// kappa = tan(xi) / K_eps (xi in rad).
template <typename T>
T KappaT(const T& eps, const T& xi_rad) {
  using std::tan;
  return tan(xi_rad) / model::KEps(eps);
}

// The model's frequency from the one-contact bounce frequency f_b [Hz]: itself (Eq. (8)), times
// K_lr (Eq. (28)), then over two (Eq. (40)). The one place the three models differ.
template <typename T>
T ModelFromBounce(ModelKind model, const T& f_b_Hz, const T& K_lr) {
  T f = f_b_Hz;
  if (model != ModelKind::kEq8) f = model::RockingFrequency(f, K_lr);  // Eq. (28)
  if (model == ModelKind::kEq40) f = model::MeasuredFrequency(f);      // Eq. (40)
  return f;
}

// Model frequency [Hz] at the launch velocity xdot_E [m/s]: Eq. (8) through ModelFromBounce,
// times the dimensionless frequency scale (1 = the paper's model).
template <typename T>
T FrequencyFromLaunch(ModelKind model, const T& load_N, const T& xdot_E_m_s, double mass_kg,
                      double kl, const T& kr, const T& scale) {
  const T f_b = model::BounceFrequency(load_N, mass_kg, xdot_E_m_s);  // Eq. (8)
  return scale * ModelFromBounce(model, f_b, model::KLr(kl, kr));
}

// Model frequency [Hz] from load F [N], speed v_s [m/s], mass m [kg], k_l, k_r, the launch-velocity
// ratio kappa = xdot_E / v_s and a dimensionless frequency scale (1 = the paper's model).
template <typename T>
T FrequencyFromKappa(ModelKind model, const T& load_N, const T& speed_m_s, double mass_kg,
                     double kl, const T& kr, const T& kappa, const T& scale) {
  return FrequencyFromLaunch(model, load_N, T(speed_m_s * kappa), mass_kg, kl, kr,
                             scale);  // Eq. (4)
}

// The same with eps and xi [rad]: xdot_E = v_v / K_eps, v_v = v_s tan(xi), as in SolveClosedForm.
template <typename T>
T Frequency(ModelKind model, const T& load_N, const T& speed_m_s, double mass_kg, double kl,
            const T& kr, const T& eps, const T& xi_rad, const T& scale) {
  const T xdot_E = model::SteadyLaunchVelocity(model::VerticalVelocity(speed_m_s, xi_rad),
                                               eps);  // Eqs. (1), (4)
  return FrequencyFromLaunch(model, load_N, xdot_E, mass_kg, kl, kr, scale);
}

// f m v_s / F = scale K_lr^a / (c kappa): the one number a frequency series pins (physics notes).
// Returns K_lr^a / c for the model, i.e. f m v_s kappa / (F scale): the model at f_b = 1/2
// (F = m = xdot_E = 1 in Eq. (8)).
inline double PinnedFactor(ModelKind m, double K_lr) { return ModelFromBounce(m, 0.5, K_lr); }

}  // namespace roughvib::fit
