// What more than one writer in src/report derives from the results, defined once. Internal to
// src/report.
#pragma once
#include "campaign/analysis.h"

namespace roughvib::report::internal {

// A parameter's role in words, on the page and in results.h5 (fit/report.cpp names them the same
// for the fit's JSON).
inline const char* RoleName(fit::ParameterEstimate::Role r) {
  using Role = fit::ParameterEstimate::Role;
  return r == Role::kFree ? "free" : r == Role::kPrior ? "prior" : "fixed";
}

// Whether `p` is the record's main (roughness-induced) peak: main_peak is kept as a copy (its
// sigma widened by the jitter), so it is recognised by its frequency.
inline bool IsMainPeak(const campaign::RecordResult& r, const campaign::RecordResult::Peak& p) {
  return r.main_peak && r.main_peak->frequency_Hz == p.frequency_Hz;
}

}  // namespace roughvib::report::internal
