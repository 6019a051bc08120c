#include "report/campaign_outputs.h"

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "common/errors.h"
#include "common/format.h"
#include "common/json_optional.h"
#include "common/provenance.h"
#include "io/atomic_file.h"
#include "report/html_report.h"
#include "report/internal/result_fields.h"
#include "report/results_h5.h"

namespace roughvib::report {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using campaign::CampaignResult;

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char ch : s) o += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return o + "\"";
}

std::string CsvNum(const std::optional<double>& v) {
  return v ? FormatNumber(*v, 10) : std::string();
}

// series.csv: the fit's points with model and residuals, or (no fit) the series' points alone.
std::string SeriesCsv(const CampaignResult& R) {
  std::string csv =
      "series,file,load_N,speed_m_s,frequency_Hz,frequency_sigma_Hz,model_Hz,residual_Hz,"
      "normalized_residual\n";
  if (R.fit)
    for (const auto& p : R.fit->residuals)
      csv += CsvField(R.fit->series_names.at(p.series)) + "," + CsvField(p.record) + "," +
             FormatNumber(p.load_N, 10) + "," + FormatNumber(p.speed_m_s, 10) + "," +
             FormatNumber(p.frequency_Hz, 10) + "," + FormatNumber(p.frequency_sigma_Hz, 10) + "," +
             FormatNumber(p.model_Hz, 10) + "," + FormatNumber(p.residual_Hz, 10) + "," +
             FormatNumber(p.normalized, 10) + "\n";
  else
    for (const auto& s : R.series)
      for (const auto& p : s.points)
        csv += CsvField(s.name) + "," + CsvField(p.record) + "," + FormatNumber(p.load_N, 10) +
               "," + FormatNumber(p.speed_m_s, 10) + "," + FormatNumber(p.frequency_Hz, 10) + "," +
               FormatNumber(p.frequency_sigma_Hz, 10) + ",,,\n";
  return csv;
}

// peaks.csv: every peak of every record.
std::string PeaksCsv(const CampaignResult& R) {
  std::string csv =
      "file,load_N,speed_m_s,spindle_rpm,frequency_Hz,frequency_sigma_Hz,amplitude,snr_dB,width_Hz,"
      "label,order,main\n";
  for (const auto& r : R.records)
    for (const auto& p : r.peaks)
      csv += CsvField(r.file) + "," + FormatNumber(r.load_N, 10) + "," +
             FormatNumber(r.speed_m_s, 10) + "," + CsvNum(r.spindle_rpm) + "," +
             FormatNumber(p.frequency_Hz, 10) + "," + FormatNumber(p.frequency_sigma_Hz, 6) + "," +
             FormatNumber(p.amplitude, 6) + "," + FormatNumber(p.snr_dB, 4) + "," +
             FormatNumber(p.width_Hz, 6) + "," + p.label + "," + std::to_string(p.order) + "," +
             (internal::IsMainPeak(r, p) ? "1" : "0") + "\n";
  return csv;
}

}  // namespace

