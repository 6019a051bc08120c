#include "study/convergence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "model/closed_form.h"
#include "signal/average.h"
#include "signal/spectrum.h"
#include "sim/phases.h"

namespace roughvib::study {

namespace {

// Impact times of the first runs of a setting, one list per phase.
using EarlyTimes = std::vector<std::vector<double>>;

// Mean and standard error of the mean (relative to |mean| when `relative`).
std::optional<double> MeanSem(const std::vector<double>& v, double* sem, bool relative) {
  if (v.empty()) return std::nullopt;
  double m = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  *sem = v.size() > 1
             ? std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()))
             : 0;
  if (relative) *sem /= std::fabs(m);
  return m;
}

ConvergenceRow RunOne(sim::Scene s, sim::FlightMethod flight, sim::EventMethod events, double step,
                      double tol, const ConvergenceOptions& opt, const EarlyTimes* reference,
                      EarlyTimes* early) {
  s.numerics.flight = flight;
  s.numerics.events = events;
  if (step > 0) s.numerics.rk4_step_s = step;
  if (tol > 0) s.numerics.penetration_tolerance_m = tol;
  s.output.impacts = true;  // the early impact times
  s.output.channels = {"xdot"};
  ConvergenceRow row;
  row.flight = flight;
  row.events = events;
  row.step_s = (flight == sim::FlightMethod::kRk4 || events == sim::EventMethod::kTolerance)
                   ? s.numerics.rk4_step_s
                   : 0;
  row.tolerance_m = events == sim::EventMethod::kTolerance ? s.numerics.penetration_tolerance_m : 0;
  row.wall_s = 0;
  std::vector<double> periods, xdots, peaks;
  const std::size_t K = static_cast<std::size_t>(std::max(0, opt.early_impacts));
  bool early_ok = reference != nullptr;
  double early_err = 0;
  // Every run counts, whatever its regime: the row reports the first run's regime, or the last
  // one that did not bounce.
  sim::PhaseOptions phases;
  phases.phases = opt.phases;
  phases.failed = sim::FailedPhase::kRecord;
  phases.repeats = opt.repeats;
  phases.simulate.keep_series = true;  // the |Xdot| peak
  const sim::PhasesSummary ran = sim::RunPhases(s, phases, [&](const sim::PhaseRun& run) {
    const sim::SimulationResult& r = run.result;
    const int k = run.index;
    std::vector<double> t;
    for (std::size_t i = 0; i < r.impacts.size() && i < K; ++i) t.push_back(r.impacts[i].t_s);
    if (reference) {
      const auto& ref = (*reference)[static_cast<std::size_t>(k)];
      if (t.size() < K || ref.size() < K) early_ok = false;
      for (std::size_t i = 0; i < std::min(t.size(), ref.size()); ++i)
        early_err = std::max(early_err, std::fabs(t[i] - ref[i]));
    }
    if (early) early->push_back(std::move(t));
    if (auto it = r.series.channels.find("xdot");
        it != r.series.channels.end() && it->second.size() >= 64) {
      const auto sp = signal::ComputeAmplitudeSpectrum(it->second, s.output.sample_rate_Hz);
      signal::SpectrumAverager one;
      one.Add(sp.frequency_Hz, sp.amplitude);
      if (auto m = MaximumInBand(one.Result(), opt.spectrum.band_lo_Hz, opt.spectrum.band_hi_Hz,
                                 opt.spectrum.smooth_Hz))
        peaks.push_back(m->frequency_Hz);
    }
    row.wall_s += run.fastest_wall_s;  // wall time of the whole setting: all phases
    row.impacts += r.summary.impacts;
    if (r.summary.impact_period_s) periods.push_back(*r.summary.impact_period_s);
    if (r.summary.xdot_E_m_s) xdots.push_back(*r.summary.xdot_E_m_s);
    row.max_penetration_m = std::max(row.max_penetration_m, r.summary.max_penetration_m);
    if (k == 0 || !run.bouncing()) row.regime = sim::RegimeName(r.summary.regime);
    row.periodic = row.periodic && r.summary.periodic;
  });
  row.runs = ran.runs;
  row.period_s = MeanSem(periods, &row.period_rel_sem, true);
  row.xdot_E_m_s = MeanSem(xdots, &row.xdot_rel_sem, true);
  row.xdot_peak_Hz = MeanSem(peaks, &row.xdot_peak_sem_Hz, false);
  if (early_ok) row.early_time_error_s = early_err;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s flight, %s",
                flight == sim::FlightMethod::kExact ? "exact" : "RK4",
                events == sim::EventMethod::kExact ? "exact events" : "events to tolerance");
  row.setting = buf;
  return row;
}

}  // namespace

