#include "fit/fit.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/binding.h"
#include "common/config.h"
#include "common/errors.h"
#include "model/model.h"

namespace roughvib::fit {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;
constexpr double kDeg = std::numbers::pi / 180.0;

Slider Sec6Slider() { return {0.002, 0.0109, 0.2, 0.25}; }

Series Synth(ModelKind m, double eps, double xi_deg, std::vector<double> loads,
             std::vector<double> speeds, double sigma, std::uint64_t seed) {
  SyntheticOptions o;
  o.model = m;
  o.eps = eps;
  o.xi_deg = xi_deg;
  o.slider = Sec6Slider();
  o.loads_N = std::move(loads);
  o.speeds_m_s = std::move(speeds);
  o.frequency_sigma_Hz = sigma;
  o.seed = seed;
  return MakeSyntheticSeries(o);
}

FitOptions XiOnly(double eps = 0.1) {
  FitOptions o;
  o.free = {"xi_deg"};
  o.fixed = {{"eps", eps}};
  return o;
}

// Through the typed accessor (FitResult::Estimate), by the name's enum.
const ParameterEstimate& Param(const FitResult& r, const std::string& n) {
  if (const ParameterEstimate* p = r.Estimate(ParameterNames().Parse(n, "parameter"))) return *p;
  throw std::runtime_error("no parameter " + n);
}

// Every parameter of a fit is reached by its enum, its row naming it as ParameterNames does;
// a result without a parameter table (a fit that failed before it) has none.
TEST(FitResult, EstimateGivesEachParameterByItsEnum) {
  const FitResult r =
      Fit({Synth(ModelKind::kEq40, 0.1, 2.0, {0.3, 0.45, 0.6}, {16}, 0.5, 7)}, XiOnly());
  ASSERT_TRUE(r.ok()) << r.message;
  for (Parameter p : {Parameter::kEps, Parameter::kXiDeg, Parameter::kKr, Parameter::kScale}) {
    const ParameterEstimate* e = r.Estimate(p);
    ASSERT_NE(e, nullptr) << ParameterNames().Name(p);
    EXPECT_EQ(e->parameter, p);
    EXPECT_EQ(e->name, ParameterNames().Name(p));
  }
  EXPECT_EQ(r.Estimate(Parameter::kXiDeg)->role, ParameterEstimate::Role::kFree);
  EXPECT_EQ(r.Estimate(Parameter::kEps)->role, ParameterEstimate::Role::kFixed);
  EXPECT_EQ(r.Estimate(Parameter::kEps)->value, 0.1);
  EXPECT_EQ(FitResult{}.Estimate(Parameter::kEps), nullptr);
  EXPECT_EQ(ParameterNames().Joined(), "eps, xi_deg, kr, scale");
}

// Section 6: eps = 0.1 fixed, xi fitted to the measured 145 Hz (m = 2 g, F = 0.45 N,
// v_s = 16 m/s, k_l = 0.2, k_r = 0.25). Eq. (40) inverted by hand:
//   tan(xi) = F K_eps K_lr / (4 m v_s f),  K_eps = 0.9/1.1,  K_lr = 1.79/1.04,
// so xi = atan(0.45 * 0.818182 * 1.721154 / (4 * 0.002 * 16 * 145)) = 1.955501 deg: slightly
// below the paper's 2 deg (which gives 141.77 Hz).
TEST(Fit, ShippedSection6SpecFitsXiJustBelowTwoDegrees) {
  const std::string spec_path = ROUGHVIB_SOURCE_DIR "/fits/paper-sec6-xi.json";
  FitOptions o =
      FitOptionsFromJson(config::ReadJsonFile(spec_path), spec_path, ROUGHVIB_SOURCE_DIR "/fits");
  FitResult r = FitFiles(o);
  ASSERT_TRUE(r.ok()) << r.message;
  const double K_eps = 0.9 / 1.1, K_lr = 1.79 / 1.04;
  const double xi_hand = std::atan(0.45 * K_eps * K_lr / (4 * 0.002 * 16 * 145.0)) / kDeg;
  const auto& xi = Param(r, "xi_deg");
  // One point, one parameter: the fit solves Eq. (40) exactly; 1e-9 relative is the solver's
  // convergence tolerance with margin.
  EXPECT_NEAR(xi.value, xi_hand, 1e-9 * xi_hand);
  EXPECT_NEAR(xi_hand, 1.955501, 1e-6);
  EXPECT_LT(xi.value, 2.0);
  EXPECT_TRUE(r.identifiable);
  EXPECT_EQ(r.dof, 0);
  ASSERT_TRUE(xi.stderr_.has_value());
  // With sigma_f = 5 Hz, the profile interval is where Eq. (40) gives 145 -+ 1.96 * 5 Hz.
  const double xi_lo =
      std::atan(0.45 * K_eps * K_lr / (4 * 0.002 * 16 * (145.0 + 1.959964 * 5))) / kDeg;
  const double xi_hi =
      std::atan(0.45 * K_eps * K_lr / (4 * 0.002 * 16 * (145.0 - 1.959964 * 5))) / kDeg;
  EXPECT_NEAR(xi.ci95.lo, xi_lo, 1e-6);
  EXPECT_NEAR(xi.ci95.hi, xi_hi, 1e-6);
  EXPECT_THAT(xi.conditional_on, HasSubstr("eps fixed at 0.1"));
  // kappa and the pinned number f m v_s / F = K_lr / (4 kappa) = 145 * 0.002 * 16 / 0.45.
  EXPECT_NEAR(r.kappa.value, std::tan(xi_hand * kDeg) / K_eps, 1e-9);
  ASSERT_EQ(r.pinned.size(), 1u);
  EXPECT_NEAR(r.pinned[0].value.value, 145.0 * 0.002 * 16 / 0.45, 1e-7);
  auto j = r.ToJson();
  for (const char* k : {"parameters", "kappa", "identifiable", "chi2", "dof", "residuals"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["parameters"]["xi_deg"].contains("ci95"));
  EXPECT_TRUE(j["parameters"]["xi_deg"].contains("stderr"));
}

TEST(Fit, RecoversXiFromALoadSeries) {
  Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.2, 0.3, 0.4, 0.5, 0.6, 0.7}, {16}, 2.0, 7);
  FitResult r = Fit({s}, XiOnly());
  ASSERT_TRUE(r.ok()) << r.message;
  const auto& xi = Param(r, "xi_deg");
  ASSERT_TRUE(xi.stderr_);
  EXPECT_NEAR(xi.value, 2.0, 4 * *xi.stderr_);
  EXPECT_LT(xi.ci95.lo, xi.value);
  EXPECT_GT(xi.ci95.hi, xi.value);
  // Nearly linear problem: profile and covariance intervals agree to a few percent of width.
  EXPECT_NEAR(xi.ci95.lo, xi.ci95_covariance.lo, 0.05 * (xi.ci95.hi - xi.ci95.lo));
  EXPECT_NEAR(xi.ci95.hi, xi.ci95_covariance.hi, 0.05 * (xi.ci95.hi - xi.ci95.lo));
  EXPECT_EQ(r.dof, 5);
  EXPECT_EQ(r.residuals.size(), 6u);
  EXPECT_THAT(r.FullReport(), HasSubstr("xi_deg"));
}

