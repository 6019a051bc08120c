// What `roughvib simulate` (and `sweep`, per grid point) reports about a run: the summary JSON of
// the `simulate --json` contract, and the run file RUN.h5 (layout: data_schema/run.md).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/engine.h"
#include "sim/scene.h"

namespace roughvib::report {

// sim::ToJson(summary) plus `peaks_xdot_Hz` / `peaks_phidot_Hz`: the spectral peaks of the
// xdot and phidot series (signal::FindSpectralPeaks, default options), largest amplitude first,
// at most 8, empty when the channel was not kept or is shorter than 64 samples; and
// `peaks_notes` when a channel has no peak (saying why). `spectrum_threads`: FFTW threads per
// spectrum (0 = all cores; sweeps pass 1 and run points in parallel instead).
nlohmann::json RunSummaryJson(const sim::Scene& scene, const sim::SimulationResult& result, int spectrum_threads = 0);

// Every key of the scene JSON whose name contains "seed", by its dotted key path
// ({"surface.seed": 7}): the seeds a run depends on, for provenance. Empty object if none.
nlohmann::json SceneSeeds(const nlohmann::json& scene_json);

struct RunFileInfo {
  std::string scene_file;               // as given on the command line
  std::vector<std::string> overrides;   // --set assignments
  std::string command = "simulate";     // provenance command
};

// Writes RUN.h5 atomically: a roughvib record (channels x, phi, xdot, phidot as kept; readable by
// `spectrum`, `peaks`, `export`, `validate`) plus /simulation with the scene, the summary and the
// impact log. `summary` is RunSummaryJson's result. Throws roughvib::Error naming the path.
void WriteRunHdf5(const std::string& path, const sim::Scene& scene, const sim::SimulationResult& result,
                  const nlohmann::json& summary, const RunFileInfo& info);

}  // namespace roughvib::report
