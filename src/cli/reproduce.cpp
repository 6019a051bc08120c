// `roughvib reproduce`: every number of the paper we compute (closed forms and simulations),
// beside ours under Table 1 as printed (m = 2e-5 kg) and under the corrected reading
// (m = 4e-5 kg).
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <utility>

#include "cli/commands.h"
#include "cli/output.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/json_optional.h"
#include "model/model.h"
#include "sim/engine.h"
#include "sim/paper_scenes.h"
#include "study/rough_ensemble.h"
#include "study/sim_spectra.h"

namespace roughvib::cli {

namespace {

// Section 4.4's ensembles on a reduced set (SharedRuns::Ensemble says why).
constexpr int kReproRealisations = 3;
constexpr int kReproWearCycles = 3;

// The simulations rows share, run once per `reproduce` run and kept as long as it: a pair of
// spectra serves two rows, an ensemble up to nine. Keyed by the scene each runs.
class SharedRuns {
 public:
  // Section 4.3's spectra averaged over 8 sawtooth phases (the runs are chaotic).
  const study::SimulatedSpectra& Spectra(const sim::Scene& scene) {
    return Memo(spectra_, scene, [](const sim::Scene& s) { return study::SimulateSpectra(s); });
  }
  // Section 4.4's ensemble on a REDUCED set so that `reproduce` stays quick:
  // kReproRealisations realisations x (1 initial + the scene's wear cycles) of 0.01 s instead of
  // the paper's 30 x (1 + 20). The full study is `roughvib ensemble
  // examples/scenes/rough-fig11[-corrected].json` and bench/rough_bench.cpp.
  const study::RoughEnsembleResult& Ensemble(const sim::Scene& scene) {
    return Memo(ensembles_, scene, [](const sim::Scene& s) {
      study::RoughEnsembleOptions o;
      o.realisations = kReproRealisations;
      o.history = false;
      return study::RunRoughEnsemble(s, o);
    });
  }

