#include "report/internal/svg_plot.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "report/internal/html_text.h"

namespace roughvib::report::internal {
namespace {

// Tick positions: the decades inside [lo, hi] on a log axis (step 0: each label takes its own
// decade's decimals); else multiples of a 1-2-5 step that gives about six ticks (a tick within
// rounding of 0 is written as 0).
struct Ticks {
  std::vector<double> at;
  double step = 0;
  Ticks(double lo, double hi, bool log) {
    if (log) {
      for (double d = std::pow(10.0, std::ceil(std::log10(lo))); d <= hi * 1.0001; d *= 10)
        at.push_back(d);
      return;
    }
    const double raw = (hi - lo) / 6;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    step = mag;
    for (double m : {1.0, 2.0, 5.0, 10.0})
      if (m * mag >= raw) {
        step = m * mag;
        break;
      }
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
      at.push_back(std::abs(v) < 1e-12 * step ? 0 : v);
  }
  double StepAt(std::size_t i) const { return step > 0 ? step : at[i]; }
};

// A tick's label with the decimals its axis's step needs ("1000", "0.25"), so that ticks read as
// plain numbers ("1e+03" was a spectrogram's 1000 Hz); %g form far from 1 (|v| >= 1e6 or a step
// below 1e-4), where plain digits would run long.
std::string TickLabel(double v, double step) {
  if (v == 0) return "0";
  if (std::abs(v) >= 1e6 || step < 1e-4) return FormatNumber(v, 4, kNa);
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  return FormatFixed(v, decimals);
}

// Legend geometry (11 px sans-serif: about 6.3 px a character).
double LegendWidth(const std::vector<LegendEntry>& items) {
  std::size_t longest = 0;
  for (const auto& it : items) longest = std::max(longest, it.first.size());
  return std::max(150.0, 6.3 * static_cast<double>(longest) + 30);
}
double LegendHeight(const std::vector<LegendEntry>& items) {
  return 15.0 * static_cast<double>(items.size()) + 6;
}

}  // namespace

void Range::Add(double v) {
  if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
}

void Range::Pad(double frac) {
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  const double d = (hi - lo) > 0 ? hi - lo : std::max(1.0, std::abs(hi));
  lo -= frac * d;
  hi += frac * d;
}

Plot::Plot(double x0, double x1, double y0, double y1, std::string xlabel, std::string ylabel,
           bool logy, int w, int h)
    : x0_(x0),
      x1_(x1),
      y0_(y0),
      y1_(y1),
      logy_(logy),
      w_(w),
      h_(h),
      xl_(std::move(xlabel)),
      yl_(std::move(ylabel)) {
  if (!(x1_ > x0_)) x1_ = x0_ + 1;
  if (logy_) {
    y0_ = std::max(y0_, 1e-300);
    if (!(y1_ > y0_)) y1_ = y0_ * 10;
  } else if (!(y1_ > y0_)) {
    y1_ = y0_ + 1;
  }
}

double Plot::X(double x) const { return l_ + (x - x0_) / (x1_ - x0_) * (w_ - l_ - r_); }

double Plot::Y(double y) const {
  const double t =
      logy_ ? (std::log10(std::max(y, y0_)) - std::log10(y0_)) / (std::log10(y1_) - std::log10(y0_))
            : (y - y0_) / (y1_ - y0_);
  return h_ - b_ - t * (h_ - t_ - b_);
}

void Plot::Line(const std::vector<double>& x, const std::vector<double>& y, const char* color,
                double width, const char* dash) {
  std::ostringstream os;
  os << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"" << width << "\""
     << (dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : std::string()) << " points=\"";
  double px0 = 0, py0 = 0;
  bool have = false;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    const double px = X(x[i]), py = Y(Clamp(y[i]));
    os << FormatNumber(px, 6, kNa) << "," << FormatNumber(py, 6, kNa) << " ";
    // The point, and the segment to it every 4 px, for the legend to avoid.
    const int steps =
        have ? std::min(1000, static_cast<int>(std::hypot(px - px0, py - py0) / 4) + 1) : 1;
    for (int k = 1; k <= steps; ++k)
      Mark(px - (px - px0) * (steps - k) / steps, py - (py - py0) * (steps - k) / steps);
    px0 = px, py0 = py, have = true;
  }
  os << "\"/>\n";
  body_ += os.str();
}

void Plot::Band(const std::vector<double>& x, const std::vector<double>& lo,
                const std::vector<double>& hi, const char* color) {
  std::ostringstream os;
  os << "<polygon fill=\"" << color << "\" fill-opacity=\"0.18\" stroke=\"none\" points=\"";
  for (std::size_t i = 0; i < x.size(); ++i)
    os << FormatNumber(X(x[i]), 6, kNa) << "," << FormatNumber(Y(Clamp(hi[i])), 6, kNa) << " ";
  for (std::size_t i = x.size(); i-- > 0;)
    os << FormatNumber(X(x[i]), 6, kNa) << "," << FormatNumber(Y(Clamp(lo[i])), 6, kNa) << " ";
  os << "\"/>\n";
  body_ += os.str();
}

