#include "report/internal/svg_plot.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace roughvib::report::internal {
namespace {

int Count(const std::string& s, const std::string& what) {
  int n = 0;
  for (auto i = s.find(what); i != std::string::npos; i = s.find(what, i + 1)) ++n;
  return n;
}

TEST(SvgRange, PadsTheSpanOfFiniteValues) {
  Range r;
  r.Add(2), r.Add(std::numeric_limits<double>::quiet_NaN()), r.Add(4);
  r.Pad(0.1);
  EXPECT_DOUBLE_EQ(r.lo, 1.8);
  EXPECT_DOUBLE_EQ(r.hi, 4.2);
}

TEST(SvgRange, EmptyBecomesUnitSingleValueWidensByItsSize) {
  Range empty;
  empty.Pad(0.5);
  EXPECT_DOUBLE_EQ(empty.lo, -0.5);
  EXPECT_DOUBLE_EQ(empty.hi, 1.5);
  Range one;
  one.Add(300);
  one.Pad(0.1);
  EXPECT_DOUBLE_EQ(one.lo, 270);
  EXPECT_DOUBLE_EQ(one.hi, 330);
}

TEST(SvgPlot, LinearTicksAreOneTwoFiveSteps) {
  // 0..6: about six ticks of 1; labels at the ticks.
  const std::string svg = Plot(0, 6, 0, 1, "x [s]", "y <m>").Svg();
  for (const char* label : {">0</text>", ">3</text>", ">6</text>"}) EXPECT_NE(svg.find(label), std::string::npos) << label;
  EXPECT_NE(svg.find("y &lt;m&gt;"), std::string::npos);  // axis labels escaped
}

TEST(SvgPlot, LogAxisTicksAtDecades) {
  const std::string svg = Plot(0, 1, 1e-3, 2, "f", "a", true).Svg();
  for (const char* label : {">0.001</text>", ">0.01</text>", ">0.1</text>", ">1</text>"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
}

TEST(SvgPlot, LineSkipsNonFinitePointsPointDrawsErrorBar) {
  Plot p(0, 2, 0, 2, "x", "y");
  p.Line({0, 1, 2}, {0, std::numeric_limits<double>::quiet_NaN(), 2}, "#000");
  p.Point(1, 1, 0.1, "#f00", "square");
  p.Point(std::numeric_limits<double>::infinity(), 1, 0, "#f00");  // not drawn
  const std::string svg = p.Svg();
  const auto pl = svg.find("<polyline");
  ASSERT_NE(pl, std::string::npos);
  const std::string points = svg.substr(pl, svg.find("/>", pl) - pl);
  EXPECT_EQ(Count(points, ","), 2);  // two of the three points
  EXPECT_EQ(Count(svg, "width=\"8\" height=\"8\""), 1);
  EXPECT_EQ(Count(svg, "stroke=\"#f00\"/>"), 1);  // the error bar
  EXPECT_EQ(Count(svg, "<circle"), 0);
}

TEST(SvgFigure, WrapsSvgWithKindAndCaption) {
  EXPECT_EQ(Figure("spectrum", "<svg/>", "cap"),
            "<figure class=\"plot\" data-kind=\"spectrum\"><svg/><figcaption>cap</figcaption></figure>\n");
}

}  // namespace
}  // namespace roughvib::report::internal
