// The energy each contact point dissipates in an impact: W_i of Eq. (39), the driver of run-in
// wear (derivation in sim/rough.h).
#pragma once
#include <vector>

#include <Eigen/Dense>

#include "sim/internal/impact.h"

namespace roughvib::sim::internal {

// Adds to W[active[k]] the work -sum_phases Lambda_k . (g_dot_start,k + g_dot_end,k) / 2 [J] of
// contact k over the impact's compression and expansion phases (>= 0 per phase and contact).
// qdot_S: velocities before the impact; Minv: diagonal of M^-1.
inline void AddPointEnergies(const Eigen::VectorXd& qdot_S, const Eigen::VectorXd& Minv,
                             const ContactSet& cs, const ImpactOutcome& out,
                             const std::vector<int>& active, std::vector<double>& W) {
  const Eigen::VectorXd& qd = qdot_S;
  const Eigen::VectorXd gN_S = cs.W_N.transpose() * qd + cs.wN_hat;
  const Eigen::VectorXd gT_S = cs.W_T.transpose() * qd + cs.wT_hat;
  const Eigen::VectorXd qd_C = qd + Minv.asDiagonal() * (cs.W_N * out.LN_C + cs.W_T * out.LT_C);
  const Eigen::VectorXd gN_C = cs.W_N.transpose() * qd_C + cs.wN_hat;
  const Eigen::VectorXd gT_C = cs.W_T.transpose() * qd_C + cs.wT_hat;
  const Eigen::VectorXd gN_E = cs.W_N.transpose() * out.qdot_E + cs.wN_hat;
  const Eigen::VectorXd gT_E = cs.W_T.transpose() * out.qdot_E + cs.wT_hat;
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(active.size()); ++k) {
    const double w = -(out.LN_C(k) * (gN_S(k) + gN_C(k)) + out.LT_C(k) * (gT_S(k) + gT_C(k)) +
                       out.LN_E(k) * (gN_C(k) + gN_E(k)) + out.LT_E(k) * (gT_C(k) + gT_E(k))) /
                     2;
    W[static_cast<std::size_t>(active[static_cast<std::size_t>(k)])] += w;
  }
}

}  // namespace roughvib::sim::internal
