#include "report/internal/html_text.h"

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

}  // namespace roughvib::report::internal
