// An optional number in JSON: null when empty (the summary.json and cache convention).
#pragma once
#include <optional>

#include <nlohmann/json.hpp>

namespace roughvib {

// The number, or JSON null for an empty optional.
inline nlohmann::json JsonOrNull(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// j[key] as a number; empty when the key is absent or null.
inline std::optional<double> OptionalNumber(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  return j[key].get<double>();
}

}  // namespace roughvib
