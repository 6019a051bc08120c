// `roughvib fit SPEC.json [flags]`: identify eps, xi (and k_r, a frequency scale) from frequency
// series with Ceres, and say how well the data pin them (src/fit/fit.h). Every spec field is
// also a flag, so a fit needs no spec file. `roughvib synth-series`: a synthetic series from the
// model with stated true parameters, noise and seed (examples/series/ is made with it).
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/output.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/provenance.h"
#include "common/text.h"
#include "fit/fit.h"
#include "model/model.h"

namespace roughvib::cli {

namespace {

struct FitCliOptions {
  std::string spec;  // empty = flags only
  std::vector<std::string> series;
  std::string series_format, model, loss, sigma_mode, name;
  std::vector<std::string> free, fix, prior, initial, bounds;
  std::optional<double> mass_kg, width_m, kl, kr;
  bool no_eiv = false, no_profile = false;
  bool json = false;
  std::string output;
};

std::pair<std::string, std::string> SplitAssignment(const std::string& flag, const std::string& a) {
  auto eq = a.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
    throw Error(flag + " " + a + ": expected NAME=VALUE");
  return {fit::CanonicalParameterName(a.substr(0, eq)), a.substr(eq + 1)};
}

double ParseDouble(const std::string& flag, const std::string& text) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw Error(flag + ": \"" + text + "\" is not a number");
  return v;
}

std::pair<double, double> ParsePair(const std::string& flag, const std::string& text) {
  auto colon = text.find(':');
  if (colon == std::string::npos) throw Error(flag + ": \"" + text + "\" must read A:B");
  return {ParseDouble(flag, text.substr(0, colon)), ParseDouble(flag, text.substr(colon + 1))};
}

void Erase(nlohmann::json& j, const std::string& list, const std::string& name) {
  if (!j.contains(list)) return;
  if (j[list].is_object()) j[list].erase(name);
  if (j[list].is_array()) {
    nlohmann::json kept = nlohmann::json::array();
    for (const auto& v : j[list])
      if (!(v.is_string() && fit::CanonicalParameterName(v.get<std::string>()) == name))
        kept.push_back(v);
    j[list] = kept;
  }
}

// The spec file (if any) with every flag applied on top, parsed by the one strict parser.
fit::FitOptions Resolve(const FitCliOptions& o, std::string* source) {
  nlohmann::json j = nlohmann::json::object();
  std::string base;
  if (!o.spec.empty()) {
    j = config::ReadJsonFile(o.spec);
    if (!j.is_object()) throw ConfigError(o.spec, "", "expected a fit spec object");
    base = std::filesystem::path(o.spec).parent_path().string();
    *source = o.spec;
  } else {
    *source = "command line";
  }
  if (!o.series.empty()) {
    j["series"] = nlohmann::json::array();
    for (const auto& s : o.series) j["series"].push_back(std::filesystem::absolute(s).string());
  }
  if (!o.series_format.empty()) j["series_format"] = o.series_format;
  if (!o.model.empty()) j["model"] = o.model;
  if (!o.loss.empty()) j["loss"] = o.loss;
  if (!o.sigma_mode.empty()) j["sigma_mode"] = o.sigma_mode;
  if (!o.name.empty()) j["name"] = o.name;
  if (o.no_eiv) j["errors_in_variables"] = false;
  if (o.no_profile) j["profile"] = false;
  for (const auto& f : o.free) {
    const std::string n = fit::CanonicalParameterName(f);
    Erase(j, "fixed", n);
    Erase(j, "free", n);
    j["free"].push_back(n);
  }
  for (const auto& a : o.fix) {
    auto [n, v] = SplitAssignment("--fix", a);
    Erase(j, "free", n);
    Erase(j, "priors", n);
    j["fixed"][n] = ParseDouble("--fix " + a, v);
  }
  for (const auto& a : o.prior) {
    auto [n, v] = SplitAssignment("--prior", a);
    auto [mean, sigma] = ParsePair("--prior " + a, v);
    Erase(j, "fixed", n);
    j["priors"][n] = {{"mean", mean}, {"sigma", sigma}};
  }
  for (const auto& a : o.initial) {
    auto [n, v] = SplitAssignment("--initial", a);
    j["initial"][n] = ParseDouble("--initial " + a, v);
  }
  for (const auto& a : o.bounds) {
    auto [n, v] = SplitAssignment("--bounds", a);
    auto [lo, hi] = ParsePair("--bounds " + a, v);
    j["bounds"][n] = {lo, hi};
  }
  // Slider flags fill what the series lack (CSV without header lines, peaks output).
  if (o.mass_kg) j["slider"]["mass_kg"] = *o.mass_kg;
  if (o.width_m) j["slider"]["width_m"] = *o.width_m;
  if (o.kl) j["slider"]["kl"] = *o.kl;
  if (o.kr) j["slider"]["kr"] = *o.kr;
  fit::FitOptions opts = fit::FitOptionsFromJson(j, *source, base);
  if (o.spec.empty() && o.name.empty()) opts.name = "fit";
  if (opts.series.empty())
    throw Error("fit: no series: give SPEC.json with \"series\" or --series FILE");
  return opts;
}

void RunFit(const FitCliOptions& o, const Streams& io) {
  std::string source;
  fit::FitOptions opts = Resolve(o, &source);
  fit::FitResult r = fit::FitFiles(opts);
  std::ostringstream text;
  if (o.json) {
    nlohmann::json j = r.ToJson();
    j["source"] = source;
    j["provenance"] = Provenance("fit");
    j["provenance"]["inputs"] = opts.series;
    text << j.dump(2) << "\n";
  } else {
    text << r.FullReport();  // series and file names in it: escaped for the terminal below
  }
  if (o.output.empty())
    *io.out << (o.json ? text.str() : PrintableText(text.str(), {.keep_newlines = true}) + "\n");
  else
    WriteFileAtomic(o.output, text.str());
  if (!r.ok()) throw Error("fit failed: " + r.message);
}

struct SynthCliOptions {
  fit::SyntheticOptions s;
  std::string model = "eq40";
  std::optional<double> mass_kg, width_m, kl, kr;
  std::string output;
};

void RunSynth(SynthCliOptions o, const Streams& io) {
  o.s.model = fit::ParseModelName(o.model);
  o.s.slider = {o.mass_kg, o.width_m, o.kl, o.kr};
  fit::Series s = fit::MakeSyntheticSeries(o.s);
  s.comment += "; made by: roughvib synth-series (roughvib " + VersionNumber() + ")";
  const bool csv = std::filesystem::path(o.output).extension() == ".csv";
  const std::string text = csv ? fit::SeriesToCsv(s) : fit::SeriesToJson(s).dump(2) + "\n";
  if (o.output.empty() || o.output == "-")
    *io.out << text;
  else
    WriteFileAtomic(o.output, text);
}

}  // namespace

