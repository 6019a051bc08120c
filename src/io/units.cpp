#include "io/units.h"

#include <cctype>
#include <cmath>
#include <utility>

namespace roughvib::io {

namespace {

struct Known {
  std::string_view name;
  std::string_view si;
  double scale;
  double offset;
};

// Exact spellings (after trimming). Case matters: "mm" vs "Mm", "g" (gravity) vs "G".
constexpr double kG = 9.80665;  // standard gravity [m/s^2], CGPM 1901
constexpr Known kUnits[] = {
    {"m", "m", 1.0, 0}, {"mm", "m", 1e-3, 0}, {"um", "m", 1e-6, 0}, {"µm", "m", 1e-6, 0},
    {"μm", "m", 1e-6, 0}, {"micron", "m", 1e-6, 0}, {"nm", "m", 1e-9, 0}, {"cm", "m", 1e-2, 0},
    {"in", "m", 0.0254, 0}, {"inch", "m", 0.0254, 0}, {"mil", "m", 25.4e-6, 0},
    {"uin", "m", 25.4e-9, 0}, {"µin", "m", 25.4e-9, 0}, {"meters", "m", 1.0, 0},
    {"m/s", "m/s", 1.0, 0}, {"mm/s", "m/s", 1e-3, 0}, {"um/s", "m/s", 1e-6, 0},
    {"µm/s", "m/s", 1e-6, 0}, {"in/s", "m/s", 0.0254, 0}, {"ips", "m/s", 0.0254, 0},
    {"m/s^2", "m/s^2", 1.0, 0}, {"m/s²", "m/s^2", 1.0, 0}, {"m/s2", "m/s^2", 1.0, 0},
    {"mm/s^2", "m/s^2", 1e-3, 0}, {"mm/s²", "m/s^2", 1e-3, 0}, {"g", "m/s^2", kG, 0},
    {"N", "N", 1.0, 0}, {"mN", "N", 1e-3, 0}, {"kN", "N", 1e3, 0}, {"Newtons", "N", 1.0, 0},
    {"newton", "N", 1.0, 0}, {"lbf", "N", 4.4482216152605, 0},
    {"V", "V", 1.0, 0}, {"mV", "V", 1e-3, 0}, {"uV", "V", 1e-6, 0}, {"µV", "V", 1e-6, 0},
    {"Volts", "V", 1.0, 0}, {"volts", "V", 1.0, 0},
    {"s", "s", 1.0, 0}, {"sec", "s", 1.0, 0}, {"ms", "s", 1e-3, 0}, {"us", "s", 1e-6, 0},
    {"µs", "s", 1e-6, 0}, {"ns", "s", 1e-9, 0}, {"min", "s", 60.0, 0},
    {"Hz", "Hz", 1.0, 0}, {"kHz", "Hz", 1e3, 0}, {"MHz", "Hz", 1e6, 0},
    {"rpm", "1/s", 1.0 / 60.0, 0}, {"RPM", "1/s", 1.0 / 60.0, 0}, {"1/min", "1/s", 1.0 / 60.0, 0},
    {"1/s", "1/s", 1.0, 0}, {"rad/s", "rad/s", 1.0, 0},
    {"Pa", "Pa", 1.0, 0}, {"kPa", "Pa", 1e3, 0}, {"MPa", "Pa", 1e6, 0}, {"bar", "Pa", 1e5, 0},
    {"mbar", "Pa", 1e2, 0},
    {"K", "K", 1.0, 0}, {"degC", "K", 1.0, 273.15}, {"°C", "K", 1.0, 273.15},
    {"kg", "kg", 1.0, 0}, {"mg", "kg", 1e-6, 0},
    {"A", "A", 1.0, 0}, {"mA", "A", 1e-3, 0},
    {"rad", "rad", 1.0, 0}, {"deg", "rad", 0.017453292519943295, 0},
    {"mrad", "rad", 1e-3, 0}, {"urad", "rad", 1e-6, 0}, {"µrad", "rad", 1e-6, 0},
    {"ml", "m^3", 1e-6, 0}, {"l", "m^3", 1e-3, 0}, {"W", "W", 1.0, 0},
};

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

}  // namespace

SiScaler::SiScaler(double scale, double offset) : mul_(scale), offset_(offset) {
  const double inv = std::round(1.0 / scale);
  if (scale != 1.0 && inv > 1.0 && inv < 9007199254740992.0 && 1.0 / inv == scale) div_ = inv;
}

std::optional<SiConversion> ToSi(std::string_view unit) {
  unit = Trim(unit);
  for (const Known& k : kUnits)
    if (k.name == unit) return SiConversion{std::string(k.si), k.scale, k.offset};
  return std::nullopt;
}

void SplitNameUnit(std::string_view heading, std::string* name, std::string* unit) {
  heading = Trim(heading);
  name->assign(heading);
  unit->clear();
  if (heading.size() >= 3) {
    const char close = heading.back();
    const char open = close == ']' ? '[' : close == ')' ? '(' : '\0';
    if (open) {
      const std::size_t at = heading.rfind(open);
      if (at != std::string_view::npos && at > 0) {
        name->assign(Trim(heading.substr(0, at)));
        unit->assign(Trim(heading.substr(at + 1, heading.size() - at - 2)));
        return;
      }
    }
  }
  // Suffixes "_s", "_um", "_m_s" ("m/s"), "_m_s2": accepted only when they name a known unit.
  const std::size_t last = heading.rfind('_');
  if (last == std::string_view::npos || last == 0) return;
  const std::size_t prev = heading.rfind('_', last - 1);
  if (prev != std::string_view::npos && prev > 0) {
    std::string two(heading.substr(prev + 1, last - prev - 1));
    std::string tail(heading.substr(last + 1));
    if (tail == "s2") tail = "s^2";
    two += "/" + tail;
    if (ToSi(two)) {
      name->assign(heading.substr(0, prev));
      *unit = two;
      return;
    }
  }
  const std::string_view one = heading.substr(last + 1);
  if (ToSi(one)) {
    name->assign(heading.substr(0, last));
    unit->assign(one);
  }
}

}  // namespace roughvib::io
