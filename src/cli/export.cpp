// `roughvib export RECORD -o OUT.csv`: `time_s,<channel>_<unit>` columns at full double
// precision (%.17g round-trips exactly), so any tool reads what roughvib read.
#include <cmath>
#include <cstdio>
#include <memory>
#include <ostream>

#include "cli/commands.h"
#include "cli/output.h"
#include "common/errors.h"
#include "common/text.h"
#include "io/io.h"

namespace roughvib::cli {

namespace {

struct ExportOptions {
  std::string file, output;
  std::vector<std::string> channels;
};

std::string Heading(const io::Channel& c) {
  std::string name = c.name, unit = c.unit;
  for (char& ch : name)
    if (ch == ',' || ch == '"' || ch == '\n' || ch == '\r') ch = ' ';
  for (char& ch : unit)
    if (ch == '/') ch = '_';
  return unit.empty() ? name : name + "_" + unit;
}

void RunExport(const ExportOptions& o, const Streams& io) {
  const io::Record r = io::ReadRecord(o.file);
  std::vector<const io::Channel*> chans;
  if (o.channels.empty())
    for (const auto& c : r.channels) chans.push_back(&c);
  else
    for (const auto& n : o.channels) chans.push_back(&r.channel(n));
  const io::Channel& first = *chans.front();
  for (const io::Channel* c : chans)
    if (c->dt_s != first.dt_s || c->t0_s != first.t0_s || c->samples.size() != first.samples.size())
      throw Error(o.file + ": channel \"" + c->name + "\" (t0 " + FormatNumber(c->t0_s, 17) +
                  " s, dt " + FormatNumber(c->dt_s, 17) + " s, " +
                  std::to_string(c->samples.size()) +
                  " samples) does not share the time base of \"" + first.name +
                  "\"; export them one at a time with --channel");
  std::string out = "time_s";
  // A channel named "=cmd" must not be a formula in a spreadsheet (common/text.h CsvTextCell).
  for (const io::Channel* c : chans) out += "," + CsvTextCell(Heading(*c));
  out += "\n";
  char buf[40];
  for (std::size_t k = 0; k < first.samples.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.17g", first.t0_s + static_cast<double>(k) * first.dt_s);
    out += buf;
    for (const io::Channel* c : chans) {
      std::snprintf(buf, sizeof buf, ",%.17g", c->samples[k]);
      out += buf;
    }
    out += '\n';
  }
  io::WriteFileAtomic(o.output, out);
  *io.out << PrintableText(o.file) << ": " << chans.size() << " channel(s) x "
          << first.samples.size() << " samples -> " << PrintableText(o.output) << "\n";
}

}  // namespace

void SetupExport(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand(
      "export", "Write a record's channels as CSV (time_s,<channel>_<unit>, exact %.17g)");
  sub->add_option("file", opt->file, "Record (HDF5) or any file roughvib reads")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", opt->output, "CSV file to write (atomically)")->required();
  sub->add_option("--channel", opt->channels, "Export only this channel (repeatable)");
  sub->callback([opt, io] { RunExport(*opt, io); });
}

}  // namespace roughvib::cli
