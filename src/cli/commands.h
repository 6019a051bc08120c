// Subcommands: each has a setup function that registers its options on the app and arranges
// for its run function to be called (CLI11's subcommand-in-files pattern).
#pragma once
#include <iosfwd>

#include <CLI/CLI.hpp>

namespace roughvib::cli {

struct Streams {
  std::ostream* out;
  std::ostream* err;
};

void SetupPredict(CLI::App& app, const Streams& io);
void SetupReproduce(CLI::App& app, const Streams& io);
void SetupSchema(CLI::App& app, const Streams& io);
void SetupSimulate(CLI::App& app, const Streams& io);
void SetupConvergence(CLI::App& app, const Streams& io);
void SetupInfo(CLI::App& app, const Streams& io);
void SetupImport(CLI::App& app, const Streams& io);
void SetupValidate(CLI::App& app, const Streams& io);
void SetupExport(CLI::App& app, const Streams& io);
void SetupFit(CLI::App& app, const Streams& io);  // fit, synth-series
void SetupLcp(CLI::App& app, const Streams& io);
void SetupSpectrum(CLI::App& app, const Streams& io);
void SetupPeaks(CLI::App& app, const Streams& io);
void SetupSweep(CLI::App& app, const Streams& io);
void SetupAnalyze(CLI::App& app, const Streams& io);
void SetupSynth(CLI::App& app, const Streams& io);
void SetupEnsemble(CLI::App& app, const Streams& io);  // rough-surface ensembles (Sec. 4.4)

}  // namespace roughvib::cli
