#include "report/campaign_outputs.h"

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/format.h"
#include "common/provenance.h"
#include "common/text.h"
#include "io/atomic_file.h"
#include "report/html_report.h"
#include "report/results_h5.h"

namespace roughvib::report {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using campaign::CampaignOutputs;
using campaign::CampaignResult;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Text cells (names, labels, units) by CsvTextCell (common/text.h): printable, cut to
// kNameDisplayChars, a leading formula character neutralised by a single quote (OWASP), quoted.
// Number cells are FormatNumber's and stay numbers ("-0.5").
std::string CsvNum(const std::optional<double>& v) {
  return v ? FormatNumber(*v, 10) : std::string();
}

// series.csv: the fit's points with model and residuals, or (no fit) the series' points alone.
std::string SeriesCsv(const CampaignOutputs& o) {
  std::string csv =
      "series,file,load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz,model_Hz,residual_Hz,"
      "normalized_residual\n";
  if (o.fit)
    for (const auto& p : o.fit->residuals)
      csv += CsvTextCell(o.fit->series_names.at(p.series)) + "," + CsvTextCell(p.record) + "," +
             FormatNumber(p.load_N, 10) + "," + FormatNumber(p.speed_m_s, 10) + "," +
             FormatNumber(p.frequency_Hz, 10) + "," + FormatNumber(p.frequency_sigma_Hz, 10) + "," +
             FormatNumber(p.model_Hz, 10) + "," + FormatNumber(p.residual_Hz, 10) + "," +
             FormatNumber(p.normalized, 10) + "\n";
  else
    for (const auto& s : o.series)
      for (const auto& p : s.points)
        csv += CsvTextCell(s.name) + "," + CsvTextCell(p.record) + "," +
               FormatNumber(p.load_N, 10) + "," + FormatNumber(p.speed_m_s, 10) + "," +
               FormatNumber(p.frequency_Hz, 10) + "," + FormatNumber(p.frequency_sigma_Hz, 10) +
               ",,,\n";
  return csv;
}

// peaks.csv: every peak of every record (the model's /peaks rows). `amplitude` is in the
// record's channel unit (SI), named by the last two columns: `unit` and `quantity`, the record's
// (summary.json records[].unit, records[].quantity).
std::string PeaksCsv(const CampaignOutputs& o) {
  std::string csv =
      "file,load_N,speed_m_s,spindle_rpm,frequency_Hz,frequency_sigma_Hz,amplitude,snr_dB,width_Hz,"
      "label,order,main,unit,quantity\n";
  for (const campaign::PeakRow& row : o.peaks) {
    const campaign::RecordResult& r = o.records.at(row.record);
    const campaign::RecordPeak& p = row.peak;
    csv += CsvTextCell(r.file) + "," + FormatNumber(r.load_N, 10) + "," +
           FormatNumber(r.speed_m_s, 10) + "," + CsvNum(r.spindle_rpm) + "," +
           FormatNumber(p.frequency_Hz, 10) + "," + FormatNumber(p.frequency_sigma_Hz, 6) + "," +
           FormatNumber(p.amplitude, 6) + "," + FormatNumber(p.snr_dB, 4) + "," +
           FormatNumber(p.width_Hz, 6) + "," + CsvTextCell(p.label) + "," +
           std::to_string(p.order) + "," + (row.main ? "1" : "0") + "," + CsvTextCell(r.unit) +
           "," + CsvTextCell(campaign::ChannelQuantity(r.unit)) + "\n";
  }
  return csv;
}

}  // namespace

namespace {
constexpr const char* kOutputNames[] = {"report.html", "summary.json", "series.csv", "peaks.csv",
                                        "results.h5"};
}  // namespace

CampaignOutputs WriteCampaignOutputs(const CampaignResult& R) {
  auto t0 = Clock::now();
  CampaignOutputs o = campaign::BuildOutputs(R, Provenance(R.command));
  // One commit for the five files (io::StagedFolder: a new generation of the folder built beside
  // it and switched into place with one rename; cache/ and anything else in it carried over).
  io::StagedFolder set(R.out_dir, {std::begin(kOutputNames), std::end(kOutputNames)});
  set.Stage("series.csv", SeriesCsv(o));
  set.Stage("peaks.csv", PeaksCsv(o));
  set.StageWith("results.h5", [&](const std::string& path) { WriteResultsH5File(o, path); });
  // Timings from here on: results.h5 (written above) carries none; report.html shows these.
  o.timings = R.stages;
  o.timings.push_back({"outputs (json, csv, h5)", Since(t0)});
  t0 = Clock::now();
  const std::string html = RenderHtmlReport(R, o);
  o.timings.push_back({"report.html", Since(t0)});
  o.timings.push_back({"total", Since(R.started)});
  set.Stage("report.html", html);
  set.Stage("summary.json", campaign::SummaryJson(o).dump(2) + "\n");
  set.Commit();
  return o;
}

void CheckOutputFolder(const std::string& out_dir, const campaign::Campaign& campaign) {
  std::error_code ec;
  const fs::file_status st = fs::status(out_dir, ec);
  if (ec || !fs::exists(st)) return;  // a new folder
  if (!fs::is_directory(st))
    throw Error("-o " + out_dir +
                ": exists and is not a folder; analyze writes a folder (report.html, summary.json, "
                "series.csv, peaks.csv, results.h5, cache/): give a folder name");
  // Inputs named like an output first: the one loss that cannot be undone.
  for (const auto& rec : campaign.recordings) {
    const fs::path p = fs::weakly_canonical(rec.path, ec);
    for (const char* name : kOutputNames)
      if (!ec && p == fs::weakly_canonical(fs::path(out_dir) / name, ec))
        throw Error("-o " + out_dir + ": the campaign's recording " + rec.file + " (" +
                    rec.location +
                    ") is named like an output and would be replaced; write the analysis into "
                    "another folder");
  }
  // The folder is replaced as one set (io::StagedFolder): other files in it (a user's notes) are
  // kept, carried into each new generation, but it must not hold the campaign's inputs.
  const fs::path dir = fs::weakly_canonical(out_dir, ec);
  auto inside = [&](const std::string& input) {
    std::error_code e;
    const fs::path p = fs::weakly_canonical(input, e);
    if (e || ec) return false;
    const auto [d, q] = std::mismatch(dir.begin(), dir.end(), p.begin(), p.end());
    return d == dir.end();
  };
  std::string held = inside(campaign.manifest) ? campaign.manifest : "";
  for (std::size_t i = 0; held.empty() && i < campaign.recordings.size(); ++i)
    if (inside(campaign.recordings[i].path)) held = campaign.recordings[i].file;
  if (!held.empty())
    throw Error("-o " + out_dir + ": holds the campaign's input " + held +
                "; analyze replaces its output folder as a whole (a new generation switched into "
                "place), which must not hold inputs: write the analysis into another folder "
                "(default CAMPAIGN/analysis)");
}

}  // namespace roughvib::report
