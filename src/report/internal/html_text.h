// Text on report.html: escaping, and the page's rule for numbers. Internal to src/report.
#pragma once
#include <string>

namespace roughvib::report::internal {

// `s` with <, >, & and " as entities: safe as element text and inside a double-quoted attribute.
std::string Esc(const std::string& s);

// FormatNumber(v, significant) (common/format.h), except that a value that is not finite reads
// "n/a": the page is for people, where summary.json and the CSVs keep nan/inf for programs.
std::string Num(double v, int significant);

}  // namespace roughvib::report::internal
