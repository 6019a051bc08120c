#include <cmath>

#include "common/errors.h"
#include "common/format.h"
#include "signal/internal/checks.h"

namespace roughvib::signal::internal {

void CheckFinite(std::span<const double> x, const std::string& what, std::size_t index_offset) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw Error(what + ": sample " + std::to_string(i + index_offset) + " = " +
                  FormatNumber(x[i], 10) + "; expected finite samples (no NaN or Inf)");
    }
  }
}

bool IsConstant(std::span<const double> x) {
  for (double v : x) {
    if (v != x[0]) return false;
  }
  return true;
}

void CheckRecord(std::span<const double> x, std::size_t min_length, const std::string& what) {
  if (x.empty())
    throw Error(what + " is empty (0 samples); expected at least " + std::to_string(min_length) +
                " samples");
  if (x.size() < min_length) {
    throw Error(what + " has " + std::to_string(x.size()) + " samples; expected at least " +
                std::to_string(min_length));
  }
  CheckFinite(x, what);
  if (IsConstant(x)) {
    throw Error(what + " is constant (every one of its " + std::to_string(x.size()) +
                " samples = " + FormatNumber(x[0], 10) + "); its spectrum is zero except at 0 Hz");
  }
}

void CheckSampleRate(double sample_rate_Hz) {
  if (!(sample_rate_Hz > 0) || !std::isfinite(sample_rate_Hz)) {
    throw ParameterError("sample_rate_Hz", sample_rate_Hz, "Hz", "0 < sample_rate_Hz < inf");
  }
}

}  // namespace roughvib::signal::internal
