// Runs of one scene at sawtooth phases spread over one tooth: the two-contact sawtooth runs are
// chaotic (physics notes), so what they predict is read over phases, never from one trajectory.
// One loop for every study that does so (the campaign's simulator prediction, simulated spectra,
// the convergence study), with one named rule for a run that leaves the bouncing regime.
#pragma once
#include <functional>
#include <string>

#include "common/binding.h"
#include "sim/engine.h"
#include "sim/scene.h"

namespace roughvib::sim {

// What a run that ends in a regime other than bouncing does to the loop:
//   kSkip    leave the phase out, count it and keep why (the campaign's prediction: a chaotic
//            run may tip over at one phase; only when every phase fails is there no prediction);
//   kStop    throw roughvib::Error naming the scene, the phase and the regime (simulated
//            spectra: an average over runs that did not all bounce is not the paper's);
//   kRecord  hand the run on like any other (the convergence study reports its regime).
enum class FailedPhase { kSkip, kStop, kRecord };
const config::EnumNames<FailedPhase>& FailedPhaseNames();  // skip, stop, record

struct PhaseOptions {
  // Sawtooth surfaces: runs at surface.phase_m + lambda k / phases, k = 0 .. phases - 1, with
  // lambda = tooth_height_m / tan(xi) the tooth's length (at least one run). Other surfaces are
  // deterministic in the phase: one run.
  int phases = 8;
  FailedPhase failed = FailedPhase::kStop;
  // kStop: what the failed run leaves undone, appended to the error ("no spectrum").
  std::string stop_note;
  // Runs per phase; the phase reports the last run with the fastest wall time (the runs are
  // identical; the machine is shared and noisy, so timings take the minimum).
  int repeats = 1;
  SimulateOptions simulate;
};

struct PhaseRun {
  int index = 0;       // k
  double phase_m = 0;  // surface.phase_m of the run
  SimulationResult result;
  double fastest_wall_s = 0;  // the minimum over the repeats
  bool bouncing() const { return result.summary.regime == Regime::kBouncing; }
};

struct PhasesSummary {
  int runs = 0;     // phases run
  int skipped = 0;  // kSkip: phases left out
  // kSkip: why the last phase left out was: "run at phase K ended in regime R (message)".
  std::string skip_message;
};

// Runs `scene` at each phase, in order, and calls `each` with every run the rule keeps. Throws
// what sim::Simulate throws, and with kStop roughvib::Error "SCENE: run at sawtooth phase P m
// ended in regime R (message); STOP_NOTE" (SCENE: scene.source, or "scene").
PhasesSummary RunPhases(const Scene& scene, const PhaseOptions& options,
                        const std::function<void(const PhaseRun&)>& each);

}  // namespace roughvib::sim
