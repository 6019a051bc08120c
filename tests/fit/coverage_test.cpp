// Validation of the intervals on synthetic data with known truth (the "Validation").
#include <chrono>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "fit/fit.h"

namespace roughvib::fit {
namespace {

struct Tally {
  int n = 0, cover_profile = 0, cover_cov = 0;
  double sum = 0, sum_sq = 0, sum_stderr = 0;
  void Add(const ParameterEstimate& p, double truth) {
    ++n;
    cover_profile += p.ci95.lo <= truth && truth <= p.ci95.hi;
    cover_cov += p.ci95_covariance.lo <= truth && truth <= p.ci95_covariance.hi;
    sum += p.value;
    sum_sq += p.value * p.value;
    sum_stderr += *p.stderr_;
  }
  double mean() const { return sum / n; }
  double sd() const { return std::sqrt((sum_sq - sum * sum / n) / (n - 1)); }
};

const ParameterEstimate& Xi(const FitResult& r) { return r.parameters[1]; }

// 1000 replicates of a 10-point load series at 16 m/s (Section 6 slider, eps = 0.1 fixed, true
// xi = 2 deg, sigma_f = 3 Hz), fixed seeds 1..1000. Both the profile-likelihood and the
// covariance 95% intervals are checked (each fit computes both; together < 1 s here).
//
// Tolerance: the number of covering intervals is Binomial(1000, 0.95): mean 950, standard
// deviation sqrt(1000 * 0.95 * 0.05) = 6.9, so 93-97% (930..970) is +-2.9 standard deviations:
// a correct method fails this check with probability ~0.4%, and the seeds are fixed, so the test
// is deterministic. A method whose true coverage were 91% or 99% would fail it with probability
// > 99%.
// Bias: the mean of 1000 estimates has standard error sd / sqrt(1000); we require
// |mean - truth| < 3 of those (and the mean reported stderr to match the spread within 10%: the
// spread of a sample standard deviation of 1000 values is 2.2%, the rest allows for the
// curvature of 1/tan(xi)).
TEST(Coverage, ThousandReplicatesOfALoadSeries) {
  const double truth = 2.0;
  Tally t;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t seed = 1; seed <= 1000; ++seed) {
    SyntheticOptions s;
    s.eps = 0.1;
    s.xi_deg = truth;
    s.slider = {0.002, 0.0109, 0.2, 0.25};
    s.loads_N = {0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65};
    s.speeds_m_s = {16};
    s.frequency_sigma_Hz = 3.0;
    s.seed = seed;
    FitOptions o;
    o.free = {"xi_deg"};
    o.fixed = {{"eps", 0.1}};
    FitResult r = Fit({MakeSyntheticSeries(s)}, o);
    ASSERT_TRUE(r.ok()) << "seed " << seed << ": " << r.message;
    ASSERT_TRUE(Xi(r).stderr_.has_value());
    ASSERT_FALSE(Xi(r).ci95.lo_open || Xi(r).ci95.hi_open);
    t.Add(Xi(r), truth);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "1000 fits in %.2f s; coverage profile %.1f%%, covariance %.1f%%; mean %.6f, sd "
      "%.6f, mean stderr %.6f\n",
      secs, 0.1 * t.cover_profile, 0.1 * t.cover_cov, t.mean(), t.sd(), t.sum_stderr / t.n);
  EXPECT_GE(t.cover_profile, 930);
  EXPECT_LE(t.cover_profile, 970);
  EXPECT_GE(t.cover_cov, 930);
  EXPECT_LE(t.cover_cov, 970);
  EXPECT_LT(std::abs(t.mean() - truth), 3 * t.sd() / std::sqrt(1000.0));
  EXPECT_NEAR(t.sum_stderr / t.n, t.sd(), 0.1 * t.sd());
}

// Both free: kappa is what is identified; its profile interval covers the true kappa.
// 1000 replicates, same tolerance argument as above.
TEST(Coverage, KappaWithBothFree) {
  const double eps = 0.3, xi_deg = 3.0;
  const double kappa = std::tan(xi_deg * M_PI / 180) / ((1 - eps) / (1 + eps));
  int cover = 0, n = 0;
  for (std::uint64_t seed = 1; seed <= 1000; ++seed) {
    SyntheticOptions s;
    s.eps = eps;
    s.xi_deg = xi_deg;
    s.slider = {0.002, 0.0109, 0.2, 0.25};
    s.loads_N = {0.3, 0.45, 0.6};
    s.speeds_m_s = {10, 16, 22};
    s.frequency_sigma_Hz = 2.0;
    s.seed = 5000 + seed;
    FitOptions o;
    o.free = {"eps", "xi_deg"};
    o.profile = false;  // the flat eps/xi profiles are not under test here; kappa's is
    FitResult r = Fit({MakeSyntheticSeries(s)}, o);
    ASSERT_FALSE(r.identifiable);
    ASSERT_TRUE(r.kappa.ci95.valid);
    ++n;
    cover += r.kappa.ci95.lo <= kappa && kappa <= r.kappa.ci95.hi;
  }
  std::printf("kappa coverage %.1f%% of %d\n", 100.0 * cover / n, n);
  EXPECT_GE(cover, 930);
  EXPECT_LE(cover, 970);
}

// Errors in variables: loads known to 0.02 N only (a 4-10% error at these loads, which dominates
// the 3 Hz frequency noise). 1000 replicates, covariance intervals (profiles re-optimise the 10
// true loads at every step and would take ~20 s here; the profile machinery is covered above).
// Same binomial tolerance. Ignoring the load errors must undercover clearly: a check that the
// errors-in-variables residuals matter.
TEST(Coverage, ErrorsInVariablesCovarianceIntervals) {
  int cover = 0, cover_naive = 0;
  for (std::uint64_t seed = 1; seed <= 1000; ++seed) {
    SyntheticOptions s;
    s.eps = 0.1;
    s.xi_deg = 2.0;
    s.slider = {0.002, 0.0109, 0.2, 0.25};
    s.loads_N = {0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65};
    s.speeds_m_s = {16};
    s.frequency_sigma_Hz = 3.0;
    s.load_sigma_N = 0.02;
    s.seed = 9000 + seed;
    const Series series = MakeSyntheticSeries(s);
    FitOptions o;
    o.free = {"xi_deg"};
    o.fixed = {{"eps", 0.1}};
    o.profile = false;
    FitResult r = Fit({series}, o);
    ASSERT_TRUE(r.ok()) << r.message;
    const auto& xi = r.parameters[1];
    cover += xi.ci95.lo <= 2.0 && 2.0 <= xi.ci95.hi;
    o.errors_in_variables = false;
    FitResult n = Fit({series}, o);
    cover_naive += n.parameters[1].ci95.lo <= 2.0 && 2.0 <= n.parameters[1].ci95.hi;
  }
  std::printf("errors in variables: coverage %.1f%%, ignoring load errors %.1f%%\n", 0.1 * cover,
              0.1 * cover_naive);
  EXPECT_GE(cover, 930);
  EXPECT_LE(cover, 970);
  EXPECT_LT(cover_naive, 900);
}

}  // namespace
}  // namespace roughvib::fit