// Both free: the report says so up front, gives no standard errors for eps and xi (and never a
// bogus one), fits kappa with an interval and gives the eps-xi curve; nothing crashes.
TEST(Fit, BothFreeIsDiagnosedNotCrashed) {
  Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.2, 0.3, 0.4, 0.5, 0.6, 0.7}, {16}, 2.0, 11);
  FitOptions o;
  o.free = {"eps", "xi_deg"};
  FitResult r = Fit({s}, o);
  EXPECT_FALSE(r.identifiable);
  EXPECT_THAT(r.identifiability, HasSubstr("NOT IDENTIFIABLE"));
  EXPECT_THAT(r.identifiability, HasSubstr("kappa"));
  EXPECT_FALSE(r.covariance_computed);
  EXPECT_THAT(r.covariance_message, HasSubstr("Compute"));
  EXPECT_FALSE(Param(r, "eps").stderr_.has_value());
  EXPECT_FALSE(Param(r, "xi_deg").stderr_.has_value());
  EXPECT_LT(r.jacobian_rank, r.jacobian_columns);
  // eps: any value fits (xi compensates): the profile interval is open on both sides.
  EXPECT_TRUE(Param(r, "eps").ci95.lo_open);
  EXPECT_TRUE(Param(r, "eps").ci95.hi_open);
  // xi: only an upper limit (eps >= 0 means xi <= atan(kappa)).
  EXPECT_TRUE(Param(r, "xi_deg").ci95.lo_open);
  EXPECT_FALSE(Param(r, "xi_deg").ci95.hi_open);
  // kappa is identified; the eps = 0.1-fixed fit gives the same kappa and interval.
  ASSERT_TRUE(r.kappa.available && r.kappa.stderr_);
  FitResult ref = Fit({s}, XiOnly());
  EXPECT_NEAR(r.kappa.value, ref.kappa.value, 1e-8 * ref.kappa.value);
  EXPECT_NEAR(r.kappa.ci95.lo, ref.kappa.ci95.lo, 1e-7 * ref.kappa.value);
  EXPECT_NEAR(r.kappa.ci95.hi, ref.kappa.ci95.hi, 1e-7 * ref.kappa.value);
  EXPECT_NEAR(Param(r, "xi_deg").ci95.hi, std::atan(r.kappa.ci95.hi) / kDeg, 1e-5);
  ASSERT_EQ(r.eps_xi_curve.size(), 20u);
  EXPECT_NEAR(r.eps_xi_curve[2].xi_deg, Param(ref, "xi_deg").value, 1e-6);  // eps = 0.1
  auto j = r.ToJson();
  EXPECT_FALSE(j["identifiable"].get<bool>());
  EXPECT_TRUE(j["parameters"]["eps"]["stderr"].is_null());
  EXPECT_TRUE(j["parameters"]["eps"]["value"].is_null());
  EXPECT_TRUE(j["kappa"]["stderr"].is_number());
  EXPECT_THAT(r.FullReport(), HasSubstr("eps-xi curve of equal fit"));
}

