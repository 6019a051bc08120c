// A tachometer's pulse train to a spindle speed, as MATLAB's `tachorpm` does:
//  1. state levels low/high from the histogram of the samples (io::FindStateLevels: the one
//     two-level rule, also what io::FindTachometer calls a pulse train);
//  2. pulse times: rising crossings of the mid reference level (low + high) / 2, linearly
//     interpolated between the two samples around it. A crossing counts only once the signal has
//     been within the low state band (io::kStateBand) and reaches the high band, so noise about
//     the mid level in one edge is one pulse;
//  3. speed at the period midpoints (t_i + t_(i+1)) / 2: rpm_i = 60 / (pulses_per_rev * (t_(i+1)
//     - t_i));
//  4. that speed linearly interpolated onto a uniform grid from the first to the last midpoint
//     (a run-up's SpeedProfile).
#pragma once
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "signal/orders.h"

namespace roughvib::signal {

struct TachoOptions {
  // Pulses per revolution (a once-per-revolution keyphasor: 1; an encoder: its line count). The
  // record's metadata key pulses_per_rev sets it (RecordSpindleSpeed).
  double pulses_per_rev = 1.0;
  // Step of the output grid [s]; 0: the mean pulse period (one speed sample per pulse, the
  // finest the pulses resolve).
  double grid_dt_s = 0.0;
  void Validate() const;  // throws roughvib::Error naming the field
};

struct TachoResult {
  double low_level = 0, high_level = 0;  // state levels, in the samples' unit
  std::vector<double> pulse_times_s;     // rising mid-level crossings
  std::size_t pulses() const { return pulse_times_s.size(); }
  std::vector<double> midpoint_time_s, midpoint_rpm;  // step 3
  std::optional<SpeedProfile> profile;                // step 4 (>= 3 pulses)
  // Mean over the pulses: 60 (pulses - 1) / (pulses_per_rev (t_last - t_first)), the
  // revolutions counted over the time they took; min/max over the midpoints.
  std::optional<double> mean_rpm, min_rpm, max_rpm;
  // Why there is no speed ("" when there is one): not two-level, or fewer than 3 pulses.
  std::string message;
};

// Steps 1-4 on samples at `sample_rate_Hz` starting at t0_s. Throws roughvib::Error for invalid
// options or a rate <= 0; a signal that gives no speed is a result with its message.
TachoResult TachoRpm(std::span<const double> samples, double sample_rate_Hz, double t0_s,
                     const TachoOptions& options = {});

}  // namespace roughvib::signal
