// Impacts by Poisson's law with Coulomb friction (paper Section 4.1; Pfeiffer & Glocker 1996).
// Compression: the closed contacts' normal velocities are driven to zero where they would
// penetrate; expansion: each normal impulse grows by eps_N times its compression impulse, plus
// whatever keeps the contacts from approaching. With several contacts both phases are LCPs;
// with one contact both reduce to a scalar law solved in closed form.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "sim/engine.h"
#include "sim/internal/flight.h"

namespace roughvib::sim::internal {

// Kinematics of p closed contacts (Eqs. (32)-(34)): gdot_N = W_N^T qdot + wN_hat,
// gdot_T = W_T^T qdot + wT_hat.
struct ContactSet {
  Eigen::MatrixXd W_N, W_T;        // dof x p
  Eigen::VectorXd wN_hat, wT_hat;  // p: the surface's own motion seen along n and t
};

struct ImpactLaw {
  double eps_N = 0, eps_T = 0, mu = 0;
  double lcp_tolerance = 1e-10;  // LcpOptions::tolerance
};

struct ImpactOutcome {
  Eigen::VectorXd qdot_E;
  Eigen::VectorXd LN_C, LT_C, LN_E, LT_E;  // compression / expansion impulses per contact
  Eigen::VectorXd gN_E;                    // normal relative velocities after the impact
  int lcp_size = 0;                        // 0 when the scalar law was used
  int pivots = 0;
  double residual = 0;  // worst LcpResidual of the two phases
  int sticks = 0;       // contacts sticking at the end of compression
  std::string failure;  // empty = every post-impact check passed
};

// qdot_S: generalised velocities before the impact; Minv: diagonal of M^-1.
// A single contact uses the scalar law (exact: the stick/slide case analysis is the LCP's
// solution for p = 1); several use Lemke. The checks after the impact (no contact approaching,
// impulses >= 0, friction inside the cone) fill `failure` instead of throwing.
ImpactOutcome ResolveImpact(const Eigen::VectorXd& qdot_S, const Eigen::VectorXd& Minv,
                            const ContactSet& c, const ImpactLaw& law);

// The impact log's entry for one resolved impact at t_s of the contacts `active` (indices into
// the scene's contact points): total normal / tangential impulses per contact (compression +
// expansion, N s), LCP size and pivots, the deepest interpenetration at detection [m] and the
// velocities after the impact; `pre` is the state at the impact and gap_m each contact's gap on
// the true profile.
ImpactRecord MakeImpactRecord(double t_s, const std::vector<int>& active, const ImpactOutcome& out,
                              double penetration_m, const State& pre, std::vector<double> gap_m,
                              double xdot_after_m_s, double phidot_after_rad_s);

}  // namespace roughvib::sim::internal
