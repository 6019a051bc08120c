// Section 4.4's ensemble: Eq. (39) applied after each cycle (sim/wear.h), determinism
// across thread counts. Small surfaces and 2 ms cycles keep it quick.
#include "study/rough_ensemble.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/rough.h"

namespace roughvib::study {
namespace {

sim::Scene Small() {
  sim::Scene s;
  s.body.kind = sim::BodyKind::kSlider;
  s.body.mass_kg = 4e-5;
  s.body.width_m = 0.01;
  s.body.kl = 0.2;
  s.contacts.kind = sim::ContactsKind::kProfile;
  s.contacts.kr = 0.25;
  s.contacts.profile.points = 80;
  s.contacts.profile.spacing_m = 0.01 / 80;
  s.surface.kind = sim::SurfaceKind::kRough;
  s.surface.xi_rad = 4 * M_PI / 180;
  s.surface.profile.points = 3000;
  s.surface.profile.spacing_m = 22e-6;
  s.surface.profile.height_range_m = 2e-6;
  s.load_N = 2;
  s.speed_m_s = 10;
  s.restitution = {0.5, 0.5};
  s.friction = 0.5;
  s.duration_s = 2e-3;
  s.output.impacts = false;
  s.seed = 3;
  s.wear.cycles = 2;
  return s;
}

TEST(RoughEnsemble, Eq39RecedesTheMostLoadedPointByUmax) {
  RoughEnsembleOptions o;
  o.realisations = 1;
  o.threads = 1;
  const RoughEnsembleResult r = RunRoughEnsemble(Small(), o);
  ASSERT_EQ(r.history.size(), 3u);  // initial run + 2 wear cycles
  std::vector<double> before =
      sim::GenerateFromSpec(Small().contacts.profile, sim::DeriveSeed(3, 0, 0)).height_m;
  for (int c = 0; c < 2; ++c) {
    const auto& W = r.history[static_cast<size_t>(c)].energy_J;
    const auto& after = r.history[static_cast<size_t>(c)].shape_m;
    const size_t imax = static_cast<size_t>(std::max_element(W.begin(), W.end()) - W.begin());
    const double wmax = W[imax];
    ASSERT_GT(wmax, 0);
    for (size_t i = 0; i < W.size(); ++i) {
      // u_i = u_max W_i / W_max exactly (Eq. (39)); rounding of the subtraction only.
      EXPECT_NEAR(before[i] - after[i], 2e-6 * std::max(W[i], 0.0) / wmax, 1e-18) << "cycle " << c;
    }
    EXPECT_NEAR(before[imax] - after[imax], 2e-6, 1e-18);
    before = after;
  }
  // A budget this short cannot reach a steady shape: reported, not hidden.
  EXPECT_FALSE(r.realisations[0].steady_cycle);
  EXPECT_EQ(r.steady, 0);
}

TEST(RoughEnsemble, IdenticalForAnyThreadCount) {
  RoughEnsembleOptions o;
  o.realisations = 3;
  o.wear_cycles = 1;
  o.threads = 1;
  const RoughEnsembleResult a = RunRoughEnsemble(Small(), o);
  o.threads = 3;
  const RoughEnsembleResult b = RunRoughEnsemble(Small(), o);
  EXPECT_EQ(a.initial.xdot.mean, b.initial.xdot.mean);
  EXPECT_EQ(a.worn.phidot.std_dev, b.worn.phidot.std_dev);
  EXPECT_EQ(a.initial.xdot_peak_sigma_Hz, b.initial.xdot_peak_sigma_Hz);  // the bootstrap too
  EXPECT_EQ(a.worn.phidot_peak_sigma_Hz, b.worn.phidot_peak_sigma_Hz);
  for (size_t k = 0; k < a.realisations.size(); ++k)
    EXPECT_EQ(a.realisations[k].impacts, b.realisations[k].impacts);
}

TEST(RoughEnsemble, BootstrapSigmaIsTheSpreadOfIndependentEnsembles) {
  // K ensembles of R realisations on independent seeds: the spread of their |Xdot| maxima is the
  // actual standard error of one ensemble's maximum; the bootstrap sigma each reports must match
  // it. With K = 12 the sample std itself is uncertain by 1/sqrt(2 (K - 1)) = 21% (1 sigma), and
  // the bootstrap of a maximum runs somewhat low (0.6-0.9x measured at rig scale,
  // bench/campaign_bench.py part 3), so the bound is a factor 2 either way.
  constexpr int K = 12;
  RoughEnsembleOptions o;
  o.realisations = 6;
  o.wear_cycles = 0;
  o.threads = 2;
  o.history = false;
  double mean = 0, m2 = 0, boot = 0;
  std::vector<double> f;
  for (int k = 0; k < K; ++k) {
    sim::Scene s = Small();
    s.wear.cycles = 0;
    s.seed = 100 + static_cast<std::uint64_t>(k);
    const RoughEnsembleResult r = RunRoughEnsemble(s, o);
    ASSERT_TRUE(r.initial.xdot_peak);
    f.push_back(r.initial.xdot_peak->frequency_Hz);
    boot += r.initial.xdot_peak_sigma_Hz / K;
    EXPECT_GT(r.initial.xdot_peak_sigma_Hz, 0);
  }
  for (double v : f) mean += v / K;
  for (double v : f) m2 += (v - mean) * (v - mean);
  const double spread = std::sqrt(m2 / (K - 1));
  std::printf("spread of %d independent ensembles %.0f Hz, mean bootstrap sigma %.0f Hz\n", K,
              spread, boot);
  EXPECT_GT(boot, 0.5 * spread) << "spread " << spread << " Hz, bootstrap " << boot << " Hz";
  EXPECT_LT(boot, 2.0 * spread) << "spread " << spread << " Hz, bootstrap " << boot << " Hz";
}

TEST(RoughEnsemble, NoBootstrapSigmaFromOneRealisation) {
  RoughEnsembleOptions o;
  o.realisations = 1;
  o.wear_cycles = 0;
  const RoughEnsembleResult r = RunRoughEnsemble(Small(), o);
  EXPECT_EQ(r.initial.xdot_peak_sigma_Hz, 0.0);
  EXPECT_EQ(r.initial.phidot_peak_sigma_Hz, 0.0);
}

}  // namespace
}  // namespace roughvib::study
