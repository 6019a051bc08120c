#include "io/metadata.h"

#include <cctype>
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

double InKeyUnit(double v, const SiConversion& si, std::string_view key_unit) {
  const auto ku = ToSi(key_unit);
  if (!ku)
    throw Error("internal: metadata key unit \"" + std::string(key_unit) +
                "\" not in the unit table");
  if (si.scale == ku->scale && si.offset == ku->offset) return v;
  return SiScaler(1.0 / ku->scale, -ku->offset / ku->scale)(SiScaler(si.scale, si.offset)(v));
}

MetadataReading ReadMetadataNumber(const MetadataKey& k, std::string_view raw,
                                   std::string_view implied_unit) {
  MetadataReading r;
  const std::string text = internal::ToUtf8(internal::Trim(raw));
  const std::string_view t = text;
  std::size_t end = 0;
  while (end < t.size() && (std::isdigit(static_cast<unsigned char>(t[end])) ||
                            std::string_view("+-.eE").find(t[end]) != std::string_view::npos))
    ++end;
  double v = 0;
  if (end == 0 || !internal::ParseDouble(t.substr(0, end), false, &v) || !std::isfinite(v)) {
    r.why = "\"" + text + "\" is not a finite number";
    return r;
  }
  const std::string unit(internal::Trim(t.substr(end)).empty() ? implied_unit
                                                               : internal::Trim(t.substr(end)));
  const auto si = unit.empty() ? std::nullopt : ToSi(unit);
  const auto want = QuantityOf(k.unit);
  if (unit.empty())
    r.why = "no unit: write it after the number, e.g. \"" + text + " " + std::string(k.unit) + "\"";
  else if (!si)
    r.why = "unit \"" + unit + "\" is not in the unit table";
  else if (!want || si->quantity != *want)
    r.why = "\"" + unit + "\" is a unit of " + std::string(QuantityName(si->quantity)) +
            ", not of " + (want ? std::string(QuantityName(*want)) : std::string(k.unit));
  else
    r.value = InKeyUnit(v, *si, k.unit);
  return r;
}

std::string MetadataNotUsedWarning(const MetadataNotUsed& n) {
  return n.where + ": " + n.what + " looks like metadata but is not understood (" + n.reason +
         "); not used";
}

void NoteMetadataNotUsed(Record& record, const MetadataNotUsed& n) {
  record.attributes["metadata_not_used"].push_back(
      {{"key", n.key}, {"where", n.where}, {"what", n.what}, {"reason", n.reason}});
  record.warnings.push_back(MetadataNotUsedWarning(n));
}

std::vector<MetadataNotUsed> MetadataNotUsedOf(const Record& record, std::string_view key) {
  std::vector<MetadataNotUsed> out;
  const auto it = record.attributes.find("metadata_not_used");
  if (it == record.attributes.end() || !it->is_array()) return out;
  auto text = [](const nlohmann::json& e, const char* k) {
    const auto f = e.find(k);
    return f != e.end() && f->is_string() ? f->get<std::string>() : std::string();
  };
  for (const nlohmann::json& e : *it)
    if (e.is_object() && text(e, "key") == key)
      out.push_back({text(e, "key"), text(e, "where"), text(e, "what"), text(e, "reason")});
  return out;
}

std::string MetadataNotUsedNote(const Record& record, std::string_view key) {
  std::string note;
  for (const MetadataNotUsed& n : MetadataNotUsedOf(record, key)) {
    // "run.csv:2" -> " (line 2)"; a place without a line number is named by `what` alone.
    std::string line;
    if (const auto colon = n.where.rfind(':');
        colon != std::string::npos && colon + 1 < n.where.size() &&
        n.where.find_first_not_of("0123456789", colon + 1) == std::string::npos)
      line = " (line " + n.where.substr(colon + 1) + ")";
    note += "; the recording's " + n.what + line + " was not used: " + n.reason;
  }
  return note;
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
