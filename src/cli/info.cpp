// `roughvib info FILE`: format, channels (length, rate, unit, start) and metadata of any file
// roughvib reads; `--json` gives {"format", "channels": [...], "metadata": {...}}.
#include <memory>
#include <ostream>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/read_flags.h"
#include "common/text.h"
#include "io/import.h"
#include "io/io.h"
#include "io/metadata.h"

namespace roughvib::cli {

namespace {

struct InfoOptions {
  std::string file;
  bool json = false;
  ReadFlags read;
};

nlohmann::json ChannelsJson(const io::Record& r) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : r.channels) {
    nlohmann::json j = {
        {"name", c.name}, {"samples", c.samples.size()},      {"rate_Hz", c.rate_Hz()},
        {"unit", c.unit}, {"original_unit", c.original_unit}, {"t0_s", c.t0_s},
        {"dt_s", c.dt_s}};
    // UFF spectra: the "time base" is a frequency axis; say so rather than let rate_Hz mislead.
    if (c.attributes.contains("abscissa")) j["abscissa"] = c.attributes["abscissa"];
    // Where the time base came from and how far the file's stamps scatter about it.
    for (const char* k : {"time_base_from", "time_jitter_max_s", "start_time"})
      if (c.attributes.contains(k)) j[k] = c.attributes[k];
    a.push_back(std::move(j));
  }
  return a;
}

void RunInfo(const InfoOptions& o, const Streams& io) {
  io::ImportSettings s = io::ImportSettingsFor(o.read);
  const io::Record r = io::ReadRecord(o.file, s);
  if (o.json) {
    *io.out << nlohmann::json{{"format", r.source_format},
                              {"channels", ChannelsJson(r)},
                              {"metadata", io::MetadataJson(r)}}
                   .dump(2)
            << "\n";
    return;
  }
  // Names, metadata and warnings come from the file: shown through common/text.h (controls and
  // bidi overrides escaped, names cut), the table's cells too.
  *io.out << PrintableText(o.file) << ": " << r.source_format << ", " << r.channels.size()
          << " channel(s)\n\n";
  Table t({"channel", "samples", "rate [Hz]", "unit", "file unit", "t0 [s]", "duration [s]"},
          {Table::Align::kLeft, Table::Align::kRight, Table::Align::kRight, Table::Align::kLeft,
           Table::Align::kLeft, Table::Align::kRight, Table::Align::kRight});
  for (const auto& c : r.channels)
    t.AddRow({c.name, std::to_string(c.samples.size()), FormatNumber(c.rate_Hz(), 8), c.unit,
              c.original_unit, FormatNumber(c.t0_s),
              FormatNumber(c.dt_s * static_cast<double>(c.samples.size()))});
  t.Print(*io.out);
  nlohmann::json m = io::MetadataJson(r);
  *io.out << "\nmetadata:\n";
  for (const char* group : {"operating_point", "slider", "gauge"})
    for (const auto& [k, v] : m[group].items())
      *io.out << "  " << group << "." << PrintableName(k) << " = " << PrintableMessage(v.dump())
              << "\n";
  if (m.contains("surface"))
    *io.out << "  surface = " << PrintableName(m["surface"].dump()) << "\n";
  for (const auto& [k, v] : r.attributes.items())
    *io.out << "  " << PrintableName(k) << " = " << PrintableText(v.dump(), {.max_chars = 100})
            << "\n";
  for (const auto& w : r.warnings) *io.out << "warning: " << PrintableMessage(w) << "\n";
}

}  // namespace

void SetupInfo(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<InfoOptions>();
  CLI::App* sub =
      app.add_subcommand("info", "List the channels, lengths, rates, units and metadata of a file");
  sub->add_option("file", opt->file, "Any file roughvib reads (csv, lvm, uff58, h5, ...)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_flag("--json", opt->json, "JSON output: {format, channels, metadata}");
  AddReadFlags(sub, opt->read);
  sub->callback([opt, io] { RunInfo(*opt, io); });
}

}  // namespace roughvib::cli
