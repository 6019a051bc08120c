// `roughvib import FILE -o RECORD.h5`: any supported file into the canonical record, with the
// operating point and other metadata from flags. A flag that contradicts the file's metadata
// is an error unless --override is given (then the flag wins and the file's value is kept in
// the record's attributes["overridden"]).
#include <memory>
#include <optional>
#include <ostream>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/read_flags.h"
#include "common/errors.h"
#include "io/import.h"

namespace roughvib::cli {

namespace {

struct ImportCliOptions {
  std::string file, output;
  std::vector<std::string> channels, set;
  std::string surface;
  std::optional<double> load_N, speed_m_s, rpm;
  ReadFlags read;
  bool override_metadata = false, json = false;
};

void RunImport(const ImportCliOptions& o, const Streams& io, const std::string& command) {
  io::ImportSettings s = io::ImportSettingsFor(o.read);
  s.channels = o.channels;
  s.conflict = o.override_metadata ? io::MetadataConflict::kOverride : io::MetadataConflict::kError;
  auto num = [&](const char* key, const std::optional<double>& v, const char* flag) {
    if (v) s.metadata.push_back({key, FormatNumber(*v, 17), flag});
  };
  num("load_N", o.load_N, "--load-N");
  num("speed_m_s", o.speed_m_s, "--speed-m-s");
  num("spindle_rpm", o.rpm, "--rpm");
  if (!o.surface.empty()) s.metadata.push_back({"surface", o.surface, "--surface"});
  for (const std::string& kv : o.set) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw Error("--set " + kv + ": expected KEY=VALUE");
    s.metadata.push_back({kv.substr(0, eq), kv.substr(eq + 1), "--set " + kv.substr(0, eq)});
  }
  s.write.command = command;
  const io::ImportSummary sum = io::ImportToHdf5(o.file, o.output, s);
  if (o.json) {
    *io.out << nlohmann::json{{"input", o.file},          {"output", o.output},
                              {"format", sum.format},     {"streamed", sum.streamed},
                              {"channels", sum.channels}, {"samples", sum.samples},
                              {"warnings", sum.warnings}}
                   .dump(2)
            << "\n";
    return;
  }
  for (const auto& w : sum.warnings) *io.err << "warning: " << w << "\n";
  *io.out << o.file << " (" << sum.format << "): " << sum.channels << " channel(s) x "
          << sum.samples << " samples -> " << o.output << "\n";
}

}  // namespace

void SetupImport(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<ImportCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "import", "Read a rig recording into the canonical HDF5 record (data_schema/record.md)");
  sub->add_option("file", opt->file, "Recording: csv, tsv, lvm, uff (58/58b), h5, ...")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", opt->output, "Record file to write (HDF5), written atomically")
      ->required();
  sub->add_option("--channel", opt->channels, "Keep only this channel (repeatable)");
  sub->add_option("--load-N", opt->load_N, "Normal load [N]")
      ->check(CLI::Validator(MustBePositive, "> 0"));
  sub->add_option("--speed-m-s", opt->speed_m_s, "Sliding speed [m/s]")
      ->check(CLI::Validator(MustBePositive, "> 0"));
  sub->add_option("--rpm", opt->rpm, "Spindle speed [rpm]")
      ->check(CLI::Validator(MustBePositive, "> 0"));
  sub->add_option("--surface", opt->surface, "Surface label, e.g. SP400");
  sub->add_option("--set", opt->set,
                  "Any metadata KEY=VALUE (gauge_range_m=50e-6, slider_mass_kg=4e-5, ...)");
  sub->add_flag("--override", opt->override_metadata,
                "Flags win over contradicting file metadata (the file's value is kept in "
                "attributes.overridden)");
  AddReadFlags(sub, opt->read);
  sub->add_flag("--json", opt->json, "JSON summary");
  sub->callback([opt, io, sub] {
    std::string c = "roughvib import";
    for (const auto& a : sub->remaining()) c += " " + a;
    c += " " + opt->file + " -o " + opt->output;
    RunImport(*opt, io, c);
  });
}

}  // namespace roughvib::cli
