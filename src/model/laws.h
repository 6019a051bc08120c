// The paper's algebraic laws, one copy of each, templated on the scalar type so that the closed
// forms (double, model/closed_form.cpp) and the fits (ceres::Jet, automatic derivatives,
// fit/frequency_model.h) evaluate the same expression in the same operation order. SI units;
// angles in rad. Header-only: it needs nothing but <cmath>.
#pragma once
#include <cmath>

namespace roughvib::model {

// Eq. (1): vertical velocity v_v = v_s tan(xi) [m/s] the sawtooth imposes at the contact.
template <typename T>
T VerticalVelocity(const T& speed_m_s, const T& xi_rad) {
  using std::tan;
  return speed_m_s * tan(xi_rad);
}

// Eq. (5): K_eps = (1 - eps) / (1 + eps), from 1 (plastic) to 0 (elastic).
template <typename T>
T KEps(const T& eps) {
  return (1.0 - eps) / (1.0 + eps);
}

// Eq. (3): post-impact velocity [m/s] from the pre-impact velocity xdot_S [m/s] (negative =
// approaching) against a contact moving up at v_v [m/s].
template <typename T>
T PostImpactVelocity(const T& xdot_S_m_s, const T& v_v_m_s, const T& eps) {
  return -eps * xdot_S_m_s + v_v_m_s * (1.0 + eps);
}

// Eq. (4): steady launch velocity xdot_E = v_v / K_eps [m/s] (precondition eps < 1).
template <typename T>
T SteadyLaunchVelocity(const T& v_v_m_s, const T& eps) {
  return v_v_m_s / KEps(eps);
}

// Eq. (6): impulse per impact I = 2 m xdot_E [N s].
template <typename T>
T ImpactImpulse(double mass_kg, const T& xdot_E_m_s) {
  return 2.0 * xdot_E_m_s * mass_kg;
}

// Eq. (7): bounce height h = m xdot_E^2 / (2 F) [m].
template <typename T>
T BounceHeight(double mass_kg, const T& xdot_E_m_s, const T& load_N) {
  return mass_kg * xdot_E_m_s * xdot_E_m_s / (2.0 * load_N);
}

// Eq. (8): impact frequency f = 1 / T = F / (2 m xdot_E) [Hz] of a body launched at xdot_E [m/s]
// under the load F [N] (flight time T = 2 m xdot_E / F). With xdot_E from Eq. (4) this is the
// paper's f_b = F K_eps / (2 m v_v); with the rocking launch velocity of Eq. (24) (or its exact
// counterpart) it is f_c.
template <typename T>
T BounceFrequency(const T& load_N, double mass_kg, const T& xdot_E_m_s) {
  return load_N / (2.0 * mass_kg * xdot_E_m_s);
}

// Eq. (23), inverted: K_lr = (1 + k_l^2 + 12 k_r^2) / (1 + k_l^2), from 1 (k_r = 0) to 4.
template <typename T>
T KLr(double kl, const T& kr) {
  return (1.0 + kl * kl + 12.0 * kr * kr) / (1.0 + kl * kl);
}

// Eq. (28): bouncing-with-rocking frequency f_c = K_lr f_b [Hz].
template <typename T>
T RockingFrequency(const T& f_b_Hz, const T& K_lr) {
  return f_b_Hz * K_lr;
}

// Eqs. (38), (40): the frequency the experiment of Section 6 compares with, f_m = f_c / 2 [Hz].
template <typename T>
T MeasuredFrequency(const T& f_c_Hz) {
  return f_c_Hz / 2.0;
}

}  // namespace roughvib::model
