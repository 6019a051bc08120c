// The one event loop every scene runs through (sim/internal/event_loop.h): its own rules, checked
// with the two real contact models and with small stand-in models whose contacts are known
// exactly. The two rules that used to differ between the two-contact and the many-contact engine
// are options now (SimulateOptions::zeno, ::infeasible_friction); both settings of each are run.
#include "sim/internal/event_loop.h"

#include <cmath>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/engine.h"
#include "sim/profile.h"

namespace roughvib::sim::internal {
namespace {

using ::testing::HasSubstr;

// Section 4.2's ball on the 1 um, 4 deg sawtooth (corrected Table 1) with eps = 0.1 and the
// surface at 1 m/s instead of 10: the ball settles on a ramp, its flights shrinking geometrically
// (in the ramp's frame a ball bouncing with restitution eps).
Scene SettlingBall() {
  Scene s;
  s.body.kind = BodyKind::kPoint;
  s.body.mass_kg = 4e-5;
  s.body.width_m = 0.01;  // the closed form's parameter set needs them (no influence on a ball)
  s.body.kl = 0.2;
  s.contacts.kind = ContactsKind::kSingle;
  s.surface.kind = SurfaceKind::kSawtooth;
  s.surface.xi_rad = 4 * M_PI / 180;
  s.surface.tooth_height_m = 1e-6;
  s.load_N = 2;
  s.speed_m_s = 1;
  s.restitution = {0.1, 0.5};
  s.duration_s = 1e-3;
  s.output.sample_rate_Hz = 1e6;
  s.output.channels = {"x"};
  s.output.impacts = false;
  return s;
}

TEST(EventLoop, ZenoStopEndsASettlingBallInRegimeZeno) {
  const SimulationResult r = Simulate(SettlingBall());  // default for a single contact: kStop
  EXPECT_EQ(r.summary.regime, Regime::kZeno) << r.summary.message;
  EXPECT_THAT(r.summary.message, HasSubstr("flights in a row shrinking towards zero"));
  EXPECT_LT(r.summary.simulated_s, 1e-3);
}

TEST(EventLoop, ZenoSustainHoldsTheSettlingBallToTheEnd) {
  SimulateOptions o;
  o.zeno = ZenoRule::kSustain;
  const Scene s = SettlingBall();
  const SimulationResult r = Simulate(s, o);
  EXPECT_EQ(r.summary.regime, Regime::kBouncing) << r.summary.message;
  EXPECT_EQ(r.summary.simulated_s, s.duration_s);
  EXPECT_GE(r.summary.sustained_contact_phases, 1);
  EXPECT_THAT(r.summary.warnings, testing::Contains(HasSubstr("held as sustained contact")));
  // Held contact costs about one plastic impact per numerics.rk4_step_s (1e-7 s) while it lasts.
  EXPECT_LE(r.summary.sustained_contact_impacts,
            static_cast<long>(s.duration_s / s.numerics.rk4_step_s) + 1);
  EXPECT_GT(r.summary.sustained_contact_impacts, 100);
  // Between held impacts the ball falls at most g t_min^2 / 2 = 5e4 m/s^2 x 1e-14 s^2 / 2 =
  // 2.5e-10 m into the ramp it slides on (it leaves each plastic impact along the facet); the
  // projection then lifts it back out.
  EXPECT_LE(r.summary.max_penetration_m, 2.5e-10 * (1 + 1e-6));
  EXPECT_GT(r.summary.projected_m, 0);
}

// A flat 40-point slider dropped flat on a flat counter surface: it settles with all points
// closed (tests/sim/rough_test.cpp drops it too).
Scene SettlingPatch() {
  Scene s;
  s.body.kind = BodyKind::kSlider;
  s.body.mass_kg = 4e-5;
  s.body.width_m = 0.01;
  s.body.kl = 0.2;
  s.contacts.kind = ContactsKind::kProfile;
  s.surface.kind = SurfaceKind::kRough;
  s.surface.xi_rad = 4 * M_PI / 180;
  auto slider = std::make_shared<Profile>();
  slider->spacing_m = 0.01 / 40;
  slider->height_m.assign(40, 0.0);
  auto counter = std::make_shared<Profile>();
  counter->spacing_m = 22e-6;
  counter->height_m.assign(3000, 0.0);
  s.slider_profile = slider;
  s.counter_profile = counter;
  s.load_N = 2;
  s.speed_m_s = 10;
  s.restitution = {0.5, 0.5};
  s.duration_s = 3e-5;
  s.initial.kind = InitialKind::kExplicit;
  s.initial.x_m = 1e-7;
  s.initial.xdot_m_s = -0.5;
  s.output.channels = {"xdot"};
  s.output.impacts = false;
  return s;
}

TEST(EventLoop, RoughScenesSustainByDefaultAndCanStop) {
  const Scene s = SettlingPatch();
  const SimulationResult held = Simulate(s);  // default for a contact profile: kSustain
  // Held until every one of its 40 points is: then it rests on the surface (persistent contact,
  // the regime the sustained-contact rule ends in rather than an LCP of all points per step).
  EXPECT_EQ(held.summary.regime, Regime::kPersistentContact) << held.summary.message;
  EXPECT_THAT(held.summary.message, HasSubstr("all 40 contact points held in sustained contact"));
  EXPECT_GE(held.summary.sustained_contact_phases, 1);
  SimulateOptions o;
  o.zeno = ZenoRule::kStop;
  const SimulationResult stopped = Simulate(s, o);
  EXPECT_TRUE(stopped.summary.regime == Regime::kZeno ||
              stopped.summary.regime == Regime::kPersistentContact)
      << RegimeName(stopped.summary.regime) << ": " << stopped.summary.message;
  EXPECT_EQ(stopped.summary.sustained_contact_phases, 0);
  EXPECT_LT(stopped.summary.simulated_s, s.duration_s);
}

// A stand-in contact model: a slider with two contacts that close together after `tau_s` of
// each flight, with fixed kinematics. Whatever the flight, the surface meets the body then.
class FixedContacts final : public ContactModel {
 public:
  // gap_m: what the true surface says of each closed contact (0: on it, as the search claims).
  FixedContacts(State initial, double tau_s, ContactSet cs, int max_impacts, double gap_m = 0.0)
      : initial_(initial), tau_(tau_s), cs_(std::move(cs)), left_(max_impacts), gap_(gap_m) {}
  int dof() const override { return static_cast<int>(cs_.W_N.rows()); }
  int points() const override { return static_cast<int>(cs_.W_N.cols()); }
  std::vector<std::string> Built() const override { return {"test:fixed-contacts"}; }
  State Initial() override { return initial_; }
  std::optional<Hit> NextContact(const State&, double, double horizon,
                                 const HeldContacts&) override {
    if (left_-- <= 0 || tau_ > horizon) return std::nullopt;
    return Hit{tau_, 0, 0.0};
  }
  double WorstGap(const State&, double, bool* approaching) const override {
    *approaching = false;
    return 1;
  }
  std::vector<int> Closed(const State&, double, const Hit&, double,
                          double* deepest_m) const override {
    *deepest_m = 0;
    std::vector<int> all(static_cast<std::size_t>(points()));
    for (int i = 0; i < points(); ++i) all[static_cast<std::size_t>(i)] = i;
    return all;
  }
  double TrueGap(const State&, double, int) const override { return gap_; }
  ContactSet Kinematics(const State&, const std::vector<int>&, double) const override {
    return cs_;
  }

