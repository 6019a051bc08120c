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
#include "common/text.h"
#include "io/import.h"
#include "io/metadata.h"

namespace roughvib::cli {

namespace {

struct ImportCliOptions {
  std::string file, output;
  std::vector<std::string> channels, set;
  // The metadata keys' own flags (--load-N, ..., --surface), by io::MetadataKeys() index.
  std::vector<std::optional<double>> numbers =
      std::vector<std::optional<double>>(io::MetadataKeys().size());
  std::vector<std::string> texts = std::vector<std::string>(io::MetadataKeys().size());
  ReadFlags read;
  bool override_metadata = false, json = false;
};

void RunImport(const ImportCliOptions& o, const Streams& io, const std::string& command) {
  io::ImportSettings s = io::ImportSettingsFor(o.read);
  s.channels = o.channels;
  s.conflict = o.override_metadata ? io::MetadataConflict::kOverride : io::MetadataConflict::kError;
  const auto keys = io::MetadataKeys();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string key(keys[i].key), flag(keys[i].flag);
    if (o.numbers[i]) s.metadata.push_back({key, FormatNumber(*o.numbers[i], 17), flag});
    if (!o.texts[i].empty()) s.metadata.push_back({key, o.texts[i], flag});
  }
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
  for (const auto& w : sum.warnings) *io.err << "warning: " << PrintableMessage(w) << "\n";
  *io.out << PrintableText(o.file) << " (" << sum.format << "): " << sum.channels
          << " channel(s) x " << sum.samples << " samples -> " << PrintableText(o.output) << "\n";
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
  const auto keys = io::MetadataKeys();  // a flag for each key that has one
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const io::MetadataKey& k = keys[i];
    if (k.flag.empty()) continue;
    const std::string flag(k.flag), help(k.description);
    if (!k.number) {
      sub->add_option(flag, opt->texts[i], help);
      continue;
    }
    CLI::Option* o =
        sub->add_option(flag, opt->numbers[i], help + " [" + std::string(k.unit) + "]");
    if (k.rule == io::MetadataRule::kPositive) o->check(CLI::Validator(MustBePositive, "> 0"));
  }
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
