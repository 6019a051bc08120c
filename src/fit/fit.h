// Public header of the fit library: identify restitution eps and roughness angle xi (and k_r, a
// frequency scale) from frequency-vs-load and frequency-vs-speed series with Ceres, and say how
// well the data pin them down (paper Section 6; shared/docs/physics-notes.md, "What the
// frequencies can and cannot tell"). It uses model and common (order: cli -> report -> campaign
// -> study -> fit, sim, signal -> io -> model -> common) and is a peer of sim and signal. Also
// public: frequency_model.h (the models, from model/laws.h), series.h, spec.h, synthetic.h.
//
// Identifiability, structurally: in Eqs. (8), (28), (40) eps and xi enter only through
// kappa = tan(xi) / K_eps = xdot_E / v_s, and k_r and the scale only through K_lr * scale, so a
// series pins exactly one number, f m v_s / F = scale K_lr^a / (c kappa). With more than one free
// parameter without a prior the Jacobian is rank-deficient; Fit() then says so, reports no
// standard errors for the confounded parameters, fits kappa on its own and gives the eps-xi curve
// of equal fit.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fit/frequency_model.h"
#include "fit/series.h"
#include "fit/spec.h"
#include "fit/synthetic.h"

namespace roughvib::fit {

// A 95% interval. An end that reaches a parameter bound before the likelihood drops by the
// threshold is "open": the data do not bound it there, and `lo`/`hi` is the bound itself.
struct Interval {
  bool valid = false;  // false: not computed (see note)
  double lo = 0, hi = 0;
  bool lo_open = false, hi_open = false;
  std::string method;  // "profile", "covariance", "delta", "fixed"
  std::string note;
};

struct ParameterEstimate {
  Parameter parameter = Parameter::kEps;
  std::string name;  // its name (ParameterNames): eps, xi_deg, kr, scale
  std::string unit;  // "deg" for xi_deg
  enum class Role { kFree, kPrior, kFixed } role = Role::kFixed;
  double value = 0;               // user units; where the optimizer ended for free ones
  std::optional<double> stderr_;  // empty when not identifiable or not computed
  Interval ci95;                  // profile likelihood (or covariance when profile is off)
  Interval ci95_covariance;       // value +- 1.96 stderr
  bool identifiable = true;       // false: confounded with another free parameter
  bool at_bound = false;
  double lower = 0, upper = 0;  // bounds used
  std::string conditional_on;   // e.g. "eps fixed at 0.1"
};

// A quantity derived from the parameters (kappa, the pinned f m v_s / F).
struct DerivedEstimate {
  bool available = false;
  double value = 0;
  std::optional<double> stderr_;
  Interval ci95;
  bool identifiable = true;
  std::string note;
};

struct PointResult {
  size_t series = 0, index = 0;
  std::string record;
  double load_N = 0, speed_m_s = 0, frequency_Hz = 0, frequency_sigma_Hz = 0;
  double model_Hz = 0, residual_Hz = 0, normalized = 0;  // (f - model) / sigma
  std::optional<double> load_true_N, speed_true_m_s;     // errors in variables
};

struct EpsXiPoint {
  double eps = 0, xi_deg = 0, xi_lo_deg = 0, xi_hi_deg = 0;
  bool in_range = true;  // xi < 45 deg for the whole band
};

struct FitResult {
  enum class Status { kConverged, kFailed } status = Status::kFailed;
  std::string message;  // why it failed, or "converged"
  std::string name;
  ModelKind model = ModelKind::kEq40;
  FitOptions options;
  std::vector<std::string> series_names;
  size_t n_points = 0, n_residuals = 0, n_parameters = 0;  // parameters incl. true loads/speeds

  std::vector<ParameterEstimate> parameters;
  bool identifiable = true;
  std::string identifiability;  // the up-front statement
  int jacobian_rank = 0, jacobian_columns = 0;
  std::vector<double> singular_values;  // of the column-scaled Jacobian, descending
  std::vector<std::pair<std::string, double>> null_direction;  // when rank-deficient

  DerivedEstimate kappa;  // tan(xi) / K_eps = xdot_E / v_s (Eq. (4))
  struct Pinned {
    std::string series;
    DerivedEstimate value;  // f m v_s / F [dimensionless]
  };
  std::vector<Pinned> pinned;
  std::vector<EpsXiPoint> eps_xi_curve;  // xi(eps) of equal fit, with the kappa band

  double chi2 = 0;       // sum of squared normalised residuals, all (data, priors, loads, speeds)
  double chi2_data = 0;  // frequency residuals only
  double objective = 0;  // 2 * Ceres cost (robust loss applied)
  int dof = 0;
  std::optional<double> reduced_chi2, p_value;
  // Information criteria with the sigmas as known (the likelihood's own form, up to a constant):
  // AIC = chi2 + 2 k, BIC = chi2 + k ln n, k = n_parameters, n = n_residuals. lmfit's, which
  // estimate one common sigma from the residuals: n ln(chi2 / n) + 2 k and n ln(chi2 / n) + k ln n
  // (aic_lmfit, bic_lmfit; comparable with lmfit's MinimizerResult.aic / .bic).
  double aic = 0, bic = 0;
  double aic_lmfit = 0, bic_lmfit = 0;

  bool covariance_computed = false;
  std::string covariance_message;
  std::vector<std::string> covariance_names;
  std::vector<std::vector<double>> covariance, correlation;  // free parameters, user units

  std::vector<PointResult> residuals;
  std::string solver_termination;
  int solver_iterations = 0;
  double initial_cost = 0, final_cost = 0;
  std::string solver_brief;
  double time_s = 0;
  std::vector<std::string> warnings;

  bool ok() const { return status == Status::kConverged; }
  // The row of `p` in `parameters`, or nullptr when the table has none (a fit that failed early).
  const ParameterEstimate* Estimate(Parameter p) const;
  std::string BriefReport() const;
  std::string FullReport() const;  // for people, like ceres::Solver::Summary::FullReport()
  nlohmann::json ToJson() const;   // the `roughvib fit --json` contract
};

// Fits `series` (slider complete, see CompleteSlider) jointly with shared parameters. Throws
// roughvib::Error for invalid options or series (FitOptions::Validate, ValidatePoints, fewer
// points than free parameters); returns a kFailed result, with the reason, when the solver fails
// or the model cannot reach the data (a parameter pressed against its bound with a poor fit).
FitResult Fit(const std::vector<Series>& series, const FitOptions& options);

// Reads options.series (ReadSeriesList: a CSV may hold several), completes their sliders from
// options.slider and fits.
FitResult FitFiles(const FitOptions& options);

}  // namespace roughvib::fit
