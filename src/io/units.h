// Unit names as rig files write them, mapped to SI: value_SI = scale * value + offset.
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace roughvib::io {

struct SiConversion {
  std::string si_unit;  // "m", "m/s", "m/s^2", "N", "V", "s", "Hz", "1/s", "Pa", "K", ...
  double scale = 1.0;
  double offset = 0.0;
};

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

// Recognises common spellings ("um", "µm", "mm", "uin", "g", "mV", "rpm", "Newtons", "m/s²",
// "degC", ...). Returns nullopt for a unit it does not know; callers keep such values unscaled
// with the unit string as written.
std::optional<SiConversion> ToSi(std::string_view unit);

// Splits a column heading into name and unit: "displacement [um]", "x (mm)", "time_s",
// "speed_m_s" (known unit suffixes only), "Voltage". The unit is empty when none is found.
void SplitNameUnit(std::string_view heading, std::string* name, std::string* unit);

}  // namespace roughvib::io
