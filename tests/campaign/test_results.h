// Hand-made results for the campaign tests: a record with every field set, converged fits with a
// chosen p-value, a small analysed campaign.
#pragma once
#include <cmath>
#include <optional>

#include "campaign/analysis.h"

namespace roughvib::campaign::fixtures {

// A steady record with three peaks, the main one the second (index 1): its sigma widened by the
// scatter, as the record analysis gives it. Peaks 1 and 2 share a frequency on purpose: only the
// index says which is the main one.
inline RecordResult SteadyRecord(const std::string& file = "rec-01.h5") {
  RecordResult r;
  r.file = file;
  r.path = "/data/" + file;
  r.hash = "0123456789abcdef";
  r.format = "hdf5";
  r.channel = "displacement";
  r.unit = "m";
  r.mode = "steady";
  r.samples = 20000;
  r.sample_rate_Hz = 10000;
  r.duration_s = 2;
  r.load_N = 0.45;
  r.speed_m_s = 16;
  r.spindle_rpm = 1200.5;
  r.filled = {"load_N from the file"};
  r.warnings = {"a warning"};
  r.clipped = true;
  r.gauge_range_m = 2.5e-3;
  r.peaks = {{20.0, 0.01, 1e-6, 30, 0.5, "order-1", 1},
             {145.25, 0.125, 3e-5, 41.5, 0.75, "unknown", 0},
             {145.25, 0.5, 1e-7, 12.5, 1.5, "unknown", 0}};
  r.main_peak = MainPeak{1, std::nullopt, 145.25, 0.25, 0.2};
  r.plot.excerpt_t_s = {0, 1e-4, 2e-4};
  r.plot.excerpt_m = {1e-6, -2e-6, 0.1 + 0.2};
  r.plot.spectrum_Hz = {5, 10};
  r.plot.spectrum_amp = {1e-7, 2e-7};
  r.seconds = 0.125;
  return r;
}

// A run-up whose main peak is a ridge (no peak index).
inline RecordResult RunUpRecord() {
  RecordResult r = SteadyRecord("rec-10-runup.h5");
  r.mode = "run-up";
  r.spindle_rpm.reset();
  r.peaks = {{145.25, 0.1, 1e-6, 20, 1, "unknown", 0}};
  r.ridges = {{{0.1, 0.2}, {150, 140}, -1.01, 0.02, 145.25, "roughness", 0}};
  r.main_peak = MainPeak{std::nullopt, 0, 145.25, 7.07, 0};
  r.plot.sg_time_s = {0.1, 0.2};
  r.plot.sg_freq_Hz = {100, 200, 300};
  r.plot.sg_amp = {1, 2, 3, 4, 5, 6};
  return r;
}

// A record without a main peak.
inline RecordResult NoPeakRecord() {
  RecordResult r = SteadyRecord("rec-06-lifted.h5");
  r.peaks.clear();
  r.main_peak.reset();
  r.message = "no peak in the band";
  return r;
}

// A converged fit with chi-square p-value `p` (none: no degrees of freedom) and, when `pinned`,
// the number its series pin, C = f m v_s / F, with an interval.
inline fit::FitResult ConvergedFit(std::optional<double> p, bool pinned = true) {
  fit::FitResult f;
  f.status = fit::FitResult::Status::kConverged;
  f.message = "converged";
  f.p_value = p;
  f.kappa.available = true;
  f.kappa.value = 0.03;
  if (pinned) {
    fit::FitResult::Pinned c;
    c.series = "frequency vs load at 16 m/s";
    c.value.available = true;
    c.value.value = 0.2;
    c.value.ci95 = {true, 0.19, 0.21, false, false, "profile", ""};
    f.pinned.push_back(c);
  }
  fit::ParameterEstimate eps, xi;
  eps.parameter = fit::Parameter::kEps;
  eps.name = "eps";
  eps.value = 0.1;
  xi.parameter = fit::Parameter::kXiDeg;
  xi.name = "xi_deg";
  xi.unit = "deg";
  xi.role = fit::ParameterEstimate::Role::kFree;
  xi.value = 1.95;
  f.parameters = {eps, xi};
  return f;
}

}  // namespace roughvib::campaign::fixtures
