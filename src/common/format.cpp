#include "common/format.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace roughvib {

namespace {
std::string NotFinite(double v) { return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"); }
}  // namespace

std::string FormatNumber(double v, int significant) {
  if (!std::isfinite(v)) return NotFinite(v);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

std::string FormatNumber(double v, int significant, std::string_view not_finite) {
  return std::isfinite(v) ? FormatNumber(v, significant) : std::string(not_finite);
}

std::string FormatNumber(const std::optional<double>& v, int significant) {
  return v ? FormatNumber(*v, significant) : "-";
}

std::string FormatFixed(double v, int decimals) {
  if (!std::isfinite(v)) return NotFinite(v);
  char buf[400];  // %.*f of 1e308 with 12 decimals: 321 characters
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string FormatExact(double v) { return FormatNumber(v, 17); }

std::string FormatShortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace roughvib
