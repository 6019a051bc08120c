// Numbers as text: one rule for every message, table, CSV and report roughvib writes.
#pragma once
#include <optional>
#include <string>

namespace roughvib {

// printf's %.*g with `significant` digits in the C locale (what std::ostream with precision(n)
// writes too); non-finite values as "nan", "inf", "-inf" (never "-nan").
std::string FormatNumber(double v, int significant = 6);
// "-" for an empty optional.
std::string FormatNumber(const std::optional<double>& v, int significant = 6);
// %.17g: the text reads back as the same double.
std::string FormatExact(double v);

}  // namespace roughvib
