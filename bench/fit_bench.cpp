// Time of a 50-point joint fit (two speeds x 25 loads, examples/series/synthetic-50-points.json):
// Eq. (40), xi free, Gaussian prior on eps (so both are identifiable), covariance and
// profile-likelihood intervals. bench/fit_vs_lmfit.py runs this beside lmfit doing the same fit.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "fit/fit.h"

namespace {

using namespace roughvib::fit;

const Series& Data() {
  static const Series s =
      ReadSeries(ROUGHVIB_SOURCE_DIR "/examples/series/synthetic-50-points.json");
  return s;
}

FitOptions Options(bool profile) {
  FitOptions o;
  o.model = ModelKind::kEq40;
  o.free = {"xi_deg"};
  o.priors = {{"eps", {0.1, 0.05}}};
  o.initial = {{"eps", 0.3}, {"xi_deg", 3.0}};  // the same start as lmfit's
  o.profile = profile;
  return o;
}

void BM_Fit50_CovarianceAndProfile(benchmark::State& state) {
  const FitOptions o = Options(true);
  for (auto _ : state) {
    FitResult r = Fit({Data()}, o);
    benchmark::DoNotOptimize(r.parameters[1].ci95.hi);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
  }
}
BENCHMARK(BM_Fit50_CovarianceAndProfile)->Unit(benchmark::kMillisecond);

void BM_Fit50_CovarianceOnly(benchmark::State& state) {
  const FitOptions o = Options(false);
  for (auto _ : state) {
    FitResult r = Fit({Data()}, o);
    benchmark::DoNotOptimize(r.parameters[1].value);
  }
}
BENCHMARK(BM_Fit50_CovarianceOnly)->Unit(benchmark::kMillisecond);

// Errors in variables: 50 extra parameters (true loads) with their own residuals.
void BM_Fit50_ErrorsInVariables(benchmark::State& state) {
  Series s = Data();
  for (auto& p : s.points) p.load_sigma_N = 0.01;
  const FitOptions o = Options(true);
  for (auto _ : state) {
    FitResult r = Fit({s}, o);
    benchmark::DoNotOptimize(r.parameters[1].ci95.hi);
  }
}
BENCHMARK(BM_Fit50_ErrorsInVariables)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
