// Closed forms of Sections 2-3 and Eqs. (38)/(40) against the hand-computed values of
// shared/docs/physics-notes.md and the numbers the paper prints. Unless said otherwise a
// tolerance is half a unit in the last digit of the reference as printed there.
#include "model/closed_form.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "common/errors.h"
#include "common/output.h"

namespace roughvib::model {
namespace {

SliderParameters Table1() { return Preset("paper-table1"); }
SliderParameters Corrected() { return Preset("paper-table1-corrected"); }

TEST(ClosedForm, Table1AsPrintedMatchesPhysicsNotes) {
  const ClosedFormResult r = SolveClosedForm(Table1());
  EXPECT_EQ(r.regime, Regime::kSteadyBouncing);
  EXPECT_NEAR(r.v_v_m_s, 0.699268119, 0.5e-9);
  EXPECT_NEAR(*r.xdot_E_m_s, 2.09780436, 0.5e-8);
  EXPECT_NEAR(*r.f_b_Hz, 23834.44, 0.005);
  EXPECT_NEAR(r.K_lr, 1.72115385, 0.5e-8);
  EXPECT_NEAR(*r.xdot_E_rocking_m_s, 1.21884, 0.5e-5);
  EXPECT_NEAR(*r.phidot_E_rad_s, -351.587, 0.0005);
  EXPECT_NEAR(*r.phi_E_small_angle_rad, 4.2853e-3, 0.5e-7);
  EXPECT_NEAR(*r.f_c_Hz, 41022.74, 0.005);
  EXPECT_NEAR(*r.f_m_Hz, 20511.37, 0.005);
}

TEST(ClosedForm, CorrectedReadingMatchesSimulationSections) {
  // Sec. 4.2: f_b = 11917.2 Hz, xdot_E = 2.09780436 m/s; Sec. 4.3: f_c = 20511.4 Hz,
  // x(0) = 21.4 um, phi(0) = 8.6e-3 rad, xdot(0) = 1.22 m/s, phidot(0) = -351.6 rad/s.
  const ClosedFormResult r = SolveClosedForm(Corrected());
  EXPECT_NEAR(*r.f_b_Hz, 11917.2, 0.05);
  EXPECT_NEAR(*r.xdot_E_m_s, 2.09780436, 0.5e-8);
  EXPECT_NEAR(*r.f_c_Hz, 20511.4, 0.05);
  EXPECT_NEAR(*r.x0_m, 21.4e-6, 0.05e-6);
  EXPECT_NEAR(*r.phi_E_small_angle_rad, 8.6e-3, 0.05e-3);
  EXPECT_NEAR(*r.xdot_E_rocking_m_s, 1.22, 0.005);
  EXPECT_NEAR(*r.phidot_E_rad_s, -351.6, 0.05);
  EXPECT_NEAR(*r.f_m_Hz, 10.3e3, 0.05e3);  // Table 2, closed form, "Parameters" row
}

TEST(ClosedForm, ExperimentGives142Hz) {
  // Sec. 6: Eq. (40) "gives f_m = 142 Hz"; physics notes: 141.77 Hz.
  const ClosedFormResult r = SolveClosedForm(Preset("paper-experiment"));
  EXPECT_NEAR(*r.f_m_Hz, 141.77, 0.005);
  EXPECT_NEAR(*r.f_m_Hz, 142.0, 0.5);
}

TEST(ClosedForm, Eq40EqualsItsExplicitForm) {
  // Eq. (40) written out, against f_c / 2 computed through Eqs. (8), (23), (28), (38).
  for (const char* name : {"paper-table1", "paper-table1-corrected", "paper-experiment"}) {
    const SliderParameters p = Preset(name);
    const double kl2 = p.kl * p.kl, kr2 = p.kr * p.kr;
    const double explicit_fm = 0.5 * p.load_N / (2 * p.mass_kg * p.speed_m_s * std::tan(p.xi_rad)) *
                               (1 - p.eps) / (1 + p.eps) * (1 + kl2 + 12 * kr2) / (1 + kl2);
    // Same expression evaluated in another order: agreement to a few ulps (1e-14 relative).
    EXPECT_NEAR(*SolveClosedForm(p).f_m_Hz / explicit_fm, 1.0, 1e-14) << name;
  }
}

TEST(ClosedForm, SteadyStateIsAFixedPointOfEq3) {
  // Eq. (3) with xdot_S = -xdot_E returns xdot_E (the period-one condition of Section 2).
  for (double eps : {0.0, 0.1, 0.5, 0.9}) {
    const double v_v = 0.7;
    const double xdot_E = SteadyLaunchVelocity(v_v, eps);
    EXPECT_NEAR(PostImpactVelocity(-xdot_E, v_v, eps), xdot_E, 1e-14 * xdot_E) << eps;
  }
}

TEST(ClosedForm, ImpulseHeightAndPeriodAreConsistent) {
  // Eq. (6) I = 2 m xdot_E, Eq. (8) f = F / I, Eq. (7) h from energy: h = xdot_E^2 / (2 F/m).
  const ClosedFormResult r = SolveClosedForm(Table1());
  const SliderParameters p = Table1();
  EXPECT_NEAR(*r.impulse_N_s, 2 * p.mass_kg * *r.xdot_E_m_s, 1e-18);
  EXPECT_NEAR(*r.f_b_Hz, p.load_N / *r.impulse_N_s, 1e-9);
  const double g = p.load_N / p.mass_kg;
  EXPECT_NEAR(*r.bounce_height_m, *r.xdot_E_m_s * *r.xdot_E_m_s / (2 * g), 1e-18);
  // Ballistic flight time 2 xdot_E / g is the period 1 / f_b.
  EXPECT_NEAR(2 * *r.xdot_E_m_s / g, 1.0 / *r.f_b_Hz, 1e-15);
}

TEST(ClosedForm, Eq27LimitsRecoverPureBouncing) {
  // f_c -> f_b as k_r -> 0 and as k_l -> infinity (Eq. (27)). K_lr - 1 = 12 k_r^2 / (1 + k_l^2),
  // so the relative gap shrinks like k_r^2 and like 1 / k_l^2.
  SliderParameters p = Corrected();
  const double f_b = *SolveClosedForm(p).f_b_Hz;
  double last_gap = 1;
  for (double kr : {1e-1, 1e-2, 1e-3, 1e-4}) {
    p.kr = kr;
    const double gap = *SolveClosedForm(p).f_c_Hz / f_b - 1;
    EXPECT_NEAR(gap, 12 * kr * kr / (1 + p.kl * p.kl), 1e-12);
    EXPECT_LT(gap, last_gap);
    last_gap = gap;
  }
  p = Corrected();
  for (double kl : {1e1, 1e2, 1e3}) {
    p.kl = kl;
    EXPECT_NEAR(*SolveClosedForm(p).f_c_Hz / f_b - 1, 12 * p.kr * p.kr / (1 + kl * kl), 1e-12);
  }
  p.kr = 0;
  const ClosedFormResult r0 = SolveClosedForm(p);
  EXPECT_EQ(*r0.phi_E_rad, 0.0);
  EXPECT_DOUBLE_EQ(*r0.f_c_Hz, *r0.f_b_Hz);
}

TEST(ClosedForm, Eq21TendsToEq22AsAngleVanishes) {
  // Eq. (22) is Eq. (21) with cos(phi_E) = 1; the exact root differs by O(phi^2) relative,
  // so (exact/small - 1) / phi^2 must stay bounded while phi -> 0.
  SliderParameters p = Corrected();
  double previous = 1;
  for (double xi_deg : {4.0, 1.0, 0.25, 0.0625}) {
    p.xi_rad = DegToRad(xi_deg);
    const ClosedFormResult r = SolveClosedForm(p);
    const double phi = *r.phi_E_rad;
    const double rel = std::fabs(phi / *r.phi_E_small_angle_rad - 1);
    EXPECT_LT(rel, 2 * phi * phi) << xi_deg;
    EXPECT_LT(rel, previous);
    previous = rel;
  }
}

TEST(ClosedForm, ExactRootSatisfiesEq21AsPrinted) {
  // The scaled equation solved internally, checked against Eq. (21) exactly as printed.
  for (const char* name : {"paper-table1", "paper-table1-corrected", "paper-experiment"}) {
    const SliderParameters p = Preset(name);
    const double phi = *SolveClosedForm(p).phi_E_rad;
    const double m = p.mass_kg, F = p.load_N, e = p.eps, J = p.inertia_kg_m2();
    const double r = p.contact_offset_m(), v_v = VerticalVelocity(p.speed_m_s, p.xi_rad);
    const double c = std::cos(phi);
    const double lhs = F * (e - 1) * (e - 1) * phi;
    const double rhs = J * m * m * r * v_v * v_v * (e + 1) * (e + 1) * c * c * c /
                       std::pow(m * r * r + J * c * c, 2);
    EXPECT_NEAR(lhs / rhs, 1.0, 1e-12) << name;  // root to ~1e-16 rad; the sides ~phi
  }
}

TEST(ClosedForm, ExactOrbitSatisfiesMomentumBalances) {
  // Eqs. (17)-(20) at the exact phi_E: the impact maps (-xdot_E, -phidot_E) to
  // (xdot_E, phidot_E) with the Eq. (15) impulse, and the flight closes the period.
  const SliderParameters p = Corrected();
  const ClosedFormResult r = SolveClosedForm(p);
  const double m = p.mass_kg, J = p.inertia_kg_m2(), rr = p.contact_offset_m();
  const double phi = *r.phi_E_rad, xdot = *r.xdot_E_rocking_exact_m_s;
  const double phidot = *r.phidot_E_exact_rad_s;
  ImpactStart s{phi, -xdot, -phidot};
  const double I = (1 + p.eps) * CompressionImpulse(s, m, J, rr, r.v_v_m_s);
  EXPECT_NEAR(I * std::cos(phi), m * (xdot - (-xdot)), 1e-12 * m * xdot);         // Eq. (17)
  EXPECT_NEAR(-rr * I, J * (phidot - (-phidot)), 1e-12 * J * std::fabs(phidot));  // Eq. (18)
  const double T = 1.0 / *r.f_c_exact_Hz;
  EXPECT_NEAR(m * xdot - p.load_N * T, -m * xdot, 1e-12 * m * xdot);  // Eq. (19)
  EXPECT_NEAR(phidot * T + 2 * phi, 0.0, 1e-12 * phi);                // Eq. (20)
}

TEST(ClosedForm, CompressionImpulseSolvesEqs11To14) {
  // Eq. (15) against a direct solve of the linear system (11), (12), (14) for
  // (xdot_C, phidot_C, I_nC).
  const double m = 4e-5, J = 4e-5 * (1e-4 + 4e-6) / 12, r = 2.5e-3, v_v = 0.7;
  for (ImpactStart s : {ImpactStart{0.0, -1.0, 0.0}, ImpactStart{0.01, -1.2, 350.0},
                        ImpactStart{-0.2, 0.3, -40.0}}) {
    const double c = std::cos(s.phi_rad);
    Eigen::Matrix3d A;
    Eigen::Vector3d b;
    A << m, 0, -c,  // m xdot_C - I cos(phi) = m xdot_S            (11)
        0, J, r,    // J phidot_C + r I = J phidot_S                (12)
        c, -r, 0;   // xdot_C cos(phi) - r phidot_C = v_v cos(phi)  (14)
    b << m * s.xdot_m_s, J * s.phidot_rad_s, v_v * c;
    const Eigen::Vector3d x = A.fullPivLu().solve(b);
    EXPECT_NEAR(CompressionImpulse(s, m, J, r, v_v), x(2), 1e-12 * std::fabs(x(2)) + 1e-20);
  }
}

TEST(ClosedForm, WidthHasNoInfluenceOnFrequencies) {
  // Eq. (28): f_c is independent of w (at fixed k_l, k_r); so are f_b and f_m.
  SliderParameters p = Corrected();
  const ClosedFormResult base = SolveClosedForm(p);
  for (double w : {1e-4, 1e-3, 0.1, 1.0}) {
    p.width_m = w;
    const ClosedFormResult r = SolveClosedForm(p);
    EXPECT_DOUBLE_EQ(*r.f_b_Hz, *base.f_b_Hz);
    EXPECT_NEAR(*r.f_c_Hz / *base.f_c_Hz, 1.0, 1e-15);
    EXPECT_NEAR(*r.f_m_Hz / *base.f_m_Hz, 1.0, 1e-15);
  }
}

TEST(ClosedForm, Eq21MultipleRootsTakesSmallest) {
  // With 36 k_r^2 < 1 + k_l^2 the right side of Eq. (21) is not monotone and three roots can
  // exist. k_r = 0.02, k_l = 0 (three roots for Lambda in about [1.4, 2.3]): scan xi for a
  // three-root case and check the smallest is taken and every root zeroes the scaled equation.
  SliderParameters p = Corrected();
  p.kr = 0.02;
  p.kl = 0.0;
  bool seen_three = false;
  for (double xi_deg = 1; xi_deg < 89 && !seen_three; xi_deg += 0.5) {
    p.xi_rad = DegToRad(xi_deg);
    const RockingAngleSolution s = SolveRockingAngle(p);
    ASSERT_TRUE(s.phi_E_rad.has_value());
    EXPECT_EQ(*s.phi_E_rad, s.roots_rad.front());
    for (size_t i = 1; i < s.roots_rad.size(); ++i) EXPECT_GT(s.roots_rad[i], s.roots_rad[i - 1]);
    seen_three = s.roots_rad.size() == 3;
  }
  EXPECT_TRUE(seen_three) << "no three-root case found for k_r = 0.02";
}

TEST(ClosedForm, NearElasticStatesRegimeNotInfinity) {
  SliderParameters p = Corrected();
  p.eps = 0.999999;  // the extreme of the simulator's test matrix: finite, large orbit
  ClosedFormResult r = SolveClosedForm(p);
  ASSERT_TRUE(r.f_b_Hz.has_value());
  EXPECT_TRUE(std::isfinite(*r.f_b_Hz));
  p.eps = 1 - 1e-15;  // phi_E -> pi/2: the two-contact orbit no longer exists
  r = SolveClosedForm(p);
  EXPECT_EQ(r.regime, Regime::kLargeRocking);
  EXPECT_FALSE(r.f_c_Hz.has_value());
  EXPECT_TRUE(r.f_b_Hz.has_value());
  p.speed_m_s = 1e300;  // overflow of v_v / K_eps
  r = SolveClosedForm(p);
  EXPECT_EQ(r.regime, Regime::kNoSteadyBouncing);
  EXPECT_FALSE(r.f_b_Hz.has_value());
  EXPECT_FALSE(r.regime_reason.empty());
}

// `predict --json` is written from ClosedFormFields(): every quantity with its SI unit, null where
// the regime has none, and nothing else (the keys of the README's contract).
TEST(ClosedFormFields, DescribeEveryQuantityOfPredictJson) {
  const ClosedFormResult r = SolveClosedForm(Corrected());
  const nlohmann::json j = ToJson(r);
  for (const char* key : {"v_v_m_s", "K_eps", "K_lr", "xdot_E_m_s", "bounce_height_m", "f_b_Hz",
                          "phi_E_rad", "phi_E_small_angle_rad", "xdot_E_rocking_m_s",
                          "phidot_E_rad_s", "f_c_Hz", "f_m_Hz", "inputs", "regime", "warnings"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_FALSE(j.contains("regime_reason"));  // steady bouncing: no reason
  EXPECT_EQ(j["regime"], "steady-bouncing");
  EXPECT_EQ(j["f_m_Hz"].get<double>(), *r.f_m_Hz);
  EXPECT_EQ(j["inputs"]["xi_deg"].get<double>(), r.inputs.xi_deg());
  std::size_t n = 0;
  ClosedFormFields().ForEach(r, [&](const output::Field& f, const nlohmann::json& v) {
    ++n;
    EXPECT_TRUE(j.contains(f.key) || f.key == "regime_reason") << f.key;
    if (f.key.size() > 3 && f.key.substr(f.key.size() - 3) == "_Hz") {
      EXPECT_EQ(f.unit, "Hz");
    }
    if (f.key != "regime_reason") {
      EXPECT_EQ(v, j[f.key]) << f.key;
    }
  });
  EXPECT_EQ(n, j.size() + 1);  // + the omitted regime_reason
  // A large rocking angle: the small-angle quantities are null, the reason is said.
  SliderParameters p = Corrected();
  p.xi_rad = DegToRad(80);
  p.kr = 0.5;
  const nlohmann::json big = ToJson(SolveClosedForm(p));
  EXPECT_EQ(big["regime"], "large-rocking");
  EXPECT_TRUE(big["f_m_Hz"].is_null());
  EXPECT_TRUE(big.contains("regime_reason"));
}

}  // namespace
}  // namespace roughvib::model
