// Linear complementarity problems (LCP) for the impact laws of Section 4.1, Eqs. (35), (36)
// (Pfeiffer & Glocker):
//   find z such that  w = M z + q,  z >= 0,  w >= 0,  z.w = 0.
// Solved by Lemke's complementary pivoting (Cottle, Pang & Stone 2009, Sec. 4.4) with
// degeneracy handled by exact zeros, a largest-pivot tie rule and a lexicographic fallback, so
// degenerate problems (hundreds of coplanar contacts, a rank-2 Delassus matrix) neither cycle
// nor fail. One acceptance check, LcpResidual /
// IsLcpSolution, is shared by the solver and its tests.
#pragma once
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Dense>

#include "common/config_fwd.h"

namespace roughvib::sim {

// How the leaving row is chosen among rows that tie in the minimum-ratio test (degenerate steps).
enum class LcpPivotRule {
  // Lexicographic minimum of the rows of [B^-1 q | B^-1] (CPS Sec. 4.4): never cycles, but
  // can walk through every coplanar contact (n pivots on a flat slider whose contacts approach
  // at different speeds).
  kLexicographic,
  // The tie with the largest pivot element (numerically the most stable choice; on a flat slider
  // it jumps to the far edge, a handful of pivots). Bases are hashed (Zobrist); if one repeats,
  // the solve restarts from scratch with kLexicographic, so termination is still guaranteed and
  // the cost at most the sum of both runs.
  kLargestPivotThenLexicographic,
};

struct LcpOptions {
  // Upper bound on basis exchanges (pivots), the first one (z0 entering) included.
  // Absent: 50 * n + 100 (PivotBudget). Lemke's worst case is exponential (Murty's example needs
  // 2^n - 1 pivots), so the bound is what guarantees termination on such problems. >= 1.
  std::optional<int> max_pivots;
  // Acceptance tolerance on LcpResidual (relative, dimensionless, > 0): the result is kSolved only
  // if IsLcpSolution(M, q, z, tolerance) holds. 1e-10 leaves room for the rounding of
  // w = M z + q (about n * eps * |M| |z|) on the Siconos set, whose worst residual is 3.5e-12.
  double tolerance = 1e-10;
  // Covering vector d of the auxiliary column (w = M z + q + d z0), all entries > 0.
  // Empty = all ones (as Siconos's lcp_lexicolemke), the standard choice.
  Eigen::VectorXd covering;
  // Relative threshold below which an entry of the entering column B^-1 a is treated as zero
  // in the ratio test: entry_i must exceed pivot_tolerance * max_k |B^-1_ik| * max_k |a_k|, the
  // scale of its rounding error (up to a factor n eps) and of the drift of the updated inverse.
  // 1e-11 is about 5e4 machine epsilons: room for n <= ~1000 terms plus drift. Range (0, 1e-3].
  double pivot_tolerance = 1e-11;
  // Two rows tie in the ratio test when the step would leave both basic variables within
  // tie_tolerance * max|x_B| of zero (they are then set to exactly 0 and pivot_rule picks one);
  // in the lexicographic comparison, entries of B^-1 rows within tie_tolerance of their row
  // scale are equal. Same order as pivot_tolerance, for the same reason. Range (0, 1e-3].
  double tie_tolerance = 1e-11;
  // The basis inverse is updated by an elementary (eta) transformation at every pivot; every
  // refactorization_interval pivots its drift ||B^-1 (B 1) - 1||_inf is probed (O(n^2)) and, if
  // above both drift_tolerance and 1e3 eps ||B||_inf ||B^-1||_inf, B^-1 is recomputed from
  // scratch by LU (O(n^3)). The second bound: a fresh inverse of an ill-conditioned basis
  // (rank-2 Delassus matrices give many) already shows drift ~ eps cond(B), which
  // refactorising cannot lower, so it would only cost time.
  // >= 1; absent: 20 pivots.
  std::optional<int> refactorization_interval;
  // 1e-10: an order above the pivot and tie tolerances, so drift is repaired before it can
  // decide a pivot; well below the acceptance tolerance. Range (0, 1e-3].
  double drift_tolerance = 1e-10;

  // Default: largest pivot with lexicographic fallback. Measured (bench/lcp_bench.cpp): 3 pivots
  // instead of n + 1 on the rank-2 flat slider (n = 10 .. 400), same path as kLexicographic on
  // the Siconos set except lcp_tobenna (cycles under the largest-pivot rule: restarted, 257
  // pivots in all instead of 127).
  LcpPivotRule pivot_rule = LcpPivotRule::kLargestPivotThenLexicographic;

