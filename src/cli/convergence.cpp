// `roughvib convergence SCENE.json`: error of the period and xdot_E against wall time for each
// accuracy setting, so a user can pick the cheapest setting that meets an accuracy.
#include <cstdio>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/rough_convergence.h"
#include "model/model.h"
#include "sim/convergence.h"

namespace roughvib::cli {

namespace {

struct ConvergenceCliOptions {
  std::string scene;
  std::vector<std::string> set;
  std::string csv;
  bool json = false;
  int repeats = 3;
  int phases = 8;
};

std::string Csv(const sim::ConvergenceResult& r) {
  std::ostringstream os;
  os << "# roughvib convergence; reference: " << r.reference << "\n";
  os << "setting,step_s,tolerance_m,runs,impacts,period_s,period_rel_error,period_rel_sem,"
        "xdot_E_m_s,xdot_rel_error,xdot_rel_sem,wall_s,max_penetration_m,regime\n";
  auto o = [](const std::optional<double>& v) { return v ? Num(*v, 17) : std::string(""); };
  for (const auto& row : r.rows) {
    os << '"' << row.setting << "\"," << Num(row.step_s, 17) << "," << Num(row.tolerance_m, 17)
       << "," << row.runs << "," << row.impacts << "," << o(row.period_s) << ","
       << o(row.period_rel_error) << "," << Num(row.period_rel_sem, 6) << "," << o(row.xdot_E_m_s)
       << "," << o(row.xdot_rel_error) << "," << Num(row.xdot_rel_sem, 6) << ","
       << Num(row.wall_s, 6) << ","
       << Num(row.max_penetration_m, 6) << "," << row.regime << "\n";
  }
  return os.str();
}

void RunConvergenceCli(const ConvergenceCliOptions& o, const Streams& io) {
  const sim::Scene scene = sim::ReadScene(o.scene, o.set);
  if (scene.rough()) {  // Section 4.4: the Fig. 11 peaks' error; --phases = realisations
    RunRoughConvergence(scene, o.scene, o.json, o.csv, o.phases == 8 ? 4 : o.phases, io);
    return;
  }
  sim::ConvergenceOptions co;
  co.repeats = o.repeats;
  co.phases = o.phases;
  const sim::ConvergenceResult r = sim::RunConvergence(scene, co);
  if (!o.csv.empty()) WriteFileAtomic(o.csv, Csv(r));
  if (o.json) {
    nlohmann::json rows = nlohmann::json::array();
    auto opt = [](const std::optional<double>& v) {
      return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
    };
    for (const auto& row : r.rows)
      rows.push_back({{"setting", row.setting}, {"step_s", row.step_s},
                      {"tolerance_m", row.tolerance_m}, {"impacts", row.impacts},
                      {"period_s", opt(row.period_s)}, {"period_rel_error", opt(row.period_rel_error)},
                      {"xdot_E_m_s", opt(row.xdot_E_m_s)}, {"xdot_rel_error", opt(row.xdot_rel_error)},
                      {"period_rel_sem", row.period_rel_sem}, {"xdot_rel_sem", row.xdot_rel_sem},
                      {"runs", row.runs},
                      {"wall_s", row.wall_s}, {"max_penetration_m", row.max_penetration_m},
                      {"regime", row.regime}});
    *io.out << nlohmann::json{{"reference", r.reference},
                              {"reference_period_s", opt(r.reference_period_s)},
                              {"reference_xdot_E_m_s", opt(r.reference_xdot_E_m_s)},
                              {"rows", rows},
                              {"scene_file", o.scene},
                              {"provenance", Provenance("convergence")}}
                   .dump(2)
            << "\n";
    return;
  }
  *io.out << "Error against run time for " << o.scene << "\nreference: " << r.reference << "\n\n";
  using A = Table::Align;
  Table t({"setting", "step [s]", "tol [m]", "runs", "impacts", "period err", "+-sem", "xdot_E err",
           "+-sem", "wall [s]", "max pen. [m]", "regime"},
          {A::kLeft, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight,
           A::kRight, A::kRight, A::kRight, A::kLeft});
  for (const auto& row : r.rows)
    t.AddRow({row.setting, row.step_s > 0 ? Num(row.step_s, 2) : "-",
              row.tolerance_m > 0 ? Num(row.tolerance_m, 2) : "-", std::to_string(row.runs),
              std::to_string(row.impacts), Num(row.period_rel_error, 2),
              Num(row.period_rel_sem, 2), Num(row.xdot_rel_error, 2), Num(row.xdot_rel_sem, 2),
              Num(row.wall_s, 3),
              Num(row.max_penetration_m, 2), row.regime});
  t.Print(*io.out);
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
  sub->add_option("--phases", opt->phases, "Sawtooth phases averaged per setting (chaotic scenes)")
      ->check(CLI::Range(1, 1000));
  sub->add_flag("--json", opt->json, "Print the table as JSON");
  sub->callback([opt, io] { RunConvergenceCli(*opt, io); });
}

}  // namespace roughvib::cli
