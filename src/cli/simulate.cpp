// `roughvib simulate SCENE.json`: one run of the event-driven impact simulator (Section 4).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <future>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/progress.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/text.h"
#include "model/model.h"
#include "report/run_file.h"
#include "sim/engine.h"
#include "sim/limits.h"
#include "sim/scene.h"
#include "study/run_summary.h"

namespace roughvib::cli {

namespace {

struct SimulateOptions {
  std::string scene;
  std::vector<std::string> set;
  std::string output;  // .h5: the run file (data_schema/run.md); .csv: the time series
  bool json = false;
  // Bounded work (sim::SimulateOptions, sim/limits.h): the memory budget of everything the run
  // keeps, the copies made after it included, and the wall time after which the run ends in
  // regime wall-time-budget (issue 34: every run under 2 GiB and 60 s).
  double max_memory_GiB = 2.0;
  double max_wall_s = 50.0;
};

// Writes the time series as CSV to `os`, row by row (a string of it would be ~3x the series).
void WriteSeriesCsv(const sim::SimulationResult& r, std::ostream& os) {
  static const std::vector<std::string> kChannels = {"x", "phi", "xdot", "phidot"};
  os << "# roughvib simulate: time series, uniform dt = " << r.series.dt_s << " s\n";
  os << "time_s";
  std::vector<const std::vector<double>*> cols;
  size_t n = 0;
  for (const auto& name : kChannels) {
    auto it = r.series.channels.find(name);
    if (it == r.series.channels.end()) continue;
    std::string u = sim::ChannelUnit(name);
    for (auto& ch : u)
      if (ch == '/') ch = '_';
    os << "," << name << "_" << u;
    cols.push_back(&it->second);
    n = it->second.size();
  }
  os << "\n";
  char buf[32];
  for (size_t k = 0; k < n; ++k) {
    std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(k) * r.series.dt_s);
    os << buf;
    for (const auto* c : cols) {
      std::snprintf(buf, sizeof buf, "%.17g", (*c)[k]);
      os << "," << buf;
    }
    os << "\n";
  }
}

// Peak bytes of the spectral peaks' work (signal::AnalysePeaks, one channel at a time) per
// byte of one channel: measured 7.0-7.5 (slider-ideal-corrected, 2 s at 2 MHz: 64 MiB of
// series, peak RSS 310 MiB with xdot's spectrum, 21 MiB without the series).
constexpr double kSpectrumCopies = 8.0;

// Copies of the time series `simulate` makes after the run, in units of the series' bytes, for
// the memory budget (sim::SimulateOptions::series_copies): the spectra of xdot and phidot and
// the run file's copy of every channel (report::WriteRunHdf5).
double SeriesCopies(const sim::Scene& scene, bool run_file) {
  bool spectra = false;
  for (const auto& c : scene.output.channels) spectra = spectra || c == "xdot" || c == "phidot";
  const auto channels = static_cast<double>(std::max<std::size_t>(1, scene.output.channels.size()));
  return (spectra ? kSpectrumCopies / channels : 0.0) + (run_file ? 1.0 : 0.0);
}

void RunSimulate(const SimulateOptions& o, const Streams& io) {
  auto ends_with = [&](const char* ext) {
    const std::string e = ext;
    return o.output.size() >= e.size() &&
           o.output.compare(o.output.size() - e.size(), e.size(), e) == 0;
  };
  const bool csv = ends_with(".csv");
  if (!o.output.empty() && !csv && !ends_with(".h5") && !ends_with(".hdf5"))
    throw Error("-o " + o.output +
                ": unsupported output type (expected RUN.h5, RUN.hdf5 or RUN.csv)");
  const sim::Scene scene = sim::ReadScene(o.scene, o.set);
  sim::SimulateOptions so;
  const auto progress = ProgressFor(io, !o.json);
  so.progress = progress.get();
  auto wants = [&](const char* c) {
    for (const auto& x : scene.output.channels)
      if (x == c) return true;
    return false;
  };
  // The series is kept for the file and for the spectral peaks of xdot and phidot.
  so.keep_series = !o.output.empty() || wants("xdot") || wants("phidot");
  so.max_memory_bytes = o.max_memory_GiB * double(1u << 30);
  so.max_wall_s = o.max_wall_s;
  so.series_copies = SeriesCopies(scene, !o.output.empty() && !csv);
  // The limits first (sim/limits.h): a run refused for its memory plans no spectrum either.
  sim::CheckRunLimits(scene, so);
  // The summary's FFT planning runs beside the engine (which uses one thread).
  std::future<void> planned;
  if (wants("xdot") || wants("phidot"))
    planned = std::async(std::launch::async, [&scene] { study::PrepareRunSummary(scene); });
  const sim::SimulationResult r = sim::Simulate(scene, so);
  // Summary with the spectral peaks of the velocities (largest first), and its wall time from
  // the engine's end (waiting for the planning included) beside the engine's wall_s.
  const auto t_peaks = std::chrono::steady_clock::now();
  if (planned.valid()) planned.get();
  nlohmann::json j = study::RunSummaryJson(scene, r);
  j["peaks_wall_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_peaks).count();
  if (csv)
    io::WriteFileAtomicWith(o.output, [&r, &o](const std::string& tmp) {
      std::ofstream f(tmp, std::ios::binary);
      WriteSeriesCsv(r, f);
      f.flush();
      if (!f) throw Error("-o " + o.output + ": cannot write " + tmp);
    });
  const bool failed = r.summary.regime == sim::Regime::kImpactCheckFailed;
  if (!o.output.empty() && !csv) {
    report::RunFileInfo info;
    info.scene_file = o.scene;
    info.overrides = o.set;
    report::WriteRunHdf5(o.output, scene, r, j, info);
  }
  if (o.json) {
    j["scene"] = sim::SceneToJson(scene);
    j["scene_file"] = o.scene;
    j["overrides"] = o.set;
    j["provenance"] = Provenance("simulate");
    *io.out << j.dump(2) << "\n";
    if (failed) throw RunFailed(o.scene + ": " + r.summary.message);
    return;
  }
  const auto& s = r.summary;
  *io.out << "Simulation of " << PrintableText(o.scene) << "\n"
          << "  regime: " << sim::RegimeName(s.regime) << " (" << PrintableMessage(s.message)
          << ")\n"
          << "  impacts: " << s.impacts << " in " << FormatNumber(s.simulated_s) << " s simulated, "
          << FormatNumber(s.wall_s, 3) << " s wall\n"
          << "  impact period (2nd half): " << FormatNumber(s.impact_period_s, 10) << " s"
          << (s.impact_period_s ? " (" + FormatNumber(1.0 / *s.impact_period_s, 10) + " Hz)" : "")
          << "\n"
          << "  xdot after impact (2nd half mean): " << FormatNumber(s.xdot_E_m_s, 10) << " m/s\n"
          << "  max penetration: " << FormatNumber(s.max_penetration_m) << " m\n"
          << "  built: ";
  for (const auto& b : s.built) *io.out << b << " ";
  *io.out << "\n";
  if (!s.lcp_sizes.empty()) {
    *io.out << "  LCP sizes used:";
    for (const auto& [k, v] : s.lcp_sizes) *io.out << " " << k << " x" << v;
    *io.out << ", " << s.lcp_pivots << " pivots, worst residual "
            << FormatNumber(s.max_lcp_residual) << "\n";
  }
  for (const char* key : {"peaks_xdot_Hz", "peaks_phidot_Hz"}) {
    if (j[key].empty()) continue;
    *io.out << "  " << key << " (largest first):";
    for (const auto& f : j[key]) *io.out << " " << FormatNumber(f.get<double>(), 5);
    *io.out << "\n";
  }
  for (const auto& w : s.warnings) *io.out << "warning: " << PrintableMessage(w) << "\n";
  if (failed) throw RunFailed(o.scene + ": " + s.message);
}

}  // namespace

void SetupSimulate(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<SimulateOptions>();
  CLI::App* sub =
      app.add_subcommand("simulate", "Event-driven impact simulation of a scene (Section 4)");
  sub->add_option("scene", opt->scene, "Scene file (data_schema/scene.schema.json)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--set", opt->set, "Override a scene key: --set body.mass_kg=4e-5 (repeatable)");
  sub->add_option("-o,--output", opt->output,
                  "Write the run (.h5: time series, impact log, summary; data_schema/run.md) or "
                  "the time series (.csv), atomically");
  sub->add_flag("--json", opt->json, "Print the run summary as JSON");
  sub->add_option("--max-memory-GiB", opt->max_memory_GiB,
                  "Memory budget of the run: time series, impact log and the copies made after "
                  "it, checked before the run and counted during it (exit 2 naming the setting "
                  "to change)")
      ->default_val(2.0)
      ->check(CLI::PositiveNumber);
  sub->add_option("--max-wall-s", opt->max_wall_s,
                  "Wall time after which the run ends in regime wall-time-budget (0: no limit)")
      ->default_val(50.0)
      ->check(CLI::NonNegativeNumber);
  sub->callback([opt, io] { RunSimulate(*opt, io); });
}

}  // namespace roughvib::cli
