#include "fit/spec.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/config.h"
#include "common/errors.h"

namespace roughvib::fit {

namespace {

std::string Fmt(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

bool InRange(const Range& r, double v) {
  if (!std::isfinite(v)) return false;
  if (r.lower_exclusive ? !(v > r.lower) : !(v >= r.lower)) return false;
  if (r.upper_exclusive ? !(v < r.upper) : !(v <= r.upper)) return false;
  return true;
}

std::string RuleText(const std::string& name, const Range& r) {
  std::string u = UnitOf(name);
  std::string s = Fmt(r.lower) + (r.lower_exclusive ? " < " : " <= ") + name;
  if (std::isfinite(r.upper)) s += (r.upper_exclusive ? " < " : " <= ") + Fmt(r.upper);
  return s + (u.empty() ? "" : " " + u);
}

config::Field ParamField(const std::string& name, config::Type type, const std::string& desc,
                         bool with_range) {
  config::Field f;
  f.key = name;
  f.type = type;
  f.unit = UnitOf(name);
  f.description = desc;
  f.required = false;
  if (with_range) {
    Range r = PhysicalRange(name);
    f.minimum = r.lower;
    f.exclusive_minimum = r.lower_exclusive;
    if (std::isfinite(r.upper)) {
      f.maximum = r.upper;
      f.exclusive_maximum = r.upper_exclusive;
    }
  }
  return f;
}

std::shared_ptr<const config::ObjectSpec> ParamObject(const std::string& title,
                                                      const std::string& what, bool with_range,
                                                      std::shared_ptr<const config::ObjectSpec> item,
                                                      config::Type type = config::Type::kNumber) {
  auto s = std::make_shared<config::ObjectSpec>();
  s->title = title;
  for (const char* n : kParameterNames) {
    config::Field f = ParamField(n, type, what + " of " + n + ".", with_range);
    f.object = item;
    if (type == config::Type::kArray) f.item_type = config::Type::kNumber;
    s->fields.push_back(f);
  }
  return s;
}

config::Field Simple(const char* key, config::Type type, const char* desc) {
  config::Field f;
  f.key = key;
  f.type = type;
  f.description = desc;
  f.required = false;
  return f;
}

}  // namespace

std::string CanonicalParameterName(const std::string& name) {
  if (name == "xi") return "xi_deg";
  for (const char* n : kParameterNames)
    if (name == n) return name;
  throw Error("\"" + name + "\" is not a fit parameter (known: eps, xi_deg (alias xi), kr, scale)");
}

Range PhysicalRange(const std::string& n) {
  if (n == "eps") return {0, 1, false, true};
  if (n == "xi_deg") return {0, 45, true, true};
  if (n == "kr") return {0, 0.5, false, false};
  if (n == "scale") return {0, INFINITY, true, false};
  throw Error("\"" + n + "\" is not a fit parameter");
}

std::string UnitOf(const std::string& n) { return n == "xi_deg" ? "deg" : ""; }

Loss ParseLoss(const std::string& text) {
  Loss l;
  std::string kind = text, scale;
  auto colon = text.find(':');
  if (colon != std::string::npos) {
    kind = text.substr(0, colon);
    scale = text.substr(colon + 1);
  }
  if (kind == "squared") l.kind = LossKind::kSquared;
  else if (kind == "huber") l.kind = LossKind::kHuber;
  else if (kind == "cauchy") l.kind = LossKind::kCauchy;
  else
    throw Error("loss \"" + text + "\" is not one of: squared, huber:SCALE, cauchy:SCALE");
  if (!scale.empty()) {
    size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(scale, &used);
    } catch (const std::exception&) {
    }
    if (used != scale.size() || !std::isfinite(v) || !(v > 0))
      throw Error("loss \"" + text + "\": scale must be a number > 0 (normalised residual units)");
    if (l.kind == LossKind::kSquared) throw Error("loss \"squared\" takes no scale");
    l.scale = v;
  }
  return l;
}

std::string LossName(const Loss& l) {
  switch (l.kind) {
    case LossKind::kSquared: return "squared";
    case LossKind::kHuber: return "huber:" + Fmt(l.scale);
    case LossKind::kCauchy: return "cauchy:" + Fmt(l.scale);
  }
  return "?";
}

void FitOptions::Validate() const {
  auto check_name = [](const std::string& field, const std::string& n) {
    for (const char* k : kParameterNames)
      if (n == k) return;
    throw Error(field + ": \"" + n + "\" is not a fit parameter (known: eps, xi_deg, kr, scale)");
  };
  for (const auto& n : free) check_name("free", n);
  for (const auto& [n, v] : fixed) check_name("fixed", n);
  for (const auto& [n, v] : priors) check_name("priors", n);
  for (const auto& [n, v] : initial) check_name("initial", n);
  for (const auto& [n, v] : bounds) check_name("bounds", n);
  auto is_free = [&](const std::string& n) {
    for (const auto& f : free)
      if (f == n) return true;
    return priors.count(n) > 0;
  };
  for (const auto& [n, v] : fixed) {
    if (is_free(n)) throw Error("parameter " + n + " is both free (or has a prior) and fixed");
  }
  for (const char* n : {"eps", "xi_deg"}) {
    if (!is_free(n) && !fixed.count(n))
      throw Error(std::string("parameter ") + n + " is neither free nor fixed: give --free " + n +
                  " or --fix " + n + "=VALUE (the model needs a value for it)");
  }
  for (const auto& [n, b] : bounds) {
    Range r = PhysicalRange(n);
    if (!(b.first < b.second))
      throw Error("bounds." + n + " = [" + Fmt(b.first) + ", " + Fmt(b.second) +
                  "] is empty: the lower bound must be below the upper");
    if (!InRange(r, b.first) && !(b.first == r.lower))
      throw Error("bounds." + n + ": lower bound " + Fmt(b.first) +
                  " is outside the physical range " + RuleText(n, r));
    if (!InRange(r, b.second) && !(b.second == r.upper))
      throw Error("bounds." + n + ": upper bound " + Fmt(b.second) +
                  " is outside the physical range " + RuleText(n, r));
  }
  auto within = [&](const std::string& what, const std::string& n, double v) {
    Range r = PhysicalRange(n);
    if (auto it = bounds.find(n); it != bounds.end()) {
      if (it->second.first > r.lower) r = {it->second.first, r.upper, false, r.upper_exclusive};
      if (it->second.second < r.upper) r = {r.lower, it->second.second, r.lower_exclusive, false};
    }
    if (!InRange(r, v))
      throw Error(what + " " + n + " = " + Fmt(v) + (UnitOf(n).empty() ? "" : " " + UnitOf(n)) +
                  " is outside its bounds " + RuleText(n, r));
  };
  for (const auto& [n, v] : fixed) within("fixed", n, v);
  for (const auto& [n, v] : initial) within("initial", n, v);
  for (const auto& [n, p] : priors) {
    if (!std::isfinite(p.mean) || !std::isfinite(p.sigma) || !(p.sigma > 0))
      throw Error("prior on " + n + ": mean " + Fmt(p.mean) + ", sigma " + Fmt(p.sigma) +
                  ": both must be finite and sigma > 0");
  }
  if (!(loss.scale > 0) || !std::isfinite(loss.scale))
    throw Error("loss scale = " + Fmt(loss.scale) + " must be finite and > 0");
  if (!(confidence_threshold > 0)) throw Error("confidence_threshold must be > 0");
}

const config::ObjectSpec& FitSpecSpec() {
  static const config::ObjectSpec spec = [] {
    config::ObjectSpec s;
    s.title = "roughvib fit spec";
    s.description =
        "What `roughvib fit` fits: series, model (Eq. 8, 28 or 40), free, fixed and prior "
        "parameters among eps, xi_deg, kr, scale, bounds, loss. Every key is also a CLI flag.";
    s.fields.push_back(Simple("$schema", config::Type::kString, "Optional schema reference; ignored."));
    s.fields.push_back(Simple("comment", config::Type::kString, "Free text; ignored."));
    s.fields.push_back(Simple("name", config::Type::kString, "Label of the fit in reports."));
    config::Field series = Simple("series", config::Type::kArray,
                                  "Series files (data_schema/series.schema.json, CSV, or the "
                                  "peaks command's JSON), relative to this file; fitted jointly.");
    series.item_type = config::Type::kString;
    s.fields.push_back(series);
    config::Field format = Simple("series_format", config::Type::kString,
                                  "How to read the series files (auto: by extension and content).");
    format.enum_values = {"auto", "json", "csv", "peaks"};
    format.default_value = "auto";
    s.fields.push_back(format);
    config::Field slider = Simple("slider", config::Type::kObject,
                                  "Slider values for series that do not state them.");
    slider.object = SeriesSpec().Find("slider")->object;
    s.fields.push_back(slider);
    config::Field model = Simple("model", config::Type::kString,
                                 "eq8: pure bouncing; eq28: bouncing with rocking; eq40: Eq. (28)/2 "
                                 "as the paper compares with measurements.");
    model.enum_values = {"eq8", "eq28", "eq40"};
    model.default_value = "eq40";
    s.fields.push_back(model);
    config::Field free = Simple("free", config::Type::kArray, "Parameters to fit.");
    free.item_type = config::Type::kString;
    s.fields.push_back(free);
    config::Field fixed = Simple("fixed", config::Type::kObject, "Parameters held at a value.");
    fixed.object = ParamObject("fixed values", "Fixed value", true, nullptr);
    s.fields.push_back(fixed);
    auto prior_obj = std::make_shared<config::ObjectSpec>();
    prior_obj->title = "Gaussian prior";
    config::Field mean = Simple("mean", config::Type::kNumber, "Prior mean (parameter's unit).");
    mean.required = true;
    config::Field sigma = Simple("sigma", config::Type::kNumber, "Prior standard deviation.");
    sigma.required = true;
    sigma.minimum = 0;
    sigma.exclusive_minimum = true;
    prior_obj->fields = {mean, sigma};
    config::Field priors = Simple("priors", config::Type::kObject,
                                  "Gaussian priors; a parameter with a prior is free.");
    priors.object = ParamObject("priors", "Prior", false, prior_obj, config::Type::kObject);
    s.fields.push_back(priors);
    config::Field initial = Simple("initial", config::Type::kObject,
                                   "Starting values of free parameters (default: from the data).");
    initial.object = ParamObject("initial values", "Starting value", true, nullptr);
    s.fields.push_back(initial);
    config::Field bounds = Simple("bounds", config::Type::kObject,
                                  "[lower, upper] narrower than the physical range.");
    bounds.object = ParamObject("bounds", "Bounds", false, nullptr, config::Type::kArray);
    s.fields.push_back(bounds);
    config::Field loss = Simple("loss", config::Type::kString,
                                "squared, huber:SCALE or cauchy:SCALE (SCALE in units of the "
                                "normalised residual).");
    loss.default_value = "squared";
    s.fields.push_back(loss);
    config::Field sm = Simple("sigma_mode", config::Type::kString,
                              "absolute: sigmas are standard uncertainties (default); scaled: "
                              "covariance and profile threshold scaled by the reduced chi-square.");
    sm.enum_values = {"absolute", "scaled"};
    sm.default_value = "absolute";
    s.fields.push_back(sm);
    config::Field eiv = Simple("errors_in_variables", config::Type::kBoolean,
                               "Fit the true load and speed of points that give load_sigma_N / "
                               "speed_sigma_m_s (weighted orthogonal distance regression).");
    eiv.default_value = true;
    s.fields.push_back(eiv);
    config::Field profile = Simple("profile", config::Type::kBoolean,
                                   "Profile-likelihood 95% intervals (else covariance only).");
    profile.default_value = true;
    s.fields.push_back(profile);
    return s;
  }();
  return spec;
}

FitOptions FitOptionsFromJson(const nlohmann::json& j, const std::string& source,
                              const std::string& base_dir) {
  FitSpecSpec().Check(j, source);
  FitOptions o;
  o.name = j.value("name", std::filesystem::path(source).stem().string());
  o.comment = j.value("comment", "");
  if (j.contains("series")) {
    for (const auto& s : j["series"]) {
      std::filesystem::path p = s.get<std::string>();
      if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
      o.series.push_back(p.lexically_normal().string());
    }
  }
  o.series_format = ParseSeriesFormat(j.value("series_format", "auto"));
  if (j.contains("slider")) {
    const auto& sl = j["slider"];
    if (sl.contains("mass_kg")) o.slider.mass_kg = sl["mass_kg"].get<double>();
    if (sl.contains("width_m")) o.slider.width_m = sl["width_m"].get<double>();
    if (sl.contains("kl")) o.slider.kl = sl["kl"].get<double>();
    if (sl.contains("kr")) o.slider.kr = sl["kr"].get<double>();
  }
  o.model = ParseModelName(j.value("model", "eq40"));
  if (j.contains("free"))
    for (const auto& f : j["free"]) {
      try {
        o.free.push_back(CanonicalParameterName(f.get<std::string>()));
      } catch (const Error& e) {
        throw ConfigError(source, "free", e.what());
      }
    }
  if (j.contains("fixed"))
    for (auto it = j["fixed"].begin(); it != j["fixed"].end(); ++it)
      o.fixed[it.key()] = it.value().get<double>();
  if (j.contains("priors"))
    for (auto it = j["priors"].begin(); it != j["priors"].end(); ++it)
      o.priors[it.key()] = {it.value()["mean"].get<double>(), it.value()["sigma"].get<double>()};
  if (j.contains("initial"))
    for (auto it = j["initial"].begin(); it != j["initial"].end(); ++it)
      o.initial[it.key()] = it.value().get<double>();
  if (j.contains("bounds"))
    for (auto it = j["bounds"].begin(); it != j["bounds"].end(); ++it) {
      if (it.value().size() != 2)
        throw ConfigError(source, "bounds." + it.key(), "expected [lower, upper]");
      o.bounds[it.key()] = {it.value()[0].get<double>(), it.value()[1].get<double>()};
    }
  try {
    o.loss = ParseLoss(j.value("loss", "squared"));
  } catch (const Error& e) {
    throw ConfigError(source, "loss", e.what());
  }
  o.sigma_mode = j.value("sigma_mode", "absolute") == "scaled" ? SigmaMode::kScaled
                                                                 : SigmaMode::kAbsolute;
  o.errors_in_variables = j.value("errors_in_variables", true);
  o.profile = j.value("profile", true);
  try {
    o.Validate();
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    throw Error(source + ": " + e.what());
  }
  return o;
}

nlohmann::json FitOptionsToJson(const FitOptions& o) {
  nlohmann::json j;
  j["name"] = o.name;
  if (!o.comment.empty()) j["comment"] = o.comment;
  j["series"] = o.series;
  j["model"] = ModelName(o.model);
  j["free"] = o.free;
  j["fixed"] = o.fixed.empty() ? nlohmann::json::object() : nlohmann::json(o.fixed);
  nlohmann::json pr = nlohmann::json::object();
  for (const auto& [n, p] : o.priors) pr[n] = {{"mean", p.mean}, {"sigma", p.sigma}};
  j["priors"] = pr;
  nlohmann::json in = nlohmann::json::object();
  for (const auto& [n, v] : o.initial) in[n] = v;
  j["initial"] = in;
  nlohmann::json b = nlohmann::json::object();
  for (const auto& [n, v] : o.bounds) b[n] = {v.first, v.second};
  j["bounds"] = b;
  nlohmann::json sl = nlohmann::json::object();
  if (o.slider.mass_kg) sl["mass_kg"] = *o.slider.mass_kg;
  if (o.slider.width_m) sl["width_m"] = *o.slider.width_m;
  if (o.slider.kl) sl["kl"] = *o.slider.kl;
  if (o.slider.kr) sl["kr"] = *o.slider.kr;
  j["slider"] = sl;
  j["loss"] = LossName(o.loss);
  j["sigma_mode"] = o.sigma_mode == SigmaMode::kScaled ? "scaled" : "absolute";
  j["errors_in_variables"] = o.errors_in_variables;
  j["profile"] = o.profile;
  return j;
}

const char* ModelName(ModelKind m) {
  switch (m) {
    case ModelKind::kEq8: return "eq8";
    case ModelKind::kEq28: return "eq28";
    case ModelKind::kEq40: return "eq40";
  }
  return "?";
}

ModelKind ParseModelName(std::string_view name) {
  if (name == "eq8") return ModelKind::kEq8;
  if (name == "eq28") return ModelKind::kEq28;
  if (name == "eq40") return ModelKind::kEq40;
  throw Error("model \"" + std::string(name) + "\" is not one of: eq8, eq28, eq40");
}

double PinnedFactor(ModelKind m, double K_lr) {
  switch (m) {
    case ModelKind::kEq8: return 0.5;
    case ModelKind::kEq28: return K_lr / 2.0;
    case ModelKind::kEq40: return K_lr / 4.0;
  }
  return 0;
}

}  // namespace roughvib::fit
