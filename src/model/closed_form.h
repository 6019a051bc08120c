// Closed-form steady states of the paper: single-contact bouncing (Section 2, Eqs. (1)-(8)), the
// compression impulse of a rocking slider (Eqs. (15)-(16)), bouncing with rocking (Section 3,
// Eqs. (21)-(28)) and the measured-frequency reading (Eqs. (38), (40)). SI units throughout.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "model/laws.h"
#include "model/parameters.h"

namespace roughvib::config {
template <typename E>
class EnumNames;  // common/binding.h
}
namespace roughvib::output {
template <typename T>
class Description;  // common/output.h
}

namespace roughvib::model {

// Eqs. (1), (3)-(8) (v_v, K_eps, post-impact and launch velocity, impulse, height, frequency)
// and Eq. (23) (K_lr) are in model/laws.h, shared with the fits.

// ---- Section 3: two contacts, bouncing with rocking ----

// Slider velocities at the start of an impact at the left contact (Fig. 2).
struct ImpactStart {
  double phi_rad = 0;       // phi_S = phi_C (Poisson: positions frozen during the impact)
  double xdot_m_s = 0;      // xdot_S
  double phidot_rad_s = 0;  // phidot_S
};
// Eq. (16): relative normal velocity g_nS = -v_v cos(phi) + xdot cos(phi) - r phidot [m/s]
// at the left contact, offset r [m] from the centre of mass.
double RelativeNormalVelocity(const ImpactStart& s, double r_m, double v_v_m_s);
// Eq. (15): normal compression impulse I_nC = -J m g_nS / (m r^2 + J cos^2 phi) [N s]; mass m
// [kg], inertia J [kg m^2].
double CompressionImpulse(const ImpactStart& s, double mass_kg, double inertia_kg_m2, double r_m,
                          double v_v_m_s);

// Eq. (21) solved for phi_E without the small-angle approximation.
// Dividing Eq. (21) by m^2 w^4 F (1 - eps)^2 gives, with c = cos(phi), a = (1 + k_l^2)/12 and the
// dimensionless launch height Lambda = m xdot_E^2 / (F w) (= 2 h / w, xdot_E from Eq. (4)),
//     g(phi) = phi (k_r^2 + a c^2)^2 - a k_r Lambda c^3 = 0,    0 <= phi < pi/2.
// g(0) = -a k_r Lambda < 0 and g(pi/2) = (pi/2) k_r^4 > 0, so a root exists whenever k_r > 0 and
// Lambda is finite. g can have three roots when 36 k_r^2 < 1 + k_l^2 (the right side is then not
// monotone in phi). The physical root is the smallest one: it is the branch that starts at
// phi = 0 as Lambda -> 0 and agrees with Eq. (22) to first order; the larger roots exist only
// at large rocking angles beyond a fold of that branch. All roots are reported.
struct RockingAngleSolution {
  std::optional<double> phi_E_rad;  // the physical (smallest) root; empty when none exists
  std::vector<double> roots_rad;    // every root found on [0, pi/2)
  std::string note;                 // why there is no root, or a remark on multiple roots
};
RockingAngleSolution SolveRockingAngle(const SliderParameters& p);

// ---- Everything at once ----

enum class Regime {
  kSteadyBouncing,    // a finite steady orbit exists (Eqs. (4)-(8) and (21)-(28) all finite)
  kLargeRocking,      // one-contact bouncing exists, but Eq. (21)'s orbit needs phi_E > pi/4:
                      // the small-angle Eqs. (22)-(28) are meaningless there and are left empty
  kNoSteadyBouncing,  // eps -> 1 or overflowing inputs: no finite steady orbit
};
// "steady-bouncing" | "large-rocking" | "no-steady-bouncing": the one names table.
const config::EnumNames<Regime>& RegimeNames();
const char* RegimeName(Regime r);

// Exact rocking angle beyond which the small-angle Section 3 results are withheld [rad].
inline constexpr double kLargeRockingAngle_rad = 0.7853981633974483;  // pi/4

// Every closed-form quantity for one parameter set. Quantities that do not exist in the regime
// are empty optionals, never inf or NaN.
struct ClosedFormResult {
  SliderParameters inputs;
  Regime regime = Regime::kSteadyBouncing;
  std::string regime_reason;          // empty for steady bouncing
  std::vector<std::string> warnings;  // e.g. rocking angle too large for Eqs. (22)-(28)

  double v_v_m_s = 0;  // Eq. (1)
  double K_eps = 0;    // Eq. (5)
  double K_lr = 0;     // Eq. (23)
  // Section 2, single contact
  std::optional<double> xdot_E_m_s;       // Eq. (4)
  std::optional<double> impulse_N_s;      // Eq. (6)
  std::optional<double> bounce_height_m;  // Eq. (7)
  std::optional<double> f_b_Hz;           // Eq. (8) = Eq. (27)
  // Section 3, two contacts
  std::optional<double> phi_E_rad;              // Eq. (21), exact
  std::vector<double> phi_E_roots_rad;          // every root of Eq. (21)
  std::optional<double> phi_E_small_angle_rad;  // Eq. (22)
  std::optional<double> xdot_E_rocking_m_s;     // Eq. (24)
  std::optional<double> phidot_E_rad_s;         // Eq. (25)
  std::optional<double> f_c_Hz;                 // Eq. (26) = Eq. (28)
  std::optional<double> f_m_Hz;                 // Eq. (38) = Eq. (40)
  // Eqs. (17)-(20) kept exact (cos phi_E not set to 1), at the exact phi_E of Eq. (21):
  // xdot_E = (v_v / K_eps) J c^2 / (m r^2 + J c^2), phidot_E = -r m xdot_E / (J c),
  // f = F / (2 m xdot_E).
  std::optional<double> xdot_E_rocking_exact_m_s;
  std::optional<double> phidot_E_exact_rad_s;
  std::optional<double> f_c_exact_Hz;
  // Section 4.3's initial state on the symmetric orbit: x(0) = r sin(phi_E), phi(0) = phi_E
  // (small-angle Eq. (22), as the paper uses), xdot(0) = Eq. (24), phidot(0) = Eq. (25).
  std::optional<double> x0_m;
};

// Validates p (throws ParameterError) and evaluates every closed form.
ClosedFormResult SolveClosedForm(const SliderParameters& p);

// Every field of a result, described once (common/output.h): key, SI unit, the equation it
// evaluates. It writes `roughvib predict --json` (output::kSummary) and is what a binding walks.
const output::Description<SliderParameters>& SliderParameterFields();
const output::Description<ClosedFormResult>& ClosedFormFields();

// JSON object with the keys of the `roughvib predict --json` contract (README): v_v_m_s, K_eps,
// K_lr, xdot_E_m_s, bounce_height_m, f_b_Hz, phi_E_rad, phi_E_small_angle_rad,
// xdot_E_rocking_m_s, phidot_E_rad_s, f_c_Hz, f_m_Hz, plus inputs, regime and warnings. Missing
// quantities are null. ClosedFormFields().Write(r, output::kSummary).
nlohmann::json ToJson(const ClosedFormResult& r);

}  // namespace roughvib::model
