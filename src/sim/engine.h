// Event-driven nonsmooth simulation of Section 4: free flight between impacts (closed form or
// RK4), the next contact located on the moving counter surface, impacts by Poisson's law with
// Coulomb friction (scalar for one contact, LCPs solved by Lemke for several).
#pragma once
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/progress.h"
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
  kWallBudget,         // SimulateOptions::max_wall_s reached before duration_s
  kImpactCheckFailed,  // a post-impact check failed (contact approaching, impulse < 0, friction
                       // outside the cone, an LCP Lemke could not solve); message dumps the state
};
const char* RegimeName(Regime r);  // "bouncing", "no-impacts", "persistent-contact", "zeno",
                                   // "unstable-rotation", "impact-budget",
                                   // "wall-time-budget", "impact-check-failed"

// Zeno accumulation (impacts with flights shrinking geometrically towards zero, e.g. a corner
// settling on a facet under the load):
//   kStop     end the run in regime zeno (or persistent-contact when the contacts leave with no
//             separation velocity): the honest answer for Sections 2-4.3's validation scenes;
//   kSustain  hold the points in sustained contact, Moreau-like: plastic impacts and no new
//             contact search for them before numerics.rk4_step_s, the penetration projected out;
//             the run goes on (what Section 4.4's rough ensembles need). The run reports how
//             many phases were held.
enum class ZenoRule { kStop, kSustain };
// A multi-contact impact whose frictional LCP has no solution (Lemke ends on a secondary ray:
// Glocker's frictional impact LCP can be infeasible for some contact geometries):
//   kStop          end the run in regime impact-check-failed, the state dumped;
//   kFrictionless  resolve that impact without friction, count it and warn.
enum class InfeasibleFrictionRule { kStop, kFrictionless };

struct SimulateOptions {
  Progress* progress = nullptr;  // progress of the run (null: silent; the CLI draws it on a tty)
  bool keep_series = true;       // fill SimulationResult::series (else only the summary)
  // Bounded work (issue 34; sim/limits.h). Memory: everything a run keeps (the time series,
  // reserved before the run; the impact log, counted as it grows; kBaselineBytes for the
  // process), estimated before the run from duration_s, output.sample_rate_Hz,
  // output.channels and (where the closed form gives the impact rate) output.impacts; a run
  // past this is refused before it starts, and a log that passes its share during the run
  // ends it with roughvib::Error naming output.impacts. 2 GiB: issue 34's "under 2 GiB each".
  double max_memory_bytes = 2.0 * (1u << 30);
  // Copies of the series the caller makes after the run (the CLI's spectra and run file),
  // counted in the budget as series_copies x the series' bytes.
  double series_copies = 0;
  // Fixed steps (RK4 flights, tolerance event searches: duration_s / numerics.rk4_step_s in
  // all) a run may take; past this it is refused before it starts. 2e9 steps: ~10-20 s.
  double max_steps = 2e9;
  // Wall time [s] after which the run ends in regime wall-time-budget (0: no limit). The CLI's
  // `simulate` sets 50 s (--max-wall-s); library callers (studies, ensembles) set their own.
  double max_wall_s = 0;
  // An impact rate that cannot reach duration_s within numerics.max_impacts ends the run
  // early in regime impact-budget once this many impacts (or max_impacts / 1000, the larger)
  // project past it: impacts x duration_s / t > max_impacts (a 1e-12 kg ball bouncing at
  // 5e11 Hz stops in milliseconds rather than after 5e7 impacts).
  long rate_check_impacts = 10'000;
  bool point_energy = false;  // rough scenes: book W_i per contact point (also on with wear)
  // Absent: the scene kind's default, kStop for single and pair contacts, kSustain for a rough
  // contact profile (and, for infeasible friction, kFrictionless there).
  std::optional<ZenoRule> zeno;
  std::optional<InfeasibleFrictionRule> infeasible_friction;
};

// One impact: compression and expansion phases at one instant.
struct ImpactRecord {
  double t_s = 0;
  std::vector<int> contacts;       // indices of the closed contacts in the impact
  std::vector<double> normal_N_s;  // total normal impulse per contact (compression + expansion)
  std::vector<double> tangential_N_s;
  int lcp_size = 0;             // 0 = scalar Poisson law
  int pivots = 0;               // Lemke pivots, both phases
  double penetration_m = 0;     // deepest interpenetration at the impact
  double x_m = 0, phi_rad = 0;  // the body's position at the impact (it does not jump)
  std::vector<double> gap_m;    // per contact: its gap on the true counter surface at the
                                // impact (negative: interpenetration), the post-check's value
  double xdot_after_m_s = 0;
  double phidot_after_rad_s = 0;
  int sticks = 0;  // contacts sticking at the end of compression
};

struct SimulationSummary {
  Regime regime = Regime::kBouncing;
  double regime_time_s = 0;  // when a stopping regime began (else duration)
  std::string message;       // what happened, in words
  long impacts = 0;
  double max_penetration_m = 0;      // deepest interpenetration at any impact, every event mode
  long penetration_exceedances = 0;  // impacts deeper than numerics.penetration_tolerance_m
  double max_contact_gap_m = 0;      // largest gap of a closed contact above the true surface
  double wall_s = 0;
  double simulated_s = 0;
  // Means over the impacts in the second half of the run (empty if there were none).
  std::optional<double> impact_period_s;  // mean interval between consecutive impacts
  std::optional<double> xdot_E_m_s;       // mean xdot just after an impact
  bool periodic = false;           // impact intervals constant to 1e-6 relative (second half)
  std::vector<std::string> built;  // the parts compiled into this run
  std::map<int, long> lcp_sizes;   // LCP size -> how many phases used it
  long lcp_pivots = 0;
  double max_lcp_residual = 0;
  long sticks = 0;
  long cliff_crossings = 0;            // contact points passing a sawtooth cliff backwards, below
                                       // its top (no vertical-face impact is modelled)
  long sustained_contact_phases = 0;   // ZenoRule::kSustain: Zeno accumulations held
  long sustained_contact_impacts = 0;  // and the plastic impacts they took
  long frictionless_fallbacks = 0;     // InfeasibleFrictionRule::kFrictionless: impacts resolved so
  double projected_m = 0;              // total upward position projection (rough scenes) [m]
  std::vector<std::string> warnings;
  nlohmann::json profiles;           // rough scenes: achieved profile statistics (else null)
  long max_concurrent_contacts = 0;  // rough scenes: the largest contact set of one impact
};

// Unit of a time-series channel: x [m], phi [rad], xdot [m/s], phidot [rad/s]; "" otherwise.
const char* ChannelUnit(std::string_view channel);

struct TimeSeries {
  double dt_s = 0;                                      // uniform sampling, t_k = k dt_s
  std::map<std::string, std::vector<double>> channels;  // only the requested ones
};

struct SimulationResult {
  SimulationSummary summary;
  TimeSeries series;
  std::vector<ImpactRecord> impacts;  // only with output.impacts
  // Rough scenes with energy bookkeeping: W_i, the mechanical energy dissipated at slider point
  // i over the run [J] (derivation in sim/rough.h); sums to the energy lost in the impacts.
  std::vector<double> point_energy_J;
};

SimulationResult Simulate(const Scene& scene, const SimulateOptions& options = {});

// The summary as the `simulate --json` contract: impacts, max_penetration_m, regime, wall_s,
// impact_period_s, xdot_E_m_s, built, ... (peaks are added by the caller that owns spectra).
nlohmann::json ToJson(const SimulationSummary& s);

}  // namespace roughvib::sim
