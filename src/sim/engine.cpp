#include "sim/engine.h"

#include <memory>

#include "common/errors.h"
#include "common/format.h"
#include "common/json_optional.h"
#include "model/closed_form.h"
#include "sim/internal/contact_models.h"
#include "sim/limits.h"
#include "sim/rough.h"

namespace roughvib::sim {

const char* RegimeName(Regime r) {
  switch (r) {
    case Regime::kBouncing:
      return "bouncing";
    case Regime::kNoImpacts:
      return "no-impacts";
    case Regime::kPersistentContact:
      return "persistent-contact";
    case Regime::kZeno:
      return "zeno";
    case Regime::kUnstableRotation:
      return "unstable-rotation";
    case Regime::kImpactBudget:
      return "impact-budget";
    case Regime::kWallBudget:
      return "wall-time-budget";
    case Regime::kImpactCheckFailed:
      return "impact-check-failed";
  }
  return "?";
}

const char* ChannelUnit(std::string_view channel) {
  if (channel == "x") return "m";
  if (channel == "phi") return "rad";
  if (channel == "xdot") return "m/s";
  if (channel == "phidot") return "rad/s";
  return "";
}

namespace internal {

State SmallAngleSteadyState(const Scene& scene, const model::ClosedFormResult& cf) {
  if (!cf.phi_E_small_angle_rad || !cf.xdot_E_rocking_m_s)
    throw ConfigError(scene.source, "initial.kind",
                      std::string("the closed form has no steady rocking orbit (") +
                          model::RegimeName(cf.regime) + "): give an explicit initial state");
  State s;
  s.phi = *cf.phi_E_small_angle_rad;
  s.xd = *cf.xdot_E_rocking_m_s;
  s.phid = *cf.phidot_E_rad_s;
  return s;
}

void AddImpactBuilt(const Scene& scene, bool several_contacts, std::vector<std::string>& built) {
  const bool friction = scene.friction > 0;
  built.push_back(friction ? "impact:poisson-coulomb" : "impact:poisson-frictionless");
  built.push_back("impact:scalar-law");
  if (several_contacts)
    built.push_back(friction ? "impact:lcp-lemke-normal+friction" : "impact:lcp-lemke-normal");
  if (friction) built.push_back("tangential-unknowns");
}

std::string OutputsBuilt(const Scene& scene) {
  std::string outs = "outputs:";
  for (const auto& c : scene.output.channels) outs += c + ",";
  if (scene.output.impacts) outs += "impact-log,";
  outs.pop_back();
  return outs;
}

}  // namespace internal

SimulationResult Simulate(const Scene& scene, const SimulateOptions& options) {
  scene.Validate();
  CheckRunLimits(scene, options);  // memory and fixed steps, before anything is kept
  const internal::Flight flight(scene.load_N / scene.body.mass_kg,
                                scene.numerics.flight == FlightMethod::kRk4,
                                scene.numerics.rk4_step_s);
  internal::LoopPolicy policy;
  std::unique_ptr<internal::ContactModel> model;
  if (scene.rough()) {  // Section 4.4
    model =
        internal::MakeProfileContacts(scene, flight, RealiseProfiles(scene), options.point_energy);
    policy.zeno = ZenoRule::kSustain;
    policy.infeasible_friction = InfeasibleFrictionRule::kFrictionless;
  } else {  // Sections 2-4.3
    model = internal::MakePointContacts(scene, flight);
    policy.zeno = ZenoRule::kStop;
    policy.infeasible_friction = InfeasibleFrictionRule::kStop;
  }
  if (options.zeno) policy.zeno = *options.zeno;
  if (options.infeasible_friction) policy.infeasible_friction = *options.infeasible_friction;
  // Sustained contact penetrates between its impacts; the projection belongs to it.
  policy.project_penetration = policy.zeno == ZenoRule::kSustain;
  return internal::RunEventLoop(scene, options, *model, flight, policy);
}

nlohmann::json ToJson(const SimulationSummary& s) {
  nlohmann::json sizes = nlohmann::json::object();
  for (const auto& [k, v] : s.lcp_sizes) sizes[std::to_string(k)] = v;
  nlohmann::json j = {{"regime", RegimeName(s.regime)},
                      {"regime_time_s", s.regime_time_s},
                      {"message", s.message},
                      {"impacts", s.impacts},
                      {"max_penetration_m", s.max_penetration_m},
                      {"penetration_exceedances", s.penetration_exceedances},
                      {"max_contact_gap_m", s.max_contact_gap_m},
                      {"wall_s", s.wall_s},
                      {"simulated_s", s.simulated_s},
                      {"impact_period_s", JsonOrNull(s.impact_period_s)},
                      {"xdot_E_m_s", JsonOrNull(s.xdot_E_m_s)},
                      {"periodic", s.periodic},
                      {"built", s.built},
                      {"lcp_sizes", sizes},
                      {"lcp_pivots", s.lcp_pivots},
                      {"max_lcp_residual", s.max_lcp_residual},
                      {"sticks", s.sticks},
                      {"cliff_crossings", s.cliff_crossings},
                      {"warnings", s.warnings}};
  if (!s.profiles.is_null()) {
    j["profiles"] = s.profiles;
    j["max_concurrent_contacts"] = s.max_concurrent_contacts;
  }
  return j;
}

}  // namespace roughvib::sim
