#include "fit/fit.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "common/errors.h"
#include "common/format.h"
#include "common/statistics.h"
#include "fit/internal/engine.h"

namespace roughvib::fit {

using namespace internal;  // Engine, Coord, CoordSetting: fit.cpp is their one user

namespace {

using Settings = std::array<CoordSetting, kNumCoords>;

// 1.96: the two-sided 95% quantile of the standard normal distribution.
constexpr double kZ95 = 1.959963984540054;

Settings BaseSettings(const FitOptions& o) {
  Settings cs;
  for (int c = 0; c < 4; ++c) {
    const std::string n = kCoordNames[c];
    Range r = PhysicalRange(n);
    double lo = r.lower, hi = r.upper;
    bool lo_ex = r.lower_exclusive, hi_ex = r.upper_exclusive;
    if (auto it = o.bounds.find(n); it != o.bounds.end()) {
      if (it->second.first > lo) {
        lo = it->second.first;
        lo_ex = false;
      }
      if (it->second.second < hi) {
        hi = it->second.second;
        hi_ex = false;
      }
    }
    if (!std::isfinite(hi)) hi = 1e12;
    cs[c].lo_user = lo;
    cs[c].hi_user = hi;
    cs[c].lo = ToInternal(c, lo_ex ? lo + kBoundMargin : lo);
    cs[c].hi = ToInternal(c, hi_ex ? hi - kBoundMargin : hi);
    cs[c].free = std::find(o.free.begin(), o.free.end(), n) != o.free.end() || o.priors.count(n);
    if (auto it = o.priors.find(n); it != o.priors.end()) cs[c].prior = it->second;
  }
  return cs;
}

double Clamp(double x, const CoordSetting& s) { return std::min(std::max(x, s.lo), s.hi); }

bool AtBound(double x, const CoordSetting& s) {
  const double tol = 1e-7 * (s.hi - s.lo);
  return x <= s.lo + tol || x >= s.hi - tol;
}

// What the stages after the main solve share. References live as long as the Fit() call.
struct FitContext {
  const FitOptions& options;
  const std::vector<Series>& series;  // sliders completed
  const Settings& cs;                 // the main fit's settings
  bool kr_shared;                     // one k_r for all series (free or fixed), else each slider's
  size_t n_unpinned;                  // free coordinates without a prior
  double kappa0;                      // the starting kappa (SetStartingValues)
  double var_scale;                   // 1, or the reduced chi-square (sigma_mode "scaled")
  double threshold;                   // objective rise that bounds a 95% profile interval
};

// The series as fitted: copies with their sliders completed from options.slider and their points
// validated (throws roughvib::Error). Adds their points to *n_points.
std::vector<Series> PrepareSeries(const std::vector<Series>& series_in, const FitOptions& options,
                                  size_t* n_points) {
  std::vector<Series> series = series_in;
  for (auto& s : series) {
    CompleteSlider(s, options.slider);
    ValidatePoints(s);
    *n_points += s.points.size();
  }
  return series;
}

// The value coordinate c is fixed at, starts from or has its prior mean at (in that precedence),
// in internal units; nullopt when the options give none.
std::optional<double> GivenValue(const FitOptions& options, int c) {
  const std::string n = kCoordNames[c];
  if (auto it = options.fixed.find(n); it != options.fixed.end()) return ToInternal(c, it->second);
  if (auto it = options.initial.find(n); it != options.initial.end())
    return ToInternal(c, it->second);
  if (auto it = options.priors.find(n); it != options.priors.end())
    return ToInternal(c, it->second.mean);
  return std::nullopt;
}

// The names of the free coordinates; counts those with a prior and those without.
std::vector<std::string> FreeNames(const Settings& cs, size_t* n_prior, size_t* n_unpinned) {
  std::vector<std::string> free_names;
  for (int c = 0; c < 4; ++c)
    if (cs[c].free) {
      free_names.push_back(kCoordNames[c]);
      if (cs[c].prior)
        ++*n_prior;
      else
        ++*n_unpinned;
    }
  return free_names;
}

// Throws roughvib::Error when the points and priors are fewer than the free parameters.
void CheckDetermined(const std::vector<std::string>& free_names, size_t n_points, size_t n_prior) {
  if (n_points + n_prior < free_names.size()) {
    std::string names;
    for (const auto& n : free_names) names += (names.empty() ? "" : ", ") + n;
    throw Error("fit: " + std::to_string(n_points) + " point(s)" +
                (n_prior ? " and " + std::to_string(n_prior) + " prior(s)" : "") +
                " cannot determine " + std::to_string(free_names.size()) + " free parameters (" +
                names + "): give more points, fix parameters, or give priors");
  }
}

// Starting values (internal units, clamped to the bounds) into cs; returns the starting kappa.
// In Eqs. (8), (28), (40) the data pin g = f m v_s / (F K_lr^a / c) = scale / kappa: kappa0 is
// the starting scale over the geometric mean of g. eps starts from the given value, else from
// xi and kappa0 (K_eps = tan(xi) / kappa, Eq. (5) inverted), else at 0.5; xi from the given
// value, else from eps and kappa0.
double SetStartingValues(const std::vector<Series>& series, const FitOptions& options,
                         size_t n_points, Settings& cs) {
  double log_g = 0;
  for (const auto& s : series)
    for (const auto& p : s.points)
      log_g += std::log(
          p.frequency_Hz * *s.slider.mass_kg * p.speed_m_s /
          (p.load_N * PinnedFactor(options.model,
                                   model::KLr(*s.slider.kl,
                                              GivenValue(options, kKr).value_or(*s.slider.kr)))));
  const double scale0 = GivenValue(options, kScale).value_or(1.0);
  const double kappa0 = scale0 / std::exp(log_g / n_points);
  cs[kScale].value = Clamp(scale0, cs[kScale]);
  cs[kKr].value = Clamp(GivenValue(options, kKr).value_or(*series.front().slider.kr), cs[kKr]);
  if (GivenValue(options, kEps)) {
    cs[kEps].value = Clamp(*GivenValue(options, kEps), cs[kEps]);
  } else if (GivenValue(options, kXi)) {
    const double K = std::tan(*GivenValue(options, kXi)) / kappa0;  // K_eps = tan(xi) / kappa
    cs[kEps].value = Clamp(model::KEps(K), cs[kEps]);  // Eq. (5) inverted: K_eps is its own inverse
  } else {
    cs[kEps].value = Clamp(0.5, cs[kEps]);
  }
  cs[kXi].value = Clamp(
      GivenValue(options, kXi).value_or(std::atan(kappa0 * model::KEps(cs[kEps].value))), cs[kXi]);
  cs[kKappa].value = kappa0;
  cs[kKappa].free = false;
  return kappa0;
}

// The main solve's outcome in R: the solver summary, the objective, chi-square (data and all),
// dof, reduced chi-square, p-value, AIC = chi2 + 2 k, BIC = chi2 + k ln n, and the status:
// failed when Ceres did not converge or the objective is not finite at the solution.
void RecordSolution(const ceres::Solver::Summary& summary, Engine& eng, FitResult& R) {
  R.solver_termination = ceres::TerminationTypeToString(summary.termination_type);
  R.solver_iterations = static_cast<int>(summary.iterations.size());
  R.initial_cost = summary.initial_cost;
  R.final_cost = summary.final_cost;
  R.solver_brief = summary.BriefReport();
  R.objective = eng.Objective();
  eng.Chi2(&R.chi2_data, &R.chi2);
  R.n_residuals = eng.n_residuals();
  R.n_parameters = eng.free().size() + eng.n_nuisance();
  R.dof = static_cast<int>(R.n_residuals) - static_cast<int>(R.n_parameters);
  if (R.dof > 0) {
    R.reduced_chi2 = R.chi2 / R.dof;
    R.p_value = ChiSquareSurvival(R.chi2, R.dof);
  }
  {  // fit.h: ours with known sigmas, and lmfit's with one estimated sigma
    const double n = static_cast<double>(R.n_residuals), k = static_cast<double>(R.n_parameters);
    R.aic = R.chi2 + 2.0 * k;
    R.bic = R.chi2 + k * std::log(n);
    const double fit_term = n * std::log(std::max(R.chi2, 1e-300) / n);
    R.aic_lmfit = fit_term + 2.0 * k;
    R.bic_lmfit = fit_term + k * std::log(n);
  }
  R.status = FitResult::Status::kConverged;
  R.message = "converged";
  if (summary.termination_type != ceres::CONVERGENCE &&
      summary.termination_type != ceres::USER_SUCCESS) {
    R.status = FitResult::Status::kFailed;
    R.message = "the solver did not converge: " + summary.message;
  }
  if (!std::isfinite(R.objective)) {
    R.status = FitResult::Status::kFailed;
    R.message =
        "the objective is not finite at the solution (a residual (value - model) / sigma or "
        "its square overflowed: check that the sigmas, the priors' too, are not tiny)";
  }
}

// Numerical identifiability: the singular values of the column-scaled Jacobian at the solution,
// its rank (singular values above 1e-7 of the largest) and, when rank-deficient, the null
// direction; a rank-deficient Jacobian clears R.identifiable (set before from the structure),
// with a warning when the structure alone would have allowed the fit.
void CheckJacobianRank(Engine& eng, FitResult& R) {
  Eigen::MatrixXd J = eng.Jacobian();
  R.jacobian_columns = static_cast<int>(J.cols());
  if (J.cols() == 0) return;
  Eigen::VectorXd norms = J.colwise().norm();
  for (int k = 0; k < J.cols(); ++k)
    if (norms(k) > 0) J.col(k) /= norms(k);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  for (int k = 0; k < sv.size(); ++k) R.singular_values.push_back(sv(k));
  R.jacobian_rank = 0;
  for (int k = 0; k < sv.size(); ++k)
    if (sv(k) > 1e-7 * sv(0)) ++R.jacobian_rank;
  if (J.rows() < J.cols()) R.jacobian_rank = std::min<int>(R.jacobian_rank, J.rows());
  if (R.jacobian_rank < J.cols()) {
    const Eigen::VectorXd v = svd.matrixV().col(J.cols() - 1);
    for (size_t k = 0; k < eng.free().size(); ++k)
      R.null_direction.emplace_back(kCoordNames[eng.free()[k]], v(k));
    if (R.identifiable)
      R.warnings.push_back("the Jacobian is numerically rank-deficient (rank " +
                           std::to_string(R.jacobian_rank) + " of " + std::to_string(J.cols()) +
                           ") although the model is structurally "
                           "identifiable: the data do not constrain the fit");
    R.identifiable = false;
  }
}

// What the estimates are conditional on, e.g. "eps fixed at 0.1; xi_deg prior 10 +- 2" (k_r and
// scale only when the options name them).
std::string ConditionalOn(const Settings& cs, const FitOptions& options) {
  std::string conditional;
  for (int c = 0; c < 4; ++c) {
    const std::string n = kCoordNames[c];
    if (c == kKr && !cs[c].free && !options.fixed.count("kr")) continue;
    if (c == kScale && !cs[c].free && !options.fixed.count("scale")) continue;
    if (!cs[c].free)
      conditional += (conditional.empty() ? "" : "; ") + n + " fixed at " +
                     FormatNumber(ToUser(c, cs[c].value), 10) +
                     (UnitOf(n).empty() ? "" : " " + UnitOf(n));
    else if (cs[c].prior)
      conditional += (conditional.empty() ? "" : "; ") + n + " prior " +
                     FormatNumber(cs[c].prior->mean) + " +- " + FormatNumber(cs[c].prior->sigma);
  }
  return conditional;
}

// "eps, xi_deg": the free coordinates without a prior.
std::string UnpinnedNames(const Settings& cs) {
  std::string unpinned_names;
  for (int c = 0; c < 4; ++c)
    if (cs[c].free && !cs[c].prior)
      unpinned_names += (unpinned_names.empty() ? "" : ", ") + std::string(kCoordNames[c]);
  return unpinned_names;
}

// The up-front identifiability statement: structural (Eqs. (8), (28), (40) see eps and xi only
// through kappa, k_r and scale only through K_lr * scale) or numerical (CheckJacobianRank).
std::string IdentifiabilityStatement(const FitResult& R, size_t n_unpinned,
                                     const std::string& unpinned_names,
                                     const std::string& conditional) {
  if (!R.identifiable && n_unpinned > 1) {
    return "NOT IDENTIFIABLE: " + unpinned_names +
           " are free together, but in Eqs. (8), (28), (40) eps and xi enter only through kappa = "
           "tan(xi)/K_eps (and k_r, scale only through K_lr * scale): the Jacobian is "
           "rank-deficient "
           "(rank " +
           std::to_string(R.jacobian_rank) + " of " + std::to_string(R.jacobian_columns) +
           "). A frequency series pins one number, f m v_s / F = scale K_lr^a / (c kappa) (Eq. "
           "(40): "
           "K_lr / (4 kappa)). Reported: kappa with its interval and the eps-xi curve of equal "
           "fit; "
           "no standard errors for the confounded parameters. Fix one of them or give it a prior "
           "to "
           "report the other conditional on that choice.";
  }
  if (R.identifiable) {
    return "identifiable" +
           (conditional.empty() ? std::string() : ", conditional on: " + conditional) +
           " (eps and xi enter the model only through kappa = tan(xi)/K_eps)";
  }
  return "not identifiable numerically: see warnings";
}

// The covariance `cov` of the free coordinates `fr` (always computed, so that its verdict is
// reported), kept only for an identifiable fit: times var_scale, in user units (xi in deg), with
// the correlation matrix.
void RecordCovariance(const CovarianceOutcome& cov, const std::vector<int>& fr, double var_scale,
                      FitResult& R) {
  R.covariance_computed = cov.computed && R.identifiable;
  R.covariance_message = cov.message;
  if (cov.computed && !R.identifiable) {
    R.covariance_message +=
        "; discarded: the parameters are structurally not identifiable, so the numbers would be "
        "round-off";
  }
  if (!R.covariance_computed || fr.empty()) return;
  Eigen::MatrixXd C = cov.cov * var_scale;
  for (size_t i = 0; i < fr.size(); ++i)
    for (size_t j = 0; j < fr.size(); ++j) C(i, j) = ToUser(fr[i], ToUser(fr[j], C(i, j)));
  for (size_t i = 0; i < fr.size(); ++i) {
    R.covariance_names.push_back(kCoordNames[fr[i]]);
    std::vector<double> crow, rrow;
    for (size_t j = 0; j < fr.size(); ++j) {
      crow.push_back(C(i, j));
      rrow.push_back(C(i, j) / std::sqrt(C(i, i) * C(j, j)));
    }
    R.covariance.push_back(crow);
    R.correlation.push_back(rrow);
  }
}

// The parameter table (eps, xi_deg, kr, scale) into R.parameters: value, role, bounds, standard
// error and value +- 1.96 stderr from the covariance, and the 95% interval from the profile
// likelihood (options.profile) or else the covariance. The profiles leave the engine at the
// optimum; their warnings go to *warnings.
void ParameterTable(const FitContext& ctx, Engine& eng, const std::string& conditional,
                    FitResult& R, std::vector<std::string>* warnings) {
  const Settings& cs = ctx.cs;
  const auto& fr = eng.free();
  // Coordinates 0-3 are the parameters, in ParameterNames' order (internal/engine.h).
  constexpr Parameter kParameterOf[] = {Parameter::kEps, Parameter::kXiDeg, Parameter::kKr,
                                        Parameter::kScale};
  for (int c = 0; c < 4; ++c) {
    ParameterEstimate p;
    p.parameter = kParameterOf[c];
    p.name = kCoordNames[c];
    p.unit = UnitOf(p.name);
    p.role = !cs[c].free   ? ParameterEstimate::Role::kFixed
             : cs[c].prior ? ParameterEstimate::Role::kPrior
                           : ParameterEstimate::Role::kFree;
    p.value = ToUser(c, eng.value(c));
    p.lower = cs[c].lo_user;
    p.upper = cs[c].hi_user;
    if (c == kKr && !ctx.kr_shared) p.value = *ctx.series.front().slider.kr;
    if (!cs[c].free) {
      p.ci95 = {true, p.value, p.value, false, false, "fixed", ""};
      p.ci95_covariance = p.ci95;
      p.stderr_ = 0.0;
      if (c == kKr && !ctx.kr_shared) p.ci95.note = "each series' slider value";
      R.parameters.push_back(p);
      continue;
    }
    p.identifiable = R.identifiable || cs[c].prior.has_value();
    if (ctx.n_unpinned > 1 && !cs[c].prior) p.identifiable = false;
    p.at_bound = AtBound(eng.value(c), cs[c]);
    p.conditional_on = conditional;
    const auto k = std::find(fr.begin(), fr.end(), c) - fr.begin();
    if (R.covariance_computed) {
      p.stderr_ = std::sqrt(R.covariance[k][k]);
      p.ci95_covariance = {true,
                           p.value - kZ95 * *p.stderr_,
                           p.value + kZ95 * *p.stderr_,
                           false,
                           false,
                           "covariance",
                           ""};
    } else {
      p.ci95_covariance.note = "no covariance: " + R.covariance_message;
    }
    if (ctx.options.profile) {
      // First step of the profile search: the standard error, else 2% of the range; at most a
      // quarter of the range.
      double step = p.stderr_ ? ToInternal(c, *p.stderr_) : 0.02 * (cs[c].hi - cs[c].lo);
      if (!(step > 0) || !std::isfinite(step)) step = 0.02 * (cs[c].hi - cs[c].lo);
      step = std::min(step, 0.25 * (cs[c].hi - cs[c].lo));
      p.ci95 = ProfileInterval(eng, c, R.objective, ctx.threshold, step, warnings);
    } else {
      p.ci95 = p.ci95_covariance;
    }
    if (p.at_bound && p.ci95_covariance.valid)
      p.ci95_covariance.note = "at a bound: the covariance ignores the bound";
    if (!p.identifiable)
      p.ci95.note = "not identifiable on its own" +
                    std::string(p.ci95.note.empty() ? "" : "; profile " + p.ci95.note);
    R.parameters.push_back(p);
  }
}

// One PointResult per data point, in series order: observed and model frequency, the residual
// in Hz and in sigmas ((f - model) / sigma), and the fitted true load and speed (errors in
// variables).
void PointResiduals(const FitContext& ctx, Engine& eng, FitResult& R) {
  const auto res = eng.DataResiduals();
  size_t i = 0;
  for (size_t si = 0; si < ctx.series.size(); ++si) {
    const auto& s = ctx.series[si];
    for (size_t pi = 0; pi < s.points.size(); ++pi, ++i) {
      const auto& p = s.points[pi];
      PointResult q;
      q.series = si;
      q.index = pi;
      q.record = p.record;
      q.load_N = p.load_N;
      q.speed_m_s = p.speed_m_s;
      q.frequency_Hz = p.frequency_Hz;
      q.frequency_sigma_Hz = p.frequency_sigma_Hz;
      q.normalized = -res[i];  // (f - model) / sigma
      q.residual_Hz = q.normalized * p.frequency_sigma_Hz;
      q.model_Hz = p.frequency_Hz - q.residual_Hz;
      if (ctx.options.errors_in_variables && p.load_sigma_N) q.load_true_N = eng.load(i);
      if (ctx.options.errors_in_variables && p.speed_sigma_m_s) q.speed_true_m_s = eng.speed(i);
      R.residuals.push_back(q);
    }
  }
}

// Settings of the kappa fit: kappa = tan(xi) / K_eps (Eq. (4)) replaces eps and xi, k_r and
// scale are held at the main fit's values (priors dropped). kappa's bounds follow from those of
// eps and xi (any positive kappa when both are fixed); it starts from the main fit's kappa.
Settings KappaSettings(const FitContext& ctx, const Engine& eng, bool eps_xi_fixed,
                       double kappa_hat) {
  const Settings& cs = ctx.cs;
  auto ks = cs;
  ks[kEps].free = ks[kXi].free = false;
  ks[kKr].free = ks[kScale].free = false;
  ks[kKr].prior.reset();
  ks[kScale].prior.reset();
  ks[kEps].value = eng.value(kEps);
  ks[kXi].value = eng.value(kXi);
  ks[kKr].value = eng.value(kKr);
  ks[kScale].value = eng.value(kScale);
  ks[kKappa].free = true;
  if (eps_xi_fixed) {
    ks[kKappa].lo = 1e-12;
    ks[kKappa].hi = 1e12;
  } else {
    const double eps_lo = cs[kEps].free ? cs[kEps].lo : eng.value(kEps);
    const double eps_hi = cs[kEps].free ? cs[kEps].hi : eng.value(kEps);
    const double xi_lo = cs[kXi].free ? cs[kXi].lo : eng.value(kXi);
    const double xi_hi = cs[kXi].free ? cs[kXi].hi : eng.value(kXi);
    ks[kKappa].lo = KappaT(eps_lo, xi_lo);  // kappa = tan(xi) / K_eps grows with both
    ks[kKappa].hi = KappaT(eps_hi, xi_hi);
  }
  ks[kKappa].lo_user = ks[kKappa].lo;
  ks[kKappa].hi_user = ks[kKappa].hi;
  ks[kKappa].value = Clamp(eps_xi_fixed ? ctx.kappa0 : kappa_hat, ks[kKappa]);
  return ks;
}

// The kappa fit (data alone, k_r and scale at the main fit's values, settings `ks`): kappa, its
// standard error (times var_scale) and its profile interval; profile warnings go to *warnings.
// The members are what Fit() must keep alive until the kappa is reported (see there).
struct KappaFit {
  KappaFit(const FitContext& ctx, const Settings& ks, std::vector<std::string>* warnings)
      : engine(ctx.series, ctx.options.model, true, ks, ctx.kr_shared, ctx.options.loss,
               ctx.options.errors_in_variables),
        summary(engine.Solve()),
        objective(engine.Objective()),
        covariance(ComputeCovariance(engine)) {
    kappa.available = summary.termination_type == ceres::CONVERGENCE;
    kappa.value = engine.value(kKappa);
    if (covariance.computed && covariance.cov.rows() >= 1)
      kappa.stderr_ = std::sqrt(covariance.cov(0, 0) * ctx.var_scale);
    double kstep = kappa.stderr_ ? *kappa.stderr_ : 0.05 * kappa.value;
    kappa.ci95 = ProfileInterval(engine, kKappa, objective, ctx.threshold, kstep, warnings);
    if (!kappa.available) kappa.note = "kappa fit did not converge: " + summary.message;
  }
  Engine engine;
  const ceres::Solver::Summary summary;
  const double objective;
  const CovarianceOutcome covariance;
  DerivedEstimate kappa;
};

// The number each series pins, f m v_s / F = scale K_lr^a / (c kappa) (Eqs. (8), (28), (40);
// Eq. (40): K_lr / (4 kappa)), from the kappa fit: monotone in kappa, so kappa's interval maps
// to it with its ends swapped.
void PinnedNumbers(const FitContext& ctx, const Engine& eng, const DerivedEstimate& kap,
                   FitResult& R) {
  const auto& series = ctx.series;
  for (size_t si = 0; si < series.size(); ++si) {
    FitResult::Pinned pin;
    pin.series = series[si].name;
    const double klr =
        model::KLr(*series[si].slider.kl, ctx.kr_shared ? eng.value(kKr) : *series[si].slider.kr);
    const double num = eng.value(kScale) * PinnedFactor(ctx.options.model, klr);
    pin.value.available = kap.available;
    pin.value.value = num / kap.value;
    if (kap.stderr_) pin.value.stderr_ = pin.value.value * *kap.stderr_ / kap.value;
    pin.value.ci95 = {
        true, num / kap.ci95.hi, num / kap.ci95.lo, kap.ci95.hi_open, kap.ci95.lo_open, "profile",
        ""};
    pin.value.note = std::string("f m v_s / F = ") +
                     (ctx.options.model == ModelKind::kEq8    ? "1/(2 kappa)"
                      : ctx.options.model == ModelKind::kEq28 ? "K_lr/(2 kappa)"
                                                              : "K_lr/(4 kappa)") +
                     (eng.value(kScale) != 1.0 ? " times scale" : "") +
                     ", the one number the series pins (data alone, priors not used)";
    R.pinned.push_back(pin);
  }
}

// kappa's standard error and interval by the delta method from the joint covariance (a prior on
// eps or xi is in the fit): d kappa / d eps = tan(xi) 2 / (1 - eps)^2 (Eq. (5)),
// d kappa / d xi_deg = 1 / (cos^2(xi) K_eps) * pi / 180. Needs R.covariance.
void KappaByDeltaMethod(const Engine& eng, double kappa_hat, FitResult& R) {
  const auto& fr = eng.free();
  const double e = eng.value(kEps), x = eng.value(kXi);
  std::vector<double> grad(fr.size(), 0.0);
  for (size_t i = 0; i < fr.size(); ++i) {
    if (fr[i] == kEps) grad[i] = std::tan(x) * 2.0 / ((1 - e) * (1 - e));
    if (fr[i] == kXi) grad[i] = 1.0 / (std::cos(x) * std::cos(x) * model::KEps(e)) * kDeg;
  }
  double var = 0;
  for (size_t i = 0; i < fr.size(); ++i)
    for (size_t j = 0; j < fr.size(); ++j) var += grad[i] * R.covariance[i][j] * grad[j];
  R.kappa.stderr_ = std::sqrt(var);
  R.kappa.ci95 = {true,
                  kappa_hat - kZ95 * *R.kappa.stderr_,
                  kappa_hat + kZ95 * *R.kappa.stderr_,
                  false,
                  false,
                  "delta",
                  "delta method from the covariance (a prior on eps or xi is in the fit)"};
}

// kappa = tan(xi) / K_eps = xdot_E / v_s (Eq. (4)) as reported: fixed when eps and xi are; from
// the joint fit (delta method) when either has a prior; else the kappa fit `kap`. Says whether
// k_r or scale confound it, and warns when the kappa fit and the main fit disagree.
void ReportKappa(const FitContext& ctx, const Engine& eng, const DerivedEstimate& kap,
                 double kappa_hat, FitResult& R, std::vector<std::string>* warnings) {
  const Settings& cs = ctx.cs;
  const bool eps_xi_prior = cs[kEps].prior || cs[kXi].prior;
  const bool eps_xi_fixed = !cs[kEps].free && !cs[kXi].free;
  const bool kr_scale_confounded =
      (cs[kKr].free && !cs[kKr].prior) || (cs[kScale].free && !cs[kScale].prior);
  if (eps_xi_fixed) {
    R.kappa.available = true;
    R.kappa.value = kappa_hat;
    R.kappa.stderr_ = 0.0;
    R.kappa.ci95 = {true, kappa_hat, kappa_hat, false, false, "fixed", ""};
    R.kappa.note = "eps and xi both fixed: kappa is fixed";
  } else if (eps_xi_prior) {
    R.kappa.available = true;
    R.kappa.value = kappa_hat;
    if (R.covariance_computed) KappaByDeltaMethod(eng, kappa_hat, R);
    R.kappa.note = "from the joint fit with priors";
  } else {
    R.kappa = kap;
    R.kappa.note = kap.note.empty() ? "fitted on its own (kappa replaces eps and xi)" : kap.note;
  }
  R.kappa.identifiable = !kr_scale_confounded;
  if (kr_scale_confounded)
    R.kappa.note +=
        "; NOT identifiable: k_r or scale is free as well, so kappa is reported at "
        "their fitted values and only f m v_s / F is pinned";
  else if (cs[kKr].prior || cs[kScale].prior)
    R.kappa.note += "; conditional on k_r and scale at their fitted values";
  if (std::abs(R.kappa.value - kappa_hat) > 1e-5 * kappa_hat && R.identifiable && !eps_xi_fixed &&
      !eps_xi_prior)
    warnings->push_back("the kappa fit (" + FormatNumber(R.kappa.value, 10) +
                        ") and tan(xi)/K_eps of the main fit (" + FormatNumber(kappa_hat, 10) +
                        ") disagree: one of the fits did not reach the minimum");
}

// The eps-xi curve of equal fit, xi(eps) = atan(kappa K_eps(eps)) (Eqs. (4), (5)) for
// eps = 0, 0.05, ..., 0.95, with the band of kappa's interval; in range while xi < 45 deg.
void EpsXiCurve(FitResult& R) {
  if (!R.kappa.available || !R.kappa.ci95.valid) return;
  for (int k = 0; k <= 19; ++k) {
    EpsXiPoint q;
    q.eps = 0.05 * k;
    const double K = model::KEps(q.eps);
    q.xi_deg = std::atan(R.kappa.value * K) / kDeg;
    q.xi_lo_deg = std::atan(R.kappa.ci95.lo * K) / kDeg;
    q.xi_hi_deg = std::atan(R.kappa.ci95.hi * K) / kDeg;
    q.in_range = q.xi_hi_deg < 45.0;
    R.eps_xi_curve.push_back(q);
  }
}

// A fit that presses a parameter against its bound and still misses the data fails: the model
// cannot reach the data (e.g. frequencies below what xi < 45 deg allows). Poor means a p-value
// below 1e-3 or, without dof, a residual beyond 3 sigma. Otherwise a parameter at its bound and
// a poor fit are warnings.
void CheckBoundsAndFit(FitResult& R, std::vector<std::string>* warnings) {
  double max_norm = 0;
  for (const auto& q : R.residuals) max_norm = std::max(max_norm, std::abs(q.normalized));
  const bool poor = R.p_value ? *R.p_value < 1e-3 : max_norm > 3.0;
  for (const auto& p : R.parameters) {
    if (!p.at_bound) continue;
    if (poor && R.ok()) {
      R.status = FitResult::Status::kFailed;
      std::ostringstream m;
      m << "the model cannot reach the data: " << p.name << " = " << FormatNumber(p.value, 8)
        << (p.unit.empty() ? "" : " " + p.unit) << " is pressed against its bound ["
        << FormatNumber(p.lower) << ", " << FormatNumber(p.upper)
        << "] and the fit is poor (chi2 = " << FormatNumber(R.chi2) << ", dof = " << R.dof
        << ", largest |residual| = " << FormatNumber(max_norm, 3) << " sigma)";
      R.message = m.str();
    } else {
      warnings->push_back(p.name + " = " + FormatNumber(p.value, 8) + " is at its bound");
    }
  }
  if (R.ok() && poor)
    warnings->push_back("poor fit: " +
                        (R.p_value ? "chi-square p-value " + FormatNumber(*R.p_value, 3)
                                   : "largest |residual| " + FormatNumber(max_norm, 3) + " sigma") +
                        ": the model does not describe the data within the stated sigmas");
}

}  // namespace

// The stages run in this order, each leaving the main engine at the optimum. Every object
// below is created and destroyed where it was when Fit() was one function (summary, cov,
// free_names, the kappa fit's engine live on), so that the heap sees the same allocations in the
// same order: ceres::Covariance orders the parameter blocks by address, so with errors in
// variables whether an engine's true speeds were allocated below its true loads reaches the last
// bits of the standard errors (of this fit and of later fits in the same process).
const ParameterEstimate* FitResult::Estimate(Parameter p) const {
  for (const auto& e : parameters)
    if (e.parameter == p) return &e;
  return nullptr;
}

FitResult Fit(const std::vector<Series>& series_in, const FitOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  options.Validate();
  if (series_in.empty())
    throw Error("fit: no series given (--series FILE or \"series\" in the spec)");
  size_t n_points = 0;
  const std::vector<Series> series = PrepareSeries(series_in, options, &n_points);
  auto cs = BaseSettings(options);
  const bool kr_shared = cs[kKr].free || options.fixed.count("kr");
  size_t n_prior = 0, n_unpinned = 0;
  const std::vector<std::string> free_names = FreeNames(cs, &n_prior, &n_unpinned);
  CheckDetermined(free_names, n_points, n_prior);
  const double kappa0 = SetStartingValues(series, options, n_points, cs);

  FitResult R;
  R.name = options.name;
  R.model = options.model;
  R.options = options;
  R.n_points = n_points;
  for (const auto& s : series) R.series_names.push_back(s.name);

  Engine eng(series, options.model, false, cs, kr_shared, options.loss,
             options.errors_in_variables);
  const auto summary = eng.Solve();
  RecordSolution(summary, eng, R);
  if (options.sigma_mode == SigmaMode::kScaled && R.dof <= 0)
    throw Error("fit: sigma_mode \"scaled\" needs more residuals than parameters (dof = " +
                std::to_string(R.dof) + ")");
  const double var_scale =
      options.sigma_mode == SigmaMode::kScaled ? R.chi2 / R.dof : 1.0;  // reduced chi-square
  const FitContext ctx{options,    series, cs,        kr_shared,
                       n_unpinned, kappa0, var_scale, options.confidence_threshold * var_scale};

  // Identifiability: structural (the closed forms see eps, xi, kr, scale only through one
  // combination) and numerical (singular values of the column-scaled Jacobian).
  R.identifiable = n_unpinned <= 1;
  CheckJacobianRank(eng, R);
  const std::string unpinned_names = UnpinnedNames(cs);
  const std::string conditional = ConditionalOn(cs, options);
  R.identifiability = IdentifiabilityStatement(R, n_unpinned, unpinned_names, conditional);

  const CovarianceOutcome cov = ComputeCovariance(eng);
  RecordCovariance(cov, eng.free(), var_scale, R);
  std::vector<std::string> warnings;  // after the Jacobian's, in the order found
  ParameterTable(ctx, eng, conditional, R, &warnings);
  PointResiduals(ctx, eng, R);

  // kappa = tan(xi) / K_eps = xdot_E / v_s. The kappa fit gives the pinned number (always) and
  // kappa's interval when eps and xi have no priors.
  const bool eps_xi_fixed = !cs[kEps].free && !cs[kXi].free;
  const double kappa_hat = KappaT(eng.value(kEps), eng.value(kXi));
  {
    const KappaFit kf(ctx, KappaSettings(ctx, eng, eps_xi_fixed, kappa_hat), &warnings);
    PinnedNumbers(ctx, eng, kf.kappa, R);
    ReportKappa(ctx, eng, kf.kappa, kappa_hat, R, &warnings);
  }
  EpsXiCurve(R);

  CheckBoundsAndFit(R, &warnings);
  for (auto& w : warnings) R.warnings.push_back(w);
  R.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return R;
}

FitResult FitFiles(const FitOptions& options) {
  std::vector<Series> series;
  for (const auto& f : options.series)
    for (Series& s : ReadSeriesList(f, options.series_format)) series.push_back(std::move(s));
  return Fit(series, options);
}

}  // namespace roughvib::fit
