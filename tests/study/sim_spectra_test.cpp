// Section 4.3's trends (issue 5 "Done when"): on the 4 um, 4 deg sawtooth with the corrected
// reading, the |Phidot| peak moves down with friction while the |Xdot| peak moves up.
#include "study/sim_spectra.h"

#include <gtest/gtest.h>

namespace roughvib::study {
namespace {

sim::Scene Section43(double mu) {
  sim::Scene s;
  s.body.kind = sim::BodyKind::kSlider;
  s.body.mass_kg = 4e-5;
  s.body.width_m = 0.01;
  s.body.kl = 0.2;
  s.contacts.kind = sim::ContactsKind::kPair;
  s.contacts.kr = 0.25;
  s.surface.kind = sim::SurfaceKind::kSawtooth;
  s.surface.xi_rad = 4 * M_PI / 180;
  s.surface.tooth_height_m = 4e-6;
  s.load_N = 2;
  s.speed_m_s = 10;
  s.restitution = {0.5, 0.5};
  s.friction = mu;
  s.duration_s = 0.01;
  s.output.sample_rate_Hz = 2e6;
  return s;
}

TEST(SimulatedSpectra, Section43PeaksMoveWithFriction) {
  // Paper: mu = 0: 10.5 / 9.0 kHz; mu = 0.5: 11.5 / 6 kHz; mu = 1: 12.0 / 3.5 kHz (|Xdot| /
  // |Phidot|). Averaged over 8 sawtooth phases the maxima are stable to a few hundred Hz, so the
  // trends are asserted with margins of 0.5 kHz.
  const SimulatedSpectra a = SimulateSpectra(Section43(0.0));
  const SimulatedSpectra b = SimulateSpectra(Section43(0.5));
  const SimulatedSpectra c = SimulateSpectra(Section43(1.0));
  for (const auto* s : {&a, &b, &c}) {
    ASSERT_TRUE(s->xdot_peak && s->phidot_peak);
    EXPECT_EQ(s->runs, 8);
  }
  RecordProperty("xdot_kHz", std::to_string(a.xdot_peak->frequency_Hz / 1e3) + " " +
                                 std::to_string(b.xdot_peak->frequency_Hz / 1e3) + " " +
                                 std::to_string(c.xdot_peak->frequency_Hz / 1e3));
  RecordProperty("phidot_kHz", std::to_string(a.phidot_peak->frequency_Hz / 1e3) + " " +
                                   std::to_string(b.phidot_peak->frequency_Hz / 1e3) + " " +
                                   std::to_string(c.phidot_peak->frequency_Hz / 1e3));
  EXPECT_GT(a.phidot_peak->frequency_Hz, b.phidot_peak->frequency_Hz + 500);
  EXPECT_GT(b.phidot_peak->frequency_Hz, c.phidot_peak->frequency_Hz + 500);
  EXPECT_GT(b.xdot_peak->frequency_Hz, a.xdot_peak->frequency_Hz + 500);
  // |Phidot| peaks below |Xdot| (paper: "usually lower ... the difference increases with mu").
  EXPECT_LT(a.phidot_peak->frequency_Hz, a.xdot_peak->frequency_Hz);
  // The mu = 0 |Xdot| peak is Table 2's numeric 10.5 kHz within 10%.
  EXPECT_NEAR(a.xdot_peak->frequency_Hz, 10.5e3, 1.05e3);
}

}  // namespace
}  // namespace roughvib::study
