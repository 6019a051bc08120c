#include "io/metadata.h"

#include <cmath>
#include <optional>

#include "common/errors.h"
#include "common/format.h"
#include "io/internal/text.h"

namespace roughvib::io {

namespace {

using R = Record;
using Rule = MetadataRule;

// The one table of record metadata keys (metadata.h says what each column drives).
const std::vector<MetadataKey>& Keys() {
  static const std::vector<MetadataKey> keys = {
      {"load_N",
       "N",
       "operating_point",
       "load_N",
       Rule::kPositive,
       "--load-N",
       "Normal load",
       {"load", "normal_load"},
       false,
       [](R& r) { return &r.operating_point.load_N; }},
      {"speed_m_s",
       "m/s",
       "operating_point",
       "speed_m_s",
       Rule::kPositive,
       "--speed-m-s",
       "Sliding speed",
       {"speed", "sliding_speed"},
       false,
       [](R& r) { return &r.operating_point.speed_m_s; }},
      {"spindle_rpm",
       "rpm",
       "operating_point",
       "spindle_rpm",
       Rule::kPositive,
       "--rpm",
       "Spindle speed",
       {"rpm", "spindle_speed", "shaft_speed"},
       true,
       [](R& r) { return &r.operating_point.spindle_rpm; }},
      {"rpm_channel",
       "",
       "operating_point",
       "rpm_channel",
       Rule::kText,
       "",
       "Name of the tachometer channel (a spindle speed that varies: a run-up)",
       {},
       false,
       nullptr,
       [](R& r) { return &r.operating_point.rpm_channel; }},
      {"pulses_per_rev",
       "1",
       "operating_point",
       "pulses_per_rev",
       Rule::kPositive,
       "",
       "Pulses per revolution of a pulse-train tachometer channel (default 1)",
       {},
       false,
       [](R& r) { return &r.operating_point.pulses_per_rev; }},
      {"surface",
       "",
       "",
       "surface",
       Rule::kText,
       "--surface",
       "Surface label, e.g. SP400",
       {},
       false,
       nullptr,
       [](R& r) { return &r.surface; }},
      {"slider_mass_kg",
       "kg",
       "slider",
       "mass_kg",
       Rule::kPositive,
       "",
       "Slider mass",
       {"slider_mass"},
       false,
       [](R& r) { return &r.slider.mass_kg; }},
      {"slider_width_m",
       "m",
       "slider",
       "width_m",
       Rule::kPositive,
       "",
       "Slider width",
       {"slider_width"},
       false,
       [](R& r) { return &r.slider.width_m; }},
      {"slider_height_m",
       "m",
       "slider",
       "height_m",
       Rule::kPositive,
       "",
       "Slider height",
       {"slider_height"},
       false,
       [](R& r) { return &r.slider.height_m; }},
      {"gauge_model",
       "",
       "gauge",
       "model",
       Rule::kText,
       "",
       "Gauge model, e.g. ADE 3046",
       {},
       false,
       nullptr,
       [](R& r) { return &r.gauge.model; }},
      {"gauge_range_m",
       "m",
       "gauge",
       "range_m",
       Rule::kPositive,
       "",
       "Gauge range, +- full scale (length channels pinned there are clipping)",
       {"gauge_range"},
       false,
       [](R& r) { return &r.gauge.range_m; }},
      {"gauge_resolution_m",
       "m",
       "gauge",
       "resolution_m",
       Rule::kPositive,
       "",
       "Gauge resolution",
       {"gauge_resolution"},
       false,
       [](R& r) { return &r.gauge.resolution_m; }},
      {"gauge_bandwidth_Hz",
       "Hz",
       "gauge",
       "bandwidth_Hz",
       Rule::kPositive,
       "",
       "Gauge bandwidth",
       {"gauge_bandwidth"},
       false,
       [](R& r) { return &r.gauge.bandwidth_Hz; }},
      {"gauge_sensitivity_V_per_m",
       "V/m",
       "gauge",
       "sensitivity_V_per_m",
       Rule::kNonzero,
       "",
       "Gauge sensitivity (signed: its polarity)",
       {},
       false,
       [](R& r) { return &r.gauge.sensitivity_V_per_m; }},
  };
  return keys;
}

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

std::span<const MetadataKey> MetadataKeys() { return Keys(); }

const MetadataKey* FindMetadataKey(std::string_view key) {
  for (const MetadataKey& k : Keys())
    if (k.key == key) return &k;
  return nullptr;
}

nlohmann::json MetadataValue(const MetadataKey& k, const Record& record) {
  Record& r = const_cast<Record&>(record);  // read only: the accessors serve both ways
  if (k.number) {
    const std::optional<double>& v = *k.number(r);
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  }
  const std::string& t = *k.text(r);
  return t.empty() ? nlohmann::json(nullptr) : nlohmann::json(t);
}

void SetMetadata(Record& record, std::string_view raw_key, std::string_view raw_value,
                 const std::string& where, MetadataConflict conflict) {
  // A file's bytes become JSON keys and values (record attributes, messages): valid UTF-8 first
  // (the CSV fuzzer: a "# key: value" line whose key held 0xED 0xA5 made nlohmann::json throw).
  const std::string key_text = internal::ToUtf8(raw_key), value_text = internal::ToUtf8(raw_value);
  const std::string_view key = key_text;
  std::string_view value = internal::Trim(value_text);
  if (const MetadataKey* k = FindMetadataKey(key); k && k->number) {
    double v = 0;
    if (!internal::ParseDouble(value, false, &v) || !std::isfinite(v))
      throw Error(where + ": " + std::string(key) + " = \"" + std::string(value) +
                  "\" is not a finite number");
    const bool signed_ok = k->rule == MetadataRule::kNonzero;
    if (signed_ok ? v == 0 : !(v > 0))
      throw Error(where + ": " + std::string(key) + " = " + FormatShortest(v) + ": must be " +
                  (signed_ok ? "nonzero" : "> 0"));
    std::optional<double>& f = *k->number(record);
    if (f && *f != v) {
      if (conflict == MetadataConflict::kError)
        Conflict(where, key, FormatShortest(*f), FormatShortest(v));
      NoteOverride(record, key, *f, where);
    }
    f = v;
    return;
  } else if (k) {
    std::string& f = *k->text(record);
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
  for (const char* group : {"operating_point", "slider", "gauge"})
    j[group] = nlohmann::json::object();
  for (const MetadataKey& k : Keys()) {
    nlohmann::json v = MetadataValue(k, r);
    if (v.is_null()) continue;
    (k.group.empty() ? j : j[std::string(k.group)])[std::string(k.field)] = std::move(v);
  }
  j["source_file"] = r.source_file;
  j["source_format"] = r.source_format;
  j["attributes"] = r.attributes;
  j["warnings"] = r.warnings;
  return j;
}

std::string MetadataKeysMarkdown() {
  std::string md =
      "| key | unit | sets | rule | flag | description | also spelled in text headers |\n"
      "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const MetadataKey& k : Keys()) {
    std::string aliases;
    for (std::string_view a : k.aliases)
      aliases += (aliases.empty() ? "`" : ", `") + std::string(a) + "`";
    if (k.aliases_imply_unit && !aliases.empty())
      aliases += " (a bare number: " + std::string(k.unit) + ")";
    const std::string sets =
        (k.group.empty() ? "" : std::string(k.group) + ".") + std::string(k.field);
    const char* rule = k.rule == MetadataRule::kPositive  ? "> 0"
                       : k.rule == MetadataRule::kNonzero ? "!= 0"
                                                          : "text";
    md += "| `" + std::string(k.key) + "` | " + std::string(k.unit) + " | " + sets + " | " + rule +
          " | " + (k.flag.empty() ? std::string() : "`" + std::string(k.flag) + "`") + " | " +
          std::string(k.description) + " | " + aliases + " |\n";
  }
  return md;
}

}  // namespace roughvib::io
