// The sweep result file of `roughvib sweep -o SWEEP.h5` (layout: data_schema/sweep.md).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/sweep.h"

namespace roughvib::report {

struct SweepFileInfo {
  nlohmann::json provenance;  // Provenance() + what the caller adds (ranks, threads, wall_s)
};

// Writes the sweep result atomically (data_schema/sweep.md). `points` must hold every grid point
// in index order. Throws roughvib::Error naming the path.
void WriteSweepHdf5(const std::string& path, const study::SweepSpec& spec,
                    const std::vector<study::SweepPoint>& points, const SweepFileInfo& info);

}  // namespace roughvib::report
