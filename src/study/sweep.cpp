#include "study/sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>

#include "common/binding.h"
#include "common/errors.h"
#include "common/json_optional.h"
#include "common/parallel.h"
#include "sim/engine.h"
#include "sim/scene.h"
#include "study/run_summary.h"

namespace roughvib::study {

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

const config::Binding<SweepAxis>& AxisBinding() {
  config::Field key = config::PlainField("key", config::Type::kString,
                                         "Scene key path, e.g. load_N, speed_m_s, surface.seed.");
  key.min_length = 1;
  key.required = true;
  config::Field values = config::PlainField("values", config::Type::kArray);
  values.item_types = {config::Type::kNumber, config::Type::kString, config::Type::kBoolean};
  values.min_items = 1;
  values.required = true;
  static const auto b =
      config::Binding<SweepAxis>("", "")
          .Custom(
              key,
              [](const nlohmann::json& v, SweepAxis& a, const config::ReadContext&) { a.key = v; },
              [](const SweepAxis& a, nlohmann::json& j) { j["key"] = a.key; })
          .Custom(
              values,
              [](const nlohmann::json& v, SweepAxis& a, const config::ReadContext&) {
                a.values.assign(v.begin(), v.end());
              },
              [](const SweepAxis& a, nlohmann::json& j) { j["values"] = a.values; });
  return b;
}

const config::Binding<SweepSpec>& SweepBinding() {
  config::Field scene = config::PlainField(
      "scene", config::Type::kString,
      "Base scene file (data_schema/scene.schema.json), relative to the sweep file's folder.");
  scene.min_length = 1;
  scene.required = true;
  config::Field set = config::PlainField(
      "set", config::Type::kArray,
      "Overrides applied to every grid point before the axes', as `--set key.path=value`.");
  set.item_type = config::Type::kString;
  set.pattern = "^[^=]+=.*$";
  set.default_value = nlohmann::json::array();
  static const auto b =
      config::Binding<SweepSpec>("roughvib sweep file",
                                 "A grid of scenes for `roughvib sweep SWEEP.json -o SWEEP.h5`: a "
                                 "base scene plus axes of --set style key "
                                 "overrides; the grid is the Cartesian product of the axes (last "
                                 "axis fastest). Parsed strictly (unknown keys "
                                 "are errors naming the key path). Result layout: sweep.md.")
          .Ignore(config::PlainField("$schema", config::Type::kString))
          .Add("description", &SweepSpec::description,
               config::Doc("Free text, copied into the result's @sweep.").OmitEmpty())
          .Custom(
              scene,
              [](const nlohmann::json& v, SweepSpec& s, const config::ReadContext&) {
                s.scene_file = v;
              },
              [](const SweepSpec& s, nlohmann::json& j) { j["scene"] = s.scene_file; })
          .Custom(
              set,
              [](const nlohmann::json& v, SweepSpec& s, const config::ReadContext&) {
                s.set.assign(v.begin(), v.end());
              },
              [](const SweepSpec& s, nlohmann::json& j) { j["set"] = s.set; }, true)
          .Add("axes", &SweepSpec::axes, AxisBinding(),
               config::Doc("Sweep axes. Each value becomes `--set KEY=VALUE` (VALUE as JSON; "
                           "strings bare). Any scene key "
                           "works, including seeds of random scenes (realisations).")
                   .Required()
                   .MinItems(1));
  return b;
}

SweepSpec SweepFromJson(const nlohmann::json& j, const std::string& source) {
  SweepSpec s = SweepBinding().Read(j, {source, ""});
  s.file = source;
  s.source = j;
  std::filesystem::path scene = s.scene_file;
  if (scene.is_relative() && !source.empty())
    scene = std::filesystem::path(source).parent_path() / scene;
  s.scene_file = scene.lexically_normal().string();
  std::set<std::string> seen;
  for (std::size_t k = 0; k < s.axes.size(); ++k)
    if (!seen.insert(s.axes[k].key).second)
      throw ConfigError(source, "axes[" + std::to_string(k) + "].key",
                        "\"" + s.axes[k].key + "\" is swept twice");
  return s;
}

SweepSpec ReadSweep(const std::string& path) {
  return SweepFromJson(config::ReadJsonFile(path), path);
}

nlohmann::json SweepPoint::ToJson() const {
  return {{"index", index},
          {"overrides", overrides},
          {"regime", regime},
          {"impacts", impacts},
          {"max_penetration_m", max_penetration_m},
          {"impact_period_s", JsonOrNull(impact_period_s)},
          {"xdot_E_m_s", JsonOrNull(xdot_E_m_s)},
          {"peaks_xdot_Hz", peaks_xdot_Hz},
          {"peaks_phidot_Hz", peaks_phidot_Hz},
          {"wall_s", wall_s},
          {"rank", rank},
          {"summary", summary}};
}

SweepPoint SweepPoint::FromJson(const nlohmann::json& j) {
  SweepPoint p;
  p.index = j.at("index");
  p.overrides = j.at("overrides").get<std::vector<std::string>>();
  p.regime = j.at("regime");
  p.impacts = j.at("impacts");
  p.max_penetration_m = j.at("max_penetration_m");
  p.impact_period_s = OptionalNumber(j, "impact_period_s");
  p.xdot_E_m_s = OptionalNumber(j, "xdot_E_m_s");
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
    throw ConfigError(spec.file, "grid point " + std::to_string(i),
                      std::string(e.what()) + " (overrides:" + set + ")");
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

std::vector<SweepPoint> RunSweepPoints(const SweepSpec& spec,
                                       const std::vector<std::size_t>& indices,
                                       const SweepRunOptions& options) {
  const nlohmann::json base = config::ReadJsonFile(spec.scene_file);
  std::vector<SweepPoint> out(indices.size());
  const int threads =
      std::max(1, std::min<int>(ThreadCount(options.threads), static_cast<int>(indices.size())));
  const ProgressReporter progress(options.progress, "sweep");
  const std::string total = std::to_string(indices.size());
  // Each worker takes the next unclaimed point; results land at the point's slot, so the output
  // does not depend on the thread count or the scheduling.
  ParallelFor(
      indices.size(), threads,
      [&](std::size_t k) { out[k] = RunPoint(spec, base, indices[k], options.rank); },
      [&](std::size_t done) {
        progress.Update(static_cast<double>(done), static_cast<double>(indices.size()),
                        std::to_string(done) + "/" + total + " points on this rank");
      });
  return out;
}

}  // namespace roughvib::study
