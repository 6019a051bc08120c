#include "study/rough_convergence.h"

#include <cmath>
#include <optional>

#include "study/rough_ensemble.h"

namespace roughvib::study {

RoughConvergenceResult RunRoughConvergence(const sim::Scene& scene,
                                           const RoughConvergenceOptions& options) {
  struct Setting {
    std::string name;
    sim::EventMethod events;
    double step, tol;
  };
  const std::vector<Setting> settings = {
      {"exact events (reference)", sim::EventMethod::kExact, 0, 0},
      {"fixed step, paper (0.1 us, 0.01 um)", sim::EventMethod::kTolerance, 1e-7, 1e-8},
      {"fixed step 0.1 us, 1 nm", sim::EventMethod::kTolerance, 1e-7, 1e-9},
      {"fixed step 0.4 us, 0.01 um", sim::EventMethod::kTolerance, 4e-7, 1e-8},
  };
  RoughEnsembleOptions o;
  o.realisations = options.realisations;
  o.wear_cycles = 0;
  o.history = false;
  RoughConvergenceResult out;
  out.realisations = options.realisations;
  RoughEnsembleResult ref;
  auto value = [](const std::optional<SpectrumMaximum>& m, bool freq) {
    return m ? (freq ? m->frequency_Hz : m->amplitude) : std::nan("");
  };
  for (const auto& st : settings) {
    sim::Scene s = scene;
    s.numerics.events = st.events;
    if (st.step > 0) s.numerics.rk4_step_s = st.step;
    if (st.tol > 0) s.numerics.penetration_tolerance_m = st.tol;
    const RoughEnsembleResult r = RunRoughEnsemble(s, o);
    if (out.rows.empty()) ref = r;
    const RoughConvergenceRow row{.setting = st.name,
                                  .step_s = st.step,
                                  .tolerance_m = st.tol,
                                  .wall_s = r.wall_s,
                                  .impacts = r.impacts,
                                  .xdot_peak_Hz = value(r.initial.xdot_peak, true),
                                  .xdot_peak_m_s = value(r.initial.xdot_peak, false),
                                  .phidot_peak_Hz = value(r.initial.phidot_peak, true),
                                  .phidot_peak_rad_s = value(r.initial.phidot_peak, false)};
    out.rows.push_back(row);
  }
  const RoughConvergenceRow& r0 = out.rows.front();
  auto rel = [](double a, double b) { return std::fabs(a - b) / std::fabs(b); };
  for (auto& r : out.rows) {
    r.xdot_peak_Hz_rel_error = rel(r.xdot_peak_Hz, r0.xdot_peak_Hz);
    r.xdot_peak_m_s_rel_error = rel(r.xdot_peak_m_s, r0.xdot_peak_m_s);
    r.phidot_peak_Hz_rel_error = rel(r.phidot_peak_Hz, r0.phidot_peak_Hz);
    r.phidot_peak_rad_s_rel_error = rel(r.phidot_peak_rad_s, r0.phidot_peak_rad_s);
  }
  const double n = std::sqrt(static_cast<double>(options.realisations));
  out.xdot_peak_Hz_rel_sem = ref.initial.xdot_stats.std_Hz / n / r0.xdot_peak_Hz;
  out.xdot_peak_m_s_rel_sem = ref.initial.xdot_stats.std_amplitude / n / r0.xdot_peak_m_s;
  out.phidot_peak_Hz_rel_sem = ref.initial.phidot_stats.std_Hz / n / r0.phidot_peak_Hz;
  out.phidot_peak_rad_s_rel_sem = ref.initial.phidot_stats.std_amplitude / n / r0.phidot_peak_rad_s;
  return out;
}

}  // namespace roughvib::study
