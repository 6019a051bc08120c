// Section 4.4: rough profiles (generator, statistics, files), the many-contact engine, the
// per-point energy of Eq. (39)'s wear. Small surfaces and short runs keep this quick.
#include "sim/rough.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"
#include "io/profile.h"
#include "sim/engine.h"
#include "sim/internal/impact.h"

namespace roughvib::sim {
namespace {

Scene RoughScene(int slider_points, int counter_points, double duration_s) {
  Scene s;
  s.body.kind = BodyKind::kSlider;
  s.body.mass_kg = 4e-5;
  s.body.width_m = 0.01;
  s.body.kl = 0.2;
  s.contacts.kind = ContactsKind::kProfile;
  s.contacts.kr = 0.25;
  s.contacts.profile.points = slider_points;
  s.contacts.profile.spacing_m = 0.01 / slider_points;
  s.contacts.profile.height_range_m = 1e-6;
  s.surface.kind = SurfaceKind::kRough;
  s.surface.xi_rad = 4 * M_PI / 180;
  s.surface.profile.points = counter_points;
  s.surface.profile.spacing_m = 22e-6;
  s.surface.profile.height_range_m = 2e-6;
  s.load_N = 2;
  s.speed_m_s = 10;
  s.restitution = {0.5, 0.5};
  s.friction = 0.5;
  s.duration_s = duration_s;
  s.output.impacts = true;
  s.output.channels = {"xdot", "phidot"};
  s.seed = 7;
  return s;
}

TEST(RoughProfile, UniformGeneratorStatistics) {
  // Section 4.4's sizes. Independent uniform heights: slope std = atan(sqrt(2/3) A / d); the
  // sample std over 10 000 segments is within ~1% (tolerance 3%).
  ProfileGeneratorOptions o;
  o.points = 10000;
  o.spacing_m = 22e-6;
  o.half_range_m = 2e-6;
  const Profile p = GenerateProfile(o, 42);
  const ProfileStats st = ComputeProfileStats(p, true);
  EXPECT_GE(st.height_min_m, -2e-6);
  EXPECT_LT(st.height_max_m, 2e-6);
  EXPECT_NEAR(st.height_std_m, 2e-6 / std::sqrt(3.0), 0.02 * 2e-6);
  const double expect = std::atan(std::sqrt(2.0 / 3.0) * 2e-6 / 22e-6) * 180 / M_PI;
  EXPECT_NEAR(st.slope_std_deg, expect, 0.03 * expect);
  EXPECT_EQ(std::accumulate(st.histogram_counts.begin(), st.histogram_counts.end(), 0L), 10000);
  // Seeded: same seed, same profile; another seed differs.
  EXPECT_EQ(GenerateProfile(o, 42).height_m, p.height_m);
  EXPECT_NE(GenerateProfile(o, 43).height_m, p.height_m);
}

TEST(RoughProfile, SlopeLimitedNearFig8) {
  // Fig. 8: sigma_alpha ~ 0.9 deg (slider, 400 x 25 um, [-1, 1] um) and sigma_beta ~ 1.3 deg
  // (counter, 10 000 x 22 um, [-2, 2] um). The bounded walk's slope is uniform in +-max, std
  // max / sqrt 3, slightly less where the range clips it; 15% covers a 400-point sample.
  ProfileGeneratorOptions s;
  s.kind = ProfileGenerator::kSlopeLimited;
  s.points = 400;
  s.spacing_m = 25e-6;
  s.half_range_m = 1e-6;
  s.max_slope_deg = 1.56;
  const ProfileStats a = ComputeProfileStats(GenerateProfile(s, 1), false);
  EXPECT_NEAR(a.slope_std_deg, 0.9, 0.15 * 0.9);
  EXPECT_GE(a.height_min_m, -1e-6);
  EXPECT_LE(a.height_max_m, 1e-6);
  s.points = 10000;
  s.spacing_m = 22e-6;
  s.half_range_m = 2e-6;
  s.max_slope_deg = 2.25;
  const ProfileStats b = ComputeProfileStats(GenerateProfile(s, 2), true);
  EXPECT_NEAR(b.slope_std_deg, 1.3, 0.15 * 1.3);
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(RoughProfile, CsvErrorsNameFileRowValue) {
  using ::testing::HasSubstr;
  auto expect = [](const std::string& text, const std::string& what) {
    const std::string p = WriteTemp("prof.csv", text);
    try {
      io::ReadProfile(p);
      ADD_FAILURE() << "no error for " << what;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(p));
      EXPECT_THAT(e.what(), HasSubstr(what)) << e.what();
    }
  };
  expect("position_m,height_m\n0,0\n1e-5,nan\n2e-5,0\n", "line 3: height_m = nan");
  expect("position_m,height_m\n0,0\n2e-5,0\n1e-5,0\n",
         "line 4: position_m = 1e-05 does not increase");
  expect("position_m,height_m\n0,0\n1e-5,0\n", "2 points; a profile needs at least 3");
  expect("position_m,height_m\n0,0\n1e-5,0\n3e-5,1e-7\n",
         "line 3: spacing 1e-05 m differs from the mean 1.5e-05 m");
  expect("x,y\n0,0\n", "line 1: header \"x,y\"");
  expect("position_m,height_m\n0,abc\n", "line 2: height_m \"abc\" is not a number");
  const std::string ok =
      WriteTemp("ok.csv", "# comment\nposition_m,height_m\n0,1e-7\n1e-5,-1e-7\n2e-5,0\n");
  const io::ProfileTrace t = io::ReadProfile(ok);
  EXPECT_EQ(t.height_m.size(), 3u);
  EXPECT_DOUBLE_EQ(t.spacing_m, 1e-5);
}

TEST(RoughProfile, SliderLongerThanCounterIsAnError) {
  Scene s = RoughScene(400, 100, 1e-4);  // counter 100 x 22 um = 2.2 mm < slider 10 mm
  try {
    RealiseProfiles(s);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("not shorter than the periodic counter surface"));
  }
}

// Eq. (39)'s W_i: on a fixed surface (w_hat = 0) the per-contact energies of one impact sum to
// the kinetic energy lost, T_before - T_after, computed independently from the velocities.
TEST(RoughEnergy, PerContactWorkSumsToKineticEnergyLoss) {
  const double m = 4e-5, J = m * (1e-4 + 4e-6) / 12;
  Eigen::VectorXd Minv(2);
  Minv << 1 / m, 1 / J;
  for (int p : {1, 2, 3, 5}) {
    internal::ContactSet c;
    c.W_N.resize(2, p);
    c.W_T.resize(2, p);
    c.wN_hat = Eigen::VectorXd::Zero(p);
    c.wT_hat = Eigen::VectorXd::Zero(p);
    for (int k = 0; k < p; ++k) {
      const double a = -4e-3 + 8e-3 * k / std::max(1, p - 1), b = -1e-3;
      const double sl = 0.02 * (k % 3 - 1), h = std::sqrt(1 + sl * sl);
      const double nY = -sl / h, nZ = 1 / h, tY = 1 / h, tZ = sl / h;
      c.W_N(0, k) = nZ;
      c.W_T(0, k) = tZ;
      c.W_N(1, k) = nY * (-b) + nZ * a;
      c.W_T(1, k) = tY * (-b) + tZ * a;
    }
    Eigen::VectorXd qd(2);
    qd << -1.2, 150.0;
    for (double mu : {0.0, 0.5}) {
      internal::ImpactLaw law{0.5, 0.5, mu};
      const auto out = internal::ResolveImpact(qd, Minv, c, law);
      ASSERT_TRUE(out.failure.empty()) << out.failure;
      const Eigen::VectorXd gNS = c.W_N.transpose() * qd, gTS = c.W_T.transpose() * qd;
      const Eigen::VectorXd qC = qd + Minv.asDiagonal() * (c.W_N * out.LN_C + c.W_T * out.LT_C);
      const Eigen::VectorXd gNC = c.W_N.transpose() * qC, gTC = c.W_T.transpose() * qC;
      const Eigen::VectorXd gNE = c.W_N.transpose() * out.qdot_E,
                            gTE = c.W_T.transpose() * out.qdot_E;
      double sum = 0;
      for (int k = 0; k < p; ++k) {
        const double w = -(out.LN_C(k) * (gNS(k) + gNC(k)) + out.LT_C(k) * (gTS(k) + gTC(k)) +
                           out.LN_E(k) * (gNC(k) + gNE(k)) + out.LT_E(k) * (gTC(k) + gTE(k))) /
                         2;
        EXPECT_GE(w, -1e-15);  // dissipation per contact is non-negative
        sum += w;
      }
      const double T0 = 0.5 * (m * qd(0) * qd(0) + J * qd(1) * qd(1));
      const double T1 =
          0.5 * (m * out.qdot_E(0) * out.qdot_E(0) + J * out.qdot_E(1) * out.qdot_E(1));
      // Rounding: the sum cancels terms of size T0 to ~1e-16 relative; 1e-10 leaves room.
      EXPECT_NEAR(sum, T0 - T1, 1e-10 * T0) << "p = " << p << ", mu = " << mu;
      EXPECT_GT(T0 - T1, 0);
    }
  }
}

TEST(RoughEngine, RunsBouncesAndStaysOutOfTheSurface) {
  Scene s = RoughScene(100, 2000, 2e-3);
  SimulateOptions o;
  o.point_energy = true;
  const SimulationResult r = Simulate(s, o);
  EXPECT_EQ(r.summary.regime, Regime::kBouncing) << r.summary.message;
  EXPECT_GT(r.summary.impacts, 5);
  EXPECT_LE(r.summary.max_penetration_m, 1e-12);  // exact events: within the contact tolerance
  ASSERT_EQ(r.point_energy_J.size(), 100u);
  double total = 0;
  for (double w : r.point_energy_J) {
    EXPECT_GE(w, -1e-15);
    total += w;
  }
  EXPECT_GT(total, 0);
  for (double v : r.series.channels.at("xdot")) ASSERT_TRUE(std::isfinite(v));
  EXPECT_TRUE(r.summary.profiles.contains("slider"));
  // No all-pairs search: exact location runs only for the few points the envelope bounds leave
  // (about a dozen per impact at Section 4.4's sizes); all 100 points per impact would be 100.
  EXPECT_LT(r.summary.profiles["candidate_searches"].get<long>(), 40 * r.summary.impacts);
  // Reproducible: same seed, same run.
  const SimulationResult r2 = Simulate(s, o);
  EXPECT_EQ(r2.summary.impacts, r.summary.impacts);
  EXPECT_EQ(r2.series.channels.at("xdot"), r.series.channels.at("xdot"));
}

TEST(RoughEngine, NoPointPenetratesBetweenImpacts) {
  // Independent check of the pruned event search: sample the flight densely (every 20 ns) and
  // evaluate every point against the true surface; no gap may be negative beyond rounding.
  Scene s = RoughScene(60, 1500, 1e-3);
  s.output.sample_rate_Hz = 5e7;
  s.output.channels = {"x", "phi"};
  const SimulationResult r = Simulate(s);
  ASSERT_EQ(r.summary.regime, Regime::kBouncing) << r.summary.message;
  const RoughProfiles pr = RealiseProfiles(s);
  const auto& xs = r.series.channels.at("x");
  const auto& ph = r.series.channels.at("phi");
  const auto& S = pr.counter->height_m;
  const double dc = pr.counter->spacing_m, L = dc * S.size(), l = 0.2 * 0.01;
  double worst = 0;
  for (size_t k = 0; k < xs.size(); ++k) {
    const double t = k * r.series.dt_s, sp = std::sin(ph[k]), cp = std::cos(ph[k]);
    for (int i = 0; i < 60; ++i) {
      const double a = (i - 29.5) * pr.slider->spacing_m, b = -l / 2 + pr.slider->height_m[i];
      double u = std::fmod(a * cp - b * sp + 10 * t, L);
      if (u < 0) u += L;
      const size_t j = static_cast<size_t>(u / dc) % S.size();
      const double z = S[j] + (S[(j + 1) % S.size()] - S[j]) * (u / dc - std::floor(u / dc));
      worst = std::min(worst, xs[k] + a * sp + b * cp - z);
    }
  }
  EXPECT_GT(worst, -1e-11);  // 1e-11 m: rounding of x (~1e-3 m lever arms x 1e-16) with margin
}

TEST(RoughEngine, ToleranceEventsAgreeInImpactCount) {
  // The paper's fixed-step method (0.1 us, 0.01 um) against the exact search over a short run:
  // the trajectories are chaotic, so compare only the start: the first impacts' times.
  Scene s = RoughScene(50, 1500, 3e-4);
  const SimulationResult e = Simulate(s);
  s.numerics.events = EventMethod::kTolerance;
  const SimulationResult f = Simulate(s);
  ASSERT_GE(e.impacts.size(), 2u);
  ASSERT_GE(f.impacts.size(), 2u);
  // The first impact time differs by at most one halving residue: the tolerance method stops
  // within delta = 1e-8 m of penetration, i.e. within delta / approach speed (~1e-8 s).
  EXPECT_NEAR(e.impacts[0].t_s, f.impacts[0].t_s, 2e-8);
  EXPECT_LE(f.summary.max_penetration_m, 1e-8 * (1 + 1e-9));
}

TEST(RoughEngine, PointEnergiesSumToTheEnergyLostOnAFixedSurface) {
  // A rough slider on a flat counter surface without friction: the surface's motion does no
  // work (it moves along its own plane), so the mechanical energy E = T + F x lost over the run
  // is exactly what the impacts dissipated: sum_i W_i = E(0) - E(T_sim), plus the work F d of
  // the engine's position projections d after sustained-contact steps (reported as projected_m).
  Scene s = RoughScene(100, 3000, 4e-4);
  s.friction = 0;
  auto flat = std::make_shared<Profile>();
  flat->spacing_m = 22e-6;
  flat->height_m.assign(3000, 0.0);
  s.counter_profile = flat;
  s.initial.kind = InitialKind::kExplicit;
  s.initial.x_m = 1e-6;
  s.initial.xdot_m_s = -0.5;
  s.initial.phidot_rad_s = 20;
  s.output.channels = {"x", "phi", "xdot", "phidot"};
  s.output.sample_rate_Hz = 1e7;
  SimulateOptions o;
  o.point_energy = true;
  const SimulationResult r = Simulate(s, o);
  ASSERT_EQ(r.summary.regime, Regime::kBouncing) << r.summary.message;
  ASSERT_GT(r.summary.impacts, 3);
  const auto& ch = r.series.channels;
  const double m = 4e-5, J = m * (1e-4 + 4e-6) / 12, F = 2;
  auto E = [&](size_t k) {
    return 0.5 * m * ch.at("xdot")[k] * ch.at("xdot")[k] +
           0.5 * J * ch.at("phidot")[k] * ch.at("phidot")[k] + F * ch.at("x")[k];
  };
  const size_t last = ch.at("x").size() - 1;
  double W = 0;
  for (double w : r.point_energy_J) W += w;
  // E is ~1e-5 J; rounding of x (1e-3 m x 1e-16) times F and of the sums: 1e-12 relative of E
  // would do, 1e-9 leaves room for the ballistic evaluation at the sample times.
  EXPECT_GT(W, 0);
  const double proj = r.summary.profiles["projected_m"].get<double>();
  EXPECT_NEAR(W, E(0) - E(last) + F * proj, 1e-9 * std::fabs(E(0)) + 1e-15);
}

TEST(RoughEngine, CoplanarPatchIsOneDegenerateImpact) {
  // A flat 40-point slider dropped flat on a flat counter surface: all 40 points close at once,
  // a rank-2 Delassus matrix (40 contacts, 2 dof). The lexicographic Lemke must resolve it as
  // one impact with and without friction; afterwards the slider settles (Zeno accumulation is
  // held as sustained contact, never a failure).
  for (double mu : {0.0, 0.5}) {
    Scene s = RoughScene(40, 3000, 3e-5);
    s.friction = mu;
    auto flat_slider = std::make_shared<Profile>();
    flat_slider->spacing_m = 0.01 / 40;
    flat_slider->height_m.assign(40, 0.0);
    auto flat_counter = std::make_shared<Profile>();
    flat_counter->spacing_m = 22e-6;
    flat_counter->height_m.assign(3000, 0.0);
    s.slider_profile = flat_slider;
    s.counter_profile = flat_counter;
    s.initial.kind = InitialKind::kExplicit;
    s.initial.x_m = 1e-7;       // 0.1 um above the surface
    s.initial.xdot_m_s = -0.5;  // falling flat
    const SimulationResult r = Simulate(s);
    EXPECT_NE(r.summary.regime, Regime::kImpactCheckFailed) << r.summary.message;
    ASSERT_FALSE(r.impacts.empty());
    EXPECT_EQ(r.impacts[0].contacts.size(), 40u) << "mu = " << mu;
    EXPECT_EQ(r.summary.max_concurrent_contacts, 40);
    EXPECT_TRUE(r.summary.lcp_sizes.count(mu > 0 ? 120 : 40));
    // Poisson: the flat slider leaves with eps_N times its approach speed (no rotation), which
    // after falling 0.1 um under F/m = 5e4 m/s^2 is sqrt(0.5^2 + 2 g h).
    EXPECT_NEAR(r.impacts[0].xdot_after_m_s, 0.5 * std::sqrt(0.25 + 2 * 5e4 * 1e-7), 1e-9);
    EXPECT_NEAR(r.impacts[0].phidot_after_rad_s, 0.0, 1e-6);
  }
}

}  // namespace
}  // namespace roughvib::sim
