// `roughvib convergence SCENE.json`: error of the period and xdot_E against wall time for each
// accuracy setting, so a user can pick the cheapest setting that meets an accuracy.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/output.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/json_optional.h"
#include "common/text.h"
#include "model/model.h"
#include "study/convergence.h"
#include "study/rough_convergence.h"

namespace roughvib::cli {

namespace {

struct ConvergenceCliOptions {
  std::string scene;
  std::vector<std::string> set;
  std::string csv;
  bool json = false;
  int repeats = 3;
  std::optional<int>
      phases;  // sawtooth phases (default 8), or realisations on a rough scene (default 4)
};

std::string Csv(const study::ConvergenceResult& r) {
  std::ostringstream os;
  os << "# roughvib convergence; reference: " << r.reference << "\n";
  os << "setting,step_s,tolerance_m,runs,impacts,period_s,period_rel_error,period_rel_sem,"
        "xdot_E_m_s,xdot_rel_error,xdot_rel_sem,wall_s,max_penetration_m,regime,early_time_error_s,"
        "xdot_peak_Hz,xdot_peak_sem_Hz,note\n";
  auto o = [](const std::optional<double>& v) {
    return v ? FormatNumber(*v, 17) : std::string("");
  };
  for (const auto& row : r.rows) {
    // Text cells by common/text.h CsvTextCell (quoted when needed, formulas guarded).
    os << CsvTextCell(row.setting, 0) << "," << FormatNumber(row.step_s, 17) << ","
       << FormatNumber(row.tolerance_m, 17) << "," << row.runs << "," << row.impacts << ","
       << o(row.period_s) << "," << o(row.period_rel_error) << ","
       << FormatNumber(row.period_rel_sem, 6) << "," << o(row.xdot_E_m_s) << ","
       << o(row.xdot_rel_error) << "," << FormatNumber(row.xdot_rel_sem, 6) << ","
       << FormatNumber(row.wall_s, 6) << "," << FormatNumber(row.max_penetration_m, 6) << ","
       << CsvTextCell(row.regime, 0) << "," << o(row.early_time_error_s) << ","
       << o(row.xdot_peak_Hz) << "," << FormatNumber(row.xdot_peak_sem_Hz, 6) << ","
       << CsvTextCell(row.note, 0) << "\n";
  }
  return os.str();
}

// Section 4.4: the error of the Fig. 11 peaks (study/rough_convergence.h).
void PrintRoughConvergence(const study::RoughConvergenceResult& r, const ConvergenceCliOptions& o,
                           const Streams& io) {
  nlohmann::json jr = nlohmann::json::array();
  std::ostringstream c;
  c << "# roughvib convergence (rough scene); reference: exact events, " << r.realisations
    << " realisations\nsetting,step_s,tolerance_m,wall_s,impacts,xdot_peak_Hz,xdot_peak_Hz_rel_"
       "error,"
       "xdot_peak_m_s,xdot_peak_m_s_rel_error,phidot_peak_Hz,phidot_peak_Hz_rel_error,"
       "phidot_peak_rad_s,phidot_peak_rad_s_rel_error\n";
  for (const auto& x : r.rows) {
    jr.push_back({{"setting", x.setting},
                  {"step_s", x.step_s},
                  {"tolerance_m", x.tolerance_m},
                  {"wall_s", x.wall_s},
                  {"impacts", x.impacts},
                  {"xdot_peak_Hz", x.xdot_peak_Hz},
                  {"xdot_peak_Hz_rel_error", x.xdot_peak_Hz_rel_error},
                  {"xdot_peak_m_s", x.xdot_peak_m_s},
                  {"xdot_peak_m_s_rel_error", x.xdot_peak_m_s_rel_error},
                  {"phidot_peak_Hz", x.phidot_peak_Hz},
                  {"phidot_peak_Hz_rel_error", x.phidot_peak_Hz_rel_error},
                  {"phidot_peak_rad_s", x.phidot_peak_rad_s},
                  {"phidot_peak_rad_s_rel_error", x.phidot_peak_rad_s_rel_error}});
    c << CsvTextCell(x.setting, 0) << "," << FormatNumber(x.step_s, 6) << ","
      << FormatNumber(x.tolerance_m, 6) << "," << FormatNumber(x.wall_s, 6) << "," << x.impacts
      << "," << FormatNumber(x.xdot_peak_Hz, 8) << "," << FormatNumber(x.xdot_peak_Hz_rel_error, 4)
      << "," << FormatNumber(x.xdot_peak_m_s, 8) << ","
      << FormatNumber(x.xdot_peak_m_s_rel_error, 4) << "," << FormatNumber(x.phidot_peak_Hz, 8)
      << "," << FormatNumber(x.phidot_peak_Hz_rel_error, 4) << ","
      << FormatNumber(x.phidot_peak_rad_s, 8) << ","
      << FormatNumber(x.phidot_peak_rad_s_rel_error, 4) << "\n";
  }
  if (!o.csv.empty()) WriteFileAtomic(o.csv, c.str());
  const nlohmann::json sem = {{"xdot_peak_Hz_rel", r.xdot_peak_Hz_rel_sem},
                              {"xdot_peak_m_s_rel", r.xdot_peak_m_s_rel_sem},
                              {"phidot_peak_Hz_rel", r.phidot_peak_Hz_rel_sem},
                              {"phidot_peak_rad_s_rel", r.phidot_peak_rad_s_rel_sem}};
  if (o.json) {
    *io.out << nlohmann::json{{"reference", "exact events"},
                              {"realisations", r.realisations},
                              {"rows", jr},
                              {"reference_statistical_error", sem},
                              {"scene_file", o.scene},
                              {"provenance", Provenance("convergence")}}
                   .dump(2)
            << "\n";
    return;
  }
  *io.out << "Error of the Fig. 11 peaks (initial shapes, " << r.realisations
          << " realisations) against run time for " << PrintableText(o.scene) << "\n"
          << "statistical error of the reference (sem/peak): |Xdot| f "
          << FormatNumber(r.xdot_peak_Hz_rel_sem, 2) << ", height "
          << FormatNumber(r.xdot_peak_m_s_rel_sem, 2) << "; |Phidot| f "
          << FormatNumber(r.phidot_peak_Hz_rel_sem, 2) << ", height "
          << FormatNumber(r.phidot_peak_rad_s_rel_sem, 2) << "\n\n";
  using A = Table::Align;
  Table t({"setting", "wall [s]", "impacts", "|Xdot| f err", "height err", "|Phidot| f err",
           "height err"},
          {A::kLeft, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight});
  for (const auto& x : r.rows)
    t.AddRow({x.setting, FormatNumber(x.wall_s, 3), std::to_string(x.impacts),
              FormatNumber(x.xdot_peak_Hz_rel_error, 2), FormatNumber(x.xdot_peak_m_s_rel_error, 2),
              FormatNumber(x.phidot_peak_Hz_rel_error, 2),
              FormatNumber(x.phidot_peak_rad_s_rel_error, 2)});
  t.Print(*io.out);
}

void RunConvergenceCli(const ConvergenceCliOptions& o, const Streams& io) {
  const sim::Scene scene = sim::ReadScene(o.scene, o.set);
  if (scene.rough()) {  // Section 4.4: the Fig. 11 peaks' error; --phases = realisations
    study::RoughConvergenceOptions ro;
    ro.realisations = o.phases.value_or(ro.realisations);
    PrintRoughConvergence(study::RunRoughConvergence(scene, ro), o, io);
    return;
  }
  study::ConvergenceOptions co;
  co.repeats = o.repeats;
  co.phases = o.phases.value_or(co.phases);
  const study::ConvergenceResult r = study::RunConvergence(scene, co);
  if (!o.csv.empty()) WriteFileAtomic(o.csv, Csv(r));
  if (o.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& row : r.rows)
      rows.push_back({{"setting", row.setting},
                      {"step_s", row.step_s},
                      {"tolerance_m", row.tolerance_m},
                      {"impacts", row.impacts},
                      {"period_s", JsonOrNull(row.period_s)},
                      {"period_rel_error", JsonOrNull(row.period_rel_error)},
                      {"xdot_E_m_s", JsonOrNull(row.xdot_E_m_s)},
                      {"xdot_rel_error", JsonOrNull(row.xdot_rel_error)},
                      {"period_rel_sem", row.period_rel_sem},
                      {"xdot_rel_sem", row.xdot_rel_sem},
                      {"runs", row.runs},
                      {"wall_s", row.wall_s},
                      {"max_penetration_m", row.max_penetration_m},
                      {"regime", row.regime},
                      {"early_time_error_s", JsonOrNull(row.early_time_error_s)},
                      {"xdot_peak_Hz", JsonOrNull(row.xdot_peak_Hz)},
                      {"xdot_peak_sem_Hz", row.xdot_peak_sem_Hz},
                      {"note", row.note}});
    *io.out << nlohmann::json{{"reference", r.reference},
                              {"reference_period_s", JsonOrNull(r.reference_period_s)},
                              {"reference_xdot_E_m_s", JsonOrNull(r.reference_xdot_E_m_s)},
                              {"rows", rows},
                              {"early_impacts", co.early_impacts},
                              {"scene_file", o.scene},
                              {"provenance", Provenance("convergence")}}
                   .dump(2)
            << "\n";
    return;
  }
  *io.out << "Error against run time for " << PrintableText(o.scene)
          << "\nreference: " << PrintableMessage(r.reference)
          << "\nearly t err: largest error of the first " << co.early_impacts
          << " impact times against the exact run at the same phase (before chaotic runs part)\n"
          << "|Xdot| peak: the smoothed spectrum's maximum per run, mean +- sem over the runs\n\n";
  using A = Table::Align;
  Table t({"setting", "step [s]", "tol [m]", "runs", "impacts", "period err", "+-sem", "xdot_E err",
           "+-sem", "early t err [s]", "|Xdot| peak [Hz]", "+-sem", "wall [s]", "max pen. [m]",
           "regime", ""},
          {A::kLeft, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight,
           A::kRight, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight, A::kLeft, A::kLeft});
  std::vector<std::string> notes;
  for (const auto& row : r.rows) {
    std::string mark;
    if (!row.note.empty()) {
      auto it = std::find(notes.begin(), notes.end(), row.note);
      if (it == notes.end()) it = notes.insert(notes.end(), row.note);
      mark = "[" + std::to_string(it - notes.begin() + 1) + "]";
    }
    t.AddRow({row.setting, row.step_s > 0 ? FormatNumber(row.step_s, 2) : "-",
              row.tolerance_m > 0 ? FormatNumber(row.tolerance_m, 2) : "-",
              std::to_string(row.runs), std::to_string(row.impacts),
              FormatNumber(row.period_rel_error, 2), FormatNumber(row.period_rel_sem, 2),
              FormatNumber(row.xdot_rel_error, 2), FormatNumber(row.xdot_rel_sem, 2),
              row.early_time_error_s ? FormatNumber(*row.early_time_error_s, 2) : "-",
              row.xdot_peak_Hz ? FormatNumber(*row.xdot_peak_Hz, 5) : "-",
              FormatNumber(row.xdot_peak_sem_Hz, 2), FormatNumber(row.wall_s, 3),
              FormatNumber(row.max_penetration_m, 2), row.regime, mark});
  }
  t.Print(*io.out);
  for (std::size_t i = 0; i < notes.size(); ++i)
    *io.out << "[" << i + 1 << "] " << PrintableMessage(notes[i]) << "\n";
}

}  // namespace

void SetupConvergence(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<ConvergenceCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "convergence", "Error of period and xdot_E against wall time for each accuracy setting");
  sub->add_option("scene", opt->scene, "Scene file")->required()->check(CLI::ExistingFile);
  sub->add_option("--set", opt->set, "Override a scene key (repeatable)");
  sub->add_option("-o,--csv", opt->csv, "Also write the table as CSV (atomically)");
  sub->add_option("--repeats", opt->repeats, "Timing repeats per setting (minimum reported)")
      ->check(CLI::Range(1, 100));
  sub->add_option("--phases", opt->phases,
                  "Sawtooth phases averaged per setting (chaotic scenes; default 8), or "
                  "realisations on a rough "
                  "scene (default 4)")
      ->check(CLI::Range(1, 1000));
  sub->add_flag("--json", opt->json, "Print the table as JSON");
  sub->callback([opt, io] { RunConvergenceCli(*opt, io); });
}

}  // namespace roughvib::cli