void WriteCampaignOutputs(CampaignResult& R) {
  const campaign::Campaign& c = R.campaign;
  auto t0 = Clock::now();
  nlohmann::json S;
  S["provenance"] = Provenance(R.command);
  S["provenance"]["inputs"] = {c.manifest};
  S["campaign"] = {{"name", c.name},
                   {"manifest", c.manifest},
                   {"surface", c.surface},
                   {"recordings", c.recordings.size()}};
  if (!c.truth.is_null()) S["truth"] = c.truth;
  S["fit"] = R.fit ? R.fit->ToJson() : nlohmann::json(nullptr);
  S["fit_message"] = R.fit_message;
  S["fit_sim_corrected"] = R.fit_corrected ? R.fit_corrected->ToJson() : nlohmann::json(nullptr);
  S["fit_sim_corrected_iterations"] = R.corrected_iterations;
  {  // which of the two leads, by campaign::ChooseLeadingFit's rule
    const campaign::LeadingFit L = campaign::ChooseLeadingFit(R);
    S["leading_fit"] = L.fit ? nlohmann::json{{"which", L.which},
                                              {"passes", L.passes},
                                              {"why", L.why},
                                              {"other", L.other ? nlohmann::json(L.other_which)
                                                                : nlohmann::json(nullptr)},
                                              {"why_not", L.why_not},
                                              {"rule", campaign::kLeadingFitRule}}
                             : nlohmann::json(nullptr);
    // Its frequency law f = C' F / v_s (campaign::LawOf), null when not available.
    const campaign::FrequencyLaw law =
        L.fit ? campaign::LawOf(*L.fit, R.campaign.slider.mass_kg) : campaign::FrequencyLaw{};
    if (L.fit) {
      nlohmann::json j(nullptr);
      if (law.available) {
        j["law"] = std::string("f = C' F / v_s");
        j["c_prime_Hz_m_per_s_per_N"] = law.c_prime;
        j["c_prime_ci95"] = {law.c_prime_lo, law.c_prime_hi};
        j["f_m_v_s_per_F"] = law.c;
        j["f_m_v_s_per_F_ci95"] = {law.c_lo, law.c_hi};
      }
      S["leading_fit"]["frequency_law"] = j;
    }
  }
  S["operating_points"] = nlohmann::json::array();
  for (const auto& op : R.points) {
    S["operating_points"].push_back(
        {{"file", op.file},
         {"load_N", op.load_N},
         {"speed_m_s", op.speed_m_s},
         {"mode", R.records[op.record].mode},
         {"series", op.series},
         {"main_peak_Hz", JsonOrNull(op.main_peak_Hz)},
         {"main_peak_sigma_Hz", JsonOrNull(op.main_peak_sigma_Hz)},
         {"predicted_closed_form_Hz", JsonOrNull(op.predicted_closed_form_Hz)},
         {"predicted_sim_Hz", JsonOrNull(op.predicted_sim_Hz)},
         {"residual_Hz", JsonOrNull(op.residual_Hz)},
         {"predicted_rough_Hz", JsonOrNull(op.predicted_rough_Hz)},
         {"predicted_rough_sigma_Hz", JsonOrNull(op.predicted_rough_sigma_Hz)},
         {"predicted_rough_worn_Hz", JsonOrNull(op.predicted_rough_worn_Hz)},
         {"predicted_rough_worn_sigma_Hz", JsonOrNull(op.predicted_rough_worn_sigma_Hz)}});
  }
  S["records"] = nlohmann::json::array();
  for (const auto& r : R.records)
    S["records"].push_back({{"file", r.file},
                            {"format", r.format},
                            {"channel", r.channel},
                            {"samples", r.samples},
                            {"sample_rate_Hz", r.sample_rate_Hz},
                            {"duration_s", r.duration_s},
                            {"mode", r.mode},
                            {"spindle_rpm", JsonOrNull(r.spindle_rpm)},
                            {"filled_from_file", r.filled},
                            {"warnings", r.warnings},
                            {"peaks", r.peaks.size()},
                            {"from_cache", r.from_cache},
                            {"hash", r.hash}});
  S["no_peak"] = R.no_peak;
  S["structural_lines"] = campaign::StructuralLinesJson(R.structural_lines);
  S["law_checks"] = nlohmann::json::array();
  for (const auto& lc : R.law_checks)
    S["law_checks"].push_back(
        {{"series", lc.series},
         {"variable", lc.variable},
         {"judged", lc.judged},
         {"dlnf_dlnx", lc.judged ? nlohmann::json(lc.slope) : nlohmann::json(nullptr)},
         {"follows_law", lc.follows}});
  S["warnings"] = R.warnings;
  S["simulator"] = {{"message", R.sim_message},
                    {"scene", "two-contact sawtooth (Sec. 4.3)"},
                    {"phases", c.simulate.phases},
                    {"duration_s", c.simulate.duration_s},
                    {"tooth_height_m", c.simulate.tooth_height_m}};
  if (c.simulate.rough) {
    const auto& RE = *c.simulate.rough;
    S["rough_ensemble"] = {
        {"scene", RE.scene_file},
        {"scene_path", RE.scene},
        {"realisations", RE.realisations},
        {"wear_cycles", RE.wear_cycles},
        {"duration_s", RE.duration_s.value_or(c.simulate.duration_s)},
        {"smooth_Hz", RE.smooth_Hz},
        {"eps", R.sim_eps},
        {"xi_deg", R.sim_xi_deg},
        {"quantity",
         "maximum of the realisation-mean |Xdot| spectrum in the analysis band (Fig. 11)"},
        {"message", R.rough_message},
        {"points", R.rough_run},
        {"failed", R.rough_failed},
        {"reused", R.rough_reused},
        {"impacts", R.rough_impacts}};
  } else {
    S["rough_ensemble"] = nullptr;
  }
  S["cache"] = {{"reused", R.reused}, {"analysed", R.analysed}};
  R.summary = S;

  fs::create_directories(R.out_dir);
  auto out = [&](const char* name) { return (fs::path(R.out_dir) / name).string(); };
  io::StagedFiles set;
  set.Stage(out("series.csv"), SeriesCsv(R));
  set.Stage(out("peaks.csv"), PeaksCsv(R));
  set.StageWith(out("results.h5"), [&](const std::string& tmp) { WriteResultsH5File(R, tmp); });
  R.stages.push_back({"outputs (json, csv, h5)", Since(t0)});
  t0 = Clock::now();
  R.summary["timings"] = nlohmann::json::array();
  const std::string html = RenderHtmlReport(R);
  R.stages.push_back({"report.html", Since(t0)});
  R.stages.push_back({"total", Since(R.started)});
  for (const auto& st : R.stages)
    R.summary["timings"].push_back({{"stage", st.stage}, {"seconds", st.seconds}});
  set.Stage(out("report.html"), html);
  set.Stage(out("summary.json"), R.summary.dump(2) + "\n");
  set.Commit();
}

