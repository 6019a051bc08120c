#include "model/parameters.h"

#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include "common/config.h"
#include "common/errors.h"

namespace roughvib::model {

namespace {

// One row per parameter: drives Validate(), the parameter-file parser and its JSON Schema.
struct Rule {
  const char* key;     // JSON key and CLI name stem
  const char* symbol;  // the paper's symbol, used in messages
  const char* unit;    // unit of the value as the user writes it
  double min, max;
  bool min_exclusive, max_exclusive;
  bool has_max;
  const char* description;
  double (*get)(const SliderParameters&);  // in the user's unit
  void (*set)(SliderParameters&, double);
};

const Rule kRules[] = {
    {"mass_kg", "m", "kg", 0, 0, true, false, false, "Slider mass m.",
     [](const SliderParameters& p) { return p.mass_kg; },
     [](SliderParameters& p, double v) { p.mass_kg = v; }},
    {"load_N", "F", "N", 0, 0, true, false, false,
     "Constant downward load F on the slider's centre of mass.",
     [](const SliderParameters& p) { return p.load_N; },
     [](SliderParameters& p, double v) { p.load_N = v; }},
    {"speed_m_s", "v_s", "m/s", 0, 0, true, false, false,
     "Sliding speed v_s of the counter surface.",
     [](const SliderParameters& p) { return p.speed_m_s; },
     [](SliderParameters& p, double v) { p.speed_m_s = v; }},
    {"xi_deg", "xi", "deg", 0, 90, true, true, true,
     "Sawtooth (roughness) angle xi; v_v = v_s tan(xi), Eq. (1).",
     [](const SliderParameters& p) { return RadToDeg(p.xi_rad); },
     [](SliderParameters& p, double v) { p.xi_rad = DegToRad(v); }},
    {"eps", "eps", "", 0, 1, false, true, true,
     "Poisson coefficient of restitution eps (0 plastic, 1 elastic), Eq. (5).",
     [](const SliderParameters& p) { return p.eps; },
     [](SliderParameters& p, double v) { p.eps = v; }},
    {"kl", "k_l", "", 0, 0, false, false, false, "Slider height over width k_l = l/w, Eq. (22).",
     [](const SliderParameters& p) { return p.kl; },
     [](SliderParameters& p, double v) { p.kl = v; }},
    {"kr", "k_r", "", 0, 0.5, false, false, true,
     "Contact-point offset over width k_r = r/w, Eq. (22).",
     [](const SliderParameters& p) { return p.kr; },
     [](SliderParameters& p, double v) { p.kr = v; }},
    {"width_m", "w", "m", 0, 0, true, false, false,
     "Slider width w (no influence on the frequencies, Eq. (28)).",
     [](const SliderParameters& p) { return p.width_m; },
     [](SliderParameters& p, double v) { p.width_m = v; }},
};

std::string RuleText(const Rule& r) {
  config::Field f;
  f.key = r.symbol;
  f.unit = r.unit;
  f.minimum = r.min;
  f.exclusive_minimum = r.min_exclusive;
  if (r.has_max) {
    f.maximum = r.max;
    f.exclusive_maximum = r.max_exclusive;
  }
  return config::RangeRule(f);
}

bool InRange(const Rule& r, double v) {
  if (!std::isfinite(v)) return false;
  if (r.min_exclusive ? !(v > r.min) : !(v >= r.min)) return false;
  if (r.has_max && (r.max_exclusive ? !(v < r.max) : !(v <= r.max))) return false;
  return true;
}

const config::ObjectSpec& Spec() {
  static const config::ObjectSpec spec = [] {
    config::ObjectSpec s;
    s.title = "roughvib slider parameters";
    s.description =
        "Parameters of the closed-form models (paper Sections 2, 3, 6). Give all eight physical "
        "keys, or a preset and any keys that override it.";
    config::Field schema_key;
    schema_key.key = "$schema";
    schema_key.type = config::Type::kString;
    schema_key.required = false;
    schema_key.description = "Optional schema reference; ignored.";
    s.fields.push_back(schema_key);
    config::Field comment;
    comment.key = "comment";
    comment.type = config::Type::kString;
    comment.required = false;
    comment.description = "Free text; ignored.";
    s.fields.push_back(comment);
    config::Field preset;
    preset.key = "preset";
    preset.type = config::Type::kString;
    preset.required = false;
    preset.description = "Start from a named parameter set; the other keys override it.";
    preset.enum_values = PresetNames();
    s.fields.push_back(preset);
    for (const auto& r : kRules) {
      config::Field f;
      f.key = r.key;
      f.type = config::Type::kNumber;
      f.unit = r.unit;
      f.description = r.description;
      f.required = false;  // required unless a preset is given; checked in ParametersFromJson
      f.minimum = r.min;
      f.exclusive_minimum = r.min_exclusive;
      if (r.has_max) {
        f.maximum = r.max;
        f.exclusive_maximum = r.max_exclusive;
      }
      s.fields.push_back(f);
    }
    return s;
  }();
  return spec;
}

}  // namespace

double DegToRad(double deg) { return deg * std::numbers::pi / 180.0; }
double RadToDeg(double rad) { return rad * 180.0 / std::numbers::pi; }

double SliderParameters::xi_deg() const { return RadToDeg(xi_rad); }

double SliderParameters::inertia_kg_m2() const {
  const double l = height_m();
  return mass_kg * (width_m * width_m + l * l) / 12.0;
}

std::vector<std::string> SliderParameters::Violations() const {
  std::vector<std::string> out;
  for (const auto& r : kRules) {
    const double v = r.get(*this);
    if (!InRange(r, v)) out.push_back(ParameterError(r.symbol, v, r.unit, RuleText(r)).what());
  }
  return out;
}

void SliderParameters::Validate() const {
  for (const auto& r : kRules) {
    const double v = r.get(*this);
    if (!InRange(r, v)) throw ParameterError(r.symbol, v, r.unit, RuleText(r));
  }
}

std::vector<std::string> PresetNames() {
  return {"paper-table1", "paper-table1-corrected", "paper-experiment"};
}

SliderParameters Preset(std::string_view name) {
  SliderParameters p;
  if (name == "paper-table1" || name == "paper-table1-corrected") {
    // Table 1 of the paper. The corrected reading doubles m: physics-notes.md, "The factor of two".
    p.mass_kg = name == "paper-table1" ? 2e-5 : 4e-5;
    p.load_N = 2.0;
    p.speed_m_s = 10.0;
    p.xi_rad = DegToRad(4.0);
    p.eps = 0.5;
    p.kl = 0.2;
    p.kr = 0.25;
    p.width_m = 0.010;
    return p;
  }
  if (name == "paper-experiment") {
    // Section 6: steel slider on a hard-disk platter covered with SP400.
    p.mass_kg = 2e-3;
    p.load_N = 0.45;
    p.speed_m_s = 16.0;
    p.xi_rad = DegToRad(2.0);
    p.eps = 0.1;
    p.kl = 0.2;
    p.kr = 0.25;
    p.width_m = 0.0109;
    return p;
  }
  std::string known;
  for (const auto& n : PresetNames()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown preset \"" + std::string(name) + "\" (known presets: " + known + ")");
}

config::ObjectSpec ParametersSpec() { return Spec(); }

nlohmann::json ParametersJsonSchema() {
  nlohmann::json s = config::SchemaDocument(Spec(), "params");
  nlohmann::json all = nlohmann::json::array();
  for (const auto& r : kRules) all.push_back(r.key);
  s["anyOf"] = {{{"required", {"preset"}}}, {{"required", all}}};
  return s;
}

SliderParameters ParametersFromJson(const nlohmann::json& j, const std::string& source) {
  Spec().Check(j, source);
  SliderParameters p;
  const bool has_preset = j.contains("preset");
  if (has_preset) p = Preset(j["preset"].get<std::string>());
  for (const auto& r : kRules) {
    if (j.contains(r.key)) {
      r.set(p, j[r.key].get<double>());
    } else if (!has_preset) {
      throw ConfigError(source, r.key,
                        std::string("required key is missing (") + r.description +
                            (std::string(r.unit).empty() ? "" : std::string(" Unit: ") + r.unit) +
                            "); give it or a \"preset\"");
    }
  }
  p.Validate();
  return p;
}

nlohmann::json ParametersToJson(const SliderParameters& p) {
  nlohmann::json j;
  for (const auto& r : kRules) j[r.key] = r.get(p);
  return j;
}

}  // namespace roughvib::model
