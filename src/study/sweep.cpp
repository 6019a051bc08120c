#include "study/sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>

#include "io/atomic_file.h"
#include "io/hdf5_tree.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/parallel.h"
#include "study/run_summary.h"
#include "sim/engine.h"
#include "sim/scene.h"

namespace roughvib::study {

namespace {


std::string TypeName(const nlohmann::json& j) {
  return j.is_number() ? "a number" : j.is_string() ? "a string" : j.is_boolean() ? "a boolean"
       : j.is_array() ? "an array" : j.is_object() ? "an object" : "null";
}

}  // namespace

std::size_t SweepSpec::points() const {
  std::size_t n = 1;
  for (const auto& a : axes) n *= a.values.size();
  return axes.empty() ? 0 : n;
}

std::vector<std::size_t> SweepSpec::Index(std::size_t i) const {
  std::vector<std::size_t> idx(axes.size());
  for (std::size_t k = axes.size(); k-- > 0;) {
    idx[k] = i % axes[k].values.size();
    i /= axes[k].values.size();
  }
  return idx;
}

std::vector<std::string> SweepSpec::Overrides(std::size_t i) const {
  std::vector<std::string> o = set;
  const auto idx = Index(i);
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const auto& v = axes[k].values[idx[k]];
    o.push_back(axes[k].key + "=" + (v.is_string() ? v.get<std::string>() : v.dump()));
  }
  return o;
}

SweepSpec SweepFromJson(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw ConfigError(source, "(root)", "expected an object, found " + TypeName(j));
  static const std::set<std::string> kKeys = {"scene", "set", "axes", "description", "$schema"};
  for (const auto& [k, v] : j.items())
    if (!kKeys.count(k))
      throw ConfigError(source, k, "unknown key (expected scene, set, axes, description)");
  SweepSpec s;
  s.file = source;
  s.source = j;
  if (!j.contains("scene") || !j["scene"].is_string() || j["scene"].get<std::string>().empty())
    throw ConfigError(source, "scene", "required: the base scene file (path, relative to the sweep file)");
  std::filesystem::path scene = j["scene"].get<std::string>();
  if (scene.is_relative() && !source.empty()) scene = std::filesystem::path(source).parent_path() / scene;
  s.scene_file = scene.lexically_normal().string();
  if (j.contains("description")) {
    if (!j["description"].is_string()) throw ConfigError(source, "description", "expected a string, found " + TypeName(j["description"]));
    s.description = j["description"];
  }
  if (j.contains("set")) {
    if (!j["set"].is_array()) throw ConfigError(source, "set", "expected an array of \"key.path=value\" strings");
    for (std::size_t k = 0; k < j["set"].size(); ++k) {
      const auto& v = j["set"][k];
      const std::string where = "set[" + std::to_string(k) + "]";
      if (!v.is_string() || v.get<std::string>().find('=') == std::string::npos || v.get<std::string>()[0] == '=')
        throw ConfigError(source, where, "expected a \"key.path=value\" string, found " + v.dump());
      s.set.push_back(v);
    }
  }
  if (!j.contains("axes") || !j["axes"].is_array() || j["axes"].empty())
    throw ConfigError(source, "axes", "required: a non-empty array of {\"key\": ..., \"values\": [...]}");
  std::set<std::string> seen;
  for (std::size_t k = 0; k < j["axes"].size(); ++k) {
    const auto& a = j["axes"][k];
    const std::string where = "axes[" + std::to_string(k) + "]";
    if (!a.is_object()) throw ConfigError(source, where, "expected an object {\"key\", \"values\"}, found " + TypeName(a));
    for (const auto& [key, v] : a.items())
      if (key != "key" && key != "values") throw ConfigError(source, where + "." + key, "unknown key (expected key, values)");
    if (!a.contains("key") || !a["key"].is_string() || a["key"].get<std::string>().empty())
      throw ConfigError(source, where + ".key", "required: a scene key path such as \"load_N\"");
    SweepAxis axis;
    axis.key = a["key"];
    if (!seen.insert(axis.key).second) throw ConfigError(source, where + ".key", "\"" + axis.key + "\" is swept twice");
    if (!a.contains("values") || !a["values"].is_array() || a["values"].empty())
      throw ConfigError(source, where + ".values", "required: a non-empty array of values");
    for (std::size_t m = 0; m < a["values"].size(); ++m) {
      const auto& v = a["values"][m];
      if (!(v.is_number() || v.is_string() || v.is_boolean()))
        throw ConfigError(source, where + ".values[" + std::to_string(m) + "]",
                          "expected a number, string or boolean, found " + TypeName(v));
      if (v.is_number_float() && !std::isfinite(v.get<double>()))
        throw ConfigError(source, where + ".values[" + std::to_string(m) + "]", "not a finite number");
      axis.values.push_back(v);
    }
    s.axes.push_back(std::move(axis));
  }
  return s;
}

