// Input checks shared by the spectral functions (not public API). Each throws roughvib::Error
// whose message names the quantity, the offending value and what was expected.
#pragma once
#include <cstddef>
#include <span>
#include <string>

namespace roughvib::signal::internal {

// Finite samples (the first NaN/Inf is reported with its index, offset by `index_offset` for
// streamed chunks).
void CheckFinite(std::span<const double> x, const std::string& what, std::size_t index_offset = 0);
// At least `min_length` samples, finite, not constant.
void CheckRecord(std::span<const double> x, std::size_t min_length, const std::string& what);
void CheckSampleRate(double sample_rate_Hz);
// Is every sample equal? (A constant record has no spectrum but DC.)
bool IsConstant(std::span<const double> x);

}  // namespace roughvib::signal::internal
