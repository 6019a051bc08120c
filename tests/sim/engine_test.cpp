// The event-driven engine against the closed forms (Sections 2-3) and the paper's Section 4
// numbers, plus the extreme-case matrix of issue 5.
#include "sim/engine.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"
#include "model/closed_form.h"

namespace roughvib::sim {
namespace {

Scene Ball(double mass_kg, SurfaceKind surface) {
  Scene s;
  s.body.kind = BodyKind::kPoint;
  s.body.mass_kg = mass_kg;
  s.body.width_m = 0.01;
  s.body.kl = 0.2;
  s.contacts.kind = ContactsKind::kSingle;
  s.surface.kind = surface;
  s.surface.xi_rad = 4 * M_PI / 180;
  s.surface.tooth_height_m = 1e-6;
  s.load_N = 2;
  s.speed_m_s = 10;
  s.restitution.normal = 0.5;
  s.duration_s = 0.01;
  s.output.impacts = false;
  return s;
}

Scene SliderScene(double mass_kg, SurfaceKind surface, double mu) {
  Scene s = Ball(mass_kg, surface);
  s.body.kind = BodyKind::kSlider;
  s.contacts.kind = ContactsKind::kPair;
  s.contacts.kr = 0.25;
  s.surface.tooth_height_m = 4e-6;
  s.friction = mu;
  s.restitution.tangential = 0.5;
  return s;
}

model::ClosedFormResult ClosedForm(const Scene& s) {
  return model::SolveClosedForm(ClosedFormParameters(s));
}

// Issue 15's replay: slider-sawtooth-corrected.json (Table 1 corrected, 4 um / 4 deg sawtooth)
// at every friction value of the report and 8 sawtooth phases, 0.01 s each. Each logged
// impact's contacts are placed on the sawtooth here, from the logged position and this file's
// own geometry (Fig. 2's corners at (+-r, -l/2), Fig. 3's teeth): before the fix 2.7-3.2% of the
// impacts had a contact 4.00 um (one tooth height) above the surface. Exact events locate a
// contact to rounding of coordinates ~1e-3 m (~1e-19 m); 1e-12 m is numerics.contact_tolerance_m.
TEST(Engine, NoPhantomImpactsOnTheSawtooth) {
  const double xi = 4 * M_PI / 180, H = 4e-6, lambda = H / std::tan(xi);
  auto height = [&](double u) {
    return std::tan(xi) * (u - std::floor(u / lambda) * lambda) - 0.5 * H;
  };
  long impacts = 0;
  for (const double mu : {0.0, 0.25, 0.5, 1.0}) {
    for (int k = 0; k < 8; ++k) {
      Scene s = SliderScene(4e-5, SurfaceKind::kSawtooth, mu);
      s.surface.phase_m = k * lambda / 8;
      s.output.impacts = true;
      s.output.channels = {"x"};
      const SimulationResult r = Simulate(s);
      ASSERT_EQ(r.summary.regime, Regime::kBouncing)
          << "mu " << mu << " phase " << k << ": " << r.summary.message;
      const double w = s.body.width_m, l = s.body.kl * w, rr = s.contacts.kr * w;
      long phantoms = 0;
      double worst = 0;
      for (const ImpactRecord& im : r.impacts) {
        ASSERT_EQ(im.gap_m.size(), im.contacts.size());
        for (std::size_t j = 0; j < im.contacts.size(); ++j) {
          const double a = im.contacts[j] == 0 ? -rr : rr, b = -l / 2;
          const double Y = a * std::cos(im.phi_rad) - b * std::sin(im.phi_rad);
          const double Z = im.x_m + a * std::sin(im.phi_rad) + b * std::cos(im.phi_rad);
          const double gap = Z - height(Y + s.speed_m_s * im.t_s + s.surface.phase_m);
          worst = std::max(worst, std::fabs(gap));
          if (std::fabs(gap) > 0.5 * H) ++phantoms;
          // The engine's own post-check value agrees with this independent one.
          EXPECT_NEAR(im.gap_m[j], gap, 1e-15);
        }
      }
      impacts += static_cast<long>(r.impacts.size());
      EXPECT_EQ(phantoms, 0) << "mu " << mu << " phase " << k << " of " << r.impacts.size()
                             << " impacts";
      EXPECT_LE(worst, s.numerics.contact_tolerance_m) << "mu " << mu << " phase " << k;
      EXPECT_LE(r.summary.max_contact_gap_m, s.numerics.contact_tolerance_m);
    }
  }
  EXPECT_GT(impacts, 32 * 150);  // ~195 impacts per 0.01 s run
}

TEST(Engine, BallIdealPeriodMatchesEq8To1e9) {
  // Section 4.2 / issue 5: exact flight and exact event location reproduce Eq. (8)'s period.
  // Each flight is solved to rounding (~1e-16 relative); 1e-9 leaves room for the accumulated
  // rounding of t over ~240 impacts.
  for (double m : {2e-5, 4e-5}) {
    const Scene s = Ball(m, SurfaceKind::kIdeal);
    const SimulationResult r = Simulate(s);
    const auto cf = ClosedForm(s);
    ASSERT_EQ(r.summary.regime, Regime::kBouncing) << r.summary.message;
    ASSERT_TRUE(r.summary.impact_period_s.has_value());
    EXPECT_NEAR(*r.summary.impact_period_s * *cf.f_b_Hz, 1.0, 1e-9);
    EXPECT_NEAR(*r.summary.xdot_E_m_s / *cf.xdot_E_m_s, 1.0, 1e-9);
    EXPECT_TRUE(r.summary.periodic);
    EXPECT_LE(r.summary.max_penetration_m, 1e-15);
  }
}

TEST(Engine, BallIdealTakesOnlyTheScalarLaw) {
  const SimulationResult r = Simulate(Ball(4e-5, SurfaceKind::kIdeal));
  EXPECT_TRUE(r.summary.lcp_sizes.empty());
  EXPECT_THAT(r.summary.built, ::testing::Contains("impact:scalar-law"));
  EXPECT_THAT(r.summary.built, ::testing::Not(::testing::Contains("impact:lcp-lemke-normal")));
  EXPECT_THAT(r.summary.built, ::testing::Not(::testing::Contains("tangential-unknowns")));
}

TEST(Engine, BallSawtoothNearEq8) {
  // On a real sawtooth the impact height varies within the 1 um tooth while the bounce is
  // 22-44 um high, so the mean period differs from Eq. (8) by O(H / h) = a few percent.
  const Scene s = Ball(4e-5, SurfaceKind::kSawtooth);
  const SimulationResult r = Simulate(s);
  const auto cf = ClosedForm(s);
  ASSERT_TRUE(r.summary.impact_period_s.has_value());
  EXPECT_NEAR(*r.summary.impact_period_s * *cf.f_b_Hz, 1.0, 0.05);
  EXPECT_NEAR(*r.summary.xdot_E_m_s / *cf.xdot_E_m_s, 1.0, 0.05);
}

TEST(Engine, SliderIdealFollowsExactOrbitInitially) {
  // Started on the exact Eq. (21) orbit the idealised slider alternates left/right impacts at
  // the closed-form period; the orbit is unstable (Floquet multiplier ~2.2 per L+R period,
  // physics notes), so compare only the first few impacts.
  Scene s = SliderScene(4e-5, SurfaceKind::kIdeal, 0.0);
  const auto cf = ClosedForm(s);
  s.duration_s = 10.5 / *cf.f_c_exact_Hz;
  s.output.impacts = true;
  const SimulationResult r = Simulate(s);
  ASSERT_GE(r.impacts.size(), 10u);
  for (size_t i = 0; i < 10; ++i) {
    EXPECT_NEAR(r.impacts[i].t_s * *cf.f_c_exact_Hz, static_cast<double>(i + 1), 1e-6 * (i + 1))
        << i;
    EXPECT_EQ(r.impacts[i].contacts.front(), static_cast<int>((i + 1) % 2)) << i;  // R, L, R, ...
  }
}

}  // namespace
}  // namespace roughvib::sim
