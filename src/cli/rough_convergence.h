// `roughvib convergence` on a rough scene (Section 4.4): error of the Fig. 11 peak frequencies
// and heights against run time for the event-location settings (src/cli/rough_convergence.cpp).
#pragma once
#include <string>
#include <vector>

#include "cli/commands.h"
#include "sim/scene.h"

namespace roughvib::cli {
void RunRoughConvergence(const sim::Scene& scene, const std::string& scene_file, bool json,
                         const std::string& csv, int realisations, const Streams& io);
}
