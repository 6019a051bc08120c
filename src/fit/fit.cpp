#include "fit/fit.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <unsupported/Eigen/SpecialFunctions>

#include "fit/internal/engine.h"
#include "common/errors.h"

namespace roughvib::fit {

using namespace internal;  // Engine, Coord, CoordSetting: fit.cpp is their one user

namespace {

std::array<CoordSetting, kNumCoords> BaseSettings(const FitOptions& o) {
  std::array<CoordSetting, kNumCoords> cs;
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

}  // namespace

double ChiSquareSurvival(double x, int dof) {
  if (dof <= 0) return NAN;
  if (!(x > 0)) return 1.0;
  Eigen::ArrayXd a(1), xx(1);
  a << dof / 2.0;
  xx << x / 2.0;
  return Eigen::igammac(a, xx)(0);
}

FitResult Fit(const std::vector<Series>& series_in, const FitOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  options.Validate();
  if (series_in.empty()) throw Error("fit: no series given (--series FILE or \"series\" in the spec)");
  std::vector<Series> series = series_in;
  size_t n_points = 0;
  for (auto& s : series) {
    CompleteSlider(s, options.slider);
    ValidatePoints(s);
    n_points += s.points.size();
  }
  auto cs = BaseSettings(options);
  // Fixed, initial and prior values, in internal units.
  auto given = [&](int c) -> std::optional<double> {
    const std::string n = kCoordNames[c];
    if (auto it = options.fixed.find(n); it != options.fixed.end()) return ToInternal(c, it->second);
    if (auto it = options.initial.find(n); it != options.initial.end())
      return ToInternal(c, it->second);
    if (auto it = options.priors.find(n); it != options.priors.end())
      return ToInternal(c, it->second.mean);
    return std::nullopt;
  };
  const bool kr_shared = cs[kKr].free || options.fixed.count("kr");
  std::vector<std::string> free_names;
  size_t n_prior = 0, n_unpinned = 0;
  for (int c = 0; c < 4; ++c)
    if (cs[c].free) {
      free_names.push_back(kCoordNames[c]);
      if (cs[c].prior) ++n_prior;
      else ++n_unpinned;
    }
  if (n_points + n_prior < free_names.size()) {
    std::string names;
    for (const auto& n : free_names) names += (names.empty() ? "" : ", ") + n;
    throw Error("fit: " + std::to_string(n_points) + " point(s)" +
                (n_prior ? " and " + std::to_string(n_prior) + " prior(s)" : "") + " cannot determine " +
                std::to_string(free_names.size()) + " free parameters (" + names +
                "): give more points, fix parameters, or give priors");
  }

  // Starting values: the data pin g = f m v_s / (F K_lr^a / c) = scale / kappa (geometric mean).
  double log_g = 0;
  for (const auto& s : series)
    for (const auto& p : s.points)
      log_g += std::log(p.frequency_Hz * *s.slider.mass_kg * p.speed_m_s /
                        (p.load_N * PinnedFactor(options.model,
                                                 KLrT(*s.slider.kl, given(kKr).value_or(*s.slider.kr)))));
  const double scale0 = given(kScale).value_or(1.0);
  const double kappa0 = scale0 / std::exp(log_g / n_points);
  cs[kScale].value = Clamp(scale0, cs[kScale]);
  cs[kKr].value = Clamp(given(kKr).value_or(*series.front().slider.kr), cs[kKr]);
  if (given(kEps)) {
    cs[kEps].value = Clamp(*given(kEps), cs[kEps]);
  } else if (given(kXi)) {
    const double K = std::tan(*given(kXi)) / kappa0;
    cs[kEps].value = Clamp((1 - K) / (1 + K), cs[kEps]);
  } else {
    cs[kEps].value = Clamp(0.5, cs[kEps]);
  }
  cs[kXi].value = Clamp(given(kXi).value_or(std::atan(kappa0 * KEpsT(cs[kEps].value))), cs[kXi]);
  cs[kKappa].value = kappa0;
  cs[kKappa].free = false;

  FitResult R;
  R.name = options.name;
  R.model = options.model;
  R.options = options;
  R.n_points = n_points;
  for (const auto& s : series) R.series_names.push_back(s.name);

  Engine eng(series, options.model, false, cs, kr_shared, options.loss, options.errors_in_variables);
  const auto summary = eng.Solve();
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
  R.aic = R.chi2 + 2.0 * R.n_parameters;
  R.bic = R.chi2 + R.n_parameters * std::log(static_cast<double>(R.n_residuals));
  R.status = FitResult::Status::kConverged;
  R.message = "converged";
  if (summary.termination_type != ceres::CONVERGENCE &&
      summary.termination_type != ceres::USER_SUCCESS) {
    R.status = FitResult::Status::kFailed;
    R.message = "the solver did not converge: " + summary.message;
  }
  if (!std::isfinite(R.objective)) {
    R.status = FitResult::Status::kFailed;
    R.message = "the objective is not finite at the solution";
  }
  if (options.sigma_mode == SigmaMode::kScaled && R.dof <= 0)
    throw Error("fit: sigma_mode \"scaled\" needs more residuals than parameters (dof = " +
                std::to_string(R.dof) + ")");
  const double var_scale =
      options.sigma_mode == SigmaMode::kScaled ? R.chi2 / R.dof : 1.0;  // reduced chi-square
  const double threshold = options.confidence_threshold * var_scale;

  // Identifiability: structural (the closed forms see eps, xi, kr, scale only through one
  // combination) and numerical (singular values of the column-scaled Jacobian).
  R.identifiable = n_unpinned <= 1;
  {
    Eigen::MatrixXd J = eng.Jacobian();
    R.jacobian_columns = static_cast<int>(J.cols());
    if (J.cols() > 0) {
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
                               std::to_string(R.jacobian_rank) + " of " +
                               std::to_string(J.cols()) + ") although the model is structurally "
                               "identifiable: the data do not constrain the fit");
        R.identifiable = false;
      }
    }
  }
  std::string unpinned_names;
  for (int c = 0; c < 4; ++c)
    if (cs[c].free && !cs[c].prior) unpinned_names += (unpinned_names.empty() ? "" : ", ") + std::string(kCoordNames[c]);
  std::string conditional;
  for (int c = 0; c < 4; ++c) {
    const std::string n = kCoordNames[c];
    if (c == kKr && !cs[c].free && !options.fixed.count("kr")) continue;
    if (c == kScale && !cs[c].free && !options.fixed.count("scale")) continue;
    if (!cs[c].free)
      conditional += (conditional.empty() ? "" : "; ") + n + " fixed at " +
                     Fmt(ToUser(c, cs[c].value), 10) + (UnitOf(n).empty() ? "" : " " + UnitOf(n));
    else if (cs[c].prior)
      conditional += (conditional.empty() ? "" : "; ") + n + " prior " + Fmt(cs[c].prior->mean) +
                     " +- " + Fmt(cs[c].prior->sigma);
  }
  if (!R.identifiable && n_unpinned > 1) {
    R.identifiability =
        "NOT IDENTIFIABLE: " + unpinned_names +
        " are free together, but in Eqs. (8), (28), (40) eps and xi enter only through kappa = "
        "tan(xi)/K_eps (and k_r, scale only through K_lr * scale): the Jacobian is rank-deficient "
        "(rank " + std::to_string(R.jacobian_rank) + " of " + std::to_string(R.jacobian_columns) +
        "). A frequency series pins one number, f m v_s / F = scale K_lr^a / (c kappa) (Eq. 40: "
        "K_lr / (4 kappa)). Reported: kappa with its interval and the eps-xi curve of equal fit; "
        "no standard errors for the confounded parameters. Fix one of them or give it a prior to "
        "report the other conditional on that choice.";
  } else if (R.identifiable) {
    R.identifiability = "identifiable" + (conditional.empty() ? std::string() : ", conditional on: " + conditional) +
                        " (eps and xi enter the model only through kappa = tan(xi)/K_eps)";
  } else {
    R.identifiability = "not identifiable numerically: see warnings";
  }

