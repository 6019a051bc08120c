#include "campaign/manifest.h"

#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <unordered_map>

#include "common/binding.h"
#include "common/errors.h"
#include "common/format.h"
#include "common/text.h"
#include "io/atomic_file.h"
#include "io/format.h"
#include "io/metadata.h"
#include "signal/window.h"
#include "sim/scene.h"

namespace roughvib::campaign {
namespace {

namespace fs = std::filesystem;

using config::Binding;
using config::Doc;

const Binding<CampaignImport>& ImportBinding() {
  static const auto b =
      Binding<CampaignImport>("how recordings are read", "")
          .Add("rate_Hz", &CampaignImport::rate_Hz,
               Doc("Sample rate of files that store no time base (CSV without a time column or "
                   "rate line, "
                   "headerless tables, MAT/TDMS/MDF without one), as `--rate-Hz`; for MAT/TDMS/MDF "
                   "it overrides "
                   "the file's rate.")
                   .Unit("Hz")
                   .Above(0))
          .Add("decimal_comma", &CampaignImport::decimal_comma,
               Doc("Text files use ',' as the decimal mark."))
          .Add(
              "resample", &CampaignImport::resample,
              Doc("Interpolate an irregular time column or timestamp channel onto a uniform grid."))
          .Add("format", &CampaignImport::format,
               Doc("Force a reader (csv, lvm, uff58, tdms, mat, mdf, wav, hdf5)."))
          .Add("units", &CampaignImport::units,
               Doc("Unit of channels whose file states none, e.g. \"um\" or \"g\"."))
          .Add("channel", &CampaignImport::channel,
               Doc("Channel to analyse (default: \"displacement\", else the first vibration "
                   "channel by quantity)."))
          .Add("names", &CampaignImport::names,
               Doc("Column names of a headerless table, one per column (units in brackets: \"gap "
                   "[um]\"); "
                   "default col1..colN.")
                   .OmitEmpty());
  return b;
}

const Binding<CampaignRecording>& RecordingBinding() {
  static const auto b =
      Binding<CampaignRecording>("recording", "")
          .Add("file", &CampaignRecording::file,
               Doc("Recording file relative to the campaign folder, any format roughvib imports; "
                   "outside the folder only with `allow_outside`.")
                   .Required())
          .Add("load_N", &CampaignRecording::load_N,
               Doc("Slider load F; default: the recording's metadata.").Unit("N").Above(0))
          .Add("speed_m_s", &CampaignRecording::speed_m_s,
               Doc("Sliding speed v_s; default: the recording's metadata.").Unit("m/s").Above(0))
          .Add("spindle_rpm", &CampaignRecording::spindle_rpm,
               Doc("Spindle speed; default: the recording's metadata or rpm channel.")
                   .Unit("rpm")
                   .Above(0))
          .Add("channel", &CampaignRecording::channel,
               Doc("Channel to analyse (default: the campaign's import.channel, else "
                   "\"displacement\", else the "
                   "first vibration channel by quantity).")
                   .OmitEmpty())
          .Add("import", &CampaignRecording::import, ImportBinding(),
               Doc("How this recording is read, over the campaign's `import`."));
  return b;
}

const Binding<CampaignAnalysis>& AnalysisBinding() {
  static const auto b =
      Binding<CampaignAnalysis>("analysis settings", "")
          .Add("band_lo_Hz", &CampaignAnalysis::band_lo_Hz,
               Doc("Lower edge of the roughness-peak search band.").Unit("Hz").Min(0))
          .Add("band_hi_Hz", &CampaignAnalysis::band_hi_Hz,
               Doc("Upper edge of the roughness-peak search band.").Unit("Hz").Above(0))
          .Add("window", &CampaignAnalysis::window, signal::WindowTypeNames(),
               Doc("Spectral window."))
          .Add("min_snr_dB", &CampaignAnalysis::min_snr_dB,
               Doc("Smallest peak-to-noise power ratio of a peak bin.").Unit("dB").Min(0))
          .Add("threads", &CampaignAnalysis::threads,
               Doc("Recordings analysed at once; default: all cores.").Min(1))
          .Add("runup_segment_s", &CampaignAnalysis::runup_segment_s,
               Doc("Spectrogram frame length for run-up records.").Unit("s").Above(0));
  return b;
}

const Binding<CampaignRoughEnsemble>& RoughBinding() {
  static const auto b =
      Binding<CampaignRoughEnsemble>("rough-surface ensembles", "")
          .Add("scene", &CampaignRoughEnsemble::scene_file,
               Doc("Rough scene file (contacts.kind \"profile\", data_schema/scene.schema.json), "
                   "relative to the "
                   "campaign folder: its profiles, seed, numerics and wear are used; slider, "
                   "operating point, eps, xi, "
                   "friction, duration and output rate come from the campaign.")
                   .Required())
          .Add("realisations", &CampaignRoughEnsemble::realisations,
               Doc("Independent surface realisations per operating point.").Min(1).Max(1000))
          .Add("wear_cycles", &CampaignRoughEnsemble::wear_cycles,
               Doc("Run-in wear cycles (Eq. (39)) after the initial run; > 0 adds the worn shape's "
                   "peak.")
                   .Min(0)
                   .Max(1000))
          .Add("duration_s", &CampaignRoughEnsemble::duration_s,
               Doc("Simulated time per run; default simulate.duration_s.")
                   .Unit("s")
                   .Above(0)
                   .Max(60))
          // 60 Hz: a quarter of the hump's width at rig scale (FWHM ~260 Hz with rough-sp400.json);
          // narrower smoothing lets the maximum jump between ripples (at 10 Hz the spread of
          // independent 8-realisation ensembles was 34 Hz against a bootstrap sigma of 21 Hz; at 60
          // Hz 17 Hz against 16 Hz, 10 seeds each).
          .Add("smooth_Hz", &CampaignRoughEnsemble::smooth_Hz,
               Doc("Moving-average width over the mean |Xdot| spectrum before its maximum is read; "
                   "a fraction of the "
                   "hump's width.")
                   .Unit("Hz")
                   .Min(0));
  return b;
}

const Binding<CampaignSimulation>& SimulationBinding() {
  static const auto b =
      Binding<CampaignSimulation>("simulator prediction", "")
          .Add("enabled", &CampaignSimulation::enabled,
               Doc("Run the two-contact sawtooth simulator at the fitted parameters."))
          .Add("phases", &CampaignSimulation::phases,
               Doc("Sawtooth phases averaged per operating point.").Min(1).Max(64))
          .Add("duration_s", &CampaignSimulation::duration_s,
               Doc("Simulated time per run.").Unit("s").Above(0).Max(60))
          .Add("tooth_height_m", &CampaignSimulation::tooth_height_m,
               Doc("Sawtooth height H (period H / tan xi).").Unit("m").Above(0))
          .Add("sample_rate_Hz", &CampaignSimulation::sample_rate_Hz,
               Doc("Output rate of the simulated runs.").Unit("Hz").Above(0))
          .Add("friction", &CampaignSimulation::friction,
               Doc("Coulomb friction coefficient at the contacts.").Min(0))
          .Add("restitution_tangential", &CampaignSimulation::restitution_tangential,
               Doc("Tangential restitution eps_T.").Min(0).Max(1))
          .Add("corrected_iterations", &CampaignSimulation::corrected_iterations,
               Doc("Rounds of the simulator-corrected fit (closed form refitted to the frequencies "
                   "divided by the "
                   "simulator's departure from it); 0 = none.")
                   .Min(0)
                   .Max(10))
          .Add("rough", &CampaignSimulation::rough, RoughBinding(),
               Doc("Also predict with rough-surface ensembles (Sec. 4.4) at every operating point: "
                   "the maximum of the "
                   "realisation-mean |Xdot| spectrum in the analysis band."));
  return b;
}

// The generator's truth of a synthetic campaign: kept as written (the report shows it).
std::shared_ptr<const config::ObjectSpec> TruthSpec() {
  auto truth = std::make_shared<config::ObjectSpec>();
  truth->title = "generator truth";
  auto num = [](const char* key, const char* unit, const char* desc) {
    config::Field f = config::PlainField(key, config::Type::kNumber, desc);
    f.unit = unit;
    return f;
  };
  config::Field eps = num("eps", "", "True restitution."),
                xi = num("xi_deg", "deg", "True sawtooth angle."),
                kappa = num("kappa", "", "True kappa = tan(xi) / K_eps.");
  eps.minimum = 0.0, eps.maximum = 1.0;
  xi.minimum = 0.0, xi.exclusive_minimum = true, xi.maximum = 45.0;
  kappa.minimum = 0.0, kappa.exclusive_minimum = true;
  truth->fields = {eps, xi, kappa,
                   config::PlainField("seed", config::Type::kInteger, "Seed of the generator.")};
  return truth;
}

// A file named in the manifest: relative names are relative to the campaign folder.
std::string InCampaign(const std::string& dir, const std::string& file) {
  fs::path p = file;
  if (p.is_relative()) p = fs::path(dir) / p;
  return p.lexically_normal().string();
}

// "allow_outside": documented with its default, written only when true (a manifest that does not
// need it never states it).
config::Field AllowOutsideField() {
  config::Field f = config::PlainField(
      "allow_outside", config::Type::kBoolean,
      "Read recordings that lie outside the campaign folder (a path with \"..\" or an absolute "
      "path leading elsewhere, or a symbolic link in the folder leading out); default: such a "
      "recording is an error (data_schema/campaign.md). `roughvib analyze --allow-outside` does "
      "the same for one run.");
  f.default_value = false;
  return f;
}

// Throws ConfigError naming the manifest, the key, the name as written and where it was looked for.
void RequireFile(const std::string& manifest, const std::string& key, const std::string& file,
                 const std::string& path) {
  if (const auto why = io::NotARegularFile(path))  // a FIFO, a device, a NUL in the name
    throw ConfigError(manifest, key,
                      "\"" + PrintableText(file) + "\" (" + PrintableText(path) + ") " + *why);
  if (!fs::is_regular_file(path))
    throw ConfigError(manifest, key, "\"" + file + "\": no such file (looked for " + path + ")");
}

}  // namespace

const config::Binding<Campaign>& CampaignBinding() {
  static const auto b = [] {
    Binding<Campaign> c("roughvib campaign manifest",
                        "campaign.json: the recordings of a rig campaign with their operating "
                        "points, the slider, the "
                        "surface, analysis settings, the fit and the simulator prediction "
                        "(`roughvib analyze`). Values "
                        "a recording's metadata gives fill what this file omits; a value both give "
                        "that differs is an "
                        "error.");
    c.Ignore(config::PlainField("$schema", config::Type::kString,
                                "Optional schema reference; ignored."))
        .Add("comment", &Campaign::comment,
             Doc("Free text, e.g. how the campaign was made.").OmitEmpty())
        .Add("name", &Campaign::name,
             Doc("Label of the campaign in reports (default: folder name).").NoDefault())
        .Add("surface", &Campaign::surface,
             Doc("Counter surface, e.g. \"SP400\"; must match recordings that state one.")
                 .OmitEmpty())
        .Add("slider", &Campaign::slider, fit::SliderBinding(true),
             Doc("The slider the campaign ran.").Required())
        .Add("recordings", &Campaign::recordings, RecordingBinding(),
             Doc("The recordings, one per operating point (or run-up).").Required())
        .Custom(
            AllowOutsideField(),
            [](const nlohmann::json& v, Campaign& out, const config::ReadContext&) {
              out.allow_outside = v.get<bool>();
            },
            [](const Campaign& in, nlohmann::json& j) {
              if (in.allow_outside) j["allow_outside"] = true;  // the default left out
            })
        .Add("import", &Campaign::import, ImportBinding(),
             Doc("How the recordings are read (as `roughvib import`'s flags); a recording's "
                 "`import` overrides it."))
        .Add("analysis", &Campaign::analysis, AnalysisBinding(),
             Doc("Spectral analysis settings."));
    // The fit spec fields are read by fit::FitOptionsFromJson with the campaign's own rules
    // (CampaignFromJson): here they are only described and checked.
    c.CustomObject(config::PlainField("fit", config::Type::kObject,
                                      "Fit-spec fields (data_schema/fitspec.schema.json) without "
                                      "`series`: the campaign makes the "
                                      "frequency-vs-load and -vs-speed series. Default: Eq. (40), "
                                      "eps fixed at 0.1, xi_deg free "
                                      "(the paper's Section 6 choice)."),
                   std::make_shared<const config::ObjectSpec>(fit::FitSpecBinding().Spec()),
                   nullptr, [](const Campaign& in, nlohmann::json& j) {
                     j["fit"] = fit::FitOptionsToJson(in.fit);
                     j["fit"].erase("series");  // the campaign makes them
                   });
    c.Add("fit_spec", &Campaign::fit_spec,
          Doc("Instead of `fit`: a fit spec file (e.g. ../../fits/paper-sec6-xi.json), relative to "
              "the campaign "
              "folder; its `series` are ignored.")
              .OmitEmpty())
        .Add("simulate", &Campaign::simulate, SimulationBinding(),
             Doc("Simulator prediction (two-contact sawtooth, Sec. 4.3)."));
    c.CustomObject(
        config::PlainField("truth", config::Type::kObject,
                           "Synthetic campaigns only (`roughvib synth`): the true parameters, "
                           "shown beside the fitted "
                           "ones."),
        TruthSpec(),
        [](const nlohmann::json& v, Campaign& out, const config::ReadContext&) { out.truth = v; },
        [](const Campaign& in, nlohmann::json& j) {
          if (!in.truth.is_null()) j["truth"] = in.truth;
        });
    return c;
  }();
  return b;
}

namespace {

// `path` within `folder` (both absolute or both relative to the same place, and normalised)?
bool Within(const fs::path& path, const fs::path& folder) {
  const fs::path rel = path.lexically_relative(folder);
  return !rel.empty() && *rel.begin() != "..";
}

// A folder as a lexical prefix: absolute, normalised, without a trailing separator.
fs::path Folder(fs::path p) {
  p = p.lexically_normal();
  return p.has_filename() || p == p.root_path() ? p : p.parent_path();
}

// Why recording `cr` lies outside the campaign folder `dir` ("" = it does not). Two tests: its
// path lexically normalised against the folder ("../x", "/abs/x"), then the path with every
// symbolic link resolved (fs::weakly_canonical, of the folder too) so that a link inside the
// folder leading elsewhere counts as outside. A path whose links cannot be resolved (no
// permission) is judged by the first test alone; the file's own check follows.
std::string OutsideWhy(const std::string& dir, const CampaignRecording& cr) {
  const fs::path folder = Folder(fs::absolute(dir)), at = fs::absolute(cr.path).lexically_normal();
  if (!Within(at, folder))
    return "resolves to " + at.string() + ", outside the campaign folder " + folder.string();
  std::error_code e1, e2;
  const fs::path real_folder = Folder(fs::weakly_canonical(folder, e1));
  const fs::path real = fs::weakly_canonical(at, e2);
  if (e1 || e2 || Within(real, real_folder)) return "";
  return "leads through a symbolic link to " + real.string() + ", outside the campaign folder " +
         folder.string() + (real_folder == folder ? "" : " (" + real_folder.string() + ")");
}

// The manifest's files: each recording's path (resolved against the campaign folder, inside it
// unless the manifest or `options` allow outside, present, listed once) and location for messages.
void ResolveRecordings(Campaign& c, const CampaignReadOptions& options) {
  if (c.recordings.empty())
    throw ConfigError(c.manifest, "recordings", "empty: a campaign needs at least one recording");
  std::unordered_map<std::string, std::size_t> first;  // path -> the recording that has it
  for (std::size_t i = 0; i < c.recordings.size(); ++i) {
    auto& cr = c.recordings[i];
    const std::string key = "recordings[" + std::to_string(i) + "].file";
    cr.location = c.manifest + ": recordings[" + std::to_string(i) + "]";
    cr.path = InCampaign(c.dir, cr.file);
    if (const auto [it, fresh] = first.emplace(cr.path, i); !fresh)
      throw ConfigError(c.manifest, key,
                        "\"" + cr.file + "\" is listed twice (also at " +
                            c.recordings[it->second].location + ")");
    if (!c.allow_outside && !options.allow_outside)
      if (const std::string why = OutsideWhy(c.dir, cr); !why.empty())
        throw ConfigError(c.manifest, key,
                          "\"" + cr.file + "\" " + why +
                              ": a recording outside it is read only when asked; move it into "
                              "the folder, or add \"allow_outside\": true at the top level of " +
                              fs::path(c.manifest).filename().string() +
                              ", or run `roughvib analyze --allow-outside`");
    RequireFile(c.manifest, key, cr.file, cr.path);
  }
}

// The fit: the manifest's `fit` or `fit_spec` (default: Eq. (40), eps fixed at 0.1, xi free),
// with the campaign's slider, which a spec's slider may only agree with.
void ReadFit(const nlohmann::json& j, Campaign& c) {
  const std::string& manifest = c.manifest;
  if (j.contains("fit") && j.contains("fit_spec"))
    throw ConfigError(manifest, "fit_spec", "give either `fit` or `fit_spec`, not both");
  nlohmann::json fj = nlohmann::json::object();
  std::string fit_source = manifest + ": fit";
  if (!c.fit_spec.empty()) {
    const std::string name = c.fit_spec;
    c.fit_spec = InCampaign(c.dir, name);
    RequireFile(manifest, "fit_spec", name, c.fit_spec);
    fj = config::ReadJsonFile(c.fit_spec);
    fit_source = c.fit_spec;
    if (fj.is_object()) fj.erase("series");
  } else if (j.contains("fit")) {
    fj = j["fit"];
    if (fj.contains("series"))
      throw ConfigError(manifest, "fit.series",
                        "not allowed in a campaign: the series are made from the recordings");
  } else {
    fj = DefaultFitJson();
  }
  if (!fj.contains("name")) fj["name"] = c.name;
  c.fit = fit::FitOptionsFromJson(fj, fit_source, c.dir);
  auto agree = [&](const char* key, std::optional<double> spec, std::optional<double> campaign) {
    if (spec && campaign && std::abs(*spec - *campaign) > 1e-12 * std::abs(*campaign))
      throw ConfigError(fit_source, std::string("slider.") + key,
                        "value " + FormatNumber(*spec, 10) + " contradicts the campaign's slider." +
                            key + " = " + FormatNumber(*campaign, 10));
  };
  agree("mass_kg", c.fit.slider.mass_kg, c.slider.mass_kg);
  agree("width_m", c.fit.slider.width_m, c.slider.width_m);
  agree("kl", c.fit.slider.kl, c.slider.kl);
  agree("kr", c.fit.slider.kr, c.slider.kr);
  c.fit.slider = c.slider;
}

// simulate.rough's scene: resolved, present, read once (so that a bad scene is reported before
// any recording is analysed; the analysis parses this JSON again and sets each point's values
// on it, sim::WithValues) and rough.
void ReadRoughScene(Campaign& c) {
  auto& re = *c.simulate.rough;
  re.scene = InCampaign(c.dir, re.scene_file);
  RequireFile(c.manifest, "simulate.rough.scene", re.scene_file, re.scene);
  re.scene_json = config::ReadJsonFile(re.scene);
  const sim::Scene scene = sim::SceneFromJson(re.scene_json, re.scene);
  if (!scene.rough())
    throw ConfigError(
        c.manifest, "simulate.rough.scene",
        "\"" + re.scene_file + "\" is not a rough scene (contacts.kind must be \"profile\")");
}

}  // namespace

CampaignImport MergeImport(const CampaignImport& base, const CampaignImport& over) {
  CampaignImport m = base;
  if (over.rate_Hz) m.rate_Hz = over.rate_Hz;
  if (over.decimal_comma) m.decimal_comma = over.decimal_comma;
  if (over.resample) m.resample = over.resample;
  if (over.format) m.format = over.format;
  if (over.units) m.units = over.units;
  if (over.channel) m.channel = over.channel;
  if (!over.names.empty()) m.names = over.names;
  return m;
}

nlohmann::json ImportJson(const CampaignImport& im) { return ImportBinding().Write(im); }

CampaignImport EffectiveImport(const Campaign& c, const CampaignRecording& cr,
                               const CampaignImport& flags) {
  CampaignImport own = cr.import.value_or(CampaignImport{});
  if (!cr.channel.empty()) own.channel = cr.channel;
  return MergeImport(MergeImport(c.import.value_or(CampaignImport{}), own), flags);
}

Campaign CampaignFromJson(const nlohmann::json& j, const std::string& manifest,
                          const CampaignReadOptions& options) {
  Campaign c = CampaignBinding().Read(j, {manifest, ""});
  c.manifest = manifest;
  c.dir = fs::path(manifest).parent_path().string();
  if (c.dir.empty()) c.dir = ".";
  c.json = j;
  if (!j.contains("name"))
    c.name = fs::path(fs::absolute(c.dir)).lexically_normal().filename().string();
  if (c.name.empty()) c.name = "campaign";
  // The name goes into every output, several times (summary.json, results.h5, the fits' names):
  // bounded, so that the outputs stay the size of the data, not of repeats of a huge name.
  if (c.name.size() > kMaxStoredNameBytes) {
    const std::size_t bytes = c.name.size();
    c.name = std::string(CutUtf8(c.name, kMaxStoredNameBytes - 3)) + "\u2026";
    c.warnings.push_back(manifest + ": name: " + std::to_string(bytes) +
                         " bytes long, cut to its first " + std::to_string(c.name.size() - 3) +
                         " and an ellipsis (the outputs keep at most " +
                         std::to_string(kMaxStoredNameBytes) + " bytes of a name); shorten it");
  }
  ResolveRecordings(c, options);
  if (!(c.analysis.band_lo_Hz < c.analysis.band_hi_Hz))
    throw ConfigError(manifest, "analysis.band_hi_Hz",
                      "value " + FormatNumber(c.analysis.band_hi_Hz, 10) +
                          " must be above band_lo_Hz = " + FormatNumber(c.analysis.band_lo_Hz, 10));
  ReadFit(j, c);
  if (c.simulate.rough) ReadRoughScene(c);
  // Only a simulation that runs samples anything (`"enabled": false` runs none).
  if (j.contains("simulate") && c.simulate.enabled &&
      !(c.simulate.sample_rate_Hz > 2 * c.analysis.band_hi_Hz))
    throw ConfigError(manifest, "simulate.sample_rate_Hz",
                      "value " + FormatNumber(c.simulate.sample_rate_Hz, 10) +
                          " must be above 2 x analysis.band_hi_Hz = " +
                          FormatNumber(2 * c.analysis.band_hi_Hz, 10) + " Hz");
  return c;
}

Campaign ReadCampaign(const std::string& path, const CampaignReadOptions& options) {
  std::string manifest = path;
  if (fs::is_directory(path)) {
    manifest = (fs::path(path) / "campaign.json").string();
    if (!fs::is_regular_file(manifest))
      throw Error(path + ": not a campaign: no campaign.json in this folder");
  } else if (!fs::exists(path)) {
    throw Error(path + ": no such campaign folder or manifest");
  }
  return CampaignFromJson(config::ReadJsonFile(manifest), manifest, options);
}

nlohmann::json DefaultFitJson() {
  return {{"model", "eq40"}, {"free", {"xi_deg"}}, {"fixed", {{"eps", 0.1}}}};
}

nlohmann::json ManifestJson(const Campaign& c, const ManifestLayout& layout) {
  nlohmann::json j = CampaignBinding().Write(c);
  std::map<std::string, std::set<std::string>> keep;  // object -> its stated keys
  for (const auto& path : layout.stated) {
    const auto dot = path.find('.');
    const std::string object = path.substr(0, dot), key = path.substr(dot + 1);
    if (dot == std::string::npos || !j.contains(object) || !j[object].contains(key))
      throw Error("manifest layout: \"" + path + "\" is not a key the campaign writes");
    keep[object].insert(key);
  }
  for (const auto& [object, keys] : keep) {
    nlohmann::json& o = j[object];
    for (auto it = o.begin(); it != o.end();)
      it = keys.count(it.key()) ? std::next(it) : o.erase(it);
  }
  for (const auto& key : layout.defaulted) {
    if (!j.contains(key))
      throw Error("manifest layout: \"" + key + "\" is not a key the campaign writes");
    j.erase(key);
  }
  if (!layout.schema.empty()) j["$schema"] = layout.schema;
  return j;
}

void WriteManifest(const std::string& path, const Campaign& c, const ManifestLayout& layout) {
  const nlohmann::json j = ManifestJson(c, layout);
  const Campaign back = CampaignFromJson(j, path);
  // A key left out must read back as what `c` holds (the reader's default is that value).
  const nlohmann::json wrote = CampaignBinding().Write(c), read = CampaignBinding().Write(back);
  for (const auto& key : layout.defaulted)
    if (read.value(key, nlohmann::json()) != wrote.value(key, nlohmann::json()))
      throw Error(path + ": \"" + key + "\" left out, but its default " +
                  config::ShortDump(read.value(key, nlohmann::json())) + " is not the campaign's " +
                  config::ShortDump(wrote.value(key, nlohmann::json())));
  io::WriteFileAtomic(path, j.dump(2) + "\n");
}

ResolvedPoint ResolveOperatingPoint(const Campaign& c, const CampaignRecording& r,
                                    const io::Record& rec) {
  ResolvedPoint p;
  auto pick = [&](const char* key, const char* unit, std::optional<double> manifest,
                  std::optional<double> file, bool required) -> std::optional<double> {
    if (manifest && file) {
      if (std::abs(*manifest - *file) > 1e-9 * std::max(std::abs(*manifest), std::abs(*file)))
        throw Error(r.location + " (" + r.file + "): " + key + " = " + FormatNumber(*manifest, 10) +
                    " " + unit + " in the manifest contradicts " + key + " = " +
                    FormatNumber(*file, 10) + " " + unit +
                    " in the recording's metadata; remove one or make them agree");
      return manifest;
    }
    if (manifest) return manifest;
    if (file) {
      p.filled.push_back(std::string(key) + " = " + FormatNumber(*file, 10) + " " + unit +
                         " from the file");
      return file;
    }
    if (required)
      throw Error(r.location + " (" + r.file + "): " + key + " [" + unit +
                  "] is given neither in the manifest nor in the recording's metadata" +
                  io::MetadataNotUsedNote(rec, key) + "; add \"" + key + "\" to this recording" +
                  (io::MetadataNotUsedOf(rec, key).empty() ? "" : " or correct it in the file"));
    return std::nullopt;
  };
  p.load_N = *pick("load_N", "N", r.load_N, rec.operating_point.load_N, true);
  p.speed_m_s = *pick("speed_m_s", "m/s", r.speed_m_s, rec.operating_point.speed_m_s, true);
  p.spindle_rpm = pick("spindle_rpm", "rpm", r.spindle_rpm, rec.operating_point.spindle_rpm, false);
  // Slider and surface: the campaign's, checked against what the recording says.
  auto check = [&](const char* key, const char* unit, std::optional<double> campaign,
                   std::optional<double> file) {
    if (campaign && file && std::abs(*campaign - *file) > 1e-9 * std::abs(*campaign))
      throw Error(r.location + " (" + r.file + "): slider." + key + " = " +
                  FormatNumber(*campaign, 10) + " " + unit + " in the manifest contradicts " +
                  FormatNumber(*file, 10) + " " + unit + " in the recording's metadata");
  };
  check("mass_kg", "kg", c.slider.mass_kg, rec.slider.mass_kg);
  check("width_m", "m", c.slider.width_m, rec.slider.width_m);
  if (!c.surface.empty() && !rec.surface.empty() && c.surface != rec.surface)
    throw Error(r.location + " (" + r.file + "): surface \"" + c.surface +
                "\" in the manifest contradicts \"" + rec.surface +
                "\" in the recording's metadata");
  return p;
}

}  // namespace roughvib::campaign
