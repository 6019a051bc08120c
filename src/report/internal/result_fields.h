// What more than one writer in src/report derives from the results, defined once. Internal to
// src/report.
#pragma once
#include "common/output.h"
#include "fit/fit.h"

namespace roughvib::report::internal {

// A parameter's role in words, on the page and in results.h5 (fit/report.cpp names them the same
// for the fit's JSON).
inline const char* RoleName(fit::ParameterEstimate::Role r) {
  using Role = fit::ParameterEstimate::Role;
  return r == Role::kFree ? "free" : r == Role::kPrior ? "prior" : "fixed";
}

// results.h5's /fit table: one row per parameter of the fit (fit::FitResult::parameters).
const output::Description<fit::ParameterEstimate>& FitParameterColumns();
// results.h5's /fit/eps_xi_curve: the eps-xi curve of equal fit.
const output::Description<fit::EpsXiPoint>& EpsXiColumns();

}  // namespace roughvib::report::internal