  // Covariance (always checked) and standard errors.
  CovarianceOutcome cov = ComputeCovariance(eng);
  R.covariance_computed = cov.computed && R.identifiable;
  R.covariance_message = cov.message;
  if (cov.computed && !R.identifiable) {
    R.covariance_message +=
        "; discarded: the parameters are structurally not identifiable, so the numbers would be "
        "round-off";
  }
  const auto& fr = eng.free();
  if (R.covariance_computed && !fr.empty()) {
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

  // Parameter table.
  std::vector<std::string> warnings;
  for (int c = 0; c < 4; ++c) {
    ParameterEstimate p;
    p.name = kCoordNames[c];
    p.unit = UnitOf(p.name);
    p.role = !cs[c].free ? ParameterEstimate::Role::kFixed
             : cs[c].prior ? ParameterEstimate::Role::kPrior
                           : ParameterEstimate::Role::kFree;
    p.value = ToUser(c, eng.value(c));
    p.lower = cs[c].lo_user;
    p.upper = cs[c].hi_user;
    if (c == kKr && !kr_shared) p.value = *series.front().slider.kr;
    if (!cs[c].free) {
      p.ci95 = {true, p.value, p.value, false, false, "fixed", ""};
      p.ci95_covariance = p.ci95;
      p.stderr_ = 0.0;
      if (c == kKr && !kr_shared) p.ci95.note = "each series' slider value";
      R.parameters.push_back(p);
      continue;
    }
    p.identifiable = R.identifiable || cs[c].prior.has_value();
    if (n_unpinned > 1 && !cs[c].prior) p.identifiable = false;
    p.at_bound = AtBound(eng.value(c), cs[c]);
    p.conditional_on = conditional;
    const auto k = std::find(fr.begin(), fr.end(), c) - fr.begin();
    if (R.covariance_computed) {
      p.stderr_ = std::sqrt(R.covariance[k][k]);
      p.ci95_covariance = {true, p.value - 1.959963984540054 * *p.stderr_,
                           p.value + 1.959963984540054 * *p.stderr_, false, false, "covariance", ""};
    } else {
      p.ci95_covariance.note = "no covariance: " + R.covariance_message;
    }
    if (options.profile) {
      double step = p.stderr_ ? ToInternal(c, *p.stderr_) : 0.02 * (cs[c].hi - cs[c].lo);
      if (!(step > 0) || !std::isfinite(step)) step = 0.02 * (cs[c].hi - cs[c].lo);
      step = std::min(step, 0.25 * (cs[c].hi - cs[c].lo));
      p.ci95 = ProfileInterval(eng, c, R.objective, threshold, step, &warnings);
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
  // After profiling, the engine is back at the optimum.

  // Residuals per point.
  {
    const auto res = eng.DataResiduals();
    size_t i = 0;
    for (size_t si = 0; si < series.size(); ++si) {
      const auto& s = series[si];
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
        if (options.errors_in_variables && p.load_sigma_N) q.load_true_N = eng.load(i);
        if (options.errors_in_variables && p.speed_sigma_m_s) q.speed_true_m_s = eng.speed(i);
        R.residuals.push_back(q);
      }
    }
  }

  // kappa = tan(xi) / K_eps = xdot_E / v_s.
  const bool eps_xi_prior = cs[kEps].prior || cs[kXi].prior;
  const bool eps_xi_fixed = !cs[kEps].free && !cs[kXi].free;
  const double kappa_hat = KappaT(eng.value(kEps), eng.value(kXi));
  // The kappa fit: kappa replaces eps and xi; k_r and scale held at the fitted values. It gives
  // the pinned number (always) and kappa's interval when eps and xi have no priors.
  {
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
      ks[kKappa].lo = std::tan(xi_lo) / KEpsT(eps_lo);
      ks[kKappa].hi = std::tan(xi_hi) / KEpsT(eps_hi);
    }
    ks[kKappa].lo_user = ks[kKappa].lo;
    ks[kKappa].hi_user = ks[kKappa].hi;
    ks[kKappa].value = Clamp(eps_xi_fixed ? kappa0 : kappa_hat, ks[kKappa]);
    Engine ke(series, options.model, true, ks, kr_shared, options.loss, options.errors_in_variables);
    const auto ksum = ke.Solve();
    const double kobj = ke.Objective();
    CovarianceOutcome kcov = ComputeCovariance(ke);
    DerivedEstimate kap;
    kap.available = ksum.termination_type == ceres::CONVERGENCE;
    kap.value = ke.value(kKappa);
    if (kcov.computed && kcov.cov.rows() >= 1) kap.stderr_ = std::sqrt(kcov.cov(0, 0) * var_scale);
    double kstep = kap.stderr_ ? *kap.stderr_ : 0.05 * kap.value;
    kap.ci95 = ProfileInterval(ke, kKappa, kobj, threshold, kstep, &warnings);
    if (!kap.available) kap.note = "kappa fit did not converge: " + ksum.message;
    // Pinned number per series: f m v_s / F = scale K_lr^a / (c kappa), monotone in kappa.
    for (size_t si = 0; si < series.size(); ++si) {
      FitResult::Pinned pin;
      pin.series = series[si].name;
      const double klr =
          KLrT(*series[si].slider.kl, kr_shared ? eng.value(kKr) : *series[si].slider.kr);
      const double num = eng.value(kScale) * PinnedFactor(options.model, klr);
      pin.value.available = kap.available;
      pin.value.value = num / kap.value;
      if (kap.stderr_) pin.value.stderr_ = pin.value.value * *kap.stderr_ / kap.value;
      pin.value.ci95 = {true, num / kap.ci95.hi, num / kap.ci95.lo, kap.ci95.hi_open,
                        kap.ci95.lo_open, "profile", ""};
      pin.value.note = std::string("f m v_s / F = ") +
                       (options.model == ModelKind::kEq8 ? "1/(2 kappa)" :
                        options.model == ModelKind::kEq28 ? "K_lr/(2 kappa)" : "K_lr/(4 kappa)") +
                       (eng.value(kScale) != 1.0 ? " times scale" : "") +
                       ", the one number the series pins (data alone, priors not used)";
      R.pinned.push_back(pin);
    }
    const bool kr_scale_confounded = (cs[kKr].free && !cs[kKr].prior) || (cs[kScale].free && !cs[kScale].prior);
    if (eps_xi_fixed) {
      R.kappa.available = true;
      R.kappa.value = kappa_hat;
      R.kappa.stderr_ = 0.0;
      R.kappa.ci95 = {true, kappa_hat, kappa_hat, false, false, "fixed", ""};
      R.kappa.note = "eps and xi both fixed: kappa is fixed";
    } else if (eps_xi_prior) {
      R.kappa.available = true;
      R.kappa.value = kappa_hat;
      // Delta method from the joint covariance (priors included).
      if (R.covariance_computed) {
        const double e = eng.value(kEps), x = eng.value(kXi);
        std::vector<double> grad(fr.size(), 0.0);
        for (size_t i = 0; i < fr.size(); ++i) {
          if (fr[i] == kEps) grad[i] = std::tan(x) * 2.0 / ((1 - e) * (1 - e));
          if (fr[i] == kXi) grad[i] = 1.0 / (std::cos(x) * std::cos(x) * KEpsT(e)) * kDeg;
        }
        double var = 0;
        for (size_t i = 0; i < fr.size(); ++i)
          for (size_t j = 0; j < fr.size(); ++j) var += grad[i] * R.covariance[i][j] * grad[j];
        R.kappa.stderr_ = std::sqrt(var);
        R.kappa.ci95 = {true, kappa_hat - 1.959963984540054 * *R.kappa.stderr_,
                        kappa_hat + 1.959963984540054 * *R.kappa.stderr_, false, false, "delta",
                        "delta method from the covariance (a prior on eps or xi is in the fit)"};
      }
      R.kappa.note = "from the joint fit with priors";
    } else {
      R.kappa = kap;
      R.kappa.note = kap.note.empty() ? "fitted on its own (kappa replaces eps and xi)" : kap.note;
    }
    R.kappa.identifiable = !kr_scale_confounded;
    if (kr_scale_confounded)
      R.kappa.note += "; NOT identifiable: k_r or scale is free as well, so kappa is reported at "
                      "their fitted values and only f m v_s / F is pinned";
    else if (cs[kKr].prior || cs[kScale].prior)
      R.kappa.note += "; conditional on k_r and scale at their fitted values";
    if (std::abs(R.kappa.value - kappa_hat) > 1e-5 * kappa_hat && R.identifiable &&
        !eps_xi_fixed && !eps_xi_prior)
      warnings.push_back("the kappa fit (" + Fmt(R.kappa.value, 10) +
                         ") and tan(xi)/K_eps of the main fit (" + Fmt(kappa_hat, 10) +
                         ") disagree: one of the fits did not reach the minimum");
  }
  if (R.kappa.available && R.kappa.ci95.valid) {
    for (int k = 0; k <= 19; ++k) {
      EpsXiPoint q;
      q.eps = 0.05 * k;
      const double K = KEpsT(q.eps);
      q.xi_deg = std::atan(R.kappa.value * K) / kDeg;
      q.xi_lo_deg = std::atan(R.kappa.ci95.lo * K) / kDeg;
      q.xi_hi_deg = std::atan(R.kappa.ci95.hi * K) / kDeg;
      q.in_range = q.xi_hi_deg < 45.0;
      R.eps_xi_curve.push_back(q);
    }
  }

  // A fit that presses a parameter against its bound and still misses the data: the model
  // cannot reach the data (e.g. frequencies below what xi < 45 deg allows).
  double max_norm = 0;
  for (const auto& q : R.residuals) max_norm = std::max(max_norm, std::abs(q.normalized));
  const bool poor = R.p_value ? *R.p_value < 1e-3 : max_norm > 3.0;
  for (const auto& p : R.parameters) {
    if (!p.at_bound) continue;
    if (poor && R.ok()) {
      R.status = FitResult::Status::kFailed;
      std::ostringstream m;
      m << "the model cannot reach the data: " << p.name << " = " << Fmt(p.value, 8)
        << (p.unit.empty() ? "" : " " + p.unit) << " is pressed against its bound ["
        << Fmt(p.lower) << ", " << Fmt(p.upper) << "] and the fit is poor (chi2 = " << Fmt(R.chi2)
        << ", dof = " << R.dof << ", largest |residual| = " << Fmt(max_norm, 3) << " sigma)";
      R.message = m.str();
    } else {
      warnings.push_back(p.name + " = " + Fmt(p.value, 8) + " is at its bound");
    }
  }
  if (R.ok() && poor)
    warnings.push_back("poor fit: " +
                       (R.p_value ? "chi-square p-value " + Fmt(*R.p_value, 3)
                                  : "largest |residual| " + Fmt(max_norm, 3) + " sigma") +
                       ": the model does not describe the data within the stated sigmas");
  for (auto& w : warnings) R.warnings.push_back(w);
  R.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return R;
}

FitResult FitFiles(const FitOptions& options) {
  std::vector<Series> series;
  for (const auto& f : options.series) series.push_back(ReadSeries(f, options.series_format));
  return Fit(series, options);
}

}  // namespace roughvib::fit
