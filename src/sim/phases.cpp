#include "sim/phases.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"

namespace roughvib::sim {

const config::EnumNames<FailedPhase>& FailedPhaseNames() {
  static const config::EnumNames<FailedPhase> n{
      {FailedPhase::kSkip, "skip"}, {FailedPhase::kStop, "stop"}, {FailedPhase::kRecord, "record"}};
  return n;
}

PhasesSummary RunPhases(const Scene& scene, const PhaseOptions& options,
                        const std::function<void(const PhaseRun&)>& each) {
  PhasesSummary summary;
  const bool saw = scene.surface.kind == SurfaceKind::kSawtooth;
  const int n = saw ? std::max(1, options.phases) : 1;
  const double lambda = saw ? scene.surface.tooth_height_m / std::tan(scene.surface.xi_rad) : 0.0;
  const double phase0 = scene.surface.phase_m;
  Scene s = scene;
  PhaseRun run;
  for (int k = 0; k < n; ++k) {
    s.surface.phase_m = phase0 + lambda * k / n;
    run.index = k;
    run.phase_m = s.surface.phase_m;
    run.fastest_wall_s = 1e300;
    for (int rep = 0; rep < std::max(1, options.repeats); ++rep) {
      run.result = Simulate(s, options.simulate);
      run.fastest_wall_s = std::min(run.fastest_wall_s, run.result.summary.wall_s);
    }
    ++summary.runs;
    if (!run.bouncing() && options.failed != FailedPhase::kRecord) {
      const auto& r = run.result.summary;
      if (options.failed == FailedPhase::kStop)
        throw Error((scene.source.empty() ? std::string("scene") : scene.source) +
                    ": run at sawtooth phase " + std::to_string(run.phase_m) +
                    " m ended in regime " + RegimeName(r.regime) + " (" + r.message + ")" +
                    (options.stop_note.empty() ? "" : "; " + options.stop_note));
      summary.skip_message = "run at phase " + std::to_string(k) + " ended in regime " +
                             RegimeName(r.regime) + " (" + r.message + ")";
      ++summary.skipped;
      continue;
    }
    each(run);
  }
  return summary;
}

}  // namespace roughvib::sim
