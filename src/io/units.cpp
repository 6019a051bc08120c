#include "io/units.h"

#include <cctype>
#include <cmath>
#include <span>
#include <utility>
#include <vector>

#include "io/internal/channel_unit.h"

namespace roughvib::io {

namespace {

using Q = Quantity;

constexpr double kG = 9.80665;                    // standard gravity [m/s^2], CGPM 1901
constexpr double kInch = 0.0254;                  // [m], exact by definition (1959)
constexpr double kLbf = 4.4482216152605;          // pound-force [N] = 0.45359237 kg * kG
constexpr double kDegree = 0.017453292519943295;  // pi/180 [rad], rounded to double
constexpr double kZeroCelsius = 273.15;           // [K]

// Exact spellings (after trimming), one array per quantity and SI unit. Case matters: "mm" vs
// "Mm", "g" (gravity) vs "G". Every spelling an importer recognised before the importers shared
// this table is here, with the factor it had ("Hz" and "kHz" are rotation speeds in 1/s, as the
// binary importers had them), and every SI unit of the table as a spelling of its own.
struct Spelling {
  std::string_view name;
  double scale;  // value_SI = scale * value + offset
  double offset = 0;
};
constexpr Spelling kLengthUnits[] = {
    {"m", 1.0},       {"mm", 1e-3},     {"um", 1e-6},     {"µm", 1e-6},   {"μm", 1e-6},
    {"micron", 1e-6}, {"nm", 1e-9},     {"cm", 1e-2},     {"in", kInch},  {"inch", kInch},
    {"mil", 25.4e-6}, {"uin", 25.4e-9}, {"µin", 25.4e-9}, {"meters", 1.0}};
constexpr Spelling kVelocityUnits[] = {{"m/s", 1.0},     {"mm/s", 1e-3},  {"um/s", 1e-6},
                                       {"µm/s", 1e-6},   {"in/s", kInch}, {"ips", kInch},
                                       {"km/h", 1 / 3.6}};
constexpr Spelling kAccelerationUnits[] = {{"m/s^2", 1.0},   {"m/s²", 1.0},   {"m/s2", 1.0},
                                           {"mm/s^2", 1e-3}, {"mm/s²", 1e-3}, {"g", kG}};
constexpr Spelling kForceUnits[] = {{"N", 1.0},       {"mN", 1e-3},    {"kN", 1e3},
                                    {"Newtons", 1.0}, {"newton", 1.0}, {"lbf", kLbf}};
constexpr Spelling kTorqueUnits[] = {{"Nm", 1.0}, {"N*m", 1.0}};
constexpr Spelling kVoltageUnits[] = {{"V", 1.0},  {"mV", 1e-3},   {"uV", 1e-6},   {"µV", 1e-6},
                                      {"kV", 1e3}, {"Volts", 1.0}, {"volts", 1.0}, {"Volt", 1.0}};
constexpr Spelling kCurrentUnits[] = {{"A", 1.0}, {"mA", 1e-3}, {"Amps", 1.0}};
constexpr Spelling kTimeUnits[] = {{"s", 1.0},   {"sec", 1.0}, {"ms", 1e-3}, {"us", 1e-6},
                                   {"µs", 1e-6}, {"ns", 1e-9}, {"min", 60.0}};
constexpr Spelling kRotationUnits[] = {
    {"Hz", 1.0},         {"kHz", 1e3},          {"MHz", 1e6}, {"rpm", 1.0 / 60.0},
    {"RPM", 1.0 / 60.0}, {"1/min", 1.0 / 60.0}, {"1/s", 1.0}};
constexpr Spelling kAngularVelocityUnits[] = {{"rad/s", 1.0}};
constexpr Spelling kAngleUnits[] = {
    {"rad", 1.0}, {"deg", kDegree}, {"mrad", 1e-3}, {"urad", 1e-6}, {"µrad", 1e-6}};
constexpr Spelling kPressureUnits[] = {
    {"Pa", 1.0}, {"kPa", 1e3}, {"MPa", 1e6}, {"bar", 1e5}, {"mbar", 1e2}};
constexpr Spelling kTemperatureUnits[] = {{"K", 1.0},
                                          {"degC", 1.0, kZeroCelsius},
                                          {"°C", 1.0, kZeroCelsius},
                                          {"deg C", 1.0, kZeroCelsius}};
constexpr Spelling kMassUnits[] = {{"kg", 1.0}, {"mg", 1e-6}};
constexpr Spelling kVolumeUnits[] = {{"m^3", 1.0}, {"ml", 1e-6}, {"l", 1e-3}};
constexpr Spelling kPowerUnits[] = {{"W", 1.0}};
constexpr Spelling kRatioUnits[] = {{"%", 0.01}, {"-", 1.0}, {"1", 1.0}};
struct QuantityUnits {
  Quantity quantity;
  std::string_view si_unit;
  std::span<const Spelling> spellings;
};
constexpr QuantityUnits kTable[] = {
    {Q::kDisplacement, "m", kLengthUnits},
    {Q::kVelocity, "m/s", kVelocityUnits},
    {Q::kAcceleration, "m/s^2", kAccelerationUnits},
    {Q::kForce, "N", kForceUnits},
    {Q::kTorque, "N*m", kTorqueUnits},
    {Q::kVoltage, "V", kVoltageUnits},
    {Q::kCurrent, "A", kCurrentUnits},
    {Q::kTime, "s", kTimeUnits},
    {Q::kRotationSpeed, "1/s", kRotationUnits},
    {Q::kAngularVelocity, "rad/s", kAngularVelocityUnits},
    {Q::kAngle, "rad", kAngleUnits},
    {Q::kPressure, "Pa", kPressureUnits},
    {Q::kTemperature, "K", kTemperatureUnits},
    {Q::kMass, "kg", kMassUnits},
    {Q::kVolume, "m^3", kVolumeUnits},
    {Q::kPower, "W", kPowerUnits},
    {Q::kRatio, "1", kRatioUnits},
};

// The table flattened, in its order: what KnownUnits() lists and ToSi() searches.
const std::vector<UnitSpelling>& Flat() {
  static const std::vector<UnitSpelling> flat = [] {
    std::vector<UnitSpelling> v;
    for (const QuantityUnits& q : kTable)
      for (const Spelling& s : q.spellings)
        v.push_back({s.name, q.si_unit, s.scale, s.offset, q.quantity});
    return v;
  }();
  return flat;
}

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

std::span<const UnitSpelling> KnownUnits() { return Flat(); }

SiScaler::SiScaler(double scale, double offset) : mul_(scale), offset_(offset) {
  const double inv = std::round(1.0 / scale);
  if (scale != 1.0 && inv > 1.0 && inv < 9007199254740992.0 && 1.0 / inv == scale) div_ = inv;
}

std::optional<SiConversion> ToSi(std::string_view unit) {
  unit = TrimBlank(unit, SpaceOrNul);
  for (const UnitSpelling& k : Flat())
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
