// Text on report.html: escaping, and the page's rule for numbers. Internal to src/report.
#pragma once
#include <string>
#include <string_view>

#include "common/format.h"

namespace roughvib::report::internal {

// `s` with <, >, & and " as entities: safe as element text and inside a double-quoted attribute.
std::string Esc(const std::string& s);

// Numbers on the page: FormatNumber(v, significant, kNa) (common/format.h), "n/a" for a value
// that is not finite: the page is for people, where summary.json and the CSVs keep nan/inf.
inline constexpr std::string_view kNa = "n/a";

// An interval's two ends with at least `significant` digits and as many more as it takes to show
// its width to two digits ("2.0005 to 2.0025", not "2 to 2.002"; "1.6801 to 1.6823", not
// "1.68 to 1.68"); at most 12. Both ends, and the value they bracket (Value), with the same
// number of decimals, trailing zeros kept: "2.0010 (1.9998 to 2.0023)", not "2.001 (...)".
// Ends below 1e-4 or from 1e7 in size are written in %g form with the digits instead.
struct IntervalEnds {
  std::string lo, hi;
  int digits = 0;     // the significant digits the wider end needs
  int decimals = -1;  // the decimals used; -1: %g form with `digits`
  std::string Value(double v) const;
};
IntervalEnds NumInterval(double lo, double hi, int significant);

}  // namespace roughvib::report::internal
