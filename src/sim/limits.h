// Bounded work for one run (issue 34): the memory a run keeps (time series, impact log), estimated
// from the scene's settings before it starts and counted while it runs, and the fixed-step work
// of RK4 flights and tolerance event searches. Each limit names the setting to change.
#pragma once
#include <cstddef>
#include <optional>
#include <string>

#include "sim/engine.h"
#include "sim/scene.h"

namespace roughvib::sim {

// The process's own memory besides what a run keeps: code, libraries (HDF5, FFTW, Ceres, MPI),
// the scene and the rough profiles. `roughvib simulate` of a 1e-9 s run peaks at 15-20 MiB
// RSS; 64 MiB leaves room for the allocator's arenas and FFTW's plans.
inline constexpr double kBaselineBytes = 64.0 * (1u << 20);
// What malloc adds to every block (glibc: an 8-byte header, blocks rounded up to 16 bytes).
inline constexpr double kMallocOverheadBytes = 16.0;

// Bytes one impact log entry holds for an impact of `contacts` closed contacts: the record, its
// four per-contact vectors (contacts, normal and tangential impulses, gaps) with malloc's
// overhead, and twice the record again for std::vector's growth (at a reallocation the old and
// the new buffer, 1 + 2 records per record kept, are live together).
double ImpactRecordBytes(std::size_t contacts);

// Samples per channel the sampler keeps over duration_s: t_k = k dt for t_k <= duration_s,
// dt = 1 / output.sample_rate_Hz, i.e. floor(duration_s x sample_rate_Hz) + 1 (as a double: the
// estimate is made before anything is allocated, so it must not overflow).
double SeriesSamples(const Scene& scene);

// The memory a run of `scene` will keep, before it starts (MemoryBudget checks it).
struct MemoryEstimate {
  double series_samples = 0;  // per channel (0 when the series is not kept)
  double channels = 0;
  double series_bytes = 0;  // samples x channels x 8, reserved exactly before the run
  double copies_bytes = 0;  // SimulateOptions::series_copies x series_bytes (the caller's)
  // The closed form's impact rate where it has one (the idealised surface: Eq. (8)'s f_b for
  // a point, Eq. (28)'s f_c for the slider), x duration_s, at most numerics.max_impacts; absent
  // elsewhere (sawtooth and rough surfaces: the log is only counted while the run goes).
  std::optional<double> expected_impacts;
  std::optional<double> impact_rate_Hz;
  double impact_log_bytes = 0;  // expected_impacts x ImpactRecordBytes (with output.impacts)
  double baseline_bytes = kBaselineBytes;
  double total_bytes() const {
    return baseline_bytes + series_bytes + copies_bytes + impact_log_bytes;
  }
};
MemoryEstimate EstimateMemory(const Scene& scene, const SimulateOptions& options);

// Fixed steps a run takes: RK4 flights and tolerance event searches step numerics.rk4_step_s
// through every flight, duration_s / rk4_step_s in all (0 for exact flights and events).
double FixedSteps(const Scene& scene);

// Throws ConfigError before a run when its estimate passes options.max_memory_bytes (naming the
// store, its estimate and the setting to change: duration_s, output.sample_rate_Hz,
// output.channels, output.impacts) or its fixed steps pass options.max_steps (naming
// numerics.rk4_step_s and duration_s).
void CheckRunLimits(const Scene& scene, const SimulateOptions& options);

// The impact log's share of the budget while the run goes: what the budget leaves after the
// baseline, the series and the caller's copies.
double ImpactLogShareBytes(const MemoryEstimate& estimate, const SimulateOptions& options);

// The error a run throws when its impact log passes its share: names the count reached, the
// bytes, the budget and the settings to change.
std::string ImpactLogLimitMessage(long records, double bytes, double share_bytes,
                                  const SimulateOptions& options);

}  // namespace roughvib::sim
