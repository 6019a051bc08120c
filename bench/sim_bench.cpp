// Simulator throughput: wall time per 0.01 s simulated and impacts per second for the paper's
// scenes (issue 5 target: under 10 ms per 0.01 s of the Section 4.3 scene). Run:
//   build/bin/sim_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include "sim/engine.h"
#include "sim/paper_scenes.h"
#include "sim/scene.h"

namespace {

using namespace roughvib::sim;

// Section 4.3's scene, corrected reading of Table 1 (as `reproduce` runs it).
Scene Section43(double mu, bool series) {
  Scene s = Section43Slider(roughvib::model::Preset("paper-table1-corrected"), mu);
  s.output.impacts = false;
  if (!series) s.output.channels.clear();
  return s;
}

Scene Ball(EventMethod events) {
  Scene s = Section43(0, false);
  s.body.kind = BodyKind::kPoint;
  s.contacts.kind = ContactsKind::kSingle;
  s.surface.kind = SurfaceKind::kIdeal;
  s.numerics.events = events;
  return s;
}

void Run(benchmark::State& state, const Scene& scene, bool series) {
  SimulateOptions o;
  o.keep_series = series;
  long impacts = 0;
  for (auto _ : state) {
    SimulationResult r = Simulate(scene, o);
    impacts = r.summary.impacts;
    benchmark::DoNotOptimize(r);
  }
  state.counters["impacts"] = static_cast<double>(impacts);
  state.counters["impacts_per_s"] = benchmark::Counter(
      static_cast<double>(impacts) * state.iterations(), benchmark::Counter::kIsRate);
}

void BM_Section43_mu05(benchmark::State& st) { Run(st, Section43(0.5, false), false); }
void BM_Section43_mu05_series2MHz(benchmark::State& st) { Run(st, Section43(0.5, true), true); }
void BM_Section43_mu0(benchmark::State& st) { Run(st, Section43(0.0, false), false); }
void BM_BallIdeal_exact(benchmark::State& st) { Run(st, Ball(EventMethod::kExact), false); }
void BM_BallIdeal_paperTolerance(benchmark::State& st) {
  Run(st, Ball(EventMethod::kTolerance), false);
}

BENCHMARK(BM_Section43_mu05)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Section43_mu05_series2MHz)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Section43_mu0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BallIdeal_exact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BallIdeal_paperTolerance)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