void Plot::Point(double x, double y, double sigma, const char* color, const char* shape) {
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  Mark(X(x), Y(Clamp(y)));
  if (sigma > 0) Mark(X(x), Y(Clamp(y - 1.96 * sigma))), Mark(X(x), Y(Clamp(y + 1.96 * sigma)));
  std::ostringstream os;
  if (sigma > 0)
    os << "<line x1=\"" << FormatNumber(X(x), 6, kNa) << "\" x2=\"" << FormatNumber(X(x), 6, kNa)
       << "\" y1=\"" << FormatNumber(Y(Clamp(y - 1.96 * sigma)), 6, kNa) << "\" y2=\""
       << FormatNumber(Y(Clamp(y + 1.96 * sigma)), 6, kNa) << "\" stroke=\"" << color << "\"/>";
  if (std::string(shape) == "triangle")
    os << "<polygon points=\"" << FormatNumber(X(x), 6, kNa) << ","
       << FormatNumber(Y(Clamp(y)) - 5, 6, kNa) << " " << FormatNumber(X(x) - 4.5, 6, kNa) << ","
       << FormatNumber(Y(Clamp(y)) + 3.5, 6, kNa) << " " << FormatNumber(X(x) + 4.5, 6, kNa) << ","
       << FormatNumber(Y(Clamp(y)) + 3.5, 6, kNa) << "\" fill=\"none\" stroke=\"" << color
       << "\" stroke-width=\"1.5\"/>\n";
  else if (std::string(shape) == "square")
    os << "<rect x=\"" << FormatNumber(X(x) - 4, 6, kNa) << "\" y=\""
       << FormatNumber(Y(y) - 4, 6, kNa) << "\" width=\"8\" height=\"8\" fill=\"none\" stroke=\""
       << color << "\" stroke-width=\"1.5\"/>\n";
  else
    os << "<circle cx=\"" << FormatNumber(X(x), 6, kNa) << "\" cy=\""
       << FormatNumber(Y(Clamp(y)), 6, kNa) << "\" r=\"3.5\" fill=\"" << color << "\"/>\n";
  body_ += os.str();
}

void Plot::VMark(double x, const char* color, const std::string& label) {
  if (x < x0_ || x > x1_) return;
  std::ostringstream os;
  os << "<line x1=\"" << FormatNumber(X(x), 6, kNa) << "\" x2=\"" << FormatNumber(X(x), 6, kNa)
     << "\" y1=\"" << t_ << "\" y2=\"" << h_ - b_ << "\" stroke=\"" << color
     << "\" stroke-dasharray=\"3,3\"/>";
  if (!label.empty()) {
    // 10 px text: about 5.8 px a character, 4 px apart from its neighbours.
    const double a = X(x) + 2, b = a + 5.8 * static_cast<double>(label.size()) + 4;
    for (std::size_t row = 0; row < label_rows_.size(); ++row) {
      bool free = b <= w_ - r_ + 16;
      for (const auto& [ua, ub] : label_rows_[row]) free = free && (b <= ua || a >= ub);
      if (!free) continue;
      label_rows_[row].emplace_back(a, b);
      const double y = t_ + 10 + 11 * static_cast<double>(row);
      os << "<text x=\"" << FormatNumber(a, 6, kNa) << "\" y=\"" << y
         << "\" font-size=\"10\" fill=\"" << color << "\">" << Esc(label) << "</text>";
      for (double px = a; px <= b; px += 4) Mark(px, y - 4);
      break;
    }
  }
  os << "\n";
  body_ += os.str();
}

void Plot::VBand(double xa, double xb, const char* color, const std::string& label) {
  xa = std::max(xa, x0_), xb = std::min(xb, x1_);
  if (!(xb > xa)) return;
  std::ostringstream os;
  os << "<rect x=\"" << FormatNumber(X(xa), 6, kNa) << "\" y=\"" << t_ << "\" width=\""
     << FormatNumber(X(xb) - X(xa), 6, kNa) << "\" height=\"" << h_ - t_ - b_ << "\" fill=\""
     << color << "\" fill-opacity=\"0.10\" stroke=\"none\"/>";
  if (!label.empty())
    os << "<text x=\"" << FormatNumber(X(xa) + 3, 6, kNa) << "\" y=\"" << h_ - b_ - 5
       << "\" font-size=\"10\" fill=\"#555\">" << Esc(label) << "</text>";
  os << "\n";
  body_ += os.str();
}

void Plot::Rect(double xa, double xb, double ya, double yb, const std::string& fill) {
  std::ostringstream os;
  // +0.3 px: neighbouring cells overlap, so no hairline gaps show between them.
  os << "<rect x=\"" << FormatNumber(X(xa), 6, kNa) << "\" y=\"" << FormatNumber(Y(yb), 6, kNa)
     << "\" width=\"" << FormatNumber(X(xb) - X(xa) + 0.3, 4, kNa) << "\" height=\""
     << FormatNumber(Y(ya) - Y(yb) + 0.3, 4, kNa) << "\" fill=\"" << fill << "\"/>";
  body_ += os.str();
}

void Plot::Legend(const std::vector<LegendEntry>& items) { legend_ = items; }

