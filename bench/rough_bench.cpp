// Section 4.4's whole Fig. 11 study, timed: 30 realisations x (1 initial + 20 wear cycles) x
// 0.01 s, 400 x 10 000 points (examples/scenes/rough-fig11-corrected.json), on 2 threads; then
// 1 vs 2 thread scaling on a reduced ensemble, and the ratio against the straightforward
// fixed-step method (the paper's 0.1 us step, halved until the penetration is within 0.01 um)
// run in the same process on the same realisations. Run:
//   build/bin/rough_bench [SCENE.json] [--quick]
// Prints one JSON object. Peak RSS from getrusage (the whole process).
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "sim/engine.h"
#include "sim/rough.h"
#include "sim/scene.h"
#include "study/rough_ensemble.h"

using namespace roughvib;

namespace {
double PeakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}
double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
nlohmann::json Peaks(const study::RoughEnsembleResult& r) {
  auto j = study::ToJson(r, false);
  return {{"initial",
           {{"xdot_peak_Hz", j["initial"]["xdot_peak_Hz"]},
            {"xdot_peak_m_s", j["initial"]["xdot_peak_m_s"]},
            {"phidot_peak_Hz", j["initial"]["phidot_peak_Hz"]},
            {"phidot_peak_rad_s", j["initial"]["phidot_peak_rad_s"]}}},
          {"worn",
           {{"xdot_peak_Hz", j["worn"]["xdot_peak_Hz"]},
            {"xdot_peak_m_s", j["worn"]["xdot_peak_m_s"]},
            {"phidot_peak_Hz", j["worn"]["phidot_peak_Hz"]},
            {"phidot_peak_rad_s", j["worn"]["phidot_peak_rad_s"]}}}};
}
}  // namespace

int main(int argc, char** argv) {
  std::string path =
      std::string(ROUGHVIB_SOURCE_DIR) + "/examples/scenes/rough-fig11-corrected.json";
  bool quick = false;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--quick") == 0)
      quick = true;
    else
      path = argv[k];
  }
  const sim::Scene scene = sim::ReadScene(path);
  nlohmann::json out;
  out["scene"] = path;
  // 1. The whole study on 2 threads.
  study::RoughEnsembleOptions o;
  o.realisations = quick ? 4 : 30;
  o.wear_cycles = quick ? 3 : scene.wear.cycles;
  o.threads = 2;
  o.history = false;
  const study::RoughEnsembleResult full = study::RunRoughEnsemble(scene, o);
  out["study"] = {{"realisations", o.realisations},
                  {"wear_cycles", *o.wear_cycles},
                  {"runs", full.runs},
                  {"wall_s", full.wall_s},
                  {"threads", 2},
                  {"impacts", full.impacts},
                  {"impacts_per_s", static_cast<double>(full.impacts) / full.wall_s},
                  {"run_wall_s_mean", full.run_wall_s / static_cast<double>(full.runs)},
                  {"cpu_s", full.cpu_s},
                  {"cpu_s_per_run", full.cpu_s / static_cast<double>(full.runs)},
                  // CPU time per wall second: 2 = both threads busy, whatever the machine load.
                  {"parallelism", full.cpu_s / full.wall_s},
                  {"cycle_wall_s", full.wall_s / static_cast<double>(full.runs) * 2},
                  {"peak_rss_MiB", PeakRssMiB()},
                  {"peaks", Peaks(full)},
                  {"steady_realisations", full.steady}};
  std::cerr << out.dump(2) << "\n";
  // 2. Scaling: a reduced ensemble on 1 and on 2 threads (identical results required).
  study::RoughEnsembleOptions s = o;
  s.realisations = quick ? 2 : 8;
  s.wear_cycles = quick ? 1 : 3;
  s.threads = 1;
  const study::RoughEnsembleResult r1 = study::RunRoughEnsemble(scene, s);
  s.threads = 2;
  const study::RoughEnsembleResult r2 = study::RunRoughEnsemble(scene, s);
  const bool identical =
      r1.worn.xdot.mean == r2.worn.xdot.mean && r1.initial.phidot.mean == r2.initial.phidot.mean;
  out["scaling"] = {{"realisations", s.realisations},
                    {"wear_cycles", *s.wear_cycles},
                    {"wall_1_thread_s", r1.wall_s},
                    {"wall_2_threads_s", r2.wall_s},
                    {"speedup", r1.wall_s / r2.wall_s},
                    {"identical_results", identical},
                    {"cpu_1_thread_s", r1.cpu_s},
                    {"cpu_2_threads_s", r2.cpu_s},
                    // Wall speed-up the CPU times allow: a loaded machine can hide it in wall time.
                    {"parallelism_2_threads", r2.cpu_s / r2.wall_s}};
  std::cerr << out["scaling"].dump(2) << "\n";
  // 3. Exact event search vs the paper's fixed step on the same realisations (initial shapes,
  // 0.01 s each). Accuracy: the first impact time against the exact one (the runs are chaotic,
  // so later impacts are compared statistically: the mean impact rate and the spectra's peaks).
  const int nreal = quick ? 1 : 3;
  double t_exact = 0, t_fixed = 0, err_first = 0;
  long imp_exact = 0, imp_fixed = 0;
  study::RoughEnsembleOptions e1;
  e1.realisations = nreal;
  e1.wear_cycles = 0;
  e1.threads = 1;
  e1.history = false;
  double t0 = Now();
  const study::RoughEnsembleResult ex = study::RunRoughEnsemble(scene, e1);
  t_exact = Now() - t0;
  imp_exact = ex.impacts;
  sim::Scene fixed = scene;
  fixed.numerics.events = sim::EventMethod::kTolerance;  // 0.1 us steps, 0.01 um (scene defaults)
  t0 = Now();
  const study::RoughEnsembleResult fx = study::RunRoughEnsemble(fixed, e1);
  t_fixed = Now() - t0;
  imp_fixed = fx.impacts;
  {
    sim::Scene a = scene;
    a.output.impacts = true;
    a.duration_s = 2e-4;
    sim::Scene b = a;
    b.numerics.events = sim::EventMethod::kTolerance;
    const auto ra = sim::Simulate(a), rb = sim::Simulate(b);
    if (!ra.impacts.empty() && !rb.impacts.empty())
      err_first = std::fabs(ra.impacts[0].t_s - rb.impacts[0].t_s);
  }
  out["fixed_step"] = {{"realisations", nreal},
                       {"exact_wall_s", t_exact},
                       {"fixed_step_wall_s", t_fixed},
                       {"ratio_fixed_over_exact", t_fixed / t_exact},
                       {"exact_impacts", imp_exact},
                       {"fixed_step_impacts", imp_fixed},
                       {"first_impact_time_difference_s", err_first},
                       {"exact_peaks", Peaks(ex)["initial"]},
                       {"fixed_step_peaks", Peaks(fx)["initial"]},
                       {"rk4_step_s", fixed.numerics.rk4_step_s},
                       {"penetration_tolerance_m", fixed.numerics.penetration_tolerance_m}};
  out["peak_rss_MiB"] = PeakRssMiB();
  std::cout << out.dump(2) << "\n";
  return 0;
}
