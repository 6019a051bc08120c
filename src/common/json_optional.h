// Numbers that may be missing, in JSON: null when there is none (the convention of summary.json,
// the cache and every --json output). The one copy of this rule in src/.
#pragma once
#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

namespace roughvib {

// The number, or null when it is not finite (JSON has no NaN or infinity).
inline nlohmann::json JsonOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// The number, or null for an empty optional (or a value that is not finite).
inline nlohmann::json JsonOrNull(const std::optional<double>& v) {
  return v ? JsonOrNull(*v) : nlohmann::json(nullptr);
}

// j[key] as a number; empty when the key is absent or null.
inline std::optional<double> OptionalNumber(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  return j[key].get<double>();
}

}  // namespace roughvib
