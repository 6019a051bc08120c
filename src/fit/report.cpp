// Reports of a fit: FullReport() for people (after ceres::Solver::Summary::FullReport), ToJson()
// for programs (the `roughvib fit --json` contract: parameters, kappa, identifiable, chi2, dof,
// residuals, ...). Non-finite numbers never reach JSON: they are null.
#include <cmath>
#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/format.h"
#include "common/json_optional.h"
#include "fit/fit.h"

namespace roughvib::fit {

namespace {

std::string IntervalText(const Interval& i, int digits = 6) {
  if (!i.valid) return "-";
  if (i.method == "fixed") return "fixed";
  std::string s = std::string(i.lo_open ? "(" : "[") + FormatNumber(i.lo, digits, "-") + ", " +
                  FormatNumber(i.hi, digits, "-") + (i.hi_open ? ")" : "]");
  if (i.lo_open || i.hi_open) s += " open";
  return s;
}

nlohmann::json IntervalJson(const Interval& i) {
  if (!i.valid) return nullptr;
  return {JsonOrNull(i.lo), JsonOrNull(i.hi)};
}

nlohmann::json DerivedJson(const DerivedEstimate& d) {
  nlohmann::json j;
  j["value"] = d.available ? JsonOrNull(d.value) : nlohmann::json(nullptr);
  j["stderr"] = d.identifiable ? JsonOrNull(d.stderr_) : nlohmann::json(nullptr);
  j["ci95"] = IntervalJson(d.ci95);
  j["ci95_open"] = {d.ci95.lo_open, d.ci95.hi_open};
  j["ci95_method"] = d.ci95.method;
  j["identifiable"] = d.identifiable;
  j["note"] = d.note;
  return j;
}

const char* RoleName(ParameterEstimate::Role r) {
  switch (r) {
    case ParameterEstimate::Role::kFree:
      return "free";
    case ParameterEstimate::Role::kPrior:
      return "prior";
    case ParameterEstimate::Role::kFixed:
      return "fixed";
  }
  return "?";
}

std::string ModelFormula(ModelKind m) {
  const char* f = m == ModelKind::kEq8    ? "f = F K_eps / (2 m v_s tan xi)"
                  : m == ModelKind::kEq28 ? "f = F K_eps K_lr / (2 m v_s tan xi)"
                                          : "f = F K_eps K_lr / (4 m v_s tan xi)";
  return std::string(ModelEquation(m)) + ": " + f;
}

}  // namespace

std::string FitResult::BriefReport() const {
  std::ostringstream o;
  o << "roughvib fit " << name << ": " << (ok() ? "CONVERGED" : "FAILED") << ", "
    << ModelName(model) << ", " << n_points << " points, chi2 = " << FormatNumber(chi2, 6, "-")
    << ", dof = " << dof << (identifiable ? "" : ", NOT IDENTIFIABLE");
  for (const auto& p : parameters)
    if (p.role != ParameterEstimate::Role::kFixed)
      o << ", " << p.name << " = " << FormatNumber(p.value, 6, "-") << " " << IntervalText(p.ci95);
  if (kappa.available)
    o << ", kappa = " << FormatNumber(kappa.value, 6, "-") << " " << IntervalText(kappa.ci95);
  return o.str();
}

std::string FitResult::FullReport() const {
  std::ostringstream o;
  o << "roughvib fit report: " << name << "\n"
    << "  model        " << ModelFormula(model) << "\n"
    << "  series       ";
  for (size_t i = 0; i < series_names.size(); ++i) o << (i ? ", " : "") << series_names[i];
  o << " (" << n_points << " points)\n"
    << "  loss         " << LossName(options.loss) << ", sigmas "
    << (options.sigma_mode == SigmaMode::kScaled
            ? "scaled by the reduced chi-square (lmfit's default, scale_covar=True)"
            : "absolute (as given; lmfit's scale_covar=False: lmfit's default would multiply the "
              "standard errors by sqrt(reduced chi2)" +
                  (reduced_chi2 ? " = " + FormatNumber(std::sqrt(*reduced_chi2), 4, "-")
                                : std::string()) +
                  ")")
    << "\n  status       " << (ok() ? "CONVERGED" : "FAILED") << (ok() ? "" : ": " + message)
    << "\n\n";
  o << "Identifiability: " << identifiability << "\n\n";

  o << std::left << std::setw(9) << "param" << std::setw(7) << "role" << std::right << std::setw(14)
    << "value" << std::setw(13) << "stderr"
    << "  " << std::left << "95% interval (profile likelihood)\n";
  for (const auto& p : parameters) {
    o << std::left << std::setw(9) << p.name << std::setw(7) << RoleName(p.role) << std::right
      << std::setw(14)
      << (p.identifiable || p.role == ParameterEstimate::Role::kFixed
              ? FormatNumber(p.value, 8, "-")
              : "n/a")
      << std::setw(13)
      << (p.role == ParameterEstimate::Role::kFixed ? "-"
          : p.stderr_                               ? FormatNumber(*p.stderr_, 4, "-")
                                                    : "n/a")
      << "  " << IntervalText(p.ci95) << (p.unit.empty() ? "" : " " + p.unit)
      << (p.at_bound ? "  AT BOUND" : "") << "\n";
    if (!p.ci95.note.empty() && p.role != ParameterEstimate::Role::kFixed)
      o << "         " << p.ci95.note << "\n";
  }
  if (!parameters.empty()) {
    for (const auto& p : parameters)
      if (!p.conditional_on.empty() && p.role != ParameterEstimate::Role::kFixed) {
        o << "  (conditional on: " << p.conditional_on << ")\n";
        break;
      }
  }
  o << "\n";
  if (kappa.available) {
    o << "kappa = tan(xi)/K_eps = xdot_E/v_s (Eq. (4)): " << FormatNumber(kappa.value, 8, "-")
      << ", stderr "
      << (kappa.stderr_ && kappa.identifiable ? FormatNumber(*kappa.stderr_, 4, "-") : "n/a")
      << ", 95% " << IntervalText(kappa.ci95, 8) << " (" << kappa.ci95.method << ")\n  "
      << kappa.note << "\n";
  }
  for (const auto& p : pinned)
    o << "pinned f m v_s / F [" << p.series << "]: " << FormatNumber(p.value.value, 8, "-")
      << ", 95% " << IntervalText(p.value.ci95, 8) << "\n";
  if (!identifiable && !eps_xi_curve.empty()) {
    o << "\neps-xi curve of equal fit: xi(eps) = atan(kappa K_eps(eps)), band from kappa's "
         "interval\n"
      << "     eps      xi [deg]   95% band [deg]\n";
    for (size_t k = 0; k < eps_xi_curve.size(); k += 2) {
      const auto& q = eps_xi_curve[k];
      o << std::right << std::setw(8) << FormatNumber(q.eps, 3, "-") << std::setw(14)
        << FormatNumber(q.xi_deg, 6, "-") << "   [" << FormatNumber(q.xi_lo_deg, 5, "-") << ", "
        << FormatNumber(q.xi_hi_deg, 5, "-") << "]" << (q.in_range ? "" : " (> 45 deg)") << "\n";
    }
  }
  o << "\nGoodness of fit\n"
    << "  chi2 " << FormatNumber(chi2, 8, "-") << " (data " << FormatNumber(chi2_data, 8, "-")
    << "), dof " << dof << ", reduced chi2 "
    << (reduced_chi2 ? FormatNumber(*reduced_chi2, 5, "-") : "-") << ", p-value "
    << (p_value ? FormatNumber(*p_value, 4, "-") : "-") << "\n  AIC " << FormatNumber(aic, 8, "-")
    << ", BIC " << FormatNumber(bic, 8, "-")
    << " (chi2 + 2k, chi2 + k ln n: sigmas as known; lmfit's n ln(chi2/n) + 2k, + k ln n: "
    << FormatNumber(aic_lmfit, 8, "-") << ", " << FormatNumber(bic_lmfit, 8, "-")
    << ")\n  objective (2 cost, loss applied) " << FormatNumber(objective, 8, "-") << "\n"
    << "  residuals " << n_residuals << ", parameters " << n_parameters
    << " (incl. fitted true loads/speeds)\n\n";
  o << "Covariance: " << covariance_message << "\n";
  if (!correlation.empty()) {
    o << "  correlation\n";
    for (size_t i = 0; i < correlation.size(); ++i) {
      o << "    " << std::left << std::setw(8) << covariance_names[i] << std::right;
      for (double c : correlation[i]) o << std::setw(10) << FormatNumber(c, 4, "-");
      o << "\n";
    }
  }
  o << "  Jacobian (column-scaled): rank " << jacobian_rank << " of " << jacobian_columns;
  if (!singular_values.empty())
    o << ", singular values " << FormatNumber(singular_values.front(), 4, "-") << " .. "
      << FormatNumber(singular_values.back(), 4, "-");
  o << "\n";
  if (!null_direction.empty()) {
    o << "  null-space direction:";
    for (const auto& [n, v] : null_direction) o << " " << n << " " << FormatNumber(v, 3, "-");
    o << "\n";
  }
  o << "\nResiduals\n"
    << "  series  point     load [N]  speed [m/s]       f [Hz]   model [Hz]   resid [Hz]   "
       "resid/sigma\n";
  for (const auto& q : residuals) {
    o << std::right << std::setw(8) << q.series << std::setw(7) << q.index << std::setw(13)
      << FormatNumber(q.load_true_N.value_or(q.load_N), 6, "-") << std::setw(13)
      << FormatNumber(q.speed_true_m_s.value_or(q.speed_m_s), 6, "-") << std::setw(13)
      << FormatNumber(q.frequency_Hz, 7, "-") << std::setw(13) << FormatNumber(q.model_Hz, 7, "-")
      << std::setw(13) << FormatNumber(q.residual_Hz, 4, "-") << std::setw(14)
      << FormatNumber(q.normalized, 3, "-") << "\n";
  }
  o << "\nSolver (Ceres): " << solver_brief << "\n  termination " << solver_termination
    << ", iterations " << solver_iterations << ", time " << FormatNumber(time_s, 3, "-")
    << " s (fit, covariance and profiles)\n";
  for (const auto& w : warnings) o << "warning: " << w << "\n";
  return o.str();
}

nlohmann::json FitResult::ToJson() const {
  nlohmann::json j;
  j["schema_version"] = 1;
  j["name"] = name;
  j["status"] = ok() ? "converged" : "failed";
  j["message"] = message;
  j["model"] = ModelName(model);
  j["series"] = series_names;
  j["spec"] = FitOptionsToJson(options);
  j["identifiable"] = identifiable;
  j["identifiability"] = {{"statement", identifiability},
                          {"jacobian_rank", jacobian_rank},
                          {"jacobian_columns", jacobian_columns},
                          {"singular_values", singular_values}};
  nlohmann::json nd = nlohmann::json::object();
  for (const auto& [n, v] : null_direction) nd[n] = v;
  j["identifiability"]["null_direction"] = nd;
  nlohmann::json ps = nlohmann::json::object();
  for (const auto& p : parameters) {
    const bool fixed = p.role == ParameterEstimate::Role::kFixed;
    nlohmann::json q;
    q["value"] = fixed || p.identifiable ? JsonOrNull(p.value) : nlohmann::json(nullptr);
    q["optimizer_value"] = JsonOrNull(p.value);
    q["stderr"] = JsonOrNull(p.stderr_);
    q["ci95"] = IntervalJson(p.ci95);
    q["ci95_open"] = {p.ci95.lo_open, p.ci95.hi_open};
    q["ci95_method"] = p.ci95.method;
    q["ci95_covariance"] = IntervalJson(p.ci95_covariance);
    q["ci95_covariance_note"] = p.ci95_covariance.note;
    q["role"] = RoleName(p.role);
    q["unit"] = p.unit;
    q["identifiable"] = p.identifiable;
    q["at_bound"] = p.at_bound;
    q["bounds"] = {JsonOrNull(p.lower), JsonOrNull(p.upper)};
    q["conditional_on"] = p.conditional_on;
    q["note"] = p.ci95.note;
    ps[p.name] = q;
  }
  j["parameters"] = ps;
  j["kappa"] = DerivedJson(kappa);
  j["xdot_E_over_v_s"] = DerivedJson(kappa);
  j["xdot_E_over_v_s"]["note"] =
      "Eq. (4): one-contact launch velocity over sliding speed, equal to kappa (with rocking, "
      "Eq. (24), divide by K_lr)";
  j["pinned"] = nlohmann::json::array();
  for (const auto& p : pinned) {
    nlohmann::json q = DerivedJson(p.value);
    q["series"] = p.series;
    q["quantity"] = "f m v_s / F";
    j["pinned"].push_back(q);
  }
  j["eps_xi_curve"] = nlohmann::json::array();
  for (const auto& q : eps_xi_curve)
    j["eps_xi_curve"].push_back({{"eps", q.eps},
                                 {"xi_deg", JsonOrNull(q.xi_deg)},
                                 {"xi_lo_deg", JsonOrNull(q.xi_lo_deg)},
                                 {"xi_hi_deg", JsonOrNull(q.xi_hi_deg)},
                                 {"in_range", q.in_range}});
  j["chi2"] = JsonOrNull(chi2);
  j["chi2_data"] = JsonOrNull(chi2_data);
  j["objective"] = JsonOrNull(objective);
  j["dof"] = dof;
  j["reduced_chi2"] = JsonOrNull(reduced_chi2);
  j["p_value"] = JsonOrNull(p_value);
  j["aic"] = JsonOrNull(aic);
  j["bic"] = JsonOrNull(bic);
  j["aic_lmfit"] = JsonOrNull(aic_lmfit);
  j["bic_lmfit"] = JsonOrNull(bic_lmfit);
  j["information_criteria"] =
      "aic = chi2 + 2k, bic = chi2 + k ln(n) (sigmas known); aic_lmfit, bic_lmfit: n ln(chi2/n) + "
      "2k, + k ln(n) (lmfit)";
  j["n_points"] = n_points;
  j["n_residuals"] = n_residuals;
  j["n_parameters"] = n_parameters;
  j["sigma_mode"] = options.sigma_mode == SigmaMode::kScaled ? "scaled" : "absolute";
  j["covariance"] = {{"computed", covariance_computed},
                     {"message", covariance_message},
                     {"names", covariance_names},
                     {"matrix", covariance},
                     {"correlation", correlation}};
  j["residuals"] = nlohmann::json::array();
  for (const auto& q : residuals) {
    nlohmann::json r = {{"series", series_names.at(q.series)},
                        {"index", q.index},
                        {"record", q.record},
                        {"load_N", q.load_N},
                        {"speed_m_s", q.speed_m_s},
                        {"frequency_Hz", q.frequency_Hz},
                        {"frequency_sigma_Hz", q.frequency_sigma_Hz},
                        {"model_Hz", JsonOrNull(q.model_Hz)},
                        {"residual_Hz", JsonOrNull(q.residual_Hz)},
                        {"normalized", JsonOrNull(q.normalized)}};
    r["load_true_N"] = JsonOrNull(q.load_true_N);
    r["speed_true_m_s"] = JsonOrNull(q.speed_true_m_s);
    j["residuals"].push_back(r);
  }
  j["solver"] = {{"library", "Ceres Solver"},
                 {"termination", solver_termination},
                 {"iterations", solver_iterations},
                 {"initial_cost", JsonOrNull(initial_cost)},
                 {"final_cost", JsonOrNull(final_cost)},
                 {"brief_report", solver_brief},
                 {"time_s", time_s}};
  j["warnings"] = warnings;
  return j;
}

}  // namespace roughvib::fit
