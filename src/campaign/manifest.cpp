#include "campaign/manifest.h"

#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>

#include "common/config.h"
#include "common/errors.h"
#include "sim/scene.h"

namespace roughvib::campaign {
namespace {

namespace fs = std::filesystem;

config::Field F(const char* key, config::Type type, const char* desc, bool required = false) {
  config::Field f;
  f.key = key;
  f.type = type;
  f.description = desc;
  f.required = required;
  return f;
}

config::Field Num(const char* key, const char* unit, const char* desc, std::optional<double> min,
                  bool min_exclusive, std::optional<double> max = {}, bool required = false) {
  config::Field f = F(key, config::Type::kNumber, desc, required);
  f.unit = unit;
  f.minimum = min;
  f.exclusive_minimum = min_exclusive;
  f.maximum = max;
  return f;
}

std::string Fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// A file named in the manifest: relative names are relative to the campaign folder.
std::string InCampaign(const std::string& dir, const std::string& file) {
  fs::path p = file;
  if (p.is_relative()) p = fs::path(dir) / p;
  return p.lexically_normal().string();
}

// Throws ConfigError naming the manifest, the key, the name as written and where it was looked for.
void RequireFile(const std::string& manifest, const std::string& key, const std::string& file, const std::string& path) {
  if (!fs::is_regular_file(path))
    throw ConfigError(manifest, key, "\"" + file + "\": no such file (looked for " + path + ")");
}

std::optional<double> OptNum(const nlohmann::json& j, const char* key) {
  if (!j.contains(key)) return std::nullopt;
  return j[key].get<double>();
}

}  // namespace

const config::ObjectSpec& CampaignSpec() {
  static const config::ObjectSpec spec = [] {
    using config::Type;
    config::ObjectSpec s;
    s.title = "roughvib campaign manifest";
    s.description =
        "campaign.json: the recordings of a rig campaign with their operating points, the slider, "
        "the surface, analysis settings, the fit and the simulator prediction (`roughvib analyze`). "
        "Values a recording's metadata gives fill what this file omits; a value both give that "
        "differs is an error.";
    s.fields.push_back(F("$schema", Type::kString, "Optional schema reference; ignored."));
    s.fields.push_back(F("comment", Type::kString, "Free text, e.g. how the campaign was made."));
    s.fields.push_back(F("name", Type::kString, "Label of the campaign in reports (default: folder name)."));
    s.fields.push_back(F("surface", Type::kString, "Counter surface, e.g. \"SP400\"; must match recordings that state one."));

    auto slider = std::make_shared<config::ObjectSpec>();
    slider->title = "slider";
    slider->fields = {
        Num("mass_kg", "kg", "Slider mass m (Eq. 40).", 0.0, true, {}, true),
        Num("width_m", "m", "Slider width w (does not enter the frequencies).", 0.0, true),
        Num("kl", "", "k_l = l / w, height over width (Eq. 23).", 0.0, false, {}, true),
        Num("kr", "", "k_r = r / w, contact offset over width (Eq. 23).", 0.0, false, 0.5, true)};
    config::Field sl = F("slider", Type::kObject, "The slider the campaign ran.", true);
    sl.object = slider;
    s.fields.push_back(sl);

    auto rec = std::make_shared<config::ObjectSpec>();
    rec->title = "recording";
    rec->fields = {
        F("file", Type::kString, "Recording file relative to the campaign folder, any format roughvib imports.", true),
        Num("load_N", "N", "Slider load F; default: the recording's metadata.", 0.0, true),
        Num("speed_m_s", "m/s", "Sliding speed v_s; default: the recording's metadata.", 0.0, true),
        Num("spindle_rpm", "rpm", "Spindle speed; default: the recording's metadata or rpm channel.", 0.0, true),
        F("channel", Type::kString, "Displacement channel (default: \"displacement\", or the only non-tachometer channel).")};
    config::Field recs = F("recordings", Type::kArray, "The recordings, one per operating point (or run-up).", true);
    recs.object = rec;
    s.fields.push_back(recs);

    auto an = std::make_shared<config::ObjectSpec>();
    an->title = "analysis settings";
    config::Field lo = Num("band_lo_Hz", "Hz", "Lower edge of the roughness-peak search band.", 0.0, false);
    lo.default_value = 20.0;
    config::Field hi = Num("band_hi_Hz", "Hz", "Upper edge of the roughness-peak search band.", 0.0, true);
    hi.default_value = 2000.0;
    config::Field win = F("window", Type::kString, "Spectral window.");
    win.enum_values = {"rectangular", "hann", "hamming", "blackmanharris", "flattop"};
    win.default_value = "hann";
    config::Field snr = Num("min_snr_dB", "dB", "Smallest peak-to-noise power ratio of a peak bin.", 0.0, false);
    snr.default_value = 12.0;
    config::Field th = F("threads", Type::kInteger, "Recordings analysed at once; default: all cores.");
    th.minimum = 1;
    config::Field seg = Num("runup_segment_s", "s", "Spectrogram frame length for run-up records.", 0.0, true);
    seg.default_value = 0.16;
    an->fields = {lo, hi, win, snr, th, seg};
    config::Field anf = F("analysis", Type::kObject, "Spectral analysis settings.");
    anf.object = an;
    s.fields.push_back(anf);

    config::Field fit = F("fit", Type::kObject,
                          "Fit-spec fields (data_schema/fitspec.schema.json) without `series`: the "
                          "campaign makes the frequency-vs-load and -vs-speed series. Default: "
                          "Eq. (40), eps fixed at 0.1, xi_deg free (the paper's Section 6 choice).");
    fit.object = std::shared_ptr<const config::ObjectSpec>(&fit::FitSpecSpec(), [](const config::ObjectSpec*) {});
    s.fields.push_back(fit);
    s.fields.push_back(F("fit_spec", Type::kString,
                         "Instead of `fit`: a fit spec file (e.g. ../../fits/paper-sec6-xi.json), relative "
                         "to the campaign folder; its `series` are ignored."));

    auto sim = std::make_shared<config::ObjectSpec>();
    sim->title = "simulator prediction";
    config::Field en = F("enabled", Type::kBoolean, "Run the two-contact sawtooth simulator at the fitted parameters.");
    en.default_value = true;
    config::Field ph = F("phases", Type::kInteger, "Sawtooth phases averaged per operating point.");
    ph.minimum = 1;
    ph.maximum = 64;
    ph.default_value = 4;
    config::Field du = Num("duration_s", "s", "Simulated time per run.", 0.0, true, 60.0);
    du.default_value = 1.0;
    config::Field th2 = Num("tooth_height_m", "m", "Sawtooth height H (period H / tan xi).", 0.0, true);
    th2.default_value = 20e-6;
    config::Field sr = Num("sample_rate_Hz", "Hz", "Output rate of the simulated runs.", 0.0, true);
    sr.default_value = 5000.0;
    config::Field mu = Num("friction", "", "Coulomb friction coefficient at the contacts.", 0.0, false);
    mu.default_value = 0.0;
    config::Field et = Num("restitution_tangential", "", "Tangential restitution eps_T.", 0.0, false, 1.0);
    et.default_value = 0.0;
    config::Field ci = F("corrected_iterations", Type::kInteger,
                         "Rounds of the simulator-corrected fit (closed form refitted to the frequencies divided by "
                         "the simulator's departure from it); 0 = none.");
    ci.minimum = 0;
    ci.maximum = 10;
    ci.default_value = 3;
    auto rough = std::make_shared<config::ObjectSpec>();
    rough->title = "rough-surface ensembles";
    config::Field rs = F("scene", Type::kString,
                         "Rough scene file (contacts.kind \"profile\", data_schema/scene.schema.json), relative to the "
                         "campaign folder: its profiles, seed, numerics and wear are used; slider, operating point, "
                         "eps, xi, friction, duration and output rate come from the campaign.");
    rs.required = true;
    config::Field rn = F("realisations", Type::kInteger, "Independent surface realisations per operating point.");
    rn.minimum = 1;
    rn.maximum = 1000;
    rn.default_value = 8;
    config::Field rw = F("wear_cycles", Type::kInteger,
                         "Run-in wear cycles (Eq. 39) after the initial run; > 0 adds the worn shape's peak.");
    rw.minimum = 0;
    rw.maximum = 1000;
    rw.default_value = 0;
    config::Field rd = Num("duration_s", "s", "Simulated time per run; default simulate.duration_s.", 0.0, true, 60.0);
    // 60 Hz: a quarter of the hump's width at rig scale (FWHM ~260 Hz with rough-sp400.json);
    // narrower smoothing lets the maximum jump between ripples (at 10 Hz the spread of
    // independent 8-realisation ensembles was 34 Hz against a bootstrap sigma of 21 Hz; at 60 Hz
    // 17 Hz against 16 Hz, 10 seeds each).
    config::Field rsm = Num("smooth_Hz", "Hz",
                            "Moving-average width over the mean |Xdot| spectrum before its maximum is read; a "
                            "fraction of the hump's width.", 0.0, false);
    rsm.default_value = 60.0;
    rough->fields = {rs, rn, rw, rd, rsm};
    config::Field rf = F("rough", Type::kObject,
                         "Also predict with rough-surface ensembles (Sec. 4.4) at every operating point: the maximum "
                         "of the realisation-mean |Xdot| spectrum in the analysis band.");
    rf.object = rough;
    sim->fields = {en, ph, du, th2, sr, mu, et, ci, rf};
    config::Field simf = F("simulate", Type::kObject, "Simulator prediction (two-contact sawtooth, Sec. 4.3).");
    simf.object = sim;
    s.fields.push_back(simf);

    auto truth = std::make_shared<config::ObjectSpec>();
    truth->title = "generator truth";
    config::Field seed = F("seed", Type::kInteger, "Seed of the generator.");
    truth->fields = {Num("eps", "", "True restitution.", 0.0, false, 1.0),
                     Num("xi_deg", "deg", "True sawtooth angle.", 0.0, true, 45.0),
                     Num("kappa", "", "True kappa = tan(xi) / K_eps.", 0.0, true), seed};
    config::Field tr = F("truth", Type::kObject,
                         "Synthetic campaigns only (`roughvib synth`): the true parameters, shown "
                         "beside the fitted ones.");
    tr.object = truth;
    s.fields.push_back(tr);
    return s;
  }();
  return spec;
}

Campaign CampaignFromJson(const nlohmann::json& j, const std::string& manifest) {
  CampaignSpec().Check(j, manifest);
  Campaign c;
  c.manifest = manifest;
  c.dir = fs::path(manifest).parent_path().string();
  if (c.dir.empty()) c.dir = ".";
  c.json = j;
  c.name = j.value("name", fs::path(fs::absolute(c.dir)).lexically_normal().filename().string());
  if (c.name.empty()) c.name = "campaign";
  c.comment = j.value("comment", "");
  c.surface = j.value("surface", "");
  const auto& sl = j["slider"];
  c.slider.mass_kg = OptNum(sl, "mass_kg");
  c.slider.width_m = OptNum(sl, "width_m");
  c.slider.kl = OptNum(sl, "kl");
  c.slider.kr = OptNum(sl, "kr");

  const auto& recs = j["recordings"];
  if (recs.empty()) throw ConfigError(manifest, "recordings", "empty: a campaign needs at least one recording");
  for (std::size_t i = 0; i < recs.size(); ++i) {
    const auto& r = recs[i];
    CampaignRecording cr;
    cr.location = manifest + ": recordings[" + std::to_string(i) + "]";
    cr.file = r["file"].get<std::string>();
    cr.path = InCampaign(c.dir, cr.file);
    cr.load_N = OptNum(r, "load_N");
    cr.speed_m_s = OptNum(r, "speed_m_s");
    cr.spindle_rpm = OptNum(r, "spindle_rpm");
    cr.channel = r.value("channel", "");
    for (const auto& prev : c.recordings)
      if (prev.path == cr.path)
        throw ConfigError(manifest, "recordings[" + std::to_string(i) + "].file",
                          "\"" + cr.file + "\" is listed twice (also at " + prev.location + ")");
    RequireFile(manifest, "recordings[" + std::to_string(i) + "].file", cr.file, cr.path);
    c.recordings.push_back(cr);
  }

  if (j.contains("analysis")) {
    const auto& a = j["analysis"];
    c.analysis.band_lo_Hz = a.value("band_lo_Hz", c.analysis.band_lo_Hz);
    c.analysis.band_hi_Hz = a.value("band_hi_Hz", c.analysis.band_hi_Hz);
    c.analysis.window = a.value("window", c.analysis.window);
    c.analysis.min_snr_dB = a.value("min_snr_dB", c.analysis.min_snr_dB);
    if (a.contains("threads")) c.analysis.threads = a["threads"].get<int>();
    c.analysis.runup_segment_s = a.value("runup_segment_s", c.analysis.runup_segment_s);
    if (!(c.analysis.band_lo_Hz < c.analysis.band_hi_Hz))
      throw ConfigError(manifest, "analysis.band_hi_Hz",
                        "value " + Fmt(c.analysis.band_hi_Hz) + " must be above band_lo_Hz = " + Fmt(c.analysis.band_lo_Hz));
  }

  if (j.contains("fit") && j.contains("fit_spec"))
    throw ConfigError(manifest, "fit_spec", "give either `fit` or `fit_spec`, not both");
  nlohmann::json fj = nlohmann::json::object();
  std::string fit_source = manifest + ": fit";
  if (j.contains("fit_spec")) {
    const std::string name = j["fit_spec"].get<std::string>();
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
    fj = {{"model", "eq40"}, {"free", {"xi_deg"}}, {"fixed", {{"eps", 0.1}}}};
  }
  if (!fj.contains("name")) fj["name"] = c.name;
  c.fit = fit::FitOptionsFromJson(fj, fit_source, c.dir);
  // The campaign's slider is the one the fit uses; a fit spec's slider may only agree with it.
  auto agree = [&](const char* key, std::optional<double> spec, std::optional<double> campaign) {
    if (spec && campaign && std::abs(*spec - *campaign) > 1e-12 * std::abs(*campaign))
      throw ConfigError(fit_source, std::string("slider.") + key,
                        "value " + Fmt(*spec) + " contradicts the campaign's slider." + key + " = " + Fmt(*campaign));
  };
  agree("mass_kg", c.fit.slider.mass_kg, c.slider.mass_kg);
  agree("width_m", c.fit.slider.width_m, c.slider.width_m);
  agree("kl", c.fit.slider.kl, c.slider.kl);
  agree("kr", c.fit.slider.kr, c.slider.kr);
  c.fit.slider = c.slider;

  if (j.contains("truth")) c.truth = j["truth"];
  if (j.contains("simulate")) {
    const auto& s = j["simulate"];
    c.simulate.enabled = s.value("enabled", c.simulate.enabled);
    c.simulate.phases = s.value("phases", c.simulate.phases);
    c.simulate.duration_s = s.value("duration_s", c.simulate.duration_s);
    c.simulate.tooth_height_m = s.value("tooth_height_m", c.simulate.tooth_height_m);
    c.simulate.sample_rate_Hz = s.value("sample_rate_Hz", c.simulate.sample_rate_Hz);
    c.simulate.friction = s.value("friction", c.simulate.friction);
    c.simulate.restitution_tangential = s.value("restitution_tangential", c.simulate.restitution_tangential);
    c.simulate.corrected_iterations = s.value("corrected_iterations", c.simulate.corrected_iterations);
    if (s.contains("rough")) {
      const auto& r = s["rough"];
      CampaignRoughEnsemble re;
      re.scene_file = r["scene"].get<std::string>();
      re.scene = InCampaign(c.dir, re.scene_file);
      re.realisations = r.value("realisations", re.realisations);
      re.wear_cycles = r.value("wear_cycles", re.wear_cycles);
      if (r.contains("duration_s")) re.duration_s = r["duration_s"].get<double>();
      re.smooth_Hz = r.value("smooth_Hz", re.smooth_Hz);
      RequireFile(manifest, "simulate.rough.scene", re.scene_file, re.scene);
      // Read once, now, so that a bad scene is reported before any recording is analysed; the
      // analysis parses this JSON again with each operating point's overrides.
      re.scene_json = config::ReadJsonFile(re.scene);
      const sim::Scene scene = sim::SceneFromJson(re.scene_json, re.scene);
      if (!scene.rough())
        throw ConfigError(manifest, "simulate.rough.scene",
                          "\"" + re.scene_file + "\" is not a rough scene (contacts.kind must be \"profile\")");
      c.simulate.rough = re;
    }
    if (!(c.simulate.sample_rate_Hz > 2 * c.analysis.band_hi_Hz))
      throw ConfigError(manifest, "simulate.sample_rate_Hz",
                        "value " + Fmt(c.simulate.sample_rate_Hz) + " must be above 2 x analysis.band_hi_Hz = " +
                            Fmt(2 * c.analysis.band_hi_Hz) + " Hz");
  }
  return c;
}

Campaign ReadCampaign(const std::string& path) {
  std::string manifest = path;
  if (fs::is_directory(path)) {
    manifest = (fs::path(path) / "campaign.json").string();
    if (!fs::is_regular_file(manifest))
      throw Error(path + ": not a campaign: no campaign.json in this folder");
  } else if (!fs::exists(path)) {
    throw Error(path + ": no such campaign folder or manifest");
  }
  return CampaignFromJson(config::ReadJsonFile(manifest), manifest);
}

ResolvedPoint ResolveOperatingPoint(const Campaign& c, const CampaignRecording& r, const io::Record& rec) {
  ResolvedPoint p;
  auto pick = [&](const char* key, const char* unit, std::optional<double> manifest,
                  std::optional<double> file, bool required) -> std::optional<double> {
    if (manifest && file) {
      if (std::abs(*manifest - *file) > 1e-9 * std::max(std::abs(*manifest), std::abs(*file)))
        throw Error(r.location + " (" + r.file + "): " + key + " = " + Fmt(*manifest) + " " + unit +
                    " in the manifest contradicts " + key + " = " + Fmt(*file) + " " + unit +
                    " in the recording's metadata; remove one or make them agree");
      return manifest;
    }
    if (manifest) return manifest;
    if (file) {
      p.filled.push_back(std::string(key) + " = " + Fmt(*file) + " " + unit + " from the file");
      return file;
    }
    if (required)
      throw Error(r.location + " (" + r.file + "): " + key + " [" + unit +
                  "] is given neither in the manifest nor in the recording's metadata; add \"" + key +
                  "\" to this recording");
    return std::nullopt;
  };
  p.load_N = *pick("load_N", "N", r.load_N, rec.operating_point.load_N, true);
  p.speed_m_s = *pick("speed_m_s", "m/s", r.speed_m_s, rec.operating_point.speed_m_s, true);
  p.spindle_rpm = pick("spindle_rpm", "rpm", r.spindle_rpm, rec.operating_point.spindle_rpm, false);
  // Slider and surface: the campaign's, checked against what the recording says.
  auto check = [&](const char* key, const char* unit, std::optional<double> campaign, std::optional<double> file) {
    if (campaign && file && std::abs(*campaign - *file) > 1e-9 * std::abs(*campaign))
      throw Error(r.location + " (" + r.file + "): slider." + key + " = " + Fmt(*campaign) + " " + unit +
                  " in the manifest contradicts " + Fmt(*file) + " " + unit + " in the recording's metadata");
  };
  check("mass_kg", "kg", c.slider.mass_kg, rec.slider.mass_kg);
  check("width_m", "m", c.slider.width_m, rec.slider.width_m);
  if (!c.surface.empty() && !rec.surface.empty() && c.surface != rec.surface)
    throw Error(r.location + " (" + r.file + "): surface \"" + c.surface + "\" in the manifest contradicts \"" +
                rec.surface + "\" in the recording's metadata");
  return p;
}

}  // namespace roughvib::campaign
