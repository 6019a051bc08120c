// The run file RUN.h5 of `roughvib simulate -o` (layout: data_schema/run.md).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/engine.h"
#include "sim/scene.h"

namespace roughvib::report {

struct RunFileInfo {
  std::string scene_file;              // as given on the command line
  std::vector<std::string> overrides;  // --set assignments
  std::string command = "simulate";    // provenance command
};

// Writes RUN.h5 atomically: a roughvib record (channels x, phi, xdot, phidot as kept; readable by
// `spectrum`, `peaks`, `export`, `validate`) plus /simulation with the scene, the summary and the
// impact log. `summary` is study::RunSummaryJson's result. Throws roughvib::Error naming the path.
void WriteRunHdf5(const std::string& path, const sim::Scene& scene,
                  const sim::SimulationResult& result, const nlohmann::json& summary,
                  const RunFileInfo& info);

}  // namespace roughvib::report
