// The two contact models the event loop runs (event_loop.h): a point or two contact points on
// the idealised surface or a sawtooth (Sections 2-4.3), and a rough contact profile on a
// periodic rough counter surface (Section 4.4).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "model/closed_form.h"
#include "sim/internal/event_loop.h"
#include "sim/rough.h"

namespace roughvib::sim::internal {

std::unique_ptr<ContactModel> MakePointContacts(const Scene& scene, const Flight& flight);
// `point_energy`: book W_i per slider point (also on when the scene has wear cycles).
std::unique_ptr<ContactModel> MakeProfileContacts(const Scene& scene, const Flight& flight,
                                                  RoughProfiles profiles, bool point_energy);

// Section 4.3's steady state just after an impact in the small-angle closed forms, Eqs. (22),
// (24), (25): phi_E, xdot_E, phidot_E (x is placed by the model). Throws ConfigError naming
// initial.kind when the closed form has no steady rocking orbit.
State SmallAngleSteadyState(const Scene& scene, const model::ClosedFormResult& cf);

// The impact parts a run builds, for SimulationSummary::built: Poisson's law with or without
// Coulomb friction, the scalar law (one contact), the Lemke LCPs when several contacts can close
// at once, tangential unknowns with friction.
void AddImpactBuilt(const Scene& scene, bool several_contacts, std::vector<std::string>& built);

// "outputs:x,phi,...,impact-log": the outputs a run builds, for SimulationSummary::built.
std::string OutputsBuilt(const Scene& scene);

}  // namespace roughvib::sim::internal
