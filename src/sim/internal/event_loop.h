// The event loop of Section 4's simulator, shared by every scene: fly to the next contact,
// sample the flight, resolve the impact (Poisson's law with Coulomb friction, Pfeiffer and
// Glocker's LCPs for several contacts), book the statistics, apply the stop rules. What differs
// between scenes is a ContactModel: where the contact points are, how the next contact is found
// on the counter surface, and the kinematics of the closed contacts.
#pragma once
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "sim/engine.h"
#include "sim/internal/flight.h"
#include "sim/internal/impact.h"

namespace roughvib::sim::internal {

// "Never" for times and distances (one definition for the event loop and both contact models).
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// The next contact found by a search: after `tau` seconds of flight, point `who` (-1 when the
// search does not say) closes; `penetration_m` is the interpenetration there (tolerance events).
struct Hit {
  double tau = 0;
  int who = -1;
  double penetration_m = 0;
};

// Points held in sustained contact (ZenoRule::kSustain): they look for their next contact only
// after `t_min_s` of flight. Empty when none is held.
struct HeldContacts {
  const std::vector<char>* held = nullptr;  // per contact point, nonzero = held
  double t_min_s = 0;
  bool Holds(int i) const { return held && (*held)[static_cast<std::size_t>(i)]; }
};

class ContactModel {
 public:
  virtual ~ContactModel() = default;
  virtual int dof() const = 0;                         // 1 (x) or 2 (x, phi)
  virtual int points() const = 0;                      // contact points
  virtual std::vector<std::string> Built() const = 0;  // the parts compiled in, for the summary
  // The state at t = 0 (the closed-form steady state just after an impact, or the scene's
  // explicit one), placing the counter surface. Throws ConfigError when there is no steady state.
  virtual State Initial() = 0;
  // Earliest contact within `horizon` seconds of flight from s0 at absolute time t0 (exact event
  // location to rounding), or none.
  virtual std::optional<Hit> NextContact(const State& s0, double t0, double horizon,
                                         const HeldContacts& held) = 0;
  // Signed gap [m] of the lowest point at `s` and time t on the true profile, and whether that
  // point approaches the surface: what the paper's fixed-step event search tests.
  virtual double WorstGap(const State& s, double t, bool* approaching) const = 0;
  // The contacts closed in `pre` at time t (within `contact_tolerance_m`, or the closest one
  // when none is: the search stopped within rounding of the surface) and the deepest
  // interpenetration [m] among them.
  virtual std::vector<int> Closed(const State& pre, double t, const Hit& hit,
                                  double contact_tolerance_m, double* deepest_m) const = 0;
  // Signed gap [m] of contact point `point` at `s` and time t on the true counter surface: its
  // height above the surface at its own abscissa (negative: interpenetration). Evaluated from
  // the profile itself, not from the piece an event search extended, so the loop can check
  // every impact with it (RunEventLoop's post-check).
  virtual double TrueGap(const State& s, double t, int point) const = 0;
  // Jacobians and the surface's own velocity at the closed contacts `active` (Section 4.1).
  virtual ContactSet Kinematics(const State& pre, const std::vector<int>& active,
                                double t) const = 0;
  // After a resolved impact (e.g. booking each point's dissipated energy, sim/rough.h).
  virtual void Impacted(const Eigen::VectorXd& qdot_S, const Eigen::VectorXd& Minv,
                        const ContactSet& cs, const ImpactOutcome& out,
                        const std::vector<int>& active, SimulationResult& result) {
    (void)qdot_S, (void)Minv, (void)cs, (void)out, (void)active, (void)result;
  }
  // At the end of the run: the model's own statistics and warnings.
  virtual void Finish(SimulationResult& result) const { (void)result; }
};

// What the loop does where scenes need different behaviour (SimulateOptions sets them; each
// scene kind has a default, engine.h).
struct LoopPolicy {
  ZenoRule zeno = ZenoRule::kStop;
  InfeasibleFrictionRule infeasible_friction = InfeasibleFrictionRule::kStop;
  // Move the body up by the interpenetration after each impact. Rough scenes need it: a
  // sustained contact penetrates up to Kz t_min^2 / 2 between its impacts. The two-contact
  // scenes locate contacts to rounding and keep the paper's method as published (no projection).
  bool project_penetration = false;
};

// Runs `scene` with `model` to duration_s or a stopping regime (engine.h, Regime).
SimulationResult RunEventLoop(const Scene& scene, const SimulateOptions& options,
                              ContactModel& model, const Flight& flight, const LoopPolicy& policy);

// The paper's fixed-step event search: steps of `step_s` over the flight, halved until the
// worst interpenetration is within `tolerance_m` (stopping at 1e-18 s). Returns the flight time
// and sets *penetration_m.
std::optional<Hit> ToleranceEventSearch(const ContactModel& model, const Flight& flight,
                                        const State& s0, double t0, double horizon, double step_s,
                                        double tolerance_m);

}  // namespace roughvib::sim::internal
