// `roughvib predict`: every closed-form quantity for one parameter set.
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "cli/commands.h"
#include "cli/output.h"
#include "common/config.h"
#include "common/errors.h"
#include "common/text.h"
#include "model/model.h"

namespace roughvib::cli {

namespace {

struct PredictOptions {
  std::optional<double> mass_kg, load_N, speed_m_s, xi_deg, eps, kl, kr, width_m;
  std::string preset;       // empty = none
  std::string params_file;  // empty = none
  bool json = false;
  std::string output;  // empty = standard output
};

struct FlagBinding {
  const char* flag;
  std::optional<double> PredictOptions::*value;
  void (*set)(model::SliderParameters&, double);
};

const FlagBinding kFlags[] = {
    {"--mass-kg", &PredictOptions::mass_kg,
     [](model::SliderParameters& p, double v) { p.mass_kg = v; }},
    {"--load-N", &PredictOptions::load_N,
     [](model::SliderParameters& p, double v) { p.load_N = v; }},
    {"--speed-m-s", &PredictOptions::speed_m_s,
     [](model::SliderParameters& p, double v) { p.speed_m_s = v; }},
    {"--xi-deg", &PredictOptions::xi_deg,
     [](model::SliderParameters& p, double v) { p.xi_rad = model::DegToRad(v); }},
    {"--eps", &PredictOptions::eps, [](model::SliderParameters& p, double v) { p.eps = v; }},
    {"--kl", &PredictOptions::kl, [](model::SliderParameters& p, double v) { p.kl = v; }},
    {"--kr", &PredictOptions::kr, [](model::SliderParameters& p, double v) { p.kr = v; }},
    {"--width-m", &PredictOptions::width_m,
     [](model::SliderParameters& p, double v) { p.width_m = v; }},
};

model::SliderParameters Resolve(const PredictOptions& o, std::string* source) {
  model::SliderParameters p;
  const bool base = !o.preset.empty() || !o.params_file.empty();
  if (!o.preset.empty()) {
    p = model::Preset(o.preset);
    *source = "preset " + o.preset;
  } else if (!o.params_file.empty()) {
    p = model::ParametersFromJson(config::ReadJsonFile(o.params_file), o.params_file);
    *source = o.params_file;
  } else {
    *source = "command line";
  }
  std::string missing;
  for (const auto& b : kFlags) {
    if (const auto& v = o.*(b.value)) {
      b.set(p, *v);
    } else if (!base) {
      missing += std::string(missing.empty() ? "" : " ") + b.flag;
    }
  }
  if (!missing.empty())
    throw Error(
        "predict needs --preset NAME, --params FILE.json, or all eight parameters; missing: " +
        missing);
  return p;
}

void PrintHuman(const model::ClosedFormResult& r, const std::string& source, std::ostream& os) {
  const auto& p = r.inputs;
  os << "Closed-form prediction (" << PrintableText(source) << ")\n"
     << "  m = " << FormatNumber(p.mass_kg) << " kg, F = " << FormatNumber(p.load_N)
     << " N, v_s = " << FormatNumber(p.speed_m_s) << " m/s, xi = " << FormatNumber(p.xi_deg())
     << " deg, eps = " << FormatNumber(p.eps) << ", k_l = " << FormatNumber(p.kl)
     << ", k_r = " << FormatNumber(p.kr) << ", w = " << FormatNumber(p.width_m) << " m\n"
     << "  regime: " << model::RegimeName(r.regime)
     << (r.regime_reason.empty() ? "" : " (" + r.regime_reason + ")") << "\n\n";
  Table t({"quantity", "symbol", "eq.", "value", "unit"},
          {Table::Align::kLeft, Table::Align::kLeft, Table::Align::kLeft, Table::Align::kRight,
           Table::Align::kLeft});
  auto row = [&](const char* q, const char* s, const char* eq, const std::optional<double>& v,
                 const char* unit) {
    t.AddRow({q, s, eq, FormatNumber(v, 9), unit});
  };
  row("vertical velocity imposed", "v_v", "(1)", r.v_v_m_s, "m/s");
  row("restitution factor", "K_eps", "(5)", r.K_eps, "-");
  row("rocking factor", "K_lr", "(23)", r.K_lr, "-");
  row("launch velocity, one contact", "xdot_E", "(4)", r.xdot_E_m_s, "m/s");
  row("impulse per impact", "I", "(6)", r.impulse_N_s, "N s");
  row("bounce height", "h", "(7)", r.bounce_height_m, "m");
  row("bouncing frequency", "f_b", "(8)", r.f_b_Hz, "Hz");
  row("rocking angle at impact, exact", "phi_E", "(21)", r.phi_E_rad, "rad");
  row("rocking angle, small angle", "phi_E", "(22)", r.phi_E_small_angle_rad, "rad");
  row("launch velocity with rocking", "xdot_E", "(24)", r.xdot_E_rocking_m_s, "m/s");
  row("angular velocity after impact", "phidot_E", "(25)", r.phidot_E_rad_s, "rad/s");
  row("bouncing-with-rocking frequency", "f_c", "(28)", r.f_c_Hz, "Hz");
  row("measured-frequency reading", "f_m", "(40)", r.f_m_Hz, "Hz");
  row("launch velocity, exact angle", "xdot_E", "(17-21)", r.xdot_E_rocking_exact_m_s, "m/s");
  row("angular velocity, exact angle", "phidot_E", "(17-21)", r.phidot_E_exact_rad_s, "rad/s");
  row("rocking frequency, exact angle", "f_c", "(17-21)", r.f_c_exact_Hz, "Hz");
  row("initial height on the orbit", "x(0)", "4.3", r.x0_m, "m");
  t.Print(os);
  for (const auto& w : r.warnings) os << "warning: " << PrintableMessage(w) << "\n";
}

void RunPredict(const PredictOptions& o, const Streams& io) {
  std::string source;
  model::SliderParameters p = Resolve(o, &source);
  model::ClosedFormResult r;
  try {
    r = model::SolveClosedForm(p);
  } catch (const ParameterError& e) {
    throw Error(std::string(e.what()) + " (from " + source + ")");
  }
  std::ostringstream text;
  if (o.json) {
    nlohmann::json j = model::ToJson(r);
    j["source"] = source;
    j["provenance"] = Provenance("predict");
    text << j.dump(2) << "\n";
  } else {
    PrintHuman(r, source, text);
  }
  if (o.output.empty())
    *io.out << text.str();
  else
    WriteFileAtomic(o.output, text.str());
}

}  // namespace

void SetupPredict(CLI::App& app, const Streams& io) {
  auto opt = std::make_shared<PredictOptions>();
  CLI::App* sub = app.add_subcommand(
      "predict", "Closed-form steady state: Eqs. (1)-(8), (15)-(16), (21)-(28), (38), (40)");
  auto* preset = sub->add_option("--preset", opt->preset, "Start from a named parameter set")
                     ->check(CLI::IsMember(model::PresetNames()));
  auto* params = sub->add_option("--params", opt->params_file,
                                 "Start from a parameter file (data_schema/params.schema.json)")
                     ->check(CLI::ExistingFile);
  preset->excludes(params);
  sub->add_option("--mass-kg", opt->mass_kg, "Slider mass m [kg], > 0");
  sub->add_option("--load-N", opt->load_N, "Load F [N], > 0");
  sub->add_option("--speed-m-s", opt->speed_m_s, "Sliding speed v_s [m/s], > 0");
  sub->add_option("--xi-deg", opt->xi_deg, "Sawtooth angle xi [deg], 0 < xi < 90");
  sub->add_option("--eps", opt->eps, "Coefficient of restitution, 0 <= eps < 1");
  sub->add_option("--kl", opt->kl, "Height over width k_l = l/w, >= 0");
  sub->add_option("--kr", opt->kr, "Contact offset over width k_r = r/w, 0 <= k_r <= 0.5");
  sub->add_option("--width-m", opt->width_m, "Slider width w [m], > 0");
  sub->add_flag("--json", opt->json, "Print one JSON object (SI units)");
  sub->add_option("-o,--output", opt->output, "Write to this file (atomically) instead of stdout");
  sub->callback([opt, io] { RunPredict(*opt, io); });
}

}  // namespace roughvib::cli