namespace {
constexpr const char* kOutputNames[] = {"report.html", "summary.json", "series.csv", "peaks.csv",
                                        "results.h5"};
}  // namespace

void CheckOutputFolder(const std::string& out_dir, const campaign::Campaign& campaign) {
  std::error_code ec;
  const fs::file_status st = fs::status(out_dir, ec);
  if (ec || !fs::exists(st)) return;  // a new folder
  if (!fs::is_directory(st))
    throw Error("-o " + out_dir +
                ": exists and is not a folder; analyze writes a folder (report.html, summary.json, "
                "series.csv, peaks.csv, results.h5, cache/): give a folder name");
  // Inputs first: the one loss that cannot be undone.
  for (const auto& rec : campaign.recordings) {
    const fs::path p = fs::weakly_canonical(rec.path, ec);
    for (const char* name : kOutputNames)
      if (!ec && p == fs::weakly_canonical(fs::path(out_dir) / name, ec))
        throw Error("-o " + out_dir + ": the campaign's recording " + rec.file + " (" +
                    rec.location +
                    ") is named like an output and would be replaced; write the analysis into "
                    "another folder");
  }
  std::vector<std::string> foreign;
  for (fs::directory_iterator it(out_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    bool ours = name == "cache" && it->is_directory();
    for (const char* o : kOutputNames)
      ours = ours || name == o || name.rfind("." + std::string(o) + ".tmp", 0) == 0;
    if (!ours) foreign.push_back(name);
  }
  if (foreign.empty()) return;
  std::sort(foreign.begin(), foreign.end());
  std::string some;
  for (std::size_t i = 0; i < foreign.size() && i < 5; ++i) some += (i ? ", " : "") + foreign[i];
  if (foreign.size() > 5) some += ", ... (" + std::to_string(foreign.size()) + " in all)";
  throw Error("-o " + out_dir + ": holds files analyze did not write (" + some +
              "); it writes report.html, summary.json, series.csv, peaks.csv, results.h5 and "
              "cache/ there and "
              "replaces files of those names: give a new or empty folder");
}

}  // namespace roughvib::report
