#include "report/internal/html_text.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/format.h"
#include "common/text.h"

namespace roughvib::report::internal {
namespace {

TEST(HtmlNum, PageNumbersSayNotAvailableForNonFinite) {
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::quiet_NaN(), 4, kNa), "n/a");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity(), 4, kNa), "n/a");
  EXPECT_EQ(FormatNumber(1234.5678, 4, kNa), "1235");
}

// Issue 16: "1.68 to 1.68" and "2 to 2.002" hid the intervals' widths; the value beside them had
// fewer digits than its own interval ("2.001 (1.9998 to 2.0023)").
TEST(HtmlNumInterval, ShowsTheWidthAndGivesTheValueTheSameDecimals) {
  auto e = NumInterval(1.9998338, 2.0022623, 4);
  EXPECT_EQ(e.lo, "1.9998");
  EXPECT_EQ(e.hi, "2.0023");
  EXPECT_EQ(e.Value(2.0010473), "2.0010");  // trailing zero kept: the same decimals as the ends
  e = NumInterval(1.68012, 1.68234, 3);
  EXPECT_EQ(e.lo + " to " + e.hi, "1.6801 to 1.6823");
  e = NumInterval(0.0426774, 0.0427293, 4);  // kappa: width 5.2e-5 shown to two digits
  EXPECT_EQ(e.lo + " to " + e.hi + " around " + e.Value(0.0427033),
            "0.042677 to 0.042729 around 0.042703");
  e = NumInterval(150.2, 310.7, 3);  // a wide interval keeps the minimum of 3 digits
  EXPECT_EQ(e.lo + " to " + e.hi, "150 to 311");
  e = NumInterval(1.2e-7, 1.3e-7, 3);  // tiny: %g form
  EXPECT_EQ(e.lo + " to " + e.hi, "1.2e-07 to 1.3e-07");
  e = NumInterval(2.0, 2.0, 4);  // no width: the minimum digits
  EXPECT_EQ(e.Value(2.0), "2.000");
}

TEST(HtmlEsc, EscapesMarkupAndQuotes) {
  EXPECT_EQ(Esc("<a href=\"x\">R&D</a>"), "&lt;a href=&quot;x&quot;&gt;R&amp;D&lt;/a&gt;");
  EXPECT_EQ(Esc("rec-01 F=0.3N 'v16'"), "rec-01 F=0.3N 'v16'");
}

// Issue 34: controls and bidi overrides shown as visible escapes before the HTML escaping; names
// cut to kNameDisplayChars.
TEST(HtmlEsc, ShowsControlsAndBidiOverridesAsEscapes) {
  EXPECT_EQ(Esc("a\x1b[31m<b>\a\u202e"), "a\\x1b[31m&lt;b&gt;\\x07\\u202e");
  EXPECT_EQ(EscName(std::string(300, '&')).size(), (kNameDisplayChars - 1) * 5 + 3);
}

}  // namespace
}  // namespace roughvib::report::internal
