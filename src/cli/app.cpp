#include <exception>
#include <ostream>
#include <string>
#include <string_view>

#include "cli/cli.h"
#include "cli/commands.h"
#include "common/errors.h"
#include "common/provenance.h"

namespace roughvib::cli {

namespace {

// A message as one line of valid UTF-8: a damaged file's bytes quoted in it (a TDMS tag, a UFF
// value holding a carriage return) must not break the line or the terminal.
std::string OneLine(std::string_view m) {
  std::string out;
  out.reserve(m.size());
  for (std::size_t i = 0; i < m.size(); ++i) {
    const auto c = static_cast<unsigned char>(m[i]);
    // Length of a valid UTF-8 sequence starting here (0: not valid).
    int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    for (int k = 1; k < len; ++k)
      if (i + k >= m.size() || (static_cast<unsigned char>(m[i + k]) >> 6) != 2) len = 0;
    // C1 controls (U+0080-U+009F, NEL among them) and the Unicode line and paragraph
    // separators (U+2028, U+2029) break lines too: escaped like C0 controls.
    if (len == 2 && c == 0xc2 && static_cast<unsigned char>(m[i + 1]) < 0xa0) len = 0;
    if (len == 3 && c == 0xe2 && static_cast<unsigned char>(m[i + 1]) == 0x80 &&
        (static_cast<unsigned char>(m[i + 2]) == 0xa8 ||
         static_cast<unsigned char>(m[i + 2]) == 0xa9))
      len = 0;
    if (len > 1) {
      out.append(m.substr(i, static_cast<std::size_t>(len)));
      i += static_cast<std::size_t>(len) - 1;
    } else if (len == 1 && (c >= 0x20 && c != 0x7f)) {
      out.push_back(static_cast<char>(c));
    } else if (c == '\n' && i + 1 == m.size()) {
      // a trailing newline is dropped
    } else {
      static const char* hex = "0123456789abcdef";
      out += c == '\n'   ? std::string("\\n")
             : c == '\r' ? std::string("\\r")
             : c == '\t' ? std::string("\\t")
                         : std::string("\\x") + hex[c >> 4] + hex[c & 15];
    }
  }
  return out;
}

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