  // Empty if the options are usable; otherwise a message naming field, value and rule broken.
  // `n` is the problem size (checks the covering vector's length).
  std::string Validate(Eigen::Index n) const;
  // The pivot budget for a problem of size n: max_pivots, else 50 n + 100.
  int PivotBudget(Eigen::Index n) const;
};

enum class LcpStatus {
  kSolved,      // z0 left the basis and IsLcpSolution holds
  kRay,         // secondary ray: no blocking row for the entering column; Lemke gives up.
                // For copositive-plus M this proves the LCP infeasible (CPS Sec. 4.4).
  kMaxPivots,   // options.max_pivots exceeded (e.g. exponential examples), no solution
  kInaccurate,  // Lemke terminated, but the solution fails the acceptance check even after
                // refactorising the basis (ill-conditioned basis); z is still returned
};

// "solved" | "ray" | "max-pivots" | "inaccurate" (JSON and human output).
std::string_view LcpStatusName(LcpStatus status);
// "lexicographic" | "largest-pivot" (then lexicographic).
std::string_view LcpPivotRuleName(LcpPivotRule rule);
// "largest-pivot" | "lexicographic": the one name table (parsing throws roughvib::Error naming
// the choices).
const config::EnumNames<LcpPivotRule>& LcpPivotRuleNames();

struct LcpResult {
  LcpStatus status = LcpStatus::kSolved;
  Eigen::VectorXd z;    // >= 0 (basic values clamped at 0 from below); on a ray: the last basis
  Eigen::VectorXd w;    // M z + q, evaluated explicitly from the returned z (not from the basis)
  int pivots = 0;       // basis exchanges incl. the first (Siconos's ITER_DONE counts one fewer)
  double residual = 0;  // LcpResidual(M, q, z)
  int refactorizations = 0;  // LU recomputations of the basis inverse (incl. a final one)
  bool restarted_lexicographic = false;  // kLargestPivotThenLexicographic met a repeated basis
  std::string message;                   // one line saying how the solve ended
};

// Solves w = M z + q, z >= 0, w >= 0, z.w = 0 by Lemke's complementary pivoting with covering
// vector d (default all ones). Ties in the minimum-ratio test go by options.pivot_rule; the
// lexicographic rule on the rows of [B^-1 q | B^-1] keeps every basis lexico-feasible, so no
// basis repeats (no cycling) whatever the degeneracy, and the default rule falls back on it.
// q >= 0 returns z = 0 with 0 pivots.
// Cost: O(n^2) per pivot (dense explicit basis inverse; columns of B^-1 that are still unit
// vectors are skipped) plus rare LU refactorisations. Thread-safe: work arrays are per thread
// and reused across calls (no allocation per solve beyond the result).
// Throws roughvib::Error if M is not square, sizes differ, entries are not finite, or the options
// are invalid (message from LcpOptions::Validate).
LcpResult SolveLcp(const Eigen::MatrixXd& M, const Eigen::VectorXd& q,
                   const LcpOptions& options = {});

// The one acceptance measure (Siconos's lcp_compute_error): with w = M z + q,
//   residual = || z - max(0, z - w) ||_2 / ||q||_2  =  || min(z, w) ||_2 / ||q||_2
// (componentwise min; divided by 1 instead when q = 0). It is zero exactly when z >= 0, w >= 0
// and z_i w_i = 0 for every i: a negative z_i or w_i, or a pair with both positive, each
// contributes |min(z_i, w_i)|. Relative to ||q||, so invariant under scaling (M, q) -> (M, s q)
// with z -> s z, and -- like Siconos -- dimensionally mixed (z and w in one norm).
// Returns +infinity if z has a non-finite entry or the sizes do not match.
double LcpResidual(const Eigen::MatrixXd& M, const Eigen::VectorXd& q, const Eigen::VectorXd& z);

// LcpResidual(M, q, z) <= tolerance. Implies, for every i, z_i >= -t, w_i >= -t and
// min(z_i, w_i) <= t with t = tolerance * ||q||_2.
bool IsLcpSolution(const Eigen::MatrixXd& M, const Eigen::VectorXd& q, const Eigen::VectorXd& z,
                   double tolerance);

}  // namespace roughvib::sim
