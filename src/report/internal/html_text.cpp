#include "report/internal/html_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/format.h"
#include "common/text.h"

namespace roughvib::report::internal {

namespace {

// <, >, & and " as entities.
std::string HtmlEntities(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

}  // namespace

std::string Esc(const std::string& s) { return HtmlEntities(PrintableMessage(s)); }

std::string EscName(const std::string& s) { return HtmlEntities(PrintableName(s)); }

IntervalEnds NumInterval(double lo, double hi, int significant) {
  IntervalEnds e;
  int d = significant;
  const double width = std::abs(hi - lo), scale = std::max(std::abs(lo), std::abs(hi));
  if (std::isfinite(width) && width > 0 && scale > 0)
    d = std::max(d, static_cast<int>(std::ceil(std::log10(scale / width))) + 2);
  e.digits = std::min(d, 12);
  if (std::isfinite(scale) && scale >= 1e-4 && scale < 1e7)
    e.decimals = std::max(0, e.digits - 1 - static_cast<int>(std::floor(std::log10(scale))));
  e.lo = e.Value(lo);
  e.hi = e.Value(hi);
  return e;
}

std::string IntervalEnds::Value(double v) const {
  if (decimals < 0 || !std::isfinite(v)) return FormatNumber(v, digits, kNa);
  return FormatFixed(v, decimals);
}

}  // namespace roughvib::report::internal