ConvergenceResult RunConvergence(const sim::Scene& scene, const ConvergenceOptions& opt) {
  ConvergenceResult out;
  // Settings, cheapest-to-describe first.
  EarlyTimes ref;
  out.rows.push_back(
      RunOne(scene, sim::FlightMethod::kExact, sim::EventMethod::kExact, 0, 0, opt, nullptr, &ref));
  for (double tol : opt.tolerances_m)
    out.rows.push_back(RunOne(scene, sim::FlightMethod::kExact, sim::EventMethod::kTolerance, 0,
                              tol, opt, &ref, nullptr));
  // The event search's step at the paper's tolerance, first with the exact flight, then with RK4:
  // RK4 integrates these flights exactly (x'' = -F/m and phi'' = 0 between impacts: polynomials
  // of degree 2 and 1 in t, within its order 4), so the two give the same impacts to rounding
  // (EventLoop tests; the table shows it) and what the step changes is the event location alone.
  const double tol0 = scene.numerics.penetration_tolerance_m;
  const char* floor_note =
      "the error is the event search's, not the step's: an impact is accepted at any penetration "
      "up to tol "
      "(its time off by up to tol / |gap rate|), and where in that range the step grid lands "
      "changes "
      "with the step, not monotonically";
  for (const auto flight : {sim::FlightMethod::kExact, sim::FlightMethod::kRk4})
    for (double h : opt.rk4_steps_s) {
      out.rows.push_back(
          RunOne(scene, flight, sim::EventMethod::kTolerance, h, tol0, opt, &ref, nullptr));
      out.rows.back().note =
          flight == sim::FlightMethod::kRk4
              ? std::string("RK4 is exact on these flights (polynomials in t): ") + floor_note
              : floor_note;
    }
  out.rows.push_back(RunOne(scene, sim::FlightMethod::kRk4, sim::EventMethod::kExact, 1e-7, 0, opt,
                            &ref, nullptr));
  if (!out.rows.front().periodic)
    out.rows.front().note =
        "this run is not periodic (the Section 3 orbit is unstable, Floquet multiplier ~2.2 per "
        "period; the "
        "sawtooth runs are chaotic): every setting, rounding included, leaves the reference "
        "trajectory after "
        "some tens of impacts, so long-run period and xdot_E differ by where each wanders, not by "
        "accuracy; "
        "the early impact times and the |Xdot| peak over phases are what converge";

  const bool closed_form =
      scene.body.kind == sim::BodyKind::kPoint && scene.surface.kind == sim::SurfaceKind::kIdeal;
  if (closed_form) {
    const auto cf = model::SolveClosedForm(sim::ClosedFormParameters(scene));
    if (cf.f_b_Hz) out.reference_period_s = 1.0 / *cf.f_b_Hz;
    out.reference_xdot_E_m_s = cf.xdot_E_m_s;
    out.reference = "closed form: period 1/f_b of Eq. (8), xdot_E of Eq. (4)";
  } else {
    out.reference_period_s = out.rows.front().period_s;
    out.reference_xdot_E_m_s = out.rows.front().xdot_E_m_s;
    out.reference = "the exact-flight, exact-event setting (no closed form for this scene), " +
                    std::to_string(out.rows.front().runs) + " sawtooth phases";
  }
  for (auto& r : out.rows) {
    if (r.period_s && out.reference_period_s)
      r.period_rel_error = std::fabs(*r.period_s / *out.reference_period_s - 1);
    if (r.xdot_E_m_s && out.reference_xdot_E_m_s)
      r.xdot_rel_error = std::fabs(*r.xdot_E_m_s / *out.reference_xdot_E_m_s - 1);
  }
  return out;
}

}  // namespace roughvib::study
