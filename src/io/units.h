// Unit names as rig files write them, mapped to SI: value_SI = scale * value + offset. One table
// serves every importer (CSV, LVM, UFF58, TDMS, MDF, the WAV calibration unit) and --units.
#pragma once
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace roughvib::io {

// What a unit measures. kRotationSpeed covers every "per time" unit (Hz, rpm, 1/s): a channel in
// such a unit is taken for a tachometer (record.h, ChooseAnalysisChannel).
enum class Quantity {
  kDisplacement,     // m
  kVelocity,         // m/s
  kAcceleration,     // m/s^2
  kTime,             // s
  kRotationSpeed,    // 1/s
  kAngularVelocity,  // rad/s
  kAngle,            // rad
  kForce,            // N
  kTorque,           // N*m
  kVoltage,          // V
  kCurrent,          // A
  kPressure,         // Pa
  kTemperature,      // K
  kMass,             // kg
  kVolume,           // m^3
  kPower,            // W
  kRatio,            // 1 (dimensionless: "%", "-", "1")
};
// "displacement", "velocity", ..., "rotation speed", ..., "ratio".
std::string_view QuantityName(Quantity q);

struct SiConversion {
  std::string si_unit;  // "m", "m/s", "m/s^2", "N", "V", "s", "1/s", "Pa", "K", ...
  double scale = 1.0;
  double offset = 0.0;
  Quantity quantity = Quantity::kRatio;
};

// One spelling of the table. Case matters: "mm" vs "Mm", "g" (gravity) vs "G".
struct UnitSpelling {
  std::string_view name;
  std::string_view si_unit;
  double scale;
  double offset;
  Quantity quantity;
};
// Every spelling ToSi recognises, in table order.
std::span<const UnitSpelling> KnownUnits();

// Applies value_SI = scale * value + offset with one rounding where possible: a scale like
// 1e-6 is applied as a division by 1e6 (exact divisor), so "5 um" becomes exactly 5e-6 m.
class SiScaler {
 public:
  SiScaler(double scale, double offset);
  double operator()(double v) const { return (div_ != 0 ? v / div_ : v * mul_) + offset_; }
  bool identity() const { return div_ == 0 && mul_ == 1.0 && offset_ == 0.0; }

 private:
  double mul_ = 1.0, div_ = 0.0, offset_ = 0.0;
};

// Recognises the spellings of KnownUnits() ("um", "µm", "mm", "uin", "g", "mV", "Volts", "rpm",
// "Hz", "Newtons", "m/s²", "degC", "%", ...) after trimming blanks, line ends and NULs on both
// sides. Returns nullopt for a unit it does not know; each importer says what it then does
// (text formats keep the unit as written, binary formats warn and leave it empty).
std::optional<SiConversion> ToSi(std::string_view unit);

// The quantity `unit` measures (ToSi(unit)->quantity); nullopt for an empty or unknown unit.
std::optional<Quantity> QuantityOf(std::string_view unit);

// Splits a column heading into name and unit: "displacement [um]", "x (mm)", "time_s",
// "speed_m_s" (suffixes only when they name a known unit that is not a ratio, so "ch_1" stays a
// name), "Voltage". The unit is empty when none is found.
void SplitNameUnit(std::string_view heading, std::string* name, std::string* unit);

}  // namespace roughvib::io
