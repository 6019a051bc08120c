#include "common/format.h"

#include <cmath>
#include <cstdio>

namespace roughvib {

std::string FormatNumber(double v, int significant) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

std::string FormatNumber(const std::optional<double>& v, int significant) {
  return v ? FormatNumber(*v, significant) : "-";
}

std::string FormatExact(double v) { return FormatNumber(v, 17); }

}  // namespace roughvib