void SetupFit(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<FitCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "fit",
      "Fit eps, xi (k_r, scale) to frequency-vs-load/speed series with Ceres; say what the data "
      "can pin (kappa = tan(xi)/K_eps)");
  sub->add_option("spec", opt->spec, "Fit spec (data_schema/fitspec.schema.json); optional")
      ->check(CLI::ExistingFile);
  sub->add_option("--series", opt->series,
                  "Series file (JSON, CSV or peaks output); repeat for a joint fit. Replaces the "
                  "spec's list")
      ->check(CLI::ExistingFile);
  sub->add_option("--series-format", opt->series_format, "auto | json | csv | peaks")
      ->check(CLI::IsMember({"auto", "json", "csv", "peaks"}));
  sub->add_option("--model", opt->model, "eq8 | eq28 | eq40 (default eq40)")
      ->check(CLI::IsMember({"eq8", "eq28", "eq40"}));
  sub->add_option("--free", opt->free, "Free parameter: eps, xi (= xi_deg), kr, scale; repeatable");
  sub->add_option("--fix", opt->fix, "NAME=VALUE, e.g. eps=0.1 (xi in deg); repeatable");
  sub->add_option("--prior", opt->prior, "NAME=MEAN:SIGMA Gaussian prior (makes NAME free)");
  sub->add_option("--initial", opt->initial, "NAME=VALUE starting value");
  sub->add_option("--bounds", opt->bounds, "NAME=LO:HI, narrower than the physical range");
  sub->add_option("--loss", opt->loss, "squared | huber:S | cauchy:S (S in sigmas)");
  sub->add_option("--sigma-mode", opt->sigma_mode,
                  "absolute (default: sigmas are standard uncertainties) | scaled (by reduced "
                  "chi-square)")
      ->check(CLI::IsMember({"absolute", "scaled"}));
  sub->add_flag("--no-eiv", opt->no_eiv, "Ignore load/speed sigmas (no errors in variables)");
  sub->add_flag("--no-profile", opt->no_profile, "Covariance intervals only (faster)");
  sub->add_option("--name", opt->name, "Label of the fit");
  sub->add_option("--mass-kg", opt->mass_kg, "Slider mass m [kg] for series that lack it");
  sub->add_option("--width-m", opt->width_m, "Slider width w [m] for series that lack it");
  sub->add_option("--kl", opt->kl, "k_l = l/w for series that lack it");
  sub->add_option("--kr", opt->kr, "k_r = r/w for series that lack it");
  sub->add_flag("--json", opt->json, "Print the report as one JSON object");
  sub->add_option("-o,--output", opt->output, "Write the report to this file (atomically)");
  sub->callback([opt, io] { RunFit(*opt, io); });

  auto syn = std::make_shared<SynthCliOptions>();
  CLI::App* s = app.add_subcommand(
      "synth-series",
      "Write a SYNTHETIC frequency series from the model (true parameters, Gaussian noise, seed)");
  s->add_option("--model", syn->model, "eq8 | eq28 | eq40")
      ->check(CLI::IsMember({"eq8", "eq28", "eq40"}));
  s->add_option("--eps", syn->s.eps, "True eps")->required();
  s->add_option("--xi-deg", syn->s.xi_deg, "True xi [deg]")->required();
  s->add_option("--scale", syn->s.scale, "True frequency scale (default 1)");
  s->add_option("--mass-kg", syn->mass_kg, "Slider mass [kg]")->required();
  s->add_option("--width-m", syn->width_m, "Slider width [m]");
  s->add_option("--kl", syn->kl, "k_l")->required();
  s->add_option("--kr", syn->kr, "k_r")->required();
  s->add_option("--loads-N", syn->s.loads_N, "Loads [N]")->required()->delimiter(',');
  s->add_option("--speeds-m-s", syn->s.speeds_m_s, "Speeds [m/s]")->required()->delimiter(',');
  s->add_option("--sigma-Hz", syn->s.frequency_sigma_Hz, "Frequency noise sigma [Hz]");
  s->add_option("--relative-sigma", syn->s.relative_sigma, "Plus this fraction of f");
  s->add_option("--load-sigma-N", syn->s.load_sigma_N, "Load noise (errors in variables)");
  s->add_option("--speed-sigma-m-s", syn->s.speed_sigma_m_s, "Speed noise");
  s->add_option("--seed", syn->s.seed, "Seed of std::mt19937_64");
  s->add_option("--name", syn->s.name, "Series name");
  s->add_option("--surface", syn->s.surface, "Surface label");
  s->add_option("-o,--output", syn->output, "Output .csv or .json (default: JSON to stdout)");
  s->callback([syn, io] { RunSynth(*syn, io); });
}

}  // namespace roughvib::cli
