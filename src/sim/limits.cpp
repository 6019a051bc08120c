#include "sim/limits.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"
#include "common/format.h"
#include "model/closed_form.h"

namespace roughvib::sim {

namespace {

constexpr double kGiB = 1u << 30;

std::string GiB(double bytes) { return FormatNumber(bytes / kGiB, 3) + " GiB"; }

// One heap block of `payload` bytes as malloc holds it: header added, rounded up to 16 bytes,
// at least 32 (glibc's smallest chunk).
double Block(double payload) { return std::max(32.0, std::ceil((payload + 8.0) / 16.0) * 16.0); }

// The closed form's impact rate [Hz] on the idealised surface (Fig. 1c): Eq. (8)'s f_b for a
// point, Eq. (28)'s f_c for the slider's rocking orbit. Absent where the closed form has no
// steady state or does not apply (sawtooth and rough surfaces).
std::optional<double> ClosedFormImpactRate(const Scene& scene) {
  if (scene.surface.kind != SurfaceKind::kIdeal) return std::nullopt;
  try {
    const auto cf = model::SolveClosedForm(ClosedFormParameters(scene));
    const auto f = scene.body.kind == BodyKind::kPoint ? cf.f_b_Hz : cf.f_c_Hz;
    if (f && std::isfinite(*f) && *f > 0) return f;
  } catch (const Error&) {
    // Parameters the closed form refuses: no estimate (the run's counters still hold).
  }
  return std::nullopt;
}

}  // namespace

double ImpactRecordBytes(std::size_t contacts) {
  const double n = static_cast<double>(std::max<std::size_t>(contacts, 1));
  const double heap = Block(4 * n) + 3 * Block(8 * n);  // contacts, normal, tangential, gap
  return heap + 3.0 * static_cast<double>(sizeof(ImpactRecord));
}

double SeriesSamples(const Scene& scene) {
  return std::floor(scene.duration_s * scene.output.sample_rate_Hz) + 1.0;
}

MemoryEstimate EstimateMemory(const Scene& scene, const SimulateOptions& options) {
  MemoryEstimate e;
  if (options.keep_series && !scene.output.channels.empty()) {
    e.series_samples = SeriesSamples(scene);
    e.channels = static_cast<double>(scene.output.channels.size());
    e.series_bytes = e.series_samples * e.channels * 8.0;
    e.copies_bytes = std::max(0.0, options.series_copies) * e.series_bytes;
  }
  e.impact_rate_Hz = ClosedFormImpactRate(scene);
  if (e.impact_rate_Hz)
    e.expected_impacts = std::min(std::floor(*e.impact_rate_Hz * scene.duration_s) + 1.0,
                                  static_cast<double>(scene.numerics.max_impacts));
  if (scene.output.impacts && e.expected_impacts)
    e.impact_log_bytes = *e.expected_impacts * ImpactRecordBytes(scene.dof() == 2 ? 2 : 1);
  return e;
}

double FixedSteps(const Scene& scene) {
  const bool stepped = scene.numerics.flight == FlightMethod::kRk4 ||
                       scene.numerics.events == EventMethod::kTolerance;
  return stepped ? scene.duration_s / scene.numerics.rk4_step_s : 0.0;
}

double ImpactLogShareBytes(const MemoryEstimate& estimate, const SimulateOptions& options) {
  return options.max_memory_bytes - estimate.baseline_bytes - estimate.series_bytes -
         estimate.copies_bytes;
}

std::string ImpactLogLimitMessage(long records, double bytes, double share_bytes,
                                  const SimulateOptions& options) {
  return "the impact log reached " + std::to_string(records) + " impacts, " + GiB(bytes) +
         ", past its share " + GiB(share_bytes) + " of the " + GiB(options.max_memory_bytes) +
         " memory budget (what the time series leaves): set output.impacts false (the summary "
         "needs no log), shorten duration_s, or lower numerics.max_impacts";
}

void CheckRunLimits(const Scene& scene, const SimulateOptions& options) {
  const std::string src = scene.source.empty() ? "scene" : scene.source;
  const double budget = options.max_memory_bytes;
  const MemoryEstimate e = EstimateMemory(scene, options);
  const double series = e.series_bytes + e.copies_bytes;
  if (e.baseline_bytes + series > budget)
    throw ConfigError(
        src, "duration_s",
        "duration_s = " + FormatNumber(scene.duration_s) +
            " s at output.sample_rate_Hz = " + FormatNumber(scene.output.sample_rate_Hz) +
            " Hz is " + FormatNumber(e.series_samples, 3) + " samples per channel, " +
            GiB(e.series_bytes) + " for " + FormatNumber(e.channels) + " channel(s)" +
            (e.copies_bytes > 0 ? " (" + GiB(series) + " with the copies made after the run)"
                                : "") +
            ", beyond the " + GiB(budget) +
            " memory budget: shorten duration_s, lower output.sample_rate_Hz or request fewer "
            "output.channels");
  if (e.total_bytes() > budget)
    throw ConfigError(
        src, "output.impacts",
        "the impact log of about " + FormatNumber(*e.expected_impacts, 3) + " impacts (" +
            (scene.body.kind == BodyKind::kPoint ? "Eq. (8)'s f_b = " : "Eq. (28)'s f_c = ") +
            FormatNumber(*e.impact_rate_Hz, 4) + " Hz x duration_s = " +
            FormatNumber(scene.duration_s) + " s, at most numerics.max_impacts) needs " +
            GiB(e.impact_log_bytes) + ", beyond what the " + GiB(budget) +
            " memory budget leaves after the series (" + GiB(ImpactLogShareBytes(e, options)) +
            "): set output.impacts false, shorten duration_s or lower numerics.max_impacts");
  const double steps = FixedSteps(scene);
  if (steps > options.max_steps)
    throw ConfigError(src, "numerics.rk4_step_s",
                      "duration_s / numerics.rk4_step_s = " + FormatNumber(scene.duration_s) +
                          " s / " + FormatNumber(scene.numerics.rk4_step_s) +
                          " s = " + FormatNumber(steps, 3) +
                          " fixed steps (RK4 flight or tolerance events), " + "more than the " +
                          FormatNumber(options.max_steps, 3) +
                          " a run may take: a longer numerics.rk4_step_s, a shorter duration_s, " +
                          "or numerics.flight and numerics.events \"exact\"");
}

}  // namespace roughvib::sim