 private:
  State initial_;
  double tau_;
  ContactSet cs_;
  int left_;
  double gap_;
};

ContactSet RisingSurface() {  // one contact, the surface rising at 0.7 m/s (Fig. 1c)
  ContactSet cs;
  cs.W_N = Eigen::MatrixXd::Ones(1, 1);
  cs.W_T = Eigen::MatrixXd::Zero(1, 1);
  cs.wN_hat = Eigen::VectorXd::Constant(1, -0.7);
  cs.wT_hat = Eigen::VectorXd::Zero(1);
  return cs;
}

// The post-impact surface check fires on a contact the search placed off the true surface: a
// search that says "closed" where the profile is one 4 um tooth lower (issue 15's phantom ramp
// impacts) ends the run impact-check-failed with the state, before the impact is applied.
TEST(EventLoop, SurfaceCheckEndsARunWhoseContactIsAboveTheTrueSurface) {
  Scene s = SettlingBall();
  s.surface.kind = SurfaceKind::kIdeal;
  s.output.impacts = true;
  const Flight flight(s.load_N / s.body.mass_kg, false, s.numerics.rk4_step_s);
  for (const double gap : {4e-6, 2 * s.numerics.contact_tolerance_m}) {
    FixedContacts model(State{0, 0, 0.25, 0}, 1e-5, RisingSurface(), 1000, gap);
    const SimulationResult r = RunEventLoop(s, {}, model, flight, LoopPolicy{});
    EXPECT_EQ(r.summary.regime, Regime::kImpactCheckFailed) << gap;
    EXPECT_THAT(r.summary.message,
                HasSubstr("post-impact check failed at t = 1.0000000000000001e-05 s (1 contact)"));
    EXPECT_THAT(r.summary.message, HasSubstr("above the counter surface"));
    EXPECT_THAT(r.summary.message, HasSubstr("xdot = -0.2499999"));  // the state before the impact
    EXPECT_EQ(r.summary.impacts, 0);
  }
  // On the surface, or below it within the tolerance: the run goes on.
  for (const double gap :
       {0.0, s.numerics.contact_tolerance_m, -0.5 * s.numerics.penetration_tolerance_m}) {
    FixedContacts model(State{0, 0, 0.25, 0}, 1e-5, RisingSurface(), 5, gap);
    const SimulationResult r = RunEventLoop(s, {}, model, flight, LoopPolicy{});
    EXPECT_NE(r.summary.regime, Regime::kImpactCheckFailed) << gap << ": " << r.summary.message;
    EXPECT_EQ(r.summary.impacts, 5);
    ASSERT_EQ(r.impacts.size(), 5u);
    EXPECT_EQ(r.impacts[0].gap_m, std::vector<double>{gap});
  }
}

// A two-contact geometry (2 dof, facets of slope ~ -0.29 and -0.24 under a 10 m/s surface)
// whose frictional impact LCP at mu = 3.277, eps_T = 0.874 has no solution (Lemke ends on a
// secondary ray) while the frictionless one has: found by a random search over slider
// configurations, and checked here through ResolveImpact first.
struct Infeasible {
  Scene scene;
  ContactSet cs;
  Eigen::Vector2d qd;
  Infeasible() {
    scene.body.kind = BodyKind::kSlider;
    scene.body.mass_kg = 4e-5;
    scene.body.width_m = 0.01;
    scene.body.kl = 0.2;
    scene.contacts.kind = ContactsKind::kPair;
    scene.surface.kind = SurfaceKind::kSawtooth;
    scene.surface.xi_rad = 4 * M_PI / 180;
    scene.surface.tooth_height_m = 4e-6;
    scene.load_N = 2;
    scene.speed_m_s = 10;
    scene.restitution = {0.5, 0.87442987371166692};
    scene.friction = 3.2769734982593914;
    scene.duration_s = 1e-3;
    scene.output.channels = {"x"};
    scene.output.impacts = true;
    cs.W_N.resize(2, 2);
    cs.W_T.resize(2, 2);
    cs.wN_hat.resize(2);
    cs.wT_hat.resize(2);
    cs.W_N << 0.95941882689619895, 0.97313514738867168, -0.0026359474441975564,
        0.002562591876439058;
    cs.W_T << 0.28198495455807809, 0.23023463014244475, 0.0002415864962309576,
        0.0018164740411438208;
    cs.wN_hat << -2.819849545580781, -2.3023463014244476;
    cs.wT_hat << 9.5941882689619895, 9.7313514738867166;
    qd << -1.2841386599839073, 31.881322778669475;
  }
};

TEST(EventLoop, InfeasibleFrictionalImpactStopsOrFallsBackToFrictionless) {
  const Infeasible f;
  const Eigen::Vector2d Minv(1 / 4e-5, 1 / (4e-5 * (1e-4 + 4e-6) / 12));
  ImpactLaw law{0.5, f.scene.restitution.tangential, f.scene.friction};
  ASSERT_THAT(ResolveImpact(f.qd, Minv, f.cs, law).failure, HasSubstr("secondary ray"));
  law.mu = 0;
  ASSERT_EQ(ResolveImpact(f.qd, Minv, f.cs, law).failure, "");

  // The flight of 1 us before the impact lowers xdot by g tau = 5e4 m/s^2 x 1e-6 s.
  const double tau = 1e-6, g = f.scene.load_N / f.scene.body.mass_kg;
  const State start{0.0, 0.0, f.qd(0) + g * tau, f.qd(1)};
  const Flight flight(g, false, f.scene.numerics.rk4_step_s);
  {
    FixedContacts model(start, tau, f.cs, 1);
    LoopPolicy p;
    p.infeasible_friction = InfeasibleFrictionRule::kStop;
    const SimulationResult r = RunEventLoop(f.scene, {}, model, flight, p);
    EXPECT_EQ(r.summary.regime, Regime::kImpactCheckFailed);
    EXPECT_THAT(r.summary.message,
                HasSubstr("post-impact check failed at t = 9.9999999999999995e-07 s (2 contacts)"));
    EXPECT_THAT(r.summary.message, HasSubstr("secondary ray"));
    EXPECT_EQ(r.summary.impacts, 0);
  }
  {
    FixedContacts model(start, tau, f.cs, 1);
    LoopPolicy p;
    p.infeasible_friction = InfeasibleFrictionRule::kFrictionless;
    const SimulationResult r = RunEventLoop(f.scene, {}, model, flight, p);
    EXPECT_NE(r.summary.regime, Regime::kImpactCheckFailed) << r.summary.message;
    EXPECT_EQ(r.summary.impacts, 1);
    EXPECT_EQ(r.summary.frictionless_fallbacks, 1);
    ASSERT_EQ(r.impacts.size(), 1u);
    for (double lt : r.impacts[0].tangential_N_s) EXPECT_EQ(lt, 0.0);  // resolved without friction
    EXPECT_THAT(r.summary.warnings, testing::Contains(HasSubstr("resolved without friction")));
  }
}

TEST(EventLoop, PeriodicFlagAndSecondHalfMeansForAnyContactModel) {
  // A stand-in model that meets the body every tau (a surface rising at 0.7 m/s, as in Fig. 1c,
  // but with the contact time fixed instead of found): the loop sees impacts tau apart, so it
  // must call the run periodic and give tau as the mean period, whatever the model.
  Scene s = SettlingBall();
  s.surface.kind = SurfaceKind::kIdeal;
  s.duration_s = 1e-3;
  ContactSet cs;
  cs.W_N = Eigen::MatrixXd::Ones(1, 1);
  cs.W_T = Eigen::MatrixXd::Zero(1, 1);
  cs.wN_hat = Eigen::VectorXd::Constant(1, -0.7);
  cs.wT_hat = Eigen::VectorXd::Zero(1);
  const double tau = 1e-5;
  FixedContacts model(State{0, 0, 0.25, 0}, tau, cs, 1000);
  const Flight flight(s.load_N / s.body.mass_kg, false, s.numerics.rk4_step_s);
  const SimulationResult r = RunEventLoop(s, {}, model, flight, LoopPolicy{});
  ASSERT_EQ(r.summary.regime, Regime::kBouncing) << r.summary.message;
  // At k tau, k = 1..99, and k = 100 when the rounded sum of the flights stays within 1e-3 s.
  EXPECT_GE(r.summary.impacts, 99);
  EXPECT_LE(r.summary.impacts, 100);
  EXPECT_TRUE(r.summary.periodic);
  ASSERT_TRUE(r.summary.impact_period_s);
  // Impact times k tau are sums of tau, exact to a few ulp of 1e-3 s.
  EXPECT_NEAR(*r.summary.impact_period_s, tau, 1e-15);
}

}  // namespace
}  // namespace roughvib::sim::internal
