// The names files give their sample rate and sample interval, one list for every reader (MAT
// variables and struct fields, TDMS properties, CSV header keys). Compared after lower-casing,
// with blanks and '-' read as '_' ("Sample Rate", "SampleRate", "Fs", "sample-rate").
#pragma once
#include <string_view>

namespace roughvib::io::internal {

// A sample rate [Hz]: fs, sr, sample_rate, sampling_rate, samplerate, sampling_frequency, fsamp,
// rate_hz, ..., and any name ending in _sample_rate / samplerate. "rate" alone is not one: MFPT
// files use it for the shaft rate.
bool IsSampleRateName(std::string_view name);
// A sample interval [s]: dt, dt_s, ts, sample_interval, sampling_interval, delta_t.
bool IsSampleIntervalName(std::string_view name);

}  // namespace roughvib::io::internal
