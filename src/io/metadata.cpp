#include "io/metadata.h"

#include <cmath>
#include <optional>

#include "common/errors.h"
#include "common/format.h"
#include "io/internal/text.h"

namespace roughvib::io {

namespace {

struct NumericKey {
  const char* key;
  std::optional<double>& (*field)(Record&);
};
struct TextKey {
  const char* key;
  std::string& (*field)(Record&);
};

const NumericKey kNumeric[] = {
    {"load_N", [](Record& r) -> std::optional<double>& { return r.operating_point.load_N; }},
    {"speed_m_s", [](Record& r) -> std::optional<double>& { return r.operating_point.speed_m_s; }},
    {"spindle_rpm",
     [](Record& r) -> std::optional<double>& { return r.operating_point.spindle_rpm; }},
    {"slider_mass_kg", [](Record& r) -> std::optional<double>& { return r.slider.mass_kg; }},
    {"slider_width_m", [](Record& r) -> std::optional<double>& { return r.slider.width_m; }},
    {"slider_height_m", [](Record& r) -> std::optional<double>& { return r.slider.height_m; }},
    {"gauge_range_m", [](Record& r) -> std::optional<double>& { return r.gauge.range_m; }},
    {"gauge_resolution_m",
     [](Record& r) -> std::optional<double>& { return r.gauge.resolution_m; }},
    {"gauge_bandwidth_Hz",
     [](Record& r) -> std::optional<double>& { return r.gauge.bandwidth_Hz; }},
    {"gauge_sensitivity_V_per_m",
     [](Record& r) -> std::optional<double>& { return r.gauge.sensitivity_V_per_m; }},
};
const TextKey kText[] = {
    {"rpm_channel", [](Record& r) -> std::string& { return r.operating_point.rpm_channel; }},
    {"surface", [](Record& r) -> std::string& { return r.surface; }},
    {"gauge_model", [](Record& r) -> std::string& { return r.gauge.model; }},
};

[[noreturn]] void Conflict(const std::string& where, std::string_view key, const std::string& old_v,
                           const std::string& new_v) {
  throw Error(where + ": contradicting metadata: " + std::string(key) + " = " + new_v +
              ", but the record already has " + std::string(key) + " = " + old_v +
              " (give one value, or use the documented override)");
}

void NoteOverride(Record& r, std::string_view key, nlohmann::json old_v, const std::string& where) {
  r.attributes["overridden"][std::string(key)] = {{"replaced", std::move(old_v)}, {"by", where}};
}

}  // namespace

const std::vector<std::string>& MetadataKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& n : kNumeric) k.push_back(n.key);
    for (const auto& t : kText) k.push_back(t.key);
    return k;
  }();
  return keys;
}

void SetMetadata(Record& record, std::string_view raw_key, std::string_view raw_value,
                 const std::string& where, MetadataConflict conflict) {
  // A file's bytes become JSON keys and values (record attributes, messages): valid UTF-8 first
  // (the CSV fuzzer: a "# key: value" line whose key held 0xED 0xA5 made nlohmann::json throw).
  const std::string key_text = internal::ToUtf8(raw_key), value_text = internal::ToUtf8(raw_value);
  const std::string_view key = key_text;
  std::string_view value = internal::Trim(value_text);
  for (const auto& n : kNumeric) {
    if (key != n.key) continue;
    double v = 0;
    if (!internal::ParseDouble(value, false, &v) || !std::isfinite(v))
      throw Error(where + ": " + std::string(key) + " = \"" + std::string(value) +
                  "\" is not a finite number");
    // Every numeric operating-point, slider and gauge value is a positive quantity (the
    // campaign manifest's rule, Above(0)), except a sensitivity, which carries a polarity.
    const bool signed_ok = key == "gauge_sensitivity_V_per_m";
    if (signed_ok ? v == 0 : !(v > 0))
      throw Error(where + ": " + std::string(key) + " = " + FormatShortest(v) + ": must be " +
                  (signed_ok ? "nonzero" : "> 0"));
    std::optional<double>& f = n.field(record);
    if (f && *f != v) {
      if (conflict == MetadataConflict::kError)
        Conflict(where, key, FormatShortest(*f), FormatShortest(v));
      NoteOverride(record, key, *f, where);
    }
    f = v;
    return;
  }
  for (const auto& t : kText) {
    if (key != t.key) continue;
    std::string& f = t.field(record);
    const std::string v = internal::ToUtf8(value);
    if (!f.empty() && f != v) {
      if (conflict == MetadataConflict::kError)
        Conflict(where, key, "\"" + f + "\"", "\"" + v + "\"");
      NoteOverride(record, key, f, where);
    }
    f = v;
    return;
  }
  // Free-form: numbers stay numbers.
  const std::string k(key);
  double v = 0;
  nlohmann::json j = internal::ParseDouble(value, false, &v) && std::isfinite(v)
                         ? nlohmann::json(v)
                         : nlohmann::json(internal::ToUtf8(value));
  if (record.attributes.contains(k) && record.attributes[k] != j) {
    if (conflict == MetadataConflict::kError)
      Conflict(where, key, record.attributes[k].dump(), j.dump());
    NoteOverride(record, key, record.attributes[k], where);
  }
  record.attributes[k] = j;
}

nlohmann::json MetadataJson(const Record& r) {
  nlohmann::json j = nlohmann::json::object();
  auto put = [](nlohmann::json& o, const char* k, const std::optional<double>& v) {
    if (v) o[k] = *v;
  };
  nlohmann::json op = nlohmann::json::object();
  put(op, "load_N", r.operating_point.load_N);
  put(op, "speed_m_s", r.operating_point.speed_m_s);
  put(op, "spindle_rpm", r.operating_point.spindle_rpm);
  if (!r.operating_point.rpm_channel.empty()) op["rpm_channel"] = r.operating_point.rpm_channel;
  j["operating_point"] = op;
  if (!r.surface.empty()) j["surface"] = r.surface;
  nlohmann::json slider = nlohmann::json::object();
  put(slider, "mass_kg", r.slider.mass_kg);
  put(slider, "width_m", r.slider.width_m);
  put(slider, "height_m", r.slider.height_m);
  j["slider"] = slider;
  nlohmann::json gauge = nlohmann::json::object();
  if (!r.gauge.model.empty()) gauge["model"] = r.gauge.model;
  put(gauge, "range_m", r.gauge.range_m);
  put(gauge, "resolution_m", r.gauge.resolution_m);
  put(gauge, "bandwidth_Hz", r.gauge.bandwidth_Hz);
  put(gauge, "sensitivity_V_per_m", r.gauge.sensitivity_V_per_m);
  j["gauge"] = gauge;
  j["source_file"] = r.source_file;
  j["source_format"] = r.source_format;
  j["attributes"] = r.attributes;
  j["warnings"] = r.warnings;
  return j;
}

}  // namespace roughvib::io
