// Issue 5's matrix of extreme cases, one parameter at a time away from Table 1 (corrected
// reading), for the idealised ball (which has a closed form) and the two-contact slider on a
// sawtooth with friction (which has not). Every run must end with a stated regime, produce no
// NaN/Inf, never penetrate beyond rounding, and match Eq. (8) where a steady state exists.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "common/errors.h"
#include "model/closed_form.h"
#include "sim/engine.h"

namespace roughvib::sim {
namespace {

struct Case {
  std::string name;
  void (*vary)(Scene&);
};

Scene Base(bool slider) {
  Scene s;
  s.body.kind = slider ? BodyKind::kSlider : BodyKind::kPoint;
  s.body.mass_kg = 4e-5;
  s.body.width_m = 0.01;
  s.body.kl = 0.2;
  s.contacts.kind = slider ? ContactsKind::kPair : ContactsKind::kSingle;
  s.contacts.kr = 0.25;
  s.surface.kind = slider ? SurfaceKind::kSawtooth : SurfaceKind::kIdeal;
  s.surface.xi_rad = 4 * M_PI / 180;
  s.surface.tooth_height_m = 4e-6;
  s.load_N = 2;
  s.speed_m_s = 10;
  s.restitution.normal = 0.5;
  s.restitution.tangential = 0.5;
  s.friction = slider ? 0.5 : 0.0;
  s.output.impacts = false;
  s.output.sample_rate_Hz = 1e5;
  s.numerics.max_impacts = 200'000;
  return s;
}

std::optional<double> ClosedFormFb(const Scene& s) {
  return model::SolveClosedForm(ClosedFormParameters(s)).f_b_Hz;
}

const Case kCases[] = {
    {"eps_0", [](Scene& s) { s.restitution.normal = 0; }},
    {"eps_1e-9", [](Scene& s) { s.restitution.normal = 1e-9; }},
    {"eps_0p5", [](Scene& s) { s.restitution.normal = 0.5; }},
    {"eps_0p999999", [](Scene& s) { s.restitution.normal = 0.999999; }},
    {"xi_1e-4deg", [](Scene& s) { s.surface.xi_rad = 1e-4 * M_PI / 180; }},
    {"xi_4deg", [](Scene& s) { s.surface.xi_rad = 4 * M_PI / 180; }},
    {"xi_60deg", [](Scene& s) { s.surface.xi_rad = 60 * M_PI / 180; }},
    {"m_1e-9kg", [](Scene& s) { s.body.mass_kg = 1e-9; }},
    {"m_1kg", [](Scene& s) { s.body.mass_kg = 1; }},
    {"F_1e-6N", [](Scene& s) { s.load_N = 1e-6; }},
    {"F_1e3N", [](Scene& s) { s.load_N = 1e3; }},
    {"vs_1e-3", [](Scene& s) { s.speed_m_s = 1e-3; }},
    {"vs_100", [](Scene& s) { s.speed_m_s = 100; }},
    {"kr_1e-6", [](Scene& s) { s.contacts.kr = 1e-6; }},
    {"kl_0", [](Scene& s) { s.body.kl = 0; }},
    {"kl_5", [](Scene& s) { s.body.kl = 5; }},
    {"mu_0", [](Scene& s) { s.friction = 0; }},
    {"mu_2", [](Scene& s) { s.friction = 2; }},
};

class Extreme : public ::testing::TestWithParam<std::tuple<bool, Case>> {};

TEST_P(Extreme, EndsWithRegimeNoNanNoPenetration) {
  const auto& [slider, c] = GetParam();
  Scene s = Base(slider);
  c.vary(s);
  if (!slider) s.friction = 0;  // the idealised surface is frictionless (Section 3)
  // Long enough for ~200 closed-form periods, capped at the paper's T_sim.
  const auto fb = ClosedFormFb(s);
  s.duration_s = fb ? std::min(0.01, 200.0 / *fb) : 0.01;
  s.output.sample_rate_Hz = 50.0 / s.duration_s * 20;  // ~1000 samples whatever the duration
  SimulationResult r;
  try {
    r = Simulate(s);
  } catch (const ConfigError& e) {
    // No closed-form steady state to start from (e.g. eps -> 1 needs phi_E > pi/4): start at
    // rest 1 um above the surface instead.
    s.initial.kind = InitialKind::kExplicit;
    s.initial.x_m =
        (slider ? s.body.kl * s.body.width_m / 2 : 0.0) + 1e-6 + s.surface.tooth_height_m;
    r = Simulate(s);
  }
  const auto& m = r.summary;
  EXPECT_NE(m.regime, Regime::kImpactCheckFailed) << m.message;
  EXPECT_FALSE(m.message.empty());
  EXPECT_TRUE(std::isfinite(m.max_penetration_m));
  // Exact events stop at the first contact to rounding: 1e-12 m is the contact tolerance,
  // orders above the ~1e-18 m seen at these scales.
  EXPECT_LE(m.max_penetration_m, 1e-12) << RegimeName(m.regime);
  for (const auto& [name, v] : r.series.channels)
    for (double x : v) ASSERT_TRUE(std::isfinite(x)) << name;
  if (m.impact_period_s) {
    EXPECT_TRUE(std::isfinite(*m.impact_period_s));
  }
  if (m.xdot_E_m_s) {
    EXPECT_TRUE(std::isfinite(*m.xdot_E_m_s));
  }
  // Where the closed form has a steady state and the run bounced periodically, it is Eq. (8).
  if (!slider && fb && m.regime == Regime::kBouncing && m.impact_period_s && m.impacts > 20) {
    EXPECT_NEAR(*m.impact_period_s * *fb, 1.0, 1e-9) << c.name;
  }
  RecordProperty("regime", RegimeName(m.regime));
}

INSTANTIATE_TEST_SUITE_P(Matrix, Extreme,
                         ::testing::Combine(::testing::Bool(), ::testing::ValuesIn(kCases)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param) ? "slider_sawtooth_"
                                                                      : "ball_ideal_") +
                                  [](std::string n) {
                                    for (auto& ch : n)
                                      if (ch == '-' || ch == '.') ch = '_';
                                    return n;
                                  }(std::get<1>(info.param).name);
                         });

}  // namespace
}  // namespace roughvib::sim
