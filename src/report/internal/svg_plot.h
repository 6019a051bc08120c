// The figures of report.html: a small inline-SVG plot and the <figure> around it. Internal to
// src/report.
#pragma once
#include <algorithm>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace roughvib::report::internal {

// The report's series colours (matplotlib's first ones), indexed by series or role.
inline constexpr const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c",
                                          "#9467bd", "#ff7f0e", "#8c564b"};

// An axis range: the span of the finite values added, then padded on both sides.
struct Range {
  double lo = std::numeric_limits<double>::infinity(),
         hi = -std::numeric_limits<double>::infinity();
  void Add(double v);
  // Widens by `frac` of the span on each side; an empty range becomes [0, 1] first, a single
  // value is widened by `frac` of max(1, |value|).
  void Pad(double frac);
};

// One legend entry: text and colour.
using LegendEntry = std::pair<std::string, const char*>;

// A small SVG plot: linear or log y axis with "nice" ticks, lines, points with error bars, bands.
// Coordinates are in data units; sizes (w, h, widths) in SVG pixels.
class Plot {
 public:
  Plot(double x0, double x1, double y0, double y1, std::string xlabel, std::string ylabel,
       bool logy = false, int w = 640, int h = 320);
  // A polyline through the points where both x and y are finite.
  void Line(const std::vector<double>& x, const std::vector<double>& y, const char* color,
            double width = 1.5, const char* dash = nullptr);
  // The filled area between lo(x) and hi(x).
  void Band(const std::vector<double>& x, const std::vector<double>& lo,
            const std::vector<double>& hi, const char* color);
  // A marker ("circle", "triangle" or "square") with a bar of +-1.96 sigma when sigma > 0.
  void Point(double x, double y, double sigma, const char* color, const char* shape = "circle");
  // A dashed vertical line at x (if inside the x range), labelled at the top: a label that would
  // overprint an earlier one goes one row lower (three rows), else it is left out.
  void VMark(double x, const char* color, const std::string& label);
  // A shaded vertical band [xa, xb] (clipped to the x range) over the whole height, under what is
  // drawn after it, with `label` at its top left (e.g. the analysis band).
  void VBand(double xa, double xb, const char* color, const std::string& label);
  // A filled cell [xa, xb] x [ya, yb] (spectrogram pixels).
  void Rect(double xa, double xb, double ya, double yb, const std::string& fill);
  // On a light box in the corner of the frame that covers the fewest drawn points and lines
  // (top right first when several are clear); outside the frame, to its right, when every corner
  // would cover data.
  void Legend(const std::vector<LegendEntry>& items);
  // The whole <svg> element: frame, ticks, axis labels, then what was drawn, then the legend.
  std::string Svg() const;

 private:
  double X(double x) const;
  double Y(double y) const;
  double Clamp(double y) const { return logy_ ? std::max(y, y0_) : y; }

  double x0_, x1_, y0_, y1_;
  bool logy_;
  int w_, h_;
  // Records the pixel positions of a drawn point or polyline (sampled every few pixels), which
  // the legend avoids.
  void Mark(double px, double py) { marks_.emplace_back(px, py); }
  std::string LegendSvg(double x, double y) const;

  int l_ = 70, r_ = 20, t_ = 20, b_ = 45;  // margins
  std::string xl_, yl_, body_;
  std::vector<LegendEntry> legend_;
  std::vector<std::pair<double, double>> marks_;                       // data positions [px]
  std::vector<std::vector<std::pair<double, double>>> label_rows_{3};  // VMark labels' x spans [px]
};

// <figure class="plot" data-kind="kind"> with the SVG and its caption (HTML, already escaped).
std::string Figure(const std::string& kind, const std::string& svg, const std::string& caption);

}  // namespace roughvib::report::internal
