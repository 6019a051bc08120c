#include "study/convergence.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "model/closed_form.h"

namespace roughvib::study {

namespace {

ConvergenceRow RunOne(sim::Scene s, sim::FlightMethod flight, sim::EventMethod events, double step,
                      double tol, int repeats, int phases) {
  s.numerics.flight = flight;
  s.numerics.events = events;
  if (step > 0) s.numerics.rk4_step_s = step;
  if (tol > 0) s.numerics.penetration_tolerance_m = tol;
  s.output.impacts = false;
  sim::SimulateOptions o;
  o.keep_series = false;  // only the summary: the series would cost time, not accuracy
  ConvergenceRow row;
  row.flight = flight;
  row.events = events;
  row.step_s = (flight == sim::FlightMethod::kRk4 || events == sim::EventMethod::kTolerance) ? s.numerics.rk4_step_s : 0;
  row.tolerance_m = events == sim::EventMethod::kTolerance ? s.numerics.penetration_tolerance_m : 0;
  row.wall_s = 0;
  const bool saw = s.surface.kind == sim::SurfaceKind::kSawtooth;
  const int n = saw ? std::max(1, phases) : 1;
  const double lambda = saw ? s.surface.tooth_height_m / std::tan(s.surface.xi_rad) : 0;
  const double phase0 = s.surface.phase_m;
  std::vector<double> periods, xdots;
  for (int k = 0; k < n; ++k) {
    s.surface.phase_m = phase0 + lambda * k / n;
    double best = 1e300;
    sim::SimulationResult r;
    for (int rep = 0; rep < std::max(1, repeats); ++rep) {
      r = sim::Simulate(s, o);
      best = std::min(best, r.summary.wall_s);
    }
    row.wall_s += best;  // wall time of the whole setting: all phases
    row.impacts += r.summary.impacts;
    if (r.summary.impact_period_s) periods.push_back(*r.summary.impact_period_s);
    if (r.summary.xdot_E_m_s) xdots.push_back(*r.summary.xdot_E_m_s);
    row.max_penetration_m = std::max(row.max_penetration_m, r.summary.max_penetration_m);
    if (k == 0 || r.summary.regime != sim::Regime::kBouncing) row.regime = sim::RegimeName(r.summary.regime);
  }
  row.runs = n;
  auto mean_sem = [](const std::vector<double>& v, double* sem) -> std::optional<double> {
    if (v.empty()) return std::nullopt;
    double m = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    double ss = 0;
    for (double x : v) ss += (x - m) * (x - m);
    *sem = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size())) / std::fabs(m) : 0;
    return m;
  };
  row.period_s = mean_sem(periods, &row.period_rel_sem);
  row.xdot_E_m_s = mean_sem(xdots, &row.xdot_rel_sem);
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s flight, %s", flight == sim::FlightMethod::kExact ? "exact" : "RK4",
                events == sim::EventMethod::kExact ? "exact events" : "events to tolerance");
  row.setting = buf;
  return row;
}

}  // namespace

ConvergenceResult RunConvergence(const sim::Scene& scene, const ConvergenceOptions& opt) {
  ConvergenceResult out;
  const int R = opt.repeats, P = opt.phases;
  // Settings, cheapest-to-describe first.
  out.rows.push_back(RunOne(scene, sim::FlightMethod::kExact, sim::EventMethod::kExact, 0, 0, R, P));
  for (double tol : opt.tolerances_m)
    out.rows.push_back(RunOne(scene, sim::FlightMethod::kExact, sim::EventMethod::kTolerance, 0, tol, R, P));
  for (double h : opt.rk4_steps_s)
    out.rows.push_back(RunOne(scene, sim::FlightMethod::kRk4, sim::EventMethod::kTolerance, h,
                              scene.numerics.penetration_tolerance_m, R, P));
  out.rows.push_back(RunOne(scene, sim::FlightMethod::kRk4, sim::EventMethod::kExact, 1e-7, 0, R, P));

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
