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
  for (const char* label : {">0</text>", ">3</text>", ">6</text>"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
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

// The x of the legend's box (its first <rect> with fill="white" after the frame), and the width.
double LegendX(const std::string& svg) {
  const auto at = svg.find("fill=\"white\" fill-opacity=\"0.85\"");
  const auto x = svg.rfind("<rect x=\"", at);
  return std::stod(svg.substr(x + 9));
}
int SvgWidth(const std::string& svg) { return std::stoi(svg.substr(svg.find("width=\"") + 7)); }

// Issue 16: the legend covered the highest-load point. It now takes a clear corner, and goes
// outside the frame when no corner is clear.
TEST(SvgPlot, LegendTakesAClearCornerElseGoesOutside) {
  Plot clear(0, 10, 0, 10, "x", "y");
  clear.Point(9.5, 9.5, 0, "#000");  // the top right corner is taken
  clear.Legend({{"measured", "#000"}});
  const std::string a = clear.Svg();
  EXPECT_LT(LegendX(a), 100);  // top left (the frame starts at 70 px)
  EXPECT_EQ(SvgWidth(a), 640);
  Plot full(0, 10, 0, 10, "x", "y");
  for (double x : {0.3, 9.7})
    for (double y : {0.3, 9.7}) full.Point(x, y, 0, "#000");
  full.Legend({{"measured", "#000"}});
  const std::string b = full.Svg();
  EXPECT_GT(LegendX(b), 620);  // right of the frame (which ends at 620 px)
  EXPECT_GT(SvgWidth(b), 640);
  Plot line(0, 10, 0, 10, "x", "y");  // a line through the top right corner counts as data
  line.Line({0, 10}, {0, 10}, "#000");
  line.Legend({{"fit", "#000"}});
  EXPECT_LT(LegendX(line.Svg()), 100);
}

TEST(SvgPlot, TickLabelsArePlainNumbers) {
  const std::string svg = Plot(0, 5, 0, 1500, "t", "f").Svg();  // "1e+03" before
  EXPECT_NE(svg.find(">1000</text>"), std::string::npos);
  EXPECT_EQ(svg.find("e+03"), std::string::npos);
  const std::string frac = Plot(0, 1.2, 0, 1, "t", "f").Svg();  // step 0.2: one decimal
  EXPECT_NE(frac.find(">0.4</text>"), std::string::npos);
  const std::string logy = Plot(0, 1, 1e-6, 20, "f", "a", true).Svg();
  EXPECT_NE(logy.find(">1e-05</text>"), std::string::npos);  // far below 1: %g form
  EXPECT_NE(logy.find(">10</text>"), std::string::npos);
}

// Issue 16: peak labels overprinted each other on the per-record spectrum.
TEST(SvgPlot, MarkLabelsThatWouldOverprintGoToTheNextRow) {
  Plot p(0, 100, 0, 1, "f", "a");
  p.VMark(10, "#000", "main 10 Hz");
  p.VMark(11, "#000", "K=2");  // 5.5 px to the right: second row
  p.VMark(12, "#000", "K=3");  // third row
  p.VMark(13, "#000", "K=4");  // no row left: the line without a label
  p.VMark(60, "#000", "K=9");  // far away: first row again
  const std::string svg = p.Svg();
  EXPECT_EQ(Count(svg, "font-size=\"10\" fill=\"#000\">"), 4);  // the four labels that fit
  EXPECT_EQ(svg.find(">K=4</text>"), std::string::npos);
  EXPECT_NE(svg.find("y=\"30\" font-size=\"10\" fill=\"#000\">main 10 Hz"), std::string::npos);
  EXPECT_NE(svg.find("y=\"41\" font-size=\"10\" fill=\"#000\">K=2"), std::string::npos);
  EXPECT_NE(svg.find("y=\"52\" font-size=\"10\" fill=\"#000\">K=3"), std::string::npos);
  EXPECT_NE(svg.find("y=\"30\" font-size=\"10\" fill=\"#000\">K=9"), std::string::npos);
}

TEST(SvgPlot, VBandShadesTheClippedRange) {
  Plot p(0, 100, 0, 1, "f", "a");
  p.VBand(50, 1000, "#2ca02c", "analysis band");  // clipped to 50..100
  p.VBand(200, 300, "#2ca02c", "outside");        // not drawn
  const std::string svg = p.Svg();
  EXPECT_EQ(Count(svg, "fill-opacity=\"0.10\""), 1);
  EXPECT_NE(svg.find("width=\"275\" height=\"255\" fill=\"#2ca02c\""),
            std::string::npos);  // (100-50)/100 * 550 px
  EXPECT_NE(svg.find(">analysis band</text>"), std::string::npos);
  EXPECT_EQ(svg.find(">outside</text>"), std::string::npos);
}

TEST(SvgFigure, WrapsSvgWithKindAndCaption) {
  EXPECT_EQ(Figure("spectrum", "<svg/>", "cap"),
            "<figure class=\"plot\" "
            "data-kind=\"spectrum\"><svg/><figcaption>cap</figcaption></figure>\n");
}

}  // namespace
}  // namespace roughvib::report::internal