SweepSpec ReadSweep(const std::string& path) { return SweepFromJson(config::ReadJsonFile(path), path); }

nlohmann::json SweepPoint::ToJson() const {
  auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  return {{"index", index}, {"overrides", overrides}, {"regime", regime}, {"impacts", impacts},
          {"max_penetration_m", max_penetration_m}, {"impact_period_s", opt(impact_period_s)},
          {"xdot_E_m_s", opt(xdot_E_m_s)}, {"peaks_xdot_Hz", peaks_xdot_Hz}, {"peaks_phidot_Hz", peaks_phidot_Hz},
          {"wall_s", wall_s}, {"rank", rank}, {"summary", summary}};
}

SweepPoint SweepPoint::FromJson(const nlohmann::json& j) {
  auto opt = [](const nlohmann::json& v) { return v.is_null() ? std::optional<double>() : v.get<double>(); };
  SweepPoint p;
  p.index = j.at("index");
  p.overrides = j.at("overrides").get<std::vector<std::string>>();
  p.regime = j.at("regime");
  p.impacts = j.at("impacts");
  p.max_penetration_m = j.at("max_penetration_m");
  p.impact_period_s = opt(j.at("impact_period_s"));
  p.xdot_E_m_s = opt(j.at("xdot_E_m_s"));
  p.peaks_xdot_Hz = j.at("peaks_xdot_Hz").get<std::vector<double>>();
  p.peaks_phidot_Hz = j.at("peaks_phidot_Hz").get<std::vector<double>>();
  p.wall_s = j.at("wall_s");
  p.rank = j.at("rank");
  p.summary = j.at("summary");
  return p;
}

namespace {

sim::Scene PointScene(const SweepSpec& spec, const nlohmann::json& base, std::size_t i) {
  const auto o = spec.Overrides(i);
  try {
    return sim::SceneFromJson(base, spec.scene_file, o);
  } catch (const Error& e) {
    std::string set;
    for (const auto& s : o) set += " --set " + s;
    throw ConfigError(spec.file, "grid point " + std::to_string(i), std::string(e.what()) + " (overrides:" + set + ")");
  }
}

SweepPoint RunPoint(const SweepSpec& spec, const nlohmann::json& base, std::size_t i, int rank) {
  const auto t0 = std::chrono::steady_clock::now();
  const sim::Scene scene = PointScene(spec, base, i);
  sim::SimulateOptions so;
  so.progress = nullptr;
  // Series only when the scene asks for a velocity (for the spectral peaks); never the impact
  // log's memory beyond what Simulate keeps for the summary.
  so.keep_series = false;
  for (const auto& c : scene.output.channels)
    if (c == "xdot" || c == "phidot") so.keep_series = true;
  const sim::SimulationResult r = sim::Simulate(scene, so);
  // One FFTW thread per spectrum: the points themselves run in parallel, and the spectra of a
  // point do not depend on how many threads the sweep has.
  nlohmann::json j = RunSummaryJson(scene, r, 1);
  SweepPoint p;
  p.index = i;
  p.overrides = spec.Overrides(i);
  p.regime = j.at("regime");
  p.impacts = r.summary.impacts;
  p.max_penetration_m = r.summary.max_penetration_m;
  p.impact_period_s = r.summary.impact_period_s;
  p.xdot_E_m_s = r.summary.xdot_E_m_s;
  p.peaks_xdot_Hz = j.at("peaks_xdot_Hz").get<std::vector<double>>();
  p.peaks_phidot_Hz = j.at("peaks_phidot_Hz").get<std::vector<double>>();
  j.erase("wall_s");
  p.summary = std::move(j);
  p.rank = rank;
  p.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

}  // namespace

void CheckSweepScenes(const SweepSpec& spec) {
  const nlohmann::json base = config::ReadJsonFile(spec.scene_file);
  for (std::size_t i = 0; i < spec.points(); ++i) PointScene(spec, base, i);
}

std::vector<SweepPoint> RunSweepPoints(const SweepSpec& spec, const std::vector<std::size_t>& indices,
                                       const SweepRunOptions& options) {
  const nlohmann::json base = config::ReadJsonFile(spec.scene_file);
  std::vector<SweepPoint> out(indices.size());
  const int threads = std::max(1, std::min<int>(ThreadCount(options.threads), static_cast<int>(indices.size())));
  const ProgressReporter progress(options.progress, "sweep");
  const std::string total = std::to_string(indices.size());
  // Each worker takes the next unclaimed point; results land at the point's slot, so the output
  // does not depend on the thread count or the scheduling.
  ParallelFor(
      indices.size(), threads, [&](std::size_t k) { out[k] = RunPoint(spec, base, indices[k], options.rank); },
      [&](std::size_t done) {
        progress.Update(static_cast<double>(done), static_cast<double>(indices.size()),
                        std::to_string(done) + "/" + total + " points on this rank");
      });
  return out;
}

}  // namespace roughvib::study
