#include "report/internal/html_text.h"

#include <algorithm>
#include <cmath>

#include "common/format.h"

namespace roughvib::report::internal {

std::string Esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string Num(double v, int significant) {
  if (!std::isfinite(v)) return "n/a";
  return FormatNumber(v, significant);
}

IntervalEnds NumInterval(double lo, double hi, int significant) {
  int d = significant;
  const double width = std::abs(hi - lo), scale = std::max(std::abs(lo), std::abs(hi));
  if (std::isfinite(width) && width > 0 && scale > 0)
    d = std::max(d, static_cast<int>(std::ceil(std::log10(scale / width))) + 2);
  d = std::min(d, 12);
  return {Num(lo, d), Num(hi, d), d};
}

}  // namespace roughvib::report::internal
