// The unit a plot shows a channel's values in: the channel's SI unit with an engineering prefix
// that fits the values (report.html's excerpt and spectrum axes). The data files keep SI.
#pragma once
#include <string>

namespace roughvib::report::internal {

// Shown value = scale * SI value, in `unit`.
struct DisplayUnit {
  std::string unit;  // "um", "mm/s", "m/s^2", "mV", ...; the SI unit itself when it has no prefixes
  double scale = 1;
};

// The display unit for values of SI unit `si_unit` whose largest magnitude is `max_abs`:
//   m      -> nm, um, mm        m/s -> um/s, mm/s, m/s
//   m/s^2  -> mm/s^2, m/s^2     V   -> mV, V
// (accelerations in m/s^2, not g: the unit the channel is in, only scaled), any other unit as
// it is (scale 1). Rule: the largest prefix under which max_abs reads at least 2 (so an axis
// up to 1.3 mm reads 0 ... 1300 um, whole-number ticks, rather than 0 ... 1.3 mm), else the
// smallest; max_abs not finite or not above 0 (no values): the SI unit.
DisplayUnit ChooseDisplayUnit(const std::string& si_unit, double max_abs);

// An axis label: "acceleration [mm/s^2]"; `what` alone when the unit is empty or "1".
std::string AxisLabel(const std::string& what, const DisplayUnit& u);

}  // namespace roughvib::report::internal
