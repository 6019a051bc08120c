#include "report/internal/display_unit.h"

#include <cmath>
#include <vector>

namespace roughvib::report::internal {

DisplayUnit ChooseDisplayUnit(const std::string& si_unit, double max_abs) {
  // The prefixed units of each SI unit, the largest scale first.
  static const std::vector<std::pair<std::string, std::vector<DisplayUnit>>> kPrefixed = {
      {"m", {{"mm", 1e3}, {"um", 1e6}, {"nm", 1e9}}},
      {"m/s", {{"m/s", 1}, {"mm/s", 1e3}, {"um/s", 1e6}}},
      {"m/s^2", {{"m/s^2", 1}, {"mm/s^2", 1e3}}},
      {"V", {{"V", 1}, {"mV", 1e3}}},
  };
  constexpr double kReadsAtLeast = 2;  // see the header: whole-number ticks up to 4 digits
  if (!(std::isfinite(max_abs) && max_abs > 0)) return {si_unit, 1};
  for (const auto& [si, choices] : kPrefixed) {
    if (si != si_unit) continue;
    for (const DisplayUnit& u : choices)
      if (max_abs * u.scale >= kReadsAtLeast) return u;
    return choices.back();
  }
  return {si_unit, 1};
}

std::string AxisLabel(const std::string& what, const DisplayUnit& u) {
  return u.unit.empty() || u.unit == "1" ? what : what + " [" + u.unit + "]";
}

}  // namespace roughvib::report::internal
