#include "io/units.h"

#include <cctype>
#include <cmath>
#include <utility>

#include "io/internal/channel_unit.h"

namespace roughvib::io {

namespace {

using Q = Quantity;

constexpr double kG = 9.80665;                    // standard gravity [m/s^2], CGPM 1901
constexpr double kInch = 0.0254;                  // [m], exact by definition (1959)
constexpr double kLbf = 4.4482216152605;          // pound-force [N] = 0.45359237 kg * kG
constexpr double kDegree = 0.017453292519943295;  // pi/180 [rad], rounded to double
constexpr double kZeroCelsius = 273.15;           // [K]

// Exact spellings (after trimming). Case matters: "mm" vs "Mm", "g" (gravity) vs "G". Every
// spelling an importer recognised before the importers shared this table is here, with the
// factor it had ("Hz" and "kHz" are rotation speeds in 1/s, as the binary importers had them),
// and every SI unit of the table as a spelling of its own.
constexpr UnitSpelling kUnits[] = {
    {"m", "m", 1.0, 0, Q::kDisplacement},
    {"mm", "m", 1e-3, 0, Q::kDisplacement},
    {"um", "m", 1e-6, 0, Q::kDisplacement},
    {"µm", "m", 1e-6, 0, Q::kDisplacement},
    {"μm", "m", 1e-6, 0, Q::kDisplacement},
    {"micron", "m", 1e-6, 0, Q::kDisplacement},
    {"nm", "m", 1e-9, 0, Q::kDisplacement},
    {"cm", "m", 1e-2, 0, Q::kDisplacement},
    {"in", "m", kInch, 0, Q::kDisplacement},
    {"inch", "m", kInch, 0, Q::kDisplacement},
    {"mil", "m", 25.4e-6, 0, Q::kDisplacement},
    {"uin", "m", 25.4e-9, 0, Q::kDisplacement},
    {"µin", "m", 25.4e-9, 0, Q::kDisplacement},
    {"meters", "m", 1.0, 0, Q::kDisplacement},
    {"m/s", "m/s", 1.0, 0, Q::kVelocity},
    {"mm/s", "m/s", 1e-3, 0, Q::kVelocity},
    {"um/s", "m/s", 1e-6, 0, Q::kVelocity},
    {"µm/s", "m/s", 1e-6, 0, Q::kVelocity},
    {"in/s", "m/s", kInch, 0, Q::kVelocity},
    {"ips", "m/s", kInch, 0, Q::kVelocity},
    {"km/h", "m/s", 1 / 3.6, 0, Q::kVelocity},
    {"m/s^2", "m/s^2", 1.0, 0, Q::kAcceleration},
    {"m/s²", "m/s^2", 1.0, 0, Q::kAcceleration},
    {"m/s2", "m/s^2", 1.0, 0, Q::kAcceleration},
    {"mm/s^2", "m/s^2", 1e-3, 0, Q::kAcceleration},
    {"mm/s²", "m/s^2", 1e-3, 0, Q::kAcceleration},
    {"g", "m/s^2", kG, 0, Q::kAcceleration},
    {"N", "N", 1.0, 0, Q::kForce},
    {"mN", "N", 1e-3, 0, Q::kForce},
    {"kN", "N", 1e3, 0, Q::kForce},
    {"Newtons", "N", 1.0, 0, Q::kForce},
    {"newton", "N", 1.0, 0, Q::kForce},
    {"lbf", "N", kLbf, 0, Q::kForce},
    {"Nm", "N*m", 1.0, 0, Q::kTorque},
    {"N*m", "N*m", 1.0, 0, Q::kTorque},
    {"V", "V", 1.0, 0, Q::kVoltage},
    {"mV", "V", 1e-3, 0, Q::kVoltage},
    {"uV", "V", 1e-6, 0, Q::kVoltage},
    {"µV", "V", 1e-6, 0, Q::kVoltage},
    {"kV", "V", 1e3, 0, Q::kVoltage},
    {"Volts", "V", 1.0, 0, Q::kVoltage},
    {"volts", "V", 1.0, 0, Q::kVoltage},
    {"Volt", "V", 1.0, 0, Q::kVoltage},
    {"A", "A", 1.0, 0, Q::kCurrent},
    {"mA", "A", 1e-3, 0, Q::kCurrent},
    {"Amps", "A", 1.0, 0, Q::kCurrent},
    {"s", "s", 1.0, 0, Q::kTime},
    {"sec", "s", 1.0, 0, Q::kTime},
    {"ms", "s", 1e-3, 0, Q::kTime},
    {"us", "s", 1e-6, 0, Q::kTime},
    {"µs", "s", 1e-6, 0, Q::kTime},
    {"ns", "s", 1e-9, 0, Q::kTime},
    {"min", "s", 60.0, 0, Q::kTime},
    {"Hz", "1/s", 1.0, 0, Q::kRotationSpeed},
    {"kHz", "1/s", 1e3, 0, Q::kRotationSpeed},
    {"MHz", "1/s", 1e6, 0, Q::kRotationSpeed},
    {"rpm", "1/s", 1.0 / 60.0, 0, Q::kRotationSpeed},
    {"RPM", "1/s", 1.0 / 60.0, 0, Q::kRotationSpeed},
    {"1/min", "1/s", 1.0 / 60.0, 0, Q::kRotationSpeed},
    {"1/s", "1/s", 1.0, 0, Q::kRotationSpeed},
    {"rad/s", "rad/s", 1.0, 0, Q::kAngularVelocity},
    {"rad", "rad", 1.0, 0, Q::kAngle},
    {"deg", "rad", kDegree, 0, Q::kAngle},
    {"mrad", "rad", 1e-3, 0, Q::kAngle},
    {"urad", "rad", 1e-6, 0, Q::kAngle},
    {"µrad", "rad", 1e-6, 0, Q::kAngle},
    {"Pa", "Pa", 1.0, 0, Q::kPressure},
    {"kPa", "Pa", 1e3, 0, Q::kPressure},
    {"MPa", "Pa", 1e6, 0, Q::kPressure},
    {"bar", "Pa", 1e5, 0, Q::kPressure},
    {"mbar", "Pa", 1e2, 0, Q::kPressure},
    {"K", "K", 1.0, 0, Q::kTemperature},
    {"degC", "K", 1.0, kZeroCelsius, Q::kTemperature},
    {"°C", "K", 1.0, kZeroCelsius, Q::kTemperature},
    {"deg C", "K", 1.0, kZeroCelsius, Q::kTemperature},
    {"kg", "kg", 1.0, 0, Q::kMass},
    {"mg", "kg", 1e-6, 0, Q::kMass},
    {"m^3", "m^3", 1.0, 0, Q::kVolume},
    {"ml", "m^3", 1e-6, 0, Q::kVolume},
    {"l", "m^3", 1e-3, 0, Q::kVolume},
    {"W", "W", 1.0, 0, Q::kPower},
    {"%", "1", 0.01, 0, Q::kRatio},
    {"-", "1", 1.0, 0, Q::kRatio},
    {"1", "1", 1.0, 0, Q::kRatio},
};

bool Space(char c) { return std::isspace(static_cast<unsigned char>(c)); }
// Binary formats pad unit strings with NULs (MDF, TDMS); text formats never hold them.
bool SpaceOrNul(char c) { return c == '\0' || Space(c); }

std::string_view TrimBlank(std::string_view s, bool (*blank)(char) = Space) {
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

// A heading suffix names a unit only when it is a known unit that is not a ratio ("ch_1").
bool SuffixUnit(std::string_view s) {
  const auto si = ToSi(s);
  return si && si->quantity != Quantity::kRatio;
}

}  // namespace

std::string_view QuantityName(Quantity q) {
  switch (q) {
    case Q::kDisplacement:
      return "displacement";
    case Q::kVelocity:
      return "velocity";
    case Q::kAcceleration:
      return "acceleration";
    case Q::kTime:
      return "time";
    case Q::kRotationSpeed:
      return "rotation speed";
    case Q::kAngularVelocity:
      return "angular velocity";
    case Q::kAngle:
      return "angle";
    case Q::kForce:
      return "force";
    case Q::kTorque:
      return "torque";
    case Q::kVoltage:
      return "voltage";
    case Q::kCurrent:
      return "current";
    case Q::kPressure:
      return "pressure";
    case Q::kTemperature:
      return "temperature";
    case Q::kMass:
      return "mass";
    case Q::kVolume:
      return "volume";
    case Q::kPower:
      return "power";
    case Q::kRatio:
      return "ratio";
  }
  return "?";
}

std::span<const UnitSpelling> KnownUnits() { return kUnits; }

SiScaler::SiScaler(double scale, double offset) : mul_(scale), offset_(offset) {
  const double inv = std::round(1.0 / scale);
  if (scale != 1.0 && inv > 1.0 && inv < 9007199254740992.0 && 1.0 / inv == scale) div_ = inv;
}

std::optional<SiConversion> ToSi(std::string_view unit) {
  unit = TrimBlank(unit, SpaceOrNul);
  for (const UnitSpelling& k : kUnits)
    if (k.name == unit) return SiConversion{std::string(k.si_unit), k.scale, k.offset, k.quantity};
  return std::nullopt;
}

std::optional<Quantity> QuantityOf(std::string_view unit) {
  const auto si = ToSi(unit);
  return si ? std::optional<Quantity>(si->quantity) : std::nullopt;
}

void SplitNameUnit(std::string_view heading, std::string* name, std::string* unit) {
  heading = TrimBlank(heading);
  name->assign(heading);
  unit->clear();
  if (heading.size() >= 3) {
    const char close = heading.back();
    const char open = close == ']' ? '[' : close == ')' ? '(' : '\0';
    if (open) {
      const std::size_t at = heading.rfind(open);
      if (at != std::string_view::npos && at > 0) {
        name->assign(TrimBlank(heading.substr(0, at)));
        unit->assign(TrimBlank(heading.substr(at + 1, heading.size() - at - 2)));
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
    if (SuffixUnit(two)) {
      name->assign(heading.substr(0, prev));
      *unit = two;
      return;
    }
  }
  const std::string_view one = heading.substr(last + 1);
  if (SuffixUnit(one)) {
    name->assign(heading.substr(0, last));
    unit->assign(one);
  }
}

}  // namespace roughvib::io

namespace roughvib::io::internal {

bool SetChannelUnit(Channel& ch, std::string_view as_written, UnknownUnit unknown) {
  ch.original_unit.assign(as_written);
  const auto si = ToSi(as_written);
  ch.unit = si                                       ? si->si_unit
            : unknown == UnknownUnit::kKeepAsWritten ? ch.original_unit
                                                     : std::string();
  ch.si_scale = si ? si->scale : 1.0;
  ch.si_offset = si ? si->offset : 0.0;
  return si.has_value();
}

}  // namespace roughvib::io::internal
