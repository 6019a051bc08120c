#include <exception>
#include <ostream>
#include <string>
#include <string_view>

#include "cli/cli.h"
#include "cli/commands.h"
#include "common/errors.h"
#include "common/provenance.h"
#include "common/text.h"

namespace roughvib::cli {

namespace {

// A message as one line of valid UTF-8 (common/text.h, PrintableText): a damaged file's bytes
// quoted in it (a TDMS tag, a UFF value holding a carriage return, a name with ESC or U+202E)
// must not break the line or act on the terminal.
std::string OneLine(std::string_view m) { return PrintableText(m); }

}  // namespace

int Run(int argc, char** argv, std::ostream& out, std::ostream& err) {
  CLI::App app{
      "roughvib: roughness-induced slider vibration, from rig measurements to the physical "
      "model (closed forms of the paper, Sections 2-3 and Eq. (40))",
      "roughvib"};
  app.set_version_flag("--version", VersionLine());
  app.require_subcommand(1);
  const Streams io{&out, &err};
  SetupPredict(app, io);
  SetupReproduce(app, io);
  SetupSchema(app, io);
  SetupSimulate(app, io);
  SetupConvergence(app, io);
  SetupInfo(app, io);
  SetupImport(app, io);
  SetupValidate(app, io);
  SetupExport(app, io);
  SetupFit(app, io);
  SetupLcp(app, io);
  SetupSpectrum(app, io);
  SetupPeaks(app, io);
  SetupSweep(app, io);
  SetupAnalyze(app, io);
  SetupSynth(app, io);
  SetupEnsemble(app, io);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion&) {
    out << app.version() << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    err << "roughvib: error: " << OneLine(e.what()) << "\n";
    err << "Run with --help for usage.\n";
    return 2;
  } catch (const roughvib::RunFailed& e) {
    err << "roughvib: run failed: " << OneLine(e.what()) << "\n";
    return 1;
  } catch (const roughvib::Error& e) {
    err << "roughvib: error: " << OneLine(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "roughvib: internal error: " << OneLine(e.what()) << "\n";
    return 1;
  }
  return 0;
}

}  // namespace roughvib::cli
