#include "model/closed_form.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/binding.h"
#include "common/format.h"
#include "common/json_optional.h"
#include "common/output.h"
#include "common/root_finding.h"

namespace roughvib::model {

double RelativeNormalVelocity(const ImpactStart& s, double r_m, double v_v_m_s) {
  const double c = std::cos(s.phi_rad);
  return -v_v_m_s * c + s.xdot_m_s * c - r_m * s.phidot_rad_s;
}

double CompressionImpulse(const ImpactStart& s, double mass_kg, double inertia_kg_m2, double r_m,
                          double v_v_m_s) {
  const double c = std::cos(s.phi_rad);
  const double g_nS = RelativeNormalVelocity(s, r_m, v_v_m_s);
  return -inertia_kg_m2 * mass_kg * g_nS / (mass_kg * r_m * r_m + inertia_kg_m2 * c * c);
}

namespace {

// Launch height over width, Lambda = m xdot_E^2 / (F w), of the scaled Eq. (21).
double LaunchHeightRatio(const SliderParameters& p) {
  const double xdot_E = SteadyLaunchVelocity(VerticalVelocity(p.speed_m_s, p.xi_rad), p.eps);
  return p.mass_kg * xdot_E / p.load_N * xdot_E / p.width_m;  // ordered to delay overflow
}

std::optional<double> Finite(double v) {
  if (std::isfinite(v)) return v;
  return std::nullopt;
}

}  // namespace

RockingAngleSolution SolveRockingAngle(const SliderParameters& p) {
  RockingAngleSolution out;
  const double kr = p.kr;
  if (kr == 0) {  // no lever arm: pure bouncing, Eq. (21) has the single root phi = 0
    out.phi_E_rad = 0.0;
    out.roots_rad = {0.0};
    return out;
  }
  const double a = (1.0 + p.kl * p.kl) / 12.0;
  const double lambda = LaunchHeightRatio(p);
  if (!std::isfinite(lambda)) {
    out.note = "launch height m xdot_E^2/(F w) overflows: no steady rocking orbit";
    return out;
  }
  const double b = a * kr * lambda;
  auto g = [&](double phi) {
    const double c = std::cos(phi);
    const double s = kr * kr + a * c * c;
    return phi * s * s - b * c * c * c;
  };
  // Scan [0, pi/2] for sign changes, then refine each bracket. The grid is fine enough that two
  // roots closer than pi/2/4096 rad (a fold of the branch) may merge into one bracket; at a fold
  // the two roots coincide anyway.
  constexpr int kGrid = 4096;
  const double top = std::numbers::pi / 2;
  double x0 = 0, g0 = g(0);
  for (int i = 1; i <= kGrid; ++i) {
    const double x1 = top * i / kGrid;
    const double g1 = g(x1);
    if (g0 == 0) {
      out.roots_rad.push_back(x0);
    } else if ((g0 < 0) != (g1 < 0) && g1 != 0) {
      auto r = BrentRoot(g, x0, x1, g0, g1, 1e-300);
      out.roots_rad.push_back(r.root);
    }
    x0 = x1;
    g0 = g1;
  }
  if (out.roots_rad.empty()) {
    out.note = "Eq. (21) has no root on [0, pi/2)";
    return out;
  }
  out.phi_E_rad = out.roots_rad.front();
  if (out.roots_rad.size() > 1) {
    std::ostringstream s;
    s << "Eq. (21) has " << out.roots_rad.size()
      << " roots; the smallest (the small-angle branch) is taken";
    out.note = s.str();
  }
  return out;
}

const config::EnumNames<Regime>& RegimeNames() {
  static const config::EnumNames<Regime> names{{Regime::kSteadyBouncing, "steady-bouncing"},
                                               {Regime::kLargeRocking, "large-rocking"},
                                               {Regime::kNoSteadyBouncing, "no-steady-bouncing"}};
  return names;
}

const char* RegimeName(Regime r) { return RegimeNames().Name(r); }

ClosedFormResult SolveClosedForm(const SliderParameters& p) {
  p.Validate();
  ClosedFormResult r;
  r.inputs = p;
  const double m = p.mass_kg, F = p.load_N, w = p.width_m;
  r.v_v_m_s = VerticalVelocity(p.speed_m_s, p.xi_rad);  // Eq. (1)
  r.K_eps = KEps(p.eps);                                // Eq. (5)
  r.K_lr = KLr(p.kl, p.kr);                             // Eq. (23)

  auto no_steady = [&](const std::string& why) {
    if (r.regime == Regime::kSteadyBouncing) {
      r.regime = Regime::kNoSteadyBouncing;
      r.regime_reason = why;
    }
  };
  if (!std::isfinite(r.v_v_m_s)) no_steady("v_v = v_s tan(xi) overflows");

  // Section 2.
  r.xdot_E_m_s = Finite(r.v_v_m_s / r.K_eps);  // Eq. (4)
  if (!r.xdot_E_m_s) {
    no_steady("xdot_E = v_v / K_eps overflows (eps -> 1: K_eps = " + std::to_string(r.K_eps) + ")");
  } else {
    r.impulse_N_s = Finite(ImpactImpulse(m, *r.xdot_E_m_s));        // Eq. (6)
    r.bounce_height_m = Finite(BounceHeight(m, *r.xdot_E_m_s, F));  // Eq. (7)
    const double f_b = BounceFrequency(F, m, *r.xdot_E_m_s);        // Eq. (8)
    if (std::isfinite(f_b) && f_b > 0) {
      r.f_b_Hz = f_b;
    } else {
      no_steady("bounce period 2 m xdot_E / F is not finite and positive");
    }
    if (!r.bounce_height_m) no_steady("bounce height m xdot_E^2 / (2F) overflows");
  }

  // Section 3 with the small-angle approximation, Eqs. (22)-(28).
  const double K = 1.0 / (r.K_lr * r.K_eps);  // |K| of Eq. (22)
  if (r.xdot_E_m_s) {
    r.phi_E_small_angle_rad = Finite(12.0 * m * r.v_v_m_s * r.v_v_m_s / (F * w) * p.kr /
                                     (1 + p.kl * p.kl) * K * K);                      // Eq. (22)
    r.xdot_E_rocking_m_s = Finite(r.v_v_m_s * K);                                     // Eq. (24)
    r.phidot_E_rad_s = Finite(-12.0 * r.v_v_m_s / w * p.kr / (1 + p.kl * p.kl) * K);  // Eq. (25)
    if (r.f_b_Hz) r.f_c_Hz = Finite(RockingFrequency(*r.f_b_Hz, r.K_lr));             // Eq. (28)
    if (r.f_c_Hz) r.f_m_Hz = MeasuredFrequency(*r.f_c_Hz);                            // Eq. (40)
    if (r.phi_E_small_angle_rad)
      r.x0_m = Finite(p.contact_offset_m() * std::sin(*r.phi_E_small_angle_rad));
  }

  // Section 3 without it: Eq. (21), then Eqs. (17)-(20) at that angle.
  const RockingAngleSolution sol = SolveRockingAngle(p);
  r.phi_E_roots_rad = sol.roots_rad;
  if (!sol.note.empty() && sol.roots_rad.size() > 1) r.warnings.push_back(sol.note);
  if (!sol.phi_E_rad) {
    no_steady(sol.note);
  } else {
    r.phi_E_rad = sol.phi_E_rad;
    const double c = std::cos(*sol.phi_E_rad);
    const double a = (1.0 + p.kl * p.kl) / 12.0;
    if (r.xdot_E_m_s) {
      const double xdot = *r.xdot_E_m_s * a * c * c / (p.kr * p.kr + a * c * c);
      r.xdot_E_rocking_exact_m_s = Finite(xdot);
      r.phidot_E_exact_rad_s = Finite(-p.kr * xdot / (a * w * c));
      const double f = BounceFrequency(F, m, xdot);  // Eq. (8) at the exact Eq. (24) velocity
      if (std::isfinite(f) && f > 0) r.f_c_exact_Hz = f;
    }
    // The small-angle forms are off by about phi^2/2 relative; say so when that exceeds 1%.
    if (*sol.phi_E_rad > 0.1 && r.phi_E_small_angle_rad) {
      r.warnings.push_back("rocking angle phi_E = " + FormatNumber(*sol.phi_E_rad, 4) +
                           " rad is not small: Eqs. (22)-(28) (small-angle) differ from the exact "
                           "Eq. (21) solution (phi_E small-angle = " +
                           FormatNumber(*r.phi_E_small_angle_rad, 4) + " rad)");
    }
  }
  if (r.regime == Regime::kSteadyBouncing && r.phi_E_rad && *r.phi_E_rad > kLargeRockingAngle_rad) {
    r.regime = Regime::kLargeRocking;
    r.regime_reason =
        "the symmetric rocking orbit of Eq. (21) needs phi_E = " + FormatNumber(*r.phi_E_rad, 4) +
        " rad > pi/4; the small-angle results (22)-(28) do not apply";
    r.phi_E_small_angle_rad.reset();
    r.xdot_E_rocking_m_s.reset();
    r.phidot_E_rad_s.reset();
    r.f_c_Hz.reset();
    r.f_m_Hz.reset();
    r.x0_m.reset();
  }
  if (r.regime == Regime::kNoSteadyBouncing) {
    // Quantities of the steady orbit do not exist; keep only what does not depend on it.
    r.impulse_N_s.reset();
    r.f_b_Hz.reset();
    r.f_c_Hz.reset();
    r.f_m_Hz.reset();
    r.f_c_exact_Hz.reset();
  }
  return r;
}

const output::Description<SliderParameters>& SliderParameterFields() {
  using P = SliderParameters;
  using output::Doc;
  static const auto d =
      output::Description<P>("inputs", "The parameter set evaluated.", output::kSummary)
          .Add("mass_kg", &P::mass_kg, Doc("Slider mass m.").Unit("kg"))
          .Add("load_N", &P::load_N, Doc("Load F on the centre of mass.").Unit("N"))
          .Add("speed_m_s", &P::speed_m_s, Doc("Sliding speed v_s.").Unit("m/s"))
          .Add("xi_rad", &P::xi_rad, Doc("Sawtooth (roughness) angle xi.").Unit("rad"))
          .Computed(
              "xi_deg", [](const P& p) { return p.xi_deg(); }, Doc("xi in degrees.").Unit("deg"))
          .Add("eps", &P::eps, Doc("Poisson coefficient of restitution, Eq. (5)."))
          .Add("kl", &P::kl, Doc("k_l = l / w, Eq. (22)."))
          .Add("kr", &P::kr, Doc("k_r = r / w, Eq. (22)."))
          .Add("width_m", &P::width_m, Doc("Slider width w.").Unit("m"));
  return d;
}

const output::Description<ClosedFormResult>& ClosedFormFields() {
  using R = ClosedFormResult;
  using output::Doc;
  static const auto d =
      output::Description<R>("closed forms",
                             "Every closed form of Sections 2, 3 and 6 at one "
                             "parameter set (null: none in this regime).",
                             output::kSummary)
          .Add("inputs", &R::inputs, SliderParameterFields(), Doc("The parameters."))
          .Add("regime", &R::regime, RegimeNames(), Doc("Which steady orbit exists."))
          .Add("regime_reason", &R::regime_reason,
               Doc("Why the regime is not steady bouncing.").OmitEmpty())
          .Add("warnings", &R::warnings, Doc("E.g. a rocking angle too large for Eqs. (22)-(28)."))
          .Add("v_v_m_s", &R::v_v_m_s, Doc("Imposed vertical velocity, Eq. (1).").Unit("m/s"))
          .Add("K_eps", &R::K_eps, Doc("Restitution factor, Eq. (5)."))
          .Add("K_lr", &R::K_lr, Doc("Geometry factor, Eq. (23)."))
          .Add("xdot_E_m_s", &R::xdot_E_m_s, Doc("Post-impact velocity, Eq. (4).").Unit("m/s"))
          .Add("impulse_N_s", &R::impulse_N_s, Doc("Impulse, Eq. (6).").Unit("N s"))
          .Add("bounce_height_m", &R::bounce_height_m, Doc("Bounce height, Eq. (7).").Unit("m"))
          .Add("f_b_Hz", &R::f_b_Hz, Doc("Bouncing frequency, Eq. (8).").Unit("Hz"))
          .Add("phi_E_rad", &R::phi_E_rad, Doc("Rocking angle, Eq. (21) exact.").Unit("rad"))
          .Add("phi_E_roots_rad", &R::phi_E_roots_rad, Doc("Every root of Eq. (21).").Unit("rad"))
          .Add("phi_E_small_angle_rad", &R::phi_E_small_angle_rad,
               Doc("Rocking angle, Eq. (22).").Unit("rad"))
          .Add("xdot_E_rocking_m_s", &R::xdot_E_rocking_m_s,
               Doc("Post-impact velocity with rocking, Eq. (24).").Unit("m/s"))
          .Add("phidot_E_rad_s", &R::phidot_E_rad_s,
               Doc("Post-impact angular velocity, Eq. (25).").Unit("rad/s"))
          .Add("f_c_Hz", &R::f_c_Hz, Doc("Bouncing frequency with rocking, Eq. (28).").Unit("Hz"))
          .Add("f_m_Hz", &R::f_m_Hz, Doc("Measured-frequency reading, Eq. (40).").Unit("Hz"))
          .Add("xdot_E_rocking_exact_m_s", &R::xdot_E_rocking_exact_m_s,
               Doc("Eqs. (17)-(20) kept exact at the exact phi_E.").Unit("m/s"))
          .Add("phidot_E_exact_rad_s", &R::phidot_E_exact_rad_s,
               Doc("Its angular velocity.").Unit("rad/s"))
          .Add("f_c_exact_Hz", &R::f_c_exact_Hz, Doc("Its frequency F / (2 m xdot_E).").Unit("Hz"))
          .Add("x0_m", &R::x0_m, Doc("Section 4.3's initial x(0) = r sin(phi_E).").Unit("m"));
  return d;
}

nlohmann::json ToJson(const ClosedFormResult& r) {
  return ClosedFormFields().Write(r, output::kSummary);
}

}  // namespace roughvib::model
