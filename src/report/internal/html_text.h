// Text on report.html: escaping, and the page's rule for numbers. Internal to src/report.
#pragma once
#include <string>
#include <string_view>

#include "common/format.h"

namespace roughvib::report::internal {

// Text on the page, in two steps: first common/text.h's rule for user-provided text (C0/C1
// controls, invalid UTF-8, line separators and bidi overrides such as U+202E as visible escapes
// "\x1b", "\u202e", so that the DOM shows where they were and nothing reorders the page), then
// <, >, & and " as entities: safe as element text and inside a double-quoted attribute.
// Esc: a message or label, cut to kMessageDisplayChars (PrintableMessage).
// EscName: a file, channel, campaign or series name, cut to kNameDisplayChars (PrintableName).
std::string Esc(const std::string& s);
std::string EscName(const std::string& s);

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
