#include "io/options.h"

#include <cmath>

#include "common/errors.h"
#include "common/format.h"
#include "io/units.h"

namespace roughvib::io {

void ImportOptions::Validate(const std::string& file) const {
  auto fail = [&](const std::string& field, double v, const std::string& rule) {
    throw Error(file + ": " + field + " = " + FormatShortest(v) + ": " + rule);
  };
  if (rate_Hz && !(std::isfinite(*rate_Hz) && *rate_Hz > 0))
    fail("rate_Hz", *rate_Hz, "must be finite and > 0 (--rate-Hz, campaign key \"rate_Hz\")");
  if (!(std::isfinite(max_time_jitter) && max_time_jitter > 0))
    fail("max_time_jitter", max_time_jitter, "must be finite and > 0 (a fraction of dt)");
  if (piece_bytes == 0) fail("piece_bytes", 0, "must be > 0");
  if (!calibration) return;
  if (!std::isfinite(*calibration) || *calibration == 0)
    fail("calibration", *calibration, "must be finite and non-zero");
  if (calibration_unit.empty()) return;
  const auto si = ToSi(calibration_unit);
  if (!si)
    throw Error(file + ": calibration unit \"" + calibration_unit +
                "\" is not a unit roughvib knows");
  if (si->offset != 0)
    throw Error(file + ": calibration unit \"" + calibration_unit +
                "\" has an offset; give it in an absolute unit");
}

std::optional<double> GivenRate(const ImportOptions& options, RateUse use, bool file_states_one) {
  switch (use) {
    case RateUse::kOverrides:
      return options.rate_Hz;
    case RateUse::kWhenAbsent:
      return file_states_one ? std::nullopt : options.rate_Hz;
    case RateUse::kUnused:
      return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace roughvib::io