 private:
  template <typename R, typename Run>
  const R& Memo(std::map<std::string, R>& memo, const sim::Scene& scene, Run run) {
    const std::string key = sim::SceneToJson(scene).dump();
    auto it = memo.find(key);
    if (it == memo.end()) it = memo.emplace(key, run(scene)).first;
    return it->second;
  }
  std::map<std::string, study::SimulatedSpectra> spectra_;
  std::map<std::string, study::RoughEnsembleResult> ensembles_;
};

using Parameters = model::SliderParameters;
// The quantity under a parameter set: a closed form, or a simulation of the scene the paper
// describes at that row.
using Quantity = std::function<std::optional<double>(const Parameters&, SharedRuns&)>;

struct Row {
  std::string quantity;
  std::string where;
  std::string paper_text;  // as printed, so the number of digits the paper gives is known
  double paper_scale;      // paper_text * paper_scale = SI value (Table 2 prints kHz)
  std::string unit;        // SI unit of paper, printed, corrected
  // Modifies the Table 1 parameters for this row (Table 2's variations); null = none.
  std::function<void(Parameters&)> vary;
  Quantity evaluate;
  bool experiment = false;  // Section 6 parameters instead of Table 1
  // Relative tolerance of agreement beyond the paper's rounding (simulation rows: the paper's
  // own method differs from ours by its RK4 step and 0.01 um penetration tolerance, which move
  // the frequency by ~1e-7 relative: `roughvib convergence` on the ball scenes).
  double rel_tol = 0;
};

using ClosedFormQuantity = std::function<std::optional<double>(const model::ClosedFormResult&)>;
Quantity Closed(ClosedFormQuantity q) {
  return [q](const Parameters& p, SharedRuns&) { return q(model::SolveClosedForm(p)); };
}

// Section 4.2's numerical example (sim::Section42Ball): the mean impact frequency or xdot_E of
// the second half.
std::optional<double> BallSawtooth(const Parameters& p, bool frequency) {
  sim::SimulateOptions o;
  o.keep_series = false;
  const sim::SimulationResult r = sim::Simulate(sim::Section42Ball(p), o);
  if (frequency) {
    if (!r.summary.impact_period_s) return std::nullopt;
    return 1.0 / *r.summary.impact_period_s;
  }
  return r.summary.xdot_E_m_s;
}

double PaperValue(const Row& r) { return std::stod(r.paper_text) * r.paper_scale; }

// Half a unit in the last digit the paper prints, in SI: the paper's rounding interval.
double PaperHalfUlp(const Row& r) {
  std::string t = r.paper_text;
  const auto e = t.find_first_of("eE");
  int exp10 = 0;
  if (e != std::string::npos) {
    exp10 = std::stoi(t.substr(e + 1));
    t = t.substr(0, e);
  }
  const auto dot = t.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(t.size() - dot - 1);
  return 0.5 * std::pow(10.0, exp10 - decimals) * r.paper_scale;
}

// The Section 4.4 ensemble (Fig. 11, Table 2's random-surface column) at p with friction mu.
const study::RoughEnsembleResult& Ensemble(SharedRuns& runs, const Parameters& p, double mu,
                                           double roughness_scale = 1.0) {
  return runs.Ensemble(sim::Section44Rough(p, mu, roughness_scale, kReproWearCycles));
}

// The closed forms of Sections 4.2, 4.3, Table 2 and Section 6.
std::vector<Row> ClosedFormRows() {
  using R = model::ClosedFormResult;
  auto f_b = Closed([](const R& r) { return r.f_b_Hz; });
  auto xdot1 = Closed([](const R& r) { return r.xdot_E_m_s; });
  auto f_c = Closed([](const R& r) { return r.f_c_Hz; });
  auto f_m = Closed([](const R& r) { return r.f_m_Hz; });
  const std::string t2 = "Table 2, closed form (38): ";
  std::vector<Row> rows = {
      {"f_b", "Sec. 4.2, Eq. (8)", "11917.2", 1, "Hz", nullptr, f_b},
      {"xdot_E", "Sec. 4.2, Eq. (4)", "2.09780436", 1, "m/s", nullptr, xdot1},
      {"f_c", "Sec. 4.3, Eq. (28)", "20511.4", 1, "Hz", nullptr, f_c},
      {"x(0)", "Sec. 4.3, r sin(phi_E)", "21.4", 1e-6, "m", nullptr,
       Closed([](const R& r) { return r.x0_m; })},
      {"phi(0)", "Sec. 4.3, Eq. (22)", "8.6e-3", 1, "rad", nullptr,
       Closed([](const R& r) { return r.phi_E_small_angle_rad; })},
      {"xdot(0)", "Sec. 4.3, Eq. (24)", "1.22", 1, "m/s", nullptr,
       Closed([](const R& r) { return r.xdot_E_rocking_m_s; })},
      {"phidot(0)", "Sec. 4.3, Eq. (25)", "-351.6", 1, "rad/s", nullptr,
       Closed([](const R& r) { return r.phidot_E_rad_s; })},
      {"f_m", t2 + "Table 1 parameters", "10.3", 1e3, "Hz", nullptr, f_m},
      {"f_m", t2 + "v_v/2 (v_s/2)", "20.5", 1e3, "Hz", [](Parameters& p) { p.speed_m_s /= 2; },
       f_m},
      {"f_m", t2 + "m/2", "20.5", 1e3, "Hz", [](Parameters& p) { p.mass_kg /= 2; }, f_m},
      {"f_m", t2 + "2F", "20.5", 1e3, "Hz", [](Parameters& p) { p.load_N *= 2; }, f_m},
      {"f_m", t2 + "2v_v (2v_s)", "5.1", 1e3, "Hz", [](Parameters& p) { p.speed_m_s *= 2; }, f_m},
      {"f_m", t2 + "2m", "5.1", 1e3, "Hz", [](Parameters& p) { p.mass_kg *= 2; }, f_m},
      {"f_m", t2 + "F/2", "5.1", 1e3, "Hz", [](Parameters& p) { p.load_N /= 2; }, f_m},
      {"f_m", t2 + "k_l = 0.5", "9.5", 1e3, "Hz", [](Parameters& p) { p.kl = 0.5; }, f_m},
      {"f_m", t2 + "eps = 0.20", "23.8", 1e3, "Hz", [](Parameters& p) { p.eps = 0.20; }, f_m},
      {"f_m", t2 + "eps = 0.25", "18.5", 1e3, "Hz", [](Parameters& p) { p.eps = 0.25; }, f_m},
      {"f_m", t2 + "xi = 2 deg", "23.8", 1e3, "Hz",
       [](Parameters& p) { p.xi_rad = model::DegToRad(2.0); }, f_m},
  };
  Row exp{"f_m", "Sec. 6, Eq. (40), experiment", "142", 1, "Hz", nullptr, f_m};
  exp.experiment = true;
  rows.push_back(exp);
  return rows;
}

// Section 4.2's simulation, and Section 4.3's |Xdot| and |Phidot| spectral peaks at each mu.
std::vector<Row> Section4243Rows() {
  std::vector<Row> rows;
  Row f_sim{"f (simulated)",
            "Sec. 4.2, simulation: ball on 1 um sawtooth",
            "11917.1756",
            1,
            "Hz",
            nullptr,
            [](const Parameters& p, SharedRuns&) { return BallSawtooth(p, true); }};
  f_sim.rel_tol = 1e-6;
  rows.push_back(f_sim);
  Row x_sim{"xdot_E (simulated)",
            "Sec. 4.2, simulation: ball on 1 um sawtooth",
            "2.0978",
            1,
            "m/s",
            nullptr,
            [](const Parameters& p, SharedRuns&) { return BallSawtooth(p, false); }};
  // "The final digit for the post-impact velocity alternated between 7 and 8": +-1 in the 4th
  // decimal, 5e-5 relative.
  x_sim.rel_tol = 5e-5;
  rows.push_back(x_sim);
  // The paper reads the Section 4.3 peaks by eye from single broad spectra ("approximately"),
  // and its Table 2 prints 12 kHz where the text says 11.5 kHz for the same run: a reading
  // spread of 5-10%, hence rel_tol = 0.1. Fig. 6 is taken as mu = 0, as Table 2's mu = 0 row
  // (10.5 kHz) says.
  struct Peak43 {
    double mu;
    const char* xdot;
    const char* phidot;
    const char* where;
  };
  for (const Peak43& k : {Peak43{0.0, "10.5", "9.0", "Sec. 4.3, Fig. 6 (mu = 0)"},
                          Peak43{0.5, "11.5", "6", "Sec. 4.3, mu = 0.5"},
                          Peak43{1.0, "12.0", "3.5", "Sec. 4.3, mu = 1"}}) {
    for (const bool phidot : {false, true}) {
      const double mu = k.mu;
      Row r{phidot ? "|Phidot| peak (simulated)" : "|Xdot| peak (simulated)",
            k.where,
            phidot ? k.phidot : k.xdot,
            1e3,
            "Hz",
            nullptr,
            [mu, phidot](const Parameters& p, SharedRuns& runs) -> std::optional<double> {
              const auto& sp = runs.Spectra(sim::Section43Slider(p, mu));
              const auto& m = phidot ? sp.phidot_peak : sp.xdot_peak;
              if (!m) return std::nullopt;
              return m->frequency_Hz;
            }};
      r.rel_tol = 0.1;
      rows.push_back(r);
    }
  }
  return rows;
}

// Section 4.4, Fig. 11 (Table 1, mu = 0.5): the mean spectra's maxima, initial and worn, and the
// |Phidot| rocking hump. `red` names the reduced ensemble.
std::vector<Row> Fig11Rows(const std::string& red) {
  std::vector<Row> rows;
  // Read by eye from averaged broad humps like Section 4.3's: rel_tol 0.1 on frequencies, 0.2
  // on heights (the +-1 sigma bands of Fig. 11 are about that wide).
  struct Peak44 {
    bool worn;
    bool phidot;
    bool height;
    const char* paper;
    const char* unit;
    double scale;
  };
  for (const Peak44& k :
       {Peak44{false, false, false, "10.3", "Hz", 1e3},
        Peak44{false, false, true, "0.052", "m/s", 1}, Peak44{true, false, false, "9.6", "Hz", 1e3},
        Peak44{true, false, true, "0.065", "m/s", 1}, Peak44{false, true, false, "6.9", "Hz", 1e3},
        Peak44{false, true, true, "10.5", "rad/s", 1}, Peak44{true, true, false, "6.4", "Hz", 1e3},
        Peak44{true, true, true, "17.3", "rad/s", 1}}) {
    const std::string q = std::string(k.phidot ? "|Phidot|" : "|Xdot|") + " peak " +
                          (k.height ? "height" : "frequency") + (k.worn ? ", worn" : ", initial") +
                          " (ensemble)";
    Row r{q,
          "Sec. 4.4.2, Fig. 11" + red,
          k.paper,
          k.scale,
          k.unit,
          nullptr,
          [k](const Parameters& p, SharedRuns& runs) -> std::optional<double> {
            const auto& e = Ensemble(runs, p, 0.5);
            const auto& sh = k.worn ? e.worn : e.initial;
            const auto& m = k.phidot ? sh.phidot_peak : sh.xdot_peak;
            if (!m) return std::nullopt;
            return k.height ? m->amplitude : m->frequency_Hz;
          }};
    r.rel_tol = k.height ? 0.2 : 0.1;
    rows.push_back(r);
  }
  // The paper's |Phidot| numbers read as the rocking hump below the |Xdot| peak (as in Section
  // 4.3), beside the global maxima above: the largest local peak of the smoothed mean |Phidot|
  // below 0.9 x the |Xdot| peak (none when the spectrum has no local peak there).
  for (const bool worn : {false, true}) {
    Row r{std::string("|Phidot| largest local peak below 0.9 x the |Xdot| peak") +
              (worn ? ", worn" : ", initial") + " (ensemble)",
          "Sec. 4.4.2, Fig. 11" + red,
          worn ? "6.4" : "6.9",
          1e3,
          "Hz",
          nullptr,
          [worn](const Parameters& p, SharedRuns& runs) -> std::optional<double> {
            const auto& e = Ensemble(runs, p, 0.5);
            const auto& m = (worn ? e.worn : e.initial).phidot_local_peak_below_xdot;
            if (!m) return std::nullopt;
            return m->frequency_Hz;
          }};
    r.rel_tol = 0.1;
    rows.push_back(r);
  }
  return rows;
}

// Table 2, random-surface column (steady-state = worn shape): ranges printed as "20-22" are
// compared with their midpoint and rel_tol covering the range plus the 10% reading spread.
std::vector<Row> Table2RoughRows(const std::string& red) {
  struct T2 {
    double mu;
    const char* what;
    const char* paper;
    double tol;
    std::function<void(Parameters&)> vary;
    double rough;
  };
  const std::vector<T2> table2_rough = {
      {0.0, "Table 1 parameters", "10.3", 0.1, nullptr, 1},
      {0.0, "m/2", "21", 0.15, [](Parameters& p) { p.mass_kg /= 2; }, 1},
      {0.0, "2m", "5.5", 0.2, [](Parameters& p) { p.mass_kg *= 2; }, 1},
      {0.0, "k_l = 0.5", "8", 0.1, [](Parameters& p) { p.kl = 0.5; }, 1},
      {0.0, "eps = 0.20", "20", 0.15, [](Parameters& p) { p.eps = 0.20; }, 1},
      {0.0, "eps = 0.25", "14", 0.1, [](Parameters& p) { p.eps = 0.25; }, 1},
      {0.0, "S [-0.5, 0.5] um, CS [-1, 1] um", "20", 0.1, nullptr, 0.5},
      {0.5, "Table 1 parameters", "10.5", 0.1, nullptr, 1},
      {0.5, "m/2", "22.5", 0.2, [](Parameters& p) { p.mass_kg /= 2; }, 1},
      {0.5, "2m", "5.5", 0.2, [](Parameters& p) { p.mass_kg *= 2; }, 1},
      {0.5, "k_l = 0.5", "7", 0.1, [](Parameters& p) { p.kl = 0.5; }, 1},
      {0.5, "eps = 0.25", "13", 0.1, [](Parameters& p) { p.eps = 0.25; }, 1},
  };
  std::vector<Row> rows;
  for (const T2& k : table2_rough) {
    const double mu = k.mu, rough = k.rough;
    Row r{"|Xdot| peak, worn (ensemble)",
          std::string("Table 2, random surface, mu = ") + (mu > 0 ? "0.5" : "0") + ": " + k.what +
              red,
          k.paper,
          1e3,
          "Hz",
          k.vary,
          [mu, rough](const Parameters& p, SharedRuns& runs) -> std::optional<double> {
            const auto& e = Ensemble(runs, p, mu, rough);
            if (!e.worn.xdot_peak) return std::nullopt;
            return e.worn.xdot_peak->frequency_Hz;
          }};
    r.rel_tol = k.tol;
    rows.push_back(r);
  }
  return rows;
}

std::vector<Row> Rows() {
  const std::string red = " [reduced ensemble " + std::to_string(kReproRealisations) + " x (1 + " +
                          std::to_string(kReproWearCycles) + " wear cycles)]";
  std::vector<Row> rows = ClosedFormRows();
  for (auto part : {Section4243Rows(), Fig11Rows(red), Table2RoughRows(red)})
    rows.insert(rows.end(), part.begin(), part.end());
  return rows;
}

// Section 4.4's qualitative claims on the (reduced) Fig. 11 ensemble under one reading.
nlohmann::json Section44Claims(const char* preset, SharedRuns& runs) {
  const Parameters p = model::Preset(preset);
  const auto& e = Ensemble(runs, p, 0.5);
  auto amp = [](const std::optional<study::SpectrumMaximum>& m) { return m ? m->amplitude : 0.0; };
  double edge = 0;
  for (const auto& r : e.realisations) edge += r.edge_to_middle_wear;
  edge /= static_cast<double>(std::max<size_t>(1, e.realisations.size()));
  return {{"xdot_peak_grows", amp(e.worn.xdot_peak) > amp(e.initial.xdot_peak)},
          {"phidot_peak_grows", amp(e.worn.phidot_peak) > amp(e.initial.phidot_peak)},
          {"xdot_peak_narrows", e.worn.xdot_halfwidth_Hz < e.initial.xdot_halfwidth_Hz},
          {"phidot_peak_narrows", e.worn.phidot_halfwidth_Hz < e.initial.phidot_halfwidth_Hz},
          {"edges_wear_most", edge > 1},
          {"edge_to_middle_wear", edge},
          {"xdot_halfwidth_Hz", {e.initial.xdot_halfwidth_Hz, e.worn.xdot_halfwidth_Hz}},
          {"phidot_halfwidth_Hz", {e.initial.phidot_halfwidth_Hz, e.worn.phidot_halfwidth_Hz}},
          {"steady_realisations", e.steady},
          {"realisations", e.realisations.size()},
          {"wear_cycles", e.wear_cycles}};
}

struct Evaluated {
  Row row;
  double paper;
  std::optional<double> printed, corrected;
  bool agrees_printed = false, agrees_corrected = false;
};

std::optional<double> Evaluate(const Row& row, const char* preset, SharedRuns& runs) {
  Parameters p = model::Preset(row.experiment ? "paper-experiment" : preset);
  if (row.vary) row.vary(p);
  return row.evaluate(p, runs);
}

std::vector<Evaluated> EvaluateAll(SharedRuns& runs) {
  std::vector<Evaluated> out;
  for (const auto& row : Rows()) {
    Evaluated e{row, PaperValue(row), Evaluate(row, "paper-table1", runs),
                Evaluate(row, "paper-table1-corrected", runs)};
    const double tol =
        std::max(PaperHalfUlp(row) * (1 + 1e-9), row.rel_tol * std::fabs(PaperValue(row)));
    e.agrees_printed = e.printed && std::fabs(*e.printed - e.paper) <= tol;
    e.agrees_corrected = e.corrected && std::fabs(*e.corrected - e.paper) <= tol;
    out.push_back(std::move(e));
  }
  return out;
}

const char* Reading(const Evaluated& e) {
  if (e.agrees_printed && e.agrees_corrected) return "both";
  if (e.agrees_corrected) return "corrected";
  if (e.agrees_printed) return "printed";
  return "neither";
}

struct ReproduceOptions {
  bool json = false;
  std::string output;
};

void RunReproduce(const ReproduceOptions& o, const Streams& io) {
  SharedRuns runs;  // every simulation of this run, once
  const auto rows = EvaluateAll(runs);
  std::ostringstream text;
  if (o.json) {
    nlohmann::json arr = nlohmann::json::array();
    for (const auto& e : rows) {
      auto rel = [&](const std::optional<double>& v) {
        return JsonOrNull(v ? std::optional<double>((*v - e.paper) / std::fabs(e.paper))
                            : std::nullopt);
      };
      arr.push_back({{"quantity", e.row.quantity},
                     {"where", e.row.where},
                     {"paper", e.paper},
                     {"paper_as_printed", e.row.paper_text},
                     {"rel_tol", e.row.rel_tol},
                     {"printed", JsonOrNull(e.printed)},
                     {"corrected", JsonOrNull(e.corrected)},
                     {"unit", e.row.unit},
                     {"printed_rel_diff", rel(e.printed)},
                     {"corrected_rel_diff", rel(e.corrected)},
                     {"agrees_printed", e.agrees_printed},
                     {"agrees_corrected", e.agrees_corrected},
                     {"reading", Reading(e)}});
    }
    nlohmann::json j = {
        {"rows", arr},
        {"readings",
         {{"printed", "Table 1 as printed: m = 2e-5 kg"},
          {"corrected", "Table 1 with m = 4e-5 kg (shared/docs/physics-notes.md)"}}},
        {"agreement_rule",
         "agrees when |ours - paper| <= half a unit in the last digit the paper prints (simulation "
         "rows: or within rel_tol)"},
        {"provenance", Provenance("reproduce")}};
    j["section_4_4_claims"] = {{"printed", Section44Claims("paper-table1", runs)},
                               {"corrected", Section44Claims("paper-table1-corrected", runs)}};
    text << j.dump(2) << "\n";
  } else {
    text << "Closed-form numbers of the paper beside ours.\n"
            "  printed   = Table 1 as printed (m = 2e-5 kg)\n"
            "  corrected = Table 1 with m = 4e-5 kg (the reading the simulation sections used)\n"
            "  agrees    = ours rounds to the paper's printed digits\n\n";
    using A = Table::Align;
    Table t(
        {"quantity", "where", "paper", "printed", "diff", "corrected", "diff", "unit", "agrees"},
        {A::kLeft, A::kLeft, A::kRight, A::kRight, A::kRight, A::kRight, A::kRight, A::kLeft,
         A::kLeft});
    for (const auto& e : rows) {
      t.AddRow({e.row.quantity, e.row.where, FormatNumber(e.paper, 9), FormatNumber(e.printed, 9),
                e.printed ? Percent(*e.printed, e.paper) : "-", FormatNumber(e.corrected, 9),
                e.corrected ? Percent(*e.corrected, e.paper) : "-", e.row.unit, Reading(e)});
    }
    t.Print(text);
    text
        << "\nTable 2 prints 23.8 kHz for eps = 0.20 and xi = 2 deg; Eq. (40) gives about 20.5 kHz "
           "for both\n(a misprint in the table, see shared/docs/physics-notes.md).\n";
    text << "\nSection 4.4's qualitative claims (reduced ensemble, Table 1, mu = 0.5):\n";
    for (const char* reading : {"paper-table1", "paper-table1-corrected"}) {
      const nlohmann::json c = Section44Claims(reading, runs);
      text << "  " << reading << ": peaks grow with wear |Xdot| "
           << (c["xdot_peak_grows"].get<bool>() ? "yes" : "NO") << ", |Phidot| "
           << (c["phidot_peak_grows"].get<bool>() ? "yes" : "NO") << "; narrow |Xdot| "
           << (c["xdot_peak_narrows"].get<bool>() ? "yes" : "NO") << ", |Phidot| "
           << (c["phidot_peak_narrows"].get<bool>() ? "yes" : "NO") << "; edges wear most "
           << (c["edges_wear_most"].get<bool>() ? "yes" : "NO") << " (edge/middle "
           << FormatNumber(c["edge_to_middle_wear"].get<double>(), 3) << ")\n";
    }
  }
  if (o.output.empty())
    *io.out << text.str();
  else
    WriteFileAtomic(o.output, text.str());
}

}  // namespace

void SetupReproduce(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<ReproduceOptions>();
  CLI::App* sub = app.add_subcommand(
      "reproduce", "Every closed-form number the paper prints, under both readings of Table 1");
  sub->add_flag("--json", opt->json,
                "Rows as JSON objects (quantity, where, paper, printed, corrected, unit, ...)");
  sub->add_option("-o,--output", opt->output, "Write to this file (atomically) instead of stdout");
  sub->callback([opt, io] { RunReproduce(*opt, io); });
}

}  // namespace roughvib::cli
