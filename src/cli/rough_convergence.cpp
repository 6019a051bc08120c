#include "cli/rough_convergence.h"

#include <cmath>
#include <ostream>
#include <sstream>

#include "cli/output.h"
#include "report/rough_ensemble.h"

namespace roughvib::cli {

// Settings: the exact event search (the reference) and the paper's fixed-step method at several
// steps and penetration tolerances, each on the same realisations (initial shapes, no wear: the
// event location is what differs). The runs are chaotic, so single trajectories cannot be
// compared: the error is that of the ensemble-mean spectrum's peaks, shown beside the
// statistical standard error of the reference's peak (std of the realisations' peaks / sqrt n),
// below which no setting can be told apart from the reference.
void RunRoughConvergence(const sim::Scene& scene, const std::string& scene_file, bool json,
                         const std::string& csv, int realisations, const Streams& io) {
  struct Setting { std::string name; sim::EventMethod events; double step, tol; };
  const std::vector<Setting> settings = {
      {"exact events (reference)", sim::EventMethod::kExact, 0, 0},
      {"fixed step, paper (0.1 us, 0.01 um)", sim::EventMethod::kTolerance, 1e-7, 1e-8},
      {"fixed step 0.1 us, 1 nm", sim::EventMethod::kTolerance, 1e-7, 1e-9},
      {"fixed step 0.4 us, 0.01 um", sim::EventMethod::kTolerance, 4e-7, 1e-8},
  };
  report::RoughEnsembleOptions o;
  o.realisations = realisations;
  o.wear_cycles = 0;
  o.history = false;
  struct Out { std::string name; double step, tol, wall, fx, ax, fp, ap; long impacts; double pen; };
  std::vector<Out> rows;
  report::RoughEnsembleResult ref;
  for (const auto& st : settings) {
    sim::Scene s = scene;
    s.numerics.events = st.events;
    if (st.step > 0) s.numerics.rk4_step_s = st.step;
    if (st.tol > 0) s.numerics.penetration_tolerance_m = st.tol;
    const report::RoughEnsembleResult r = report::RunRoughEnsemble(s, o);
    if (rows.empty()) ref = r;
    auto f = [](const std::optional<report::SpectrumMaximum>& m, bool freq) {
      return m ? (freq ? m->frequency_Hz : m->amplitude) : std::nan("");
    };
    rows.push_back({st.name, st.step, st.tol, r.wall_s, f(r.initial.xdot_peak, true),
                    f(r.initial.xdot_peak, false), f(r.initial.phidot_peak, true),
                    f(r.initial.phidot_peak, false), r.impacts, 0});
  }
  const double n = std::sqrt(static_cast<double>(realisations));
  const double sem_fx = ref.initial.xdot_stats.std_Hz / n, sem_ax = ref.initial.xdot_stats.std_amplitude / n;
  const double sem_fp = ref.initial.phidot_stats.std_Hz / n, sem_ap = ref.initial.phidot_stats.std_amplitude / n;
  const Out& r0 = rows.front();
  auto rel = [](double a, double b) { return std::fabs(a - b) / std::fabs(b); };
  nlohmann::json jr = nlohmann::json::array();
  std::ostringstream c;
  c << "# roughvib convergence (rough scene); reference: exact events, " << realisations
    << " realisations\nsetting,step_s,tolerance_m,wall_s,impacts,xdot_peak_Hz,xdot_peak_Hz_rel_error,"
       "xdot_peak_m_s,xdot_peak_m_s_rel_error,phidot_peak_Hz,phidot_peak_Hz_rel_error,"
       "phidot_peak_rad_s,phidot_peak_rad_s_rel_error\n";
  for (const auto& r : rows) {
    jr.push_back({{"setting", r.name}, {"step_s", r.step}, {"tolerance_m", r.tol}, {"wall_s", r.wall},
                  {"impacts", r.impacts},
                  {"xdot_peak_Hz", r.fx}, {"xdot_peak_Hz_rel_error", rel(r.fx, r0.fx)},
                  {"xdot_peak_m_s", r.ax}, {"xdot_peak_m_s_rel_error", rel(r.ax, r0.ax)},
                  {"phidot_peak_Hz", r.fp}, {"phidot_peak_Hz_rel_error", rel(r.fp, r0.fp)},
                  {"phidot_peak_rad_s", r.ap}, {"phidot_peak_rad_s_rel_error", rel(r.ap, r0.ap)}});
    c << '"' << r.name << "\"," << Num(r.step, 6) << "," << Num(r.tol, 6) << "," << Num(r.wall, 6) << ","
      << r.impacts << "," << Num(r.fx, 8) << "," << Num(rel(r.fx, r0.fx), 4) << "," << Num(r.ax, 8) << ","
      << Num(rel(r.ax, r0.ax), 4) << "," << Num(r.fp, 8) << "," << Num(rel(r.fp, r0.fp), 4) << ","
      << Num(r.ap, 8) << "," << Num(rel(r.ap, r0.ap), 4) << "\n";
  }
  if (!csv.empty()) WriteFileAtomic(csv, c.str());
  const nlohmann::json sem = {{"xdot_peak_Hz_rel", sem_fx / r0.fx}, {"xdot_peak_m_s_rel", sem_ax / r0.ax},
                              {"phidot_peak_Hz_rel", sem_fp / r0.fp}, {"phidot_peak_rad_s_rel", sem_ap / r0.ap}};
  if (json) {
    *io.out << nlohmann::json{{"reference", "exact events"}, {"realisations", realisations},
                              {"rows", jr}, {"reference_statistical_error", sem},
                              {"scene_file", scene_file}, {"provenance", Provenance("convergence")}}
                   .dump(2)
            << "\n";
    return;
  }
  *io.out << "Error of the Fig. 11 peaks (initial shapes, " << realisations
          << " realisations) against run time for " << scene_file << "\n"
          << "statistical error of the reference (sem/peak): |Xdot| f " << Num(sem_fx / r0.fx, 2)
          << ", height " << Num(sem_ax / r0.ax, 2) << "; |Phidot| f " << Num(sem_fp / r0.fp, 2)
          << ", height " << Num(sem_ap / r0.ap, 2) << "\n\n";
  using A = Table::Align;
  Table t({"setting", "wall [s]", "impacts", "|Xdot| f err", "height err", "|Phidot| f err", "height err"},
          {A::kLeft, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight});
  for (const auto& r : rows)
    t.AddRow({r.name, Num(r.wall, 3), std::to_string(r.impacts), Num(rel(r.fx, r0.fx), 2),
              Num(rel(r.ax, r0.ax), 2), Num(rel(r.fp, r0.fp), 2), Num(rel(r.ap, r0.ap), 2)});
  t.Print(*io.out);
}

}  // namespace roughvib::cli
