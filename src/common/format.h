// Numbers as text: the one formatter of every message, table, CSV, report and file roughvib
// writes. Each function states its rule; nothing else in src/ formats a double.
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace roughvib {

// printf's %.*g with `significant` digits in the C locale (what std::ostream with precision(n)
// writes too); non-finite values as "nan", "inf", "-inf" (never "-nan").
std::string FormatNumber(double v, int significant = 6);
// The same, with `not_finite` for a NaN or an infinity: "n/a" on the report (for people), "-" in
// tables, where summary.json and the CSVs keep nan/inf for programs.
std::string FormatNumber(double v, int significant, std::string_view not_finite);
// "-" for an empty optional.
std::string FormatNumber(const std::optional<double>& v, int significant = 6);
// %.*f: `decimals` digits after the point ("0.25", "1000"); non-finite as FormatNumber.
std::string FormatFixed(double v, int decimals);
// %.17g: the text reads back as the same double.
std::string FormatExact(double v);
// The shortest text that reads back as the same double (std::to_chars): "0.1", not
// "0.10000000000000001"; what a file most likely said.
std::string FormatShortest(double v);

}  // namespace roughvib
