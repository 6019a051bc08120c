// What `roughvib simulate` (and `sweep`, per grid point) reports about a run: the summary JSON of
// the `simulate --json` contract, with the spectral peaks of the simulated velocities.
#pragma once
#include <cstddef>
#include <optional>

#include <nlohmann/json.hpp>

#include "sim/engine.h"
#include "sim/scene.h"

namespace roughvib::study {

// RunSummaryJson keeps at most this many peaks per channel (the sweep file's row width).
inline constexpr std::size_t kRunSummaryPeaks = 8;

// sim::ToJson(summary) plus `peaks_xdot_Hz` / `peaks_phidot_Hz`: the spectral peaks of the
// xdot and phidot series (signal::FindSpectralPeaks, default options), largest amplitude first,
// at most 8, empty when the channel was not kept or is shorter than 64 samples; and
// `peaks_notes` when a channel has no peak (saying why). `spectrum_threads`: FFTW threads per
// spectrum (absent: all cores; sweeps pass 1 and run points in parallel instead).
nlohmann::json RunSummaryJson(const sim::Scene& scene, const sim::SimulationResult& result,
                              std::optional<int> spectrum_threads = std::nullopt);

// Plans the spectra RunSummaryJson(scene, ...) computes for a run that reaches duration_s
// (signal::PrepareAmplitudeSpectrum): called on another thread while the engine runs, it takes
// FFTW's planning (9-11 ms at a process's first plan) off the path after the run.
void PrepareRunSummary(const sim::Scene& scene, std::optional<int> spectrum_threads = std::nullopt);

// Every key of the scene JSON whose name contains "seed", by its dotted key path
// ({"surface.seed": 7}): the seeds a run depends on, for provenance. Empty object if none.
nlohmann::json SceneSeeds(const nlohmann::json& scene_json);

}  // namespace roughvib::study