std::string Plot::LegendSvg(double x, double y) const {
  std::string s = "<rect x=\"" + FormatNumber(x, 6, kNa) + "\" y=\"" + FormatNumber(y, 6, kNa) +
                  "\" width=\"" + FormatNumber(LegendWidth(legend_), 6, kNa) + "\" height=\"" +
                  FormatNumber(LegendHeight(legend_), 6, kNa) +
                  "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#ccc\"/>\n";
  double row = y + 12;
  for (const auto& [text, color] : legend_) {
    std::ostringstream os;
    os << "<rect x=\"" << FormatNumber(x + 6, 6, kNa) << "\" y=\"" << FormatNumber(row - 8, 6, kNa)
       << "\" width=\"10\" height=\"10\" fill=\"" << color << "\"/><text x=\""
       << FormatNumber(x + 21, 6, kNa) << "\" y=\"" << FormatNumber(row + 1, 6, kNa)
       << "\" font-size=\"11\">" << Esc(text) << "</text>\n";
    s += os.str();
    row += 15;
  }
  return s;
}

std::string Plot::Svg() const {
  // The legend's place: the frame corner covering the fewest data marks (6 px around the box),
  // top right first among equals; to the right of the frame, widening the picture, when none is
  // clear.
  int width = w_;
  std::string legend;
  if (!legend_.empty()) {
    const double W = LegendWidth(legend_), H = LegendHeight(legend_);
    const std::pair<double, double> corners[] = {{w_ - r_ - W - 4, t_ + 2.0},
                                                 {l_ + 4.0, t_ + 2.0},
                                                 {w_ - r_ - W - 4, h_ - b_ - H - 2},
                                                 {l_ + 4.0, h_ - b_ - H - 2}};
    std::size_t best = 0, best_count = std::numeric_limits<std::size_t>::max();
    for (std::size_t c = 0; c < 4; ++c) {
      const auto [x, y] = corners[c];
      std::size_t n = 0;
      for (const auto& [px, py] : marks_)
        n += px >= x - 6 && px <= x + W + 6 && py >= y - 6 && py <= y + H + 6;
      if (n < best_count) best = c, best_count = n;
    }
    if (best_count == 0) {
      legend = LegendSvg(corners[best].first, corners[best].second);
    } else {
      legend = LegendSvg(w_ - r_ + 10, t_);
      width = static_cast<int>(std::ceil(w_ - r_ + 10 + W + 6));
    }
  }
  std::ostringstream os;
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << h_
     << "\" viewBox=\"0 0 " << width << " " << h_ << "\" font-family=\"sans-serif\">\n";
  os << "<rect x=\"" << l_ << "\" y=\"" << t_ << "\" width=\"" << w_ - l_ - r_ << "\" height=\""
     << h_ - t_ - b_ << "\" fill=\"white\" stroke=\"#333\"/>\n";
  const Ticks xt(x0_, x1_, false), yt(y0_, y1_, logy_);
  for (std::size_t i = 0; i < xt.at.size(); ++i)
    os << "<line x1=\"" << FormatNumber(X(xt.at[i]), 6, kNa) << "\" x2=\""
       << FormatNumber(X(xt.at[i]), 6, kNa) << "\" y1=\"" << t_ << "\" y2=\"" << h_ - b_
       << "\" stroke=\"#ddd\"/><text x=\"" << FormatNumber(X(xt.at[i]), 6, kNa) << "\" y=\""
       << h_ - b_ + 15 << "\" font-size=\"11\" text-anchor=\"middle\">"
       << TickLabel(xt.at[i], xt.StepAt(i)) << "</text>\n";
  for (std::size_t i = 0; i < yt.at.size(); ++i)
    os << "<line x1=\"" << l_ << "\" x2=\"" << w_ - r_ << "\" y1=\""
       << FormatNumber(Y(yt.at[i]), 6, kNa) << "\" y2=\"" << FormatNumber(Y(yt.at[i]), 6, kNa)
       << "\" stroke=\"#ddd\"/><text x=\"" << l_ - 5 << "\" y=\""
       << FormatNumber(Y(yt.at[i]) + 4, 6, kNa) << "\" font-size=\"11\" text-anchor=\"end\">"
       << TickLabel(yt.at[i], yt.StepAt(i)) << "</text>\n";
  os << "<text x=\"" << (l_ + w_ - r_) / 2 << "\" y=\"" << h_ - 8
     << "\" font-size=\"12\" text-anchor=\"middle\">" << Esc(xl_) << "</text>\n";
  os << "<text transform=\"translate(14," << (t_ + h_ - b_) / 2
     << ") rotate(-90)\" font-size=\"12\" text-anchor=\"middle\">" << Esc(yl_) << "</text>\n";
  os << "<g clip-path=\"none\">" << body_ << "</g>" << legend << "</svg>";
  return os.str();
}

std::string Figure(const std::string& kind, const std::string& svg, const std::string& caption) {
  return "<figure class=\"plot\" data-kind=\"" + kind + "\">" + svg + "<figcaption>" + caption +
         "</figcaption></figure>\n";
}

}  // namespace roughvib::report::internal
