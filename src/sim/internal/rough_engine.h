// The many-contact engine of Section 4.4 (sim/rough_engine.cpp); Simulate() dispatches to it.
#pragma once
#include "sim/engine.h"

namespace roughvib::sim::internal {
SimulationResult SimulateRough(const Scene& scene, const SimulateOptions& options);
}
