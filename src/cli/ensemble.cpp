// `roughvib ensemble SCENE.json`: Section 4.4's Fig. 11 study on a rough scene: realisations x
// (initial run + wear cycles), averaged |Xdot| and |Phidot| spectra for the initial and the worn
// shapes, peak statistics, the wear history of realisation 0 (Figs. 9, 10).
#include <cmath>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/progress.h"
#include "common/errors.h"
#include "common/text.h"
#include "sim/scene.h"
#include "study/rough_ensemble.h"

namespace roughvib::cli {

namespace {

struct EnsembleOptions {
  std::string scene;
  std::vector<std::string> set;
  // The flags set these directly; their defaults are RoughEnsembleOptions' (30 realisations,
  // the scene's wear cycles, all cores, band 1000-50000 Hz, 1500 Hz smoothing).
  study::RoughEnsembleOptions ensemble;
  bool json = false;
  std::string output;  // .json: the full result (spectra per bin, wear history)
};

void RunEnsemble(const EnsembleOptions& o, const Streams& io) {
  const sim::Scene scene = sim::ReadScene(o.scene, o.set);
  if (!scene.rough())
    throw ConfigError(o.scene, "contacts.kind",
                      "ensemble runs rough scenes (contacts.kind \"profile\")");
  study::RoughEnsembleOptions eo = o.ensemble;
  if (!(eo.band_lo_Hz < eo.band_hi_Hz))
    throw Error("--band-hi-Hz " + FormatNumber(eo.band_hi_Hz) + " must be above --band-lo-Hz " +
                FormatNumber(eo.band_lo_Hz));
  const auto progress = ProgressFor(io);
  eo.progress = progress.get();
  const study::RoughEnsembleResult r = study::RunRoughEnsemble(scene, eo);
  auto decorate = [&](nlohmann::json j) {
    j["scene"] = sim::SceneToJson(scene);
    j["scene_file"] = o.scene;
    j["overrides"] = o.set;
    j["seed"] = scene.seed;
    j["provenance"] = Provenance("ensemble");
    return j;
  };
  if (!o.output.empty()) {
    if (o.output.size() < 5 || o.output.substr(o.output.size() - 5) != ".json")
      throw Error(o.output + ": unsupported output type (expected a .json file name)");
    WriteFileAtomic(o.output, decorate(study::ToJson(r, true)).dump(1) + "\n");
  }
  if (o.json) {
    *io.out << decorate(study::ToJson(r, false)).dump(2) << "\n";
    return;
  }
  *io.out << "Rough-surface ensemble of " << PrintableText(o.scene) << " (seed " << scene.seed
          << ")\n"
          << "  " << r.realisations.size() << " realisations x (1 initial + " << r.wear_cycles
          << " wear cycles) x " << FormatNumber(scene.duration_s) << " s = " << r.runs << " runs, "
          << r.impacts << " impacts, " << FormatNumber(r.wall_s, 3) << " s wall on " << r.threads
          << " threads\n";
  using A = Table::Align;
  Table t({"shape", "|Xdot| peak [Hz]", "[m/s]", "FWHM [Hz]", "|Phidot| peak [Hz]", "[rad/s]",
           "FWHM [Hz]", "|Phidot| local peak < 0.9 f_X [Hz]"},
          {A::kLeft, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight});
  for (const auto* sp : {&r.initial, &r.worn}) {
    auto f = [](const std::optional<study::SpectrumMaximum>& m, bool freq) {
      return m ? FormatNumber(freq ? m->frequency_Hz : m->amplitude, 4) : std::string("-");
    };
    // Frequencies with their bootstrap standard errors (none from one realisation).
    // Whole hertz: the bins are 1 / duration_s wide (>= 1 Hz for runs up to 1 s).
    auto hz = [](double v) { return std::to_string(std::lround(v)); };
    auto fs = [&](const std::optional<study::SpectrumMaximum>& m, double sigma) {
      if (!m) return std::string("-");
      return hz(m->frequency_Hz) + (sigma > 0 ? " +- " + hz(sigma) : std::string());
    };
    t.AddRow({sp == &r.initial ? "initial" : "worn", fs(sp->xdot_peak, sp->xdot_peak_sigma_Hz),
              f(sp->xdot_peak, false), hz(sp->xdot_halfwidth_Hz),
              fs(sp->phidot_peak, sp->phidot_peak_sigma_Hz), f(sp->phidot_peak, false),
              hz(sp->phidot_halfwidth_Hz),
              sp->phidot_local_peak_below_xdot ? hz(sp->phidot_local_peak_below_xdot->frequency_Hz)
                                               : "none"});
  }
  t.Print(*io.out);
  *io.out << "  |Phidot| peak: the global maximum of the smoothed mean; local peak: the largest "
             "local peak below\n"
             "  0.9 x the |Xdot| peak (the rocking hump, as the paper reads its 6.9 kHz)\n";
  *io.out << "  steady shape reached in " << r.steady << " of " << r.realisations.size()
          << " realisations within " << r.wear_cycles
          << " cycles (criterion: scene wear.steady_tolerance)\n";
  if (!r.realisations.empty())
    *io.out << "  realisation 0: fitted radius "
            << FormatNumber(r.realisations[0].radius_initial_m, 3) << " m -> "
            << FormatNumber(r.realisations[0].radius_worn_m, 3) << " m, edge/middle wear "
            << FormatNumber(r.realisations[0].edge_to_middle_wear, 3) << "\n";
  if (r.profiles.contains("slider"))
    *io.out << "  profiles (realisation 0): slider slope std "
            << FormatNumber(r.profiles["slider"]["slope_std_deg"].get<double>(), 3)
            << " deg, counter "
            << FormatNumber(r.profiles["counter"]["slope_std_deg"].get<double>(), 3) << " deg\n";
}

}  // namespace

void SetupEnsemble(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<EnsembleOptions>();
  CLI::App* sub = app.add_subcommand(
      "ensemble",
      "Rough-surface realisations with run-in wear: averaged spectra (Section 4.4, Fig. 11)");
  sub->add_option("scene", opt->scene, "Rough scene file (contacts.kind profile)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--set", opt->set, "Override a scene key (repeatable)");
  sub->add_option("--realisations", opt->ensemble.realisations,
                  "Independent realisations (default 30)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--wear-cycles", opt->ensemble.wear_cycles,
                  "Wear cycles (default: the scene's wear.cycles)")
      ->check(CLI::Range(0, 100000));
  sub->add_option("--threads", opt->ensemble.threads,
                  "Threads (default: all cores); results do not depend on it")
      ->check(CLI::Range(1, 1024));
  sub->add_option("--band-lo-Hz", opt->ensemble.band_lo_Hz,
                  "Peak search band, lower end [Hz] (default 1000: Fig. 11)")
      ->check(CLI::Validator(MustBePositive, "> 0"));
  sub->add_option("--band-hi-Hz", opt->ensemble.band_hi_Hz,
                  "Peak search band, upper end [Hz] (default 50000)")
      ->check(CLI::Validator(MustBePositive, "> 0"));
  sub->add_option("--smooth-Hz", opt->ensemble.smooth_Hz,
                  "Moving-average width over the mean spectrum before its maximum is read [Hz] "
                  "(default 1500; 0 = none)")
      ->check(CLI::Validator(MustBeNonNegative, ">= 0"));
  sub->add_flag("--json", opt->json, "Print the summary as JSON");
  sub->add_option("-o,--output", opt->output,
                  "Write the full result (.json: spectra, wear history)");
  sub->callback([opt, io] { RunEnsemble(*opt, io); });
}

}  // namespace roughvib::cli
