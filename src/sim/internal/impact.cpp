#include "sim/internal/impact.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "sim/lcp.h"

namespace roughvib::sim::internal {

namespace {

struct Phase {
  Eigen::VectorXd LN, LT;
  int pivots = 0;
  double residual = 0;
  std::string failure;
};

struct Delassus {
  Eigen::MatrixXd NN, NT, TN, TT;  // G = W^T M^-1 W blocks
};

Delassus MakeDelassus(const Eigen::VectorXd& Minv, const ContactSet& c, bool friction) {
  Delassus G;
  const Eigen::MatrixXd MiWN = Minv.asDiagonal() * c.W_N;
  G.NN = c.W_N.transpose() * MiWN;
  if (friction) {
    const Eigen::MatrixXd MiWT = Minv.asDiagonal() * c.W_T;
    G.NT = c.W_N.transpose() * MiWT;
    G.TN = c.W_T.transpose() * MiWN;
    G.TT = c.W_T.transpose() * MiWT;
  }
  return G;
}

// One contact. Finds (LN >= 0, LT) with gN + GNN LN + GNT LT >= 0 complementary to LN, and
// Coulomb's law on the tangential velocity gT + GTN LN + GTT LT: stick if |LT| <= mu LN with zero
// tangential velocity, else LT = -sign(gT_end) mu LN. These three cases exhaust the 1-contact
// LCP (3 x 3 in Glocker's form); the first consistent one is its solution.
Phase ScalarPhase(double gN, double gT, const Delassus& G, double mu, bool friction) {
  Phase p;
  p.LN = Eigen::VectorXd::Zero(1);
  p.LT = Eigen::VectorXd::Zero(1);
  if (gN >= 0) return p;  // not approaching: no impulse needed
  const double nn = G.NN(0, 0);
  if (!friction) {
    p.LN(0) = -gN / nn;
    return p;
  }
  const double nt = G.NT(0, 0), tn = G.TN(0, 0), tt = G.TT(0, 0);
  // Stick: both relative velocities zero.
  const double det = nn * tt - nt * tn;
  if (det > 0) {
    const double LN = (-gN * tt + gT * nt) / det;
    const double LT = (-gT * nn + gN * tn) / det;
    if (LN >= 0 && std::fabs(LT) <= mu * LN) {
      p.LN(0) = LN;
      p.LT(0) = LT;
      return p;
    }
  }
  // Slide in direction sigma (+1: body moves along +t relative to the surface).
  for (double sigma : {gT >= 0 ? 1.0 : -1.0, gT >= 0 ? -1.0 : 1.0}) {
    const double a = nn - sigma * mu * nt;
    if (a <= 0) continue;
    const double LN = -gN / a;
    const double gT_end = gT + (tn - sigma * mu * tt) * LN;
    if (sigma * gT_end >= -1e-12 * (std::fabs(gT) + std::fabs(gN))) {
      p.LN(0) = LN;
      p.LT(0) = -sigma * mu * LN;
      return p;
    }
  }
  p.failure = "no consistent stick/slide case for a single frictional contact";
  return p;
}

// Several contacts: Glocker's LCP. Without friction z = LN, w = gN_end.
// With friction (per contact: LR = mu LN + LT >= 0 | gT+ >= 0, LL = mu LN - LT >= 0 | gT- >= 0):
//   z = (LN, LR, gT-),  w = (gN, gT+, LL) = A z + q,
//   A = [[GNN - GNT mu, GNT, 0], [GTN - GTT mu, GTT, I], [2 mu, -I, 0]],  q = (gN, gT, 0).
//
// The LCP is solved in units of the impact: velocities over V (the largest approach or sliding
// velocity), impulses over P = V / max diag(G_NN). Complementarity is unchanged by such positive
// diagonal scalings, but Lemke's covering vector and pivot tolerances are not unit-free: with a
// 1e-9 kg body G reaches 1e14 and q 1e-4, and unscaled the ratio tests misjudge.
Phase LcpPhase(const Eigen::VectorXd& gN, const Eigen::VectorXd& gT, const Delassus& G, double mu,
               bool friction, double tol) {
  Phase p;
  const Eigen::Index n = gN.size();
  LcpOptions opt;
  opt.tolerance = tol;
  const double V = std::max(gN.cwiseAbs().maxCoeff(), friction ? gT.cwiseAbs().maxCoeff() : 0.0);
  const double Gs = G.NN.diagonal().cwiseAbs().maxCoeff();
  if (!(V > 0) || !(Gs > 0)) {  // nothing approaches: no impulse
    p.LN = p.LT = Eigen::VectorXd::Zero(n);
    return p;
  }
  const double P = V / Gs;
  if (!friction) {
    const LcpResult r = SolveLcp(G.NN / Gs, gN / V, opt);
    p.pivots = r.pivots;
    p.residual = r.residual;
    p.LN = r.z * P;
    p.LT = Eigen::VectorXd::Zero(n);
    if (r.status != LcpStatus::kSolved)
      p.failure = "normal LCP (size " + std::to_string(n) + "): " + r.message;
    return p;
  }
  // z' = (LN / P, LR / P, gT- / V), w' = (gN / V, gT+ / V, LL / P).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  A.block(0, 0, n, n) = (G.NN - mu * G.NT) / Gs;
  A.block(0, n, n, n) = G.NT / Gs;
  A.block(n, 0, n, n) = (G.TN - mu * G.TT) / Gs;
  A.block(n, n, n, n) = G.TT / Gs;
  A.block(n, 2 * n, n, n) = Eigen::MatrixXd::Identity(n, n);
  A.block(2 * n, 0, n, n) = 2 * mu * Eigen::MatrixXd::Identity(n, n);
  A.block(2 * n, n, n, n) = -Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd q(3 * n);
  q << gN / V, gT / V, Eigen::VectorXd::Zero(n);
  const LcpResult r = SolveLcp(A, q, opt);
  p.pivots = r.pivots;
  p.residual = r.residual;
  p.LN = r.z.head(n) * P;
  p.LT = r.z.segment(n, n) * P - mu * p.LN;
  if (r.status != LcpStatus::kSolved)
    p.failure = "frictional LCP (size " + std::to_string(3 * n) + "): " + r.message;
  return p;
}

}  // namespace

ImpactOutcome ResolveImpact(const Eigen::VectorXd& qdot_S, const Eigen::VectorXd& Minv,
                            const ContactSet& c, const ImpactLaw& law) {
  ImpactOutcome out;
  const Eigen::Index p = c.W_N.cols();
  const bool friction = law.mu > 0;
  const Delassus G = MakeDelassus(Minv, c, friction);
  const bool scalar = p == 1;
  out.lcp_size = scalar ? 0 : static_cast<int>(friction ? 3 * p : p);

  auto phase = [&](const Eigen::VectorXd& gN, const Eigen::VectorXd& gT) {
    return scalar ? ScalarPhase(gN(0), friction ? gT(0) : 0.0, G, law.mu, friction)
                  : LcpPhase(gN, gT, G, law.mu, friction, law.lcp_tolerance);
  };

  // Compression, Eqs. (31)-(36): gdot_S = W^T qdot_S + w_hat (Eq. (34) at the start), then the
  // LCP y = A x + b, y, x >= 0, y^T x = 0 (Eqs. (35), (36)) for the compression impulses.
  const Eigen::VectorXd gN_S = c.W_N.transpose() * qdot_S + c.wN_hat;
  const Eigen::VectorXd gT_S =
      friction ? Eigen::VectorXd(c.W_T.transpose() * qdot_S + c.wT_hat) : Eigen::VectorXd::Zero(p);
  const Phase comp = phase(gN_S, gT_S);
  out.LN_C = comp.LN;
  out.LT_C = comp.LT;
  Eigen::VectorXd dq = c.W_N * comp.LN;
  if (friction) dq += c.W_T * comp.LT;
  const Eigen::VectorXd qdot_C =
      qdot_S + Minv.asDiagonal() * dq;  // Eq. (31): M (qdot_C - qdot_S) = W I_C
  const Eigen::VectorXd gN_C = c.W_N.transpose() * qdot_C + c.wN_hat;
  if (friction) {
    for (Eigen::Index i = 0; i < p; ++i)
      if (comp.LN(i) > 0 && std::fabs(comp.LT(i)) < law.mu * comp.LN(i) * (1 - 1e-9)) ++out.sticks;
  }

  // Expansion, Eq. (37) solved as an LCP (Section 4.1.2): LN_E = eps_N LN_C + LN_A, LT_E = eps_T
  // LT_C + LT_A, with (LN_A, LT_A) obeying the compression phase's complementarity at the
  // velocities the restitution impulses produce.
  Eigen::VectorXd dq_R = c.W_N * (law.eps_N * comp.LN);
  if (friction) dq_R += c.W_T * (law.eps_T * comp.LT);
  const Eigen::VectorXd qdot_R = qdot_C + Minv.asDiagonal() * dq_R;
  const Eigen::VectorXd gN_R = c.W_N.transpose() * qdot_R + c.wN_hat;
  const Eigen::VectorXd gT_R =
      friction ? Eigen::VectorXd(c.W_T.transpose() * qdot_R + c.wT_hat) : Eigen::VectorXd::Zero(p);
  const Phase exp = phase(gN_R, gT_R);
  out.LN_E = law.eps_N * comp.LN + exp.LN;
  out.LT_E = law.eps_T * comp.LT + exp.LT;
  Eigen::VectorXd dq_A = c.W_N * exp.LN;
  if (friction) dq_A += c.W_T * exp.LT;
  out.qdot_E = qdot_R + Minv.asDiagonal() * dq_A;  // Eq. (37): M (qdot_E - qdot_C) = W I_E
  out.gN_E = c.W_N.transpose() * out.qdot_E + c.wN_hat;
  out.pivots = comp.pivots + exp.pivots;
  out.residual = std::max(comp.residual, exp.residual);

  // Post-impact checks. Velocity tolerance: the LCPs are solved to lcp_tolerance relative to
  // |q|, i.e. to the approach velocities; 1e-8 of the largest leaves two orders of room.
  out.failure = !comp.failure.empty() ? comp.failure : exp.failure;
  if (out.failure.empty()) {
    // Rounding in gdot = W^T qdot + w_hat is relative to its terms, not to their sum (which
    // can cancel to ~0 for a grazing contact): scale by |W|^T |qdot| + |w_hat|.
    const Eigen::VectorXd terms =
        c.W_N.cwiseAbs().transpose() * qdot_S.cwiseAbs() + c.wN_hat.cwiseAbs();
    const double vscale =
        gN_S.cwiseAbs().maxCoeff() + gT_S.cwiseAbs().maxCoeff() + terms.maxCoeff();
    const double vtol = 1e-8 * vscale;
    std::ostringstream why;
    for (Eigen::Index i = 0; i < p; ++i) {
      const double lscale = 1e-8 * (std::fabs(comp.LN(i)) + std::fabs(out.LN_E(i))) + 1e-300;
      if (gN_C(i) < -vtol)
        why << "contact " << i << " still approaching after compression (" << gN_C(i) << " m/s); ";
      if (out.gN_E(i) < -vtol)
        why << "contact " << i << " approaching after expansion (" << out.gN_E(i) << " m/s); ";
      if (comp.LN(i) < -lscale || out.LN_E(i) < -lscale)
        why << "contact " << i << " has a negative normal impulse; ";
      if (friction) {
        if (std::fabs(comp.LT(i)) > law.mu * comp.LN(i) + lscale)
          why << "contact " << i << " compression friction outside the cone; ";
        if (std::fabs(exp.LT(i)) > law.mu * exp.LN(i) + lscale)
          why << "contact " << i << " expansion friction outside the cone; ";
      }
    }
    out.failure = why.str();
  }
  return out;
}

ImpactRecord MakeImpactRecord(double t_s, const std::vector<int>& active, const ImpactOutcome& out,
                              double penetration_m, const State& pre, std::vector<double> gap_m,
                              double xdot_after_m_s, double phidot_after_rad_s) {
  ImpactRecord rec;
  rec.t_s = t_s;
  rec.contacts = active;
  for (Eigen::Index k = 0; k < out.LN_C.size(); ++k) {
    rec.normal_N_s.push_back(out.LN_C(k) + out.LN_E(k));
    rec.tangential_N_s.push_back(out.LT_C(k) + out.LT_E(k));
  }
  rec.lcp_size = out.lcp_size;
  rec.pivots = out.pivots;
  rec.penetration_m = penetration_m;
  rec.x_m = pre.x;
  rec.phi_rad = pre.phi;
  rec.gap_m = std::move(gap_m);
  rec.xdot_after_m_s = xdot_after_m_s;
  rec.phidot_after_rad_s = phidot_after_rad_s;
  rec.sticks = out.sticks;
  return rec;
}

}  // namespace roughvib::sim::internal
