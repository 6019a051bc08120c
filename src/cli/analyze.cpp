// `roughvib analyze CAMPAIGN [-o OUTDIR] [--json] [--no-cache]`: a rig campaign end to end
// (campaign::AnalyzeCampaign, report::WriteCampaignOutputs): per-file import report, peaks, series,
// fit, predictions, and OUTDIR/{summary.json, series.csv, peaks.csv, results.h5, report.html}.
// --json prints summary.json (keys `fit`, `operating_points`, `warnings` are the issue-8 contract).
#include <filesystem>
#include <memory>
#include <ostream>

#include "campaign/analysis.h"
#include "campaign/warnings.h"
#include "cli/commands.h"
#include "cli/output.h"
#include "cli/progress.h"
#include "cli/read_flags.h"
#include "common/errors.h"
#include "common/text.h"
#include "io/atomic_file.h"
#include "report/campaign_outputs.h"

namespace roughvib::cli {
namespace {

struct AnalyzeCliOptions {
  std::string campaign, out, channel;
  bool json = false, no_cache = false;
  bool allow_outside = false;  // --allow-outside: as "allow_outside": true in the manifest
  ReadFlags read;
};

// The reading flags as campaign import settings (a flag not given sets nothing).
campaign::CampaignImport FlagsAsImport(const AnalyzeCliOptions& o) {
  campaign::CampaignImport im;
  im.rate_Hz = o.read.rate_Hz;
  if (o.read.decimal_comma) im.decimal_comma = true;
  if (o.read.resample) im.resample = true;
  if (!o.read.format.empty()) im.format = o.read.format;
  if (!o.read.units.empty()) im.units = o.read.units;
  if (!o.channel.empty()) im.channel = o.channel;
  if (!o.read.names.empty()) im.names = o.read.names;
  return im;
}

// The default output folder (CAMPAIGN/analysis) as a symlink may be another campaign's outputs,
// which analyze would replace: refused unless -o names it (issue 34).
void RefuseLinkedDefaultFolder(const std::string& out_dir) {
  std::error_code ec;
  if (!std::filesystem::is_symlink(out_dir, ec)) return;
  const std::string to = std::filesystem::read_symlink(out_dir, ec).string();
  throw Error("the default output folder " + out_dir + " is a symlink (to " + to +
              "), perhaps to another campaign's outputs, which analyze would replace; to write "
              "there, name it explicitly: -o " +
              out_dir +
              "; else remove the link or give "
              "another -o");
}

void RunAnalyze(const AnalyzeCliOptions& o, const Streams& io) {
  const campaign::Campaign c =
      campaign::ReadCampaign(o.campaign, {.allow_outside = o.allow_outside});
  campaign::AnalyzeOptions ao;
  ao.out_dir = o.out;
  ao.use_cache = !o.no_cache;
  const auto progress = ProgressFor(io, !o.json);
  ao.progress = progress.get();
  ao.command = "analyze " + o.campaign;
  ao.read_flags = FlagsAsImport(o);
  const std::string out_dir = campaign::OutputFolder(c, ao);
  if (o.out.empty()) RefuseLinkedDefaultFolder(out_dir);
  // Before minutes of work: a folder that must not be written, then one that cannot be.
  report::CheckOutputFolder(out_dir, c);
  roughvib::io::EnsureOutputFolder(out_dir);
  // Held until the outputs are committed: the cache and the set are this run's alone.
  const roughvib::io::OutputFolderLock lock(out_dir);
  const campaign::CampaignResult r = campaign::AnalyzeCampaign(c, ao);
  const campaign::CampaignOutputs out = report::WriteCampaignOutputs(r);
  if (o.json) {
    *io.out << campaign::SummaryJson(out).dump(2) << "\n";
    return;
  }
  std::ostream& os = *io.out;
  // Names and messages from the user's files through common/text.h (controls and bidi overrides
  // escaped, names cut); the table does the same for its cells.
  os << "campaign " << PrintableName(c.name) << ": " << c.recordings.size() << " recording(s) from "
     << PrintableText(c.manifest) << "\n";
  Table t({"file", "format", "samples", "rate [Hz]", "mode", "load [N]", "speed [m/s]",
           "main peak [Hz]", "from file", "cache"},
          {Table::Align::kLeft, Table::Align::kLeft, Table::Align::kRight, Table::Align::kRight,
           Table::Align::kLeft, Table::Align::kRight, Table::Align::kRight, Table::Align::kRight,
           Table::Align::kLeft, Table::Align::kLeft});
  for (const auto& x : r.records) {
    std::string filled;
    for (const auto& f : x.filled) filled += (filled.empty() ? "" : "; ") + f;
    t.AddRow({x.file, x.format, std::to_string(x.samples), FormatNumber(x.sample_rate_Hz), x.mode,
              FormatNumber(x.load_N, 4), FormatNumber(x.speed_m_s, 4),
              x.main_peak ? FormatNumber(x.main_peak->frequency_Hz, 6) + " +- " +
                                FormatNumber(x.main_peak->frequency_sigma_Hz, 2)
                          : "none",
              filled.empty() ? "-" : filled, x.from_cache ? "reused" : "analysed"});
  }
  t.Print(os);
  os << "cache: " << r.reused << " record(s) reused from " << PrintableText(r.out_dir) << "/cache, "
     << r.analysed << " analysed\n";
  // Recordings without a clear peak are among the warnings below ("no clear roughness-induced
  // peak: FILE: why"), grouped with the others: said once.
  // The fit's brief report, then the answer: the leading fit (campaign::ChooseLeadingFit's rule,
  // as in report.html) and the other one with why it was not chosen.
  auto values = [&os, &c](const fit::FitResult& f) {
    if (const auto law = campaign::LawOf(f, c.slider.mass_kg))
      os << "  law: f = C' F / v_s, C' = " << FormatNumber(law->c_prime, 6)
         << " Hz (m/s)/N  (95%: " << FormatNumber(law->c_prime_lo, 6) << " .. "
         << FormatNumber(law->c_prime_hi, 6) << ")\n";
    if (f.kappa.available)
      os << "  kappa = " << FormatNumber(f.kappa.value, 6)
         << (f.kappa.ci95.valid ? "  (95%: " + FormatNumber(f.kappa.ci95.lo, 6) + " .. " +
                                      FormatNumber(f.kappa.ci95.hi, 6) + ")"
                                : "")
         << "\n";
    for (const auto& p : f.parameters)
      if (p.role != fit::ParameterEstimate::Role::kFixed)
        os << "  " << p.name << " = " << FormatNumber(p.value, 6)
           << (p.unit.empty() ? "" : " " + p.unit)
           << (p.ci95.valid && p.identifiable ? "  (95%: " + FormatNumber(p.ci95.lo, 6) + " .. " +
                                                    FormatNumber(p.ci95.hi, 6) + ")"
                                              : "")
           << "\n";
  };
  if (r.fit) os << "\n" << PrintableText(r.fit->BriefReport(), {.keep_newlines = true}) << "\n";
  const campaign::LeadingFit L = campaign::ChooseLeadingFit(r);
  if (L.fit) {
    os << "\nleading fit: " << campaign::FitTitle(L.which)
       << (L.passes ? "" : " (NO fit passes its test)") << ", because " << PrintableMessage(L.why)
       << "\n";
    values(*L.fit);
    os << "  identifiability: " << PrintableMessage(L.fit->identifiability) << "\n";
    if (L.other) {
      os << "other fit: " << campaign::FitTitle(L.other_which)
         << ", not chosen: " << PrintableMessage(L.why_not) << "\n";
      values(*L.other);
    }
  } else if (!r.fit) {
    os << "no fit: " << PrintableMessage(r.fit_status.message) << "\n";
  }
  {
    const bool rough = r.campaign.simulate.rough.has_value();
    auto o = [](const std::optional<double>& v, const std::optional<double>& s = {}) {
      return v ? FormatNumber(*v, 5) + (s ? " +- " + FormatNumber(*s, 2) : "") : std::string("-");
    };
    std::vector<std::string> head = {
        "file", "F [N]", "v_s [m/s]", "measured [Hz]", "closed form [Hz]", "sawtooth sim [Hz]"};
    if (rough) head.push_back("rough ensemble [Hz]");
    if (rough && r.campaign.simulate.rough->wear_cycles > 0) head.push_back("rough, worn [Hz]");
    std::vector<Table::Align> align(head.size(), Table::Align::kRight);
    align[0] = Table::Align::kLeft;
    Table pt(head, align);
    for (const auto& p : r.points) {
      std::vector<std::string> row = {p.file,
                                      FormatNumber(p.load_N, 4),
                                      FormatNumber(p.speed_m_s, 4),
                                      o(p.main_peak_Hz),
                                      o(p.predicted_closed_form_Hz),
                                      o(p.predicted_sim_Hz)};
      if (rough) row.push_back(o(p.predicted_rough_Hz, p.predicted_rough_sigma_Hz));
      if (rough && r.campaign.simulate.rough->wear_cycles > 0)
        row.push_back(o(p.predicted_rough_worn_Hz, p.predicted_rough_worn_sigma_Hz));
      pt.AddRow(row);
    }
    os << "\npredictions at the fitted parameters:\n";
    pt.Print(os);
  }
  // The records' warnings and the campaign's, one repeating per record once (as report.html).
  for (const auto& w : campaign::CampaignWarningLines(r))
    os << "warning: " << PrintableMessage(w) << "\n";
  os << "\ntime per stage:\n";
  for (const auto& s : out.timings)
    os << "  " << s.stage << ": " << FormatNumber(s.seconds, 3) << " s\n";
  os << "wrote " << PrintableText(r.out_dir)
     << "/{report.html, summary.json, series.csv, peaks.csv, results.h5}\n";
}

}  // namespace

void SetupAnalyze(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<AnalyzeCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "analyze", "Analyse a rig campaign end to end: peaks, series, fit, predictions, report.html");
  sub->add_option("campaign", opt->campaign,
                  "Campaign folder (with campaign.json) or the manifest itself")
      ->required();
  sub->add_option("-o,--out", opt->out, "Output folder (default: CAMPAIGN/analysis)");
  sub->add_flag("--json", opt->json,
                "Print summary.json (keys fit, operating_points, warnings, ...)");
  sub->add_flag("--no-cache", opt->no_cache,
                "Analyse every recording again (ignore and do not write the cache)");
  sub->add_flag("--allow-outside", opt->allow_outside,
                "Read recordings outside the campaign folder (as \"allow_outside\": true in "
                "campaign.json); without it such a recording is an error");
  sub->add_option("--channel", opt->channel,
                  "Channel to analyse in every recording (over the manifest's)");
  AddReadFlags(sub, opt->read);  // over the manifest's `import` settings, for every recording
  sub->callback([opt, io] { RunAnalyze(*opt, io); });
}

}  // namespace roughvib::cli