// With a prior on eps, xi is reported conditional on it, with an interval.
TEST(Fit, PriorOnEpsMakesXiIdentifiable) {
  Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.2, 0.4, 0.6}, {8, 16, 24}, 2.0, 3);
  FitOptions o;
  o.free = {"xi_deg"};
  o.priors = {{"eps", {0.1, 0.05}}};
  FitResult r = Fit({s}, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.identifiable);
  EXPECT_TRUE(r.covariance_computed);
  const auto& eps = Param(r, "eps");
  const auto& xi = Param(r, "xi_deg");
  // The data say nothing about eps alone: its estimate and stderr are the prior's.
  EXPECT_NEAR(eps.value, 0.1, 1e-6);
  ASSERT_TRUE(eps.stderr_);
  EXPECT_NEAR(*eps.stderr_, 0.05, 1e-4);
  EXPECT_THAT(xi.conditional_on, HasSubstr("eps prior 0.1 +- 0.05"));
  ASSERT_TRUE(xi.stderr_);
  // xi's uncertainty is dominated by the prior on eps: wider than with eps fixed.
  FitResult fixed = Fit({s}, XiOnly());
  EXPECT_GT(*xi.stderr_, 3 * *Param(fixed, "xi_deg").stderr_);
  ASSERT_EQ(r.correlation.size(), 2u);
  EXPECT_GT(std::abs(r.correlation[0][1]), 0.9);
}

// Joint load + speed series with shared parameters; errors in variables.
TEST(Fit, JointLoadAndSpeedSeriesWithErrorsInVariables) {
  SyntheticOptions a;
  a.slider = Sec6Slider();
  a.loads_N = {0.2, 0.3, 0.4, 0.5, 0.6};
  a.speeds_m_s = {16};
  a.frequency_sigma_Hz = 2;
  a.load_sigma_N = 0.01;
  a.seed = 5;
  a.name = "load";
  SyntheticOptions b = a;
  b.loads_N = {0.45};
  b.speeds_m_s = {8, 12, 16, 20, 24};
  b.load_sigma_N = 0;
  b.speed_sigma_m_s = 0.2;
  b.seed = 6;
  b.name = "speed";
  FitResult r = Fit({MakeSyntheticSeries(a), MakeSyntheticSeries(b)}, XiOnly());
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.n_points, 10u);
  EXPECT_EQ(r.n_residuals, 20u);   // 10 frequencies + 5 loads + 5 speeds
  EXPECT_EQ(r.n_parameters, 11u);  // xi + 5 true loads + 5 true speeds
  EXPECT_EQ(r.dof, 9);
  const auto& xi = Param(r, "xi_deg");
  EXPECT_NEAR(xi.value, 2.0, 4 * *xi.stderr_);
  ASSERT_TRUE(r.residuals[0].load_true_N.has_value());
  EXPECT_FALSE(r.residuals[0].speed_true_m_s.has_value());
  ASSERT_TRUE(r.residuals[5].speed_true_m_s.has_value());
  // Errors in the load widen xi's interval relative to ignoring them.
  FitOptions no_eiv = XiOnly();
  no_eiv.errors_in_variables = false;
  FitResult plain = Fit({MakeSyntheticSeries(a), MakeSyntheticSeries(b)}, no_eiv);
  EXPECT_GT(*xi.stderr_, *Param(plain, "xi_deg").stderr_);
}

