#include "report/internal/html_text.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/format.h"

namespace roughvib::report::internal {
namespace {

TEST(HtmlNum, IsFormatNumberForFiniteValues) {
  for (double v : {0.0, -0.0, 1.0, 1234.5678, -0.000012345, 6.02e23, 1e-300})
    for (int significant : {2, 3, 4, 6, 10}) EXPECT_EQ(Num(v, significant), FormatNumber(v, significant)) << v;
  EXPECT_EQ(Num(1234.5678, 4), "1235");
  EXPECT_EQ(Num(0.000012345, 3), "1.23e-05");
}

TEST(HtmlNum, SaysNotAvailableForNonFinite) {
  EXPECT_EQ(Num(std::numeric_limits<double>::quiet_NaN(), 4), "n/a");
  EXPECT_EQ(Num(std::numeric_limits<double>::infinity(), 4), "n/a");
  EXPECT_EQ(Num(-std::numeric_limits<double>::infinity(), 4), "n/a");
}

TEST(HtmlEsc, EscapesMarkupAndQuotes) {
  EXPECT_EQ(Esc("<a href=\"x\">R&D</a>"), "&lt;a href=&quot;x&quot;&gt;R&amp;D&lt;/a&gt;");
  EXPECT_EQ(Esc("rec-01 F=0.3N 'v16'"), "rec-01 F=0.3N 'v16'");
}

}  // namespace
}  // namespace roughvib::report::internal
