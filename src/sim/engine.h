// Event-driven nonsmooth simulation of Section 4: free flight between impacts (closed form or
// RK4), the next contact located on the moving counter surface, impacts by Poisson's law with
// Coulomb friction (scalar for one contact, LCPs solved by Lemke for several).
#pragma once
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scene.h"

namespace roughvib::sim {

// How a run ended. Every run ends in one of these; none is a silent budget.
enum class Regime {
  kBouncing,           // ran to duration_s with impacts (periodic or not: see `periodic`)
  kNoImpacts,          // the body never came back to the surface within duration_s
  kPersistentContact,  // a contact stayed closed after an impact (zero separation velocity)
  kZeno,               // impacts accumulated: flights shrinking geometrically towards zero
  kUnstableRotation,   // |phi| exceeded pi/4: the slider tips over (paper: k_l > 0.5, mu > 0.5)
  kImpactBudget,       // numerics.max_impacts reached before duration_s
  kImpactCheckFailed,  // a post-impact check failed (contact approaching, impulse < 0, friction
                       // outside the cone, an LCP Lemke could not solve); message dumps the state
};
const char* RegimeName(Regime r);  // "bouncing", "no-impacts", "persistent-contact", "zeno",
                                   // "unstable-rotation", "impact-budget",
                                   // "impact-check-failed"

struct SimulateOptions {
  bool progress = false;        // progress bar on stderr (the CLI sets it when stderr is a tty)
  bool keep_series = true;      // fill SimulationResult::series (else only the summary)
  bool point_energy = false;    // rough scenes: book W_i per contact point (also on with wear)
};

// One impact: compression and expansion phases at one instant.
struct ImpactRecord {
  double t_s = 0;
  std::vector<int> contacts;        // indices of the closed contacts in the impact
  std::vector<double> normal_N_s;   // total normal impulse per contact (compression + expansion)
  std::vector<double> tangential_N_s;
  int lcp_size = 0;                 // 0 = scalar Poisson law
  int pivots = 0;                   // Lemke pivots, both phases
  double penetration_m = 0;         // deepest interpenetration at the impact
  double xdot_after_m_s = 0;
  double phidot_after_rad_s = 0;
  int sticks = 0;                   // contacts sticking at the end of compression
};

struct SimulationSummary {
  Regime regime = Regime::kBouncing;
  double regime_time_s = 0;         // when a stopping regime began (else duration)
  std::string message;              // what happened, in words
  long impacts = 0;
  double max_penetration_m = 0;
  double wall_s = 0;
  double simulated_s = 0;
  // Means over the impacts in the second half of the run (empty if there were none).
  std::optional<double> impact_period_s;  // mean interval between consecutive impacts
  std::optional<double> xdot_E_m_s;       // mean xdot just after an impact
  bool periodic = false;            // impact intervals constant to 1e-6 relative (second half)
  std::vector<std::string> built;   // the parts compiled into this run
  std::map<int, long> lcp_sizes;    // LCP size -> how many phases used it
  long lcp_pivots = 0;
  double max_lcp_residual = 0;
  long sticks = 0;
  long cliff_crossings = 0;         // contact points passing a sawtooth cliff backwards, below
                                    // its top (no vertical-face impact is modelled)
  std::vector<std::string> warnings;
  nlohmann::json profiles;          // rough scenes: achieved profile statistics (else null)
  long max_concurrent_contacts = 0; // rough scenes: the largest contact set of one impact
};

struct TimeSeries {
  double dt_s = 0;                  // uniform sampling, t_k = k dt_s
  std::map<std::string, std::vector<double>> channels;  // only the requested ones
};

struct SimulationResult {
  SimulationSummary summary;
  TimeSeries series;
  std::vector<ImpactRecord> impacts;   // only with output.impacts
  // Rough scenes with energy bookkeeping: W_i, the mechanical energy dissipated at slider point
  // i over the run [J] (derivation in sim/rough.h); sums to the energy lost in the impacts.
  std::vector<double> point_energy_J;
};

SimulationResult Simulate(const Scene& scene, const SimulateOptions& options = {});

// The summary as the `simulate --json` contract: impacts, max_penetration_m, regime, wall_s,
// impact_period_s, xdot_E_m_s, built, ... (peaks are added by the caller that owns spectra).
nlohmann::json ToJson(const SimulationSummary& s);

}  // namespace roughvib::sim