TEST(Fit, HuberLossResistsAnOutlier) {
  Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8}, {16}, 1.0, 9);
  s.points[3].frequency_Hz += 60;  // a 60-sigma outlier (e.g. a spindle harmonic picked)
  FitOptions sq = XiOnly();
  FitOptions hu = XiOnly();
  hu.loss = ParseLoss("huber:1");
  const double xi_sq = Param(Fit({s}, sq), "xi_deg").value;
  FitResult rh = Fit({s}, hu);
  const double xi_hu = Param(rh, "xi_deg").value;
  EXPECT_LT(std::abs(xi_hu - 2.0), 0.3 * std::abs(xi_sq - 2.0));
}

TEST(Fit, ScaledSigmasMultiplyTheCovarianceByReducedChi2) {
  Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.2, 0.3, 0.4, 0.5, 0.6, 0.7}, {16}, 2.0, 13);
  for (auto& p : s.points) p.frequency_sigma_Hz *= 10;  // sigmas too large by 10
  FitOptions abs = XiOnly(), scaled = XiOnly();
  scaled.sigma_mode = SigmaMode::kScaled;
  FitResult ra = Fit({s}, abs), rs = Fit({s}, scaled);
  ASSERT_TRUE(ra.reduced_chi2);
  EXPECT_NEAR(*Param(rs, "xi_deg").stderr_,
              *Param(ra, "xi_deg").stderr_ * std::sqrt(*ra.reduced_chi2), 1e-12);
}

TEST(Fit, KrFreeWithXiIsNotIdentifiable) {
  Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.2, 0.4, 0.6}, {16}, 2.0, 17);
  FitOptions o = XiOnly();
  o.free = {"xi_deg", "kr"};
  FitResult r = Fit({s}, o);
  EXPECT_FALSE(r.identifiable);
  EXPECT_FALSE(r.kappa.identifiable);
  EXPECT_FALSE(Param(r, "kr").stderr_.has_value());
  // The pinned number is still there.
  ASSERT_EQ(r.pinned.size(), 1u);
  EXPECT_TRUE(r.pinned[0].value.ci95.valid);
}

TEST(Fit, EveryModelRecoversItsOwnTruthAndScaleAloneIsIdentifiable) {
  for (ModelKind m : {ModelKind::kEq8, ModelKind::kEq28, ModelKind::kEq40}) {
    Series s = Synth(m, 0.2, 3.0, {0.2, 0.4, 0.6}, {10, 20}, 1.0, 21);
    FitOptions o = XiOnly(0.2);
    o.model = m;
    FitResult r = Fit({s}, o);
    ASSERT_TRUE(r.ok()) << ModelName(m) << ": " << r.message;
    EXPECT_NEAR(Param(r, "xi_deg").value, 3.0, 4 * *Param(r, "xi_deg").stderr_) << ModelName(m);
  }
  // eps and xi fixed, the frequency scale free: identifiable, and 1 for data from the model.
  Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.2, 0.4, 0.6}, {10, 20}, 1.0, 22);
  FitOptions o;
  o.fixed = {{"eps", 0.1}, {"xi_deg", 2.0}};
  o.free = {"scale"};
  FitResult r = Fit({s}, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_TRUE(r.identifiable);
  EXPECT_NEAR(Param(r, "scale").value, 1.0, 4 * *Param(r, "scale").stderr_);
  EXPECT_EQ(r.kappa.ci95.method, "fixed");
}

TEST(Fit, CauchyLossAlsoResistsAnOutlier) {
  Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8}, {16}, 1.0, 9);
  s.points[3].frequency_Hz += 60;
  FitOptions sq = XiOnly(), ca = XiOnly();
  ca.loss = ParseLoss("cauchy:1");
  const double xi_sq = Param(Fit({s}, sq), "xi_deg").value;
  const double xi_ca = Param(Fit({s}, ca), "xi_deg").value;
  EXPECT_LT(std::abs(xi_ca - 2.0), 0.3 * std::abs(xi_sq - 2.0));
}

// ---- Bad input: clear errors or a failed fit saying why ----

TEST(FitBadInput, FewerPointsThanFreeParameters) {
  Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.45}, {16}, 2.0, 1);
  FitOptions o = XiOnly();
  o.fixed.clear();
  o.free = {"eps", "xi_deg"};
  try {
    Fit({s}, o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("1 point(s) cannot determine 2 free parameters (eps, xi_deg)"));
  }
}

