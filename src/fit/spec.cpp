#include "fit/spec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>

#include <nlohmann/json.hpp>

#include "common/binding.h"
#include "common/errors.h"
#include "common/format.h"

namespace roughvib::fit {

namespace {

bool InRange(const Range& r, double v) {
  if (!std::isfinite(v)) return false;
  if (r.lower_exclusive ? !(v > r.lower) : !(v >= r.lower)) return false;
  if (r.upper_exclusive ? !(v < r.upper) : !(v <= r.upper)) return false;
  return true;
}

std::string RuleText(const std::string& name, const Range& r) {
  std::string u = UnitOf(name);
  std::string s = FormatNumber(r.lower, 12) + (r.lower_exclusive ? " < " : " <= ") + name;
  if (std::isfinite(r.upper)) s += (r.upper_exclusive ? " < " : " <= ") + FormatNumber(r.upper, 12);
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

std::shared_ptr<const config::ObjectSpec> ParamObject(
    const std::string& title, const std::string& what, bool with_range,
    std::shared_ptr<const config::ObjectSpec> item, config::Type type = config::Type::kNumber) {
  auto s = std::make_shared<config::ObjectSpec>();
  s->title = title;
  for (const std::string& n : ParameterNames().List()) {
    config::Field f = ParamField(n, type, what + " of " + n + ".", with_range);
    f.object = item;
    if (type == config::Type::kArray) f.item_type = config::Type::kNumber;
    s->fields.push_back(f);
  }
  return s;
}

const config::EnumNames<LossKind>& LossKindNames() {
  static const config::EnumNames<LossKind> n{
      {LossKind::kSquared, "squared"}, {LossKind::kHuber, "huber"}, {LossKind::kCauchy, "cauchy"}};
  return n;
}

const config::EnumNames<SigmaMode>& SigmaModeNames() {
  static const config::EnumNames<SigmaMode> n{{SigmaMode::kAbsolute, "absolute"},
                                              {SigmaMode::kScaled, "scaled"}};
  return n;
}

// A map keyed by parameter name (fixed, initial, priors, bounds): read with `item`, written with
// `write`, described by `spec`.
template <typename V>
config::Binding<FitOptions>& AddParameterMap(
    config::Binding<FitOptions>& b, const char* key, const char* desc,
    std::map<std::string, V> FitOptions::*member, std::shared_ptr<const config::ObjectSpec> spec,
    std::function<V(const nlohmann::json&, const config::ReadContext&)> item,
    std::function<nlohmann::json(const V&)> write) {
  return b.CustomObject(
      config::PlainField(key, config::Type::kObject, desc), std::move(spec),
      [member, item, key = std::string(key)](const nlohmann::json& v, FitOptions& o,
                                             const config::ReadContext& at) {
        for (auto it = v.begin(); it != v.end(); ++it)
          (o.*member)[it.key()] =
              item(it.value(), config::ReadContext{at.source, at.Key(key) + "." + it.key()});
      },
      [member, write, key = std::string(key)](const FitOptions& o, nlohmann::json& j) {
        nlohmann::json m = nlohmann::json::object();
        for (const auto& [n, v] : o.*member) m[n] = write(v);
        j[key] = m;
      });
}

}  // namespace

const config::EnumNames<Parameter>& ParameterNames() {
  static const config::EnumNames<Parameter> n{{Parameter::kEps, "eps"},
                                              {Parameter::kXiDeg, "xi_deg"},
                                              {Parameter::kKr, "kr"},
                                              {Parameter::kScale, "scale"}};
  return n;
}

std::string CanonicalParameterName(const std::string& name) {
  if (name == "xi") return "xi_deg";
  for (const std::string& n : ParameterNames().List())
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
  try {
    l.kind = LossKindNames().Parse(kind, "loss");
  } catch (const Error&) {
    throw Error("loss \"" + text + "\" is not one of: squared, huber:SCALE, cauchy:SCALE");
  }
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
  const std::string kind = LossKindNames().Name(l.kind);
  return l.kind == LossKind::kSquared ? kind : kind + ":" + FormatNumber(l.scale, 12);
}

void FitOptions::Validate() const {
  auto check_name = [](const std::string& field, const std::string& n) {
    for (const std::string& k : ParameterNames().List())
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
      throw Error("bounds." + n + " = [" + FormatNumber(b.first, 12) + ", " +
                  FormatNumber(b.second, 12) +
                  "] is empty: the lower bound must be below the upper");
    if (!InRange(r, b.first) && !(b.first == r.lower))
      throw Error("bounds." + n + ": lower bound " + FormatNumber(b.first, 12) +
                  " is outside the physical range " + RuleText(n, r));
    if (!InRange(r, b.second) && !(b.second == r.upper))
      throw Error("bounds." + n + ": upper bound " + FormatNumber(b.second, 12) +
                  " is outside the physical range " + RuleText(n, r));
  }
  auto within = [&](const std::string& what, const std::string& n, double v) {
    Range r = PhysicalRange(n);
    if (auto it = bounds.find(n); it != bounds.end()) {
      if (it->second.first > r.lower) r = {it->second.first, r.upper, false, r.upper_exclusive};
      if (it->second.second < r.upper) r = {r.lower, it->second.second, r.lower_exclusive, false};
    }
    if (!InRange(r, v))
      throw Error(what + " " + n + " = " + FormatNumber(v, 12) +
                  (UnitOf(n).empty() ? "" : " " + UnitOf(n)) + " is outside its bounds " +
                  RuleText(n, r));
  };
  for (const auto& [n, v] : fixed) within("fixed", n, v);
  for (const auto& [n, v] : initial) within("initial", n, v);
  for (const auto& [n, p] : priors) {
    if (!std::isfinite(p.mean) || !std::isfinite(p.sigma) || !(p.sigma > 0))
      throw Error("prior on " + n + ": mean " + FormatNumber(p.mean, 12) + ", sigma " +
                  FormatNumber(p.sigma, 12) + ": both must be finite and sigma > 0");
    // The prior's residual (x - mean) / sigma: the parameters are of order 1 in their units
    // (eps, kr, scale dimensionless, xi in degrees), so below 1e-15 x max(|mean|, 1) sigma is
    // round-off and its square can overflow the cost (as for the series' sigmas).
    if (p.sigma < 1e-15 * std::max(std::abs(p.mean), 1.0))
      throw Error("prior on " + n + ": sigma " + FormatNumber(p.sigma, 12) +
                  " is below 1e-15 x max(|mean|, 1) = " +
                  FormatNumber(1e-15 * std::max(std::abs(p.mean), 1.0), 3) +
                  ": a double cannot resolve it and the fit's cost would overflow; give the "
                  "prior's real width");
  }
  if (!(loss.scale > 0) || !std::isfinite(loss.scale))
    throw Error("loss scale = " + FormatNumber(loss.scale, 12) + " must be finite and > 0");
  if (!(confidence_threshold > 0)) throw Error("confidence_threshold must be > 0");
}

const config::Binding<FitOptions>& FitSpecBinding() {
  using config::Doc;
  static const auto b = [] {
    config::Binding<FitOptions> f("roughvib fit spec",
                                  "What `roughvib fit` fits: series, model (Eq. (8), (28) or "
                                  "(40)), free, fixed and prior parameters among eps, "
                                  "xi_deg, kr, scale, bounds, loss. Every key is also a CLI flag.");
    f.Ignore(config::PlainField("$schema", config::Type::kString,
                                "Optional schema reference; ignored."))
        .Add("comment", &FitOptions::comment, Doc("Free text; ignored.").OmitEmpty())
        .Add("name", &FitOptions::name,
             Doc("Label of the fit in reports (default: the spec's file name).").NoDefault())
        .Add("series", &FitOptions::series,
             Doc("Series files (data_schema/series.schema.json, CSV, or the peaks command's JSON), "
                 "relative to this "
                 "file; fitted jointly.")
                 .NoDefault());
    // How the series files are read: a setting of the reading, not part of the spec a fit
    // reports (so read, never written).
    config::Field format =
        config::PlainField("series_format", config::Type::kString,
                           "How to read the series files (auto: by extension and content).");
    format.enum_values = SeriesFormatNames().List();
    format.default_value = "auto";
    f.Custom(
        format,
        [](const nlohmann::json& v, FitOptions& o, const config::ReadContext& at) {
          o.series_format =
              SeriesFormatNames().Parse(v.get<std::string>(), at.source + ": series_format");
        },
        nullptr);
    f.Add("slider", &FitOptions::slider, SliderBinding(false),
          Doc("Slider values for series that do not state them."))
        .Add("model", &FitOptions::model, ModelKindNames(),
             Doc("eq8: pure bouncing; eq28: bouncing with rocking; eq40: Eq. (28)/2 as the paper "
                 "compares with "
                 "measurements."))
        .Custom(
            [] {
              config::Field f =
                  config::PlainField("free", config::Type::kArray, "Parameters to fit.");
              f.item_type = config::Type::kString;
              return f;
            }(),
            [](const nlohmann::json& v, FitOptions& o, const config::ReadContext& at) {
              for (const auto& n : v) {
                try {
                  o.free.push_back(CanonicalParameterName(n.get<std::string>()));
                } catch (const Error& e) {
                  throw ConfigError(at.source, at.Key("free"), e.what());
                }
              }
            },
            [](const FitOptions& o, nlohmann::json& j) { j["free"] = o.free; }, true);
    AddParameterMap<double>(
        f, "fixed", "Parameters held at a value.", &FitOptions::fixed,
        ParamObject("fixed values", "Fixed value", true, nullptr),
        [](const nlohmann::json& v, const config::ReadContext&) { return v.get<double>(); },
        [](const double& v) { return nlohmann::json(v); });
    auto prior_obj = std::make_shared<config::ObjectSpec>();
    prior_obj->title = "Gaussian prior";
    config::Field mean =
        config::PlainField("mean", config::Type::kNumber, "Prior mean (parameter's unit).");
    mean.required = true;
    config::Field sigma =
        config::PlainField("sigma", config::Type::kNumber, "Prior standard deviation.");
    sigma.required = true;
    sigma.minimum = 0;
    sigma.exclusive_minimum = true;
    prior_obj->fields = {mean, sigma};
    AddParameterMap<Prior>(
        f, "priors", "Gaussian priors; a parameter with a prior is free.", &FitOptions::priors,
        ParamObject("priors", "Prior", false, prior_obj, config::Type::kObject),
        [](const nlohmann::json& v, const config::ReadContext&) {
          return Prior{v["mean"].get<double>(), v["sigma"].get<double>()};
        },
        [](const Prior& p) {
          return nlohmann::json{{"mean", p.mean}, {"sigma", p.sigma}};
        });
    AddParameterMap<double>(
        f, "initial", "Starting values of free parameters (default: from the data).",
        &FitOptions::initial, ParamObject("initial values", "Starting value", true, nullptr),
        [](const nlohmann::json& v, const config::ReadContext&) { return v.get<double>(); },
        [](const double& v) { return nlohmann::json(v); });
    AddParameterMap<std::pair<double, double>>(
        f, "bounds", "[lower, upper] narrower than the physical range.", &FitOptions::bounds,
        ParamObject("bounds", "Bounds", false, nullptr, config::Type::kArray),
        [](const nlohmann::json& v, const config::ReadContext& at) {
          if (v.size() != 2) throw ConfigError(at.source, at.path, "expected [lower, upper]");
          return std::pair<double, double>{v[0].get<double>(), v[1].get<double>()};
        },
        [](const std::pair<double, double>& v) {
          return nlohmann::json{v.first, v.second};
        });
    config::Field loss = config::PlainField(
        "loss", config::Type::kString,
        "squared, huber:SCALE or cauchy:SCALE (SCALE in units of the normalised residual).");
    f.Custom(
        loss,
        [](const nlohmann::json& v, FitOptions& o, const config::ReadContext& at) {
          try {
            o.loss = ParseLoss(v.get<std::string>());
          } catch (const Error& e) {
            throw ConfigError(at.source, at.Key("loss"), e.what());
          }
        },
        [](const FitOptions& o, nlohmann::json& j) { j["loss"] = LossName(o.loss); });
    f.Add("sigma_mode", &FitOptions::sigma_mode, SigmaModeNames(),
          Doc("absolute: sigmas are standard uncertainties (default); scaled: covariance and "
              "profile threshold "
              "scaled by the reduced chi-square."))
        .Add("errors_in_variables", &FitOptions::errors_in_variables,
             Doc("Fit the true load and speed of points that give load_sigma_N / speed_sigma_m_s "
                 "(weighted "
                 "orthogonal distance regression)."))
        .Add("profile", &FitOptions::profile,
             Doc("Profile-likelihood 95% intervals (else covariance only)."));
    return f;
  }();
  return b;
}

FitOptions FitOptionsFromJson(const nlohmann::json& j, const std::string& source,
                              const std::string& base_dir) {
  FitOptions o = FitSpecBinding().Read(j, {source, ""});
  if (!j.contains("name")) o.name = std::filesystem::path(source).stem().string();
  for (auto& s : o.series) {  // relative to the spec's folder
    std::filesystem::path p = s;
    if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
    s = p.lexically_normal().string();
  }
  try {
    o.Validate();
  } catch (const ConfigError&) {
    throw;
  } catch (const Error& e) {
    throw Error(source + ": " + e.what());
  }
  return o;
}

nlohmann::json FitOptionsToJson(const FitOptions& o) { return FitSpecBinding().Write(o); }

const config::EnumNames<ModelKind>& ModelKindNames() {
  static const config::EnumNames<ModelKind> n{
      {ModelKind::kEq8, "eq8"}, {ModelKind::kEq28, "eq28"}, {ModelKind::kEq40, "eq40"}};
  return n;
}

const char* ModelName(ModelKind m) { return ModelKindNames().Name(m); }

ModelKind ParseModelName(std::string_view name) { return ModelKindNames().Parse(name, "model"); }

const char* ModelEquation(ModelKind m) {
  switch (m) {
    case ModelKind::kEq8:
      return "Eq. (8)";
    case ModelKind::kEq28:
      return "Eq. (28)";
    case ModelKind::kEq40:
      return "Eq. (40)";
  }
  return "?";
}

}  // namespace roughvib::fit