TEST(FitBadInput, ZeroOrNegativeSigmaNanAndNonPositiveLoadOrSpeed) {
  struct Case {
    void (*spoil)(SeriesPoint&);
    const char* message;
  };
  const Case cases[] = {
      {[](SeriesPoint& p) { p.frequency_sigma_Hz = 0; },
       "frequency_sigma_Hz = 0 Hz must be finite and > 0"},
      {[](SeriesPoint& p) { p.frequency_sigma_Hz = -1; },
       "frequency_sigma_Hz = -1 Hz must be finite and > 0"},
      {[](SeriesPoint& p) { p.frequency_Hz = NAN; },
       "frequency_Hz = nan Hz must be finite and > 0"},
      {[](SeriesPoint& p) { p.load_N = 0; }, "load_N = 0 N must be finite and > 0"},
      {[](SeriesPoint& p) { p.speed_m_s = -16; }, "speed_m_s = -16 m/s must be finite and > 0"},
      {[](SeriesPoint& p) { p.load_sigma_N = 0.0; }, "load_sigma_N = 0 N must be finite and > 0"},
  };
  for (const auto& c : cases) {
    Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.2, 0.4}, {16}, 2.0, 1);
    c.spoil(s.points[1]);
    try {
      Fit({s}, XiOnly());
      ADD_FAILURE() << "no error for " << c.message;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.message));
      EXPECT_THAT(e.what(), HasSubstr("point 2"));  // names the point
    }
  }
}

TEST(FitBadInput, FixedParameterOutOfBounds) {
  Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.2, 0.4}, {16}, 2.0, 1);
  FitOptions o = XiOnly(1.0);
  try {
    Fit({s}, o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("fixed eps = 1 is outside its bounds 0 <= eps < 1"));
  }
  o = XiOnly();
  o.fixed.clear();
  o.free = {"eps"};
  o.fixed["xi_deg"] = 50;
  EXPECT_THROW(
      {
        try {
          Fit({s}, o);
        } catch (const Error& e) {
          EXPECT_THAT(e.what(),
                      HasSubstr("fixed xi_deg = 50 deg is outside its bounds 0 < xi_deg < 45 deg"));
          throw;
        }
      },
      Error);
}

TEST(FitBadInput, ParameterNeitherFreeNorFixedAndBothFreeAndFixed) {
  Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.2, 0.4}, {16}, 2.0, 1);
  FitOptions o;
  o.free = {"xi_deg"};
  EXPECT_THROW(
      {
        try {
          Fit({s}, o);
        } catch (const Error& e) {
          EXPECT_THAT(e.what(), HasSubstr("parameter eps is neither free nor fixed"));
          throw;
        }
      },
      Error);
  o.fixed = {{"xi_deg", 2.0}, {"eps", 0.1}};
  EXPECT_THROW(
      {
        try {
          Fit({s}, o);
        } catch (const Error& e) {
          EXPECT_THAT(e.what(), HasSubstr("xi_deg is both free (or has a prior) and fixed"));
          throw;
        }
      },
      Error);
}

// Eq. (40) with eps = 0.1 cannot go below F K_eps K_lr / (4 m v_s tan 45 deg) = 4.36 Hz at
// 0.45 N and 16 m/s: data at 2 Hz press xi against 45 deg and the fit fails, saying why.
TEST(FitBadInput, ModelThatCannotReachTheDataFails) {
  Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.40, 0.45, 0.5}, {16}, 0.05, 1);
  for (auto& p : s.points) p.frequency_Hz = 2.0 + 0.01 * p.load_N;
  FitResult r = Fit({s}, XiOnly());
  EXPECT_FALSE(r.ok());
  EXPECT_THAT(r.message, HasSubstr("the model cannot reach the data: xi_deg = 45"));
  EXPECT_THAT(r.message, HasSubstr("pressed against its bound"));
  EXPECT_TRUE(Param(r, "xi_deg").at_bound);
  EXPECT_EQ(r.ToJson()["status"], "failed");
}

TEST(FitBadInput, IncompleteSlider) {
  Series s = Synth(ModelKind::kEq40, 0.1, 2.0, {0.2, 0.4}, {16}, 2.0, 1);
  s.slider.mass_kg.reset();
  s.source = "s.csv";
  try {
    Fit({s}, XiOnly());
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("s.csv: the slider is incomplete; missing: mass_kg (--mass-kg)"));
  }
}

}  // namespace
}  // namespace roughvib::fit
