// Lexicographic minimum-ratio test of Lemke's method (Cottle, Pang & Stone 2009, Sec. 4.4),
// a free function so that its tie-breaking can be tested on its own.
#pragma once
#include <span>
#include <vector>

#include <Eigen/Dense>

namespace roughvib::sim::internal {

// Buffers reused across pivots (no allocation per pivot once sized).
struct LexicoWorkspace {
  std::vector<int> ties;  // out: rows tying in the first component (become zero together)
  int num_ties = 0;       // out
  std::vector<int> set;   // rows still tied while the components of B^-1 are compared
  std::vector<double> inv_col, scale;
  std::vector<char> in_set;
  void Resize(int n) {
    ties.resize(n);
    set.resize(n);
    inv_col.resize(n);
    scale.resize(n);
    in_set.assign(n, 0);
  }
};

// Among the rows i in `candidates` (col(i) > 0 for each), returns the row whose vector
//   (max(x_i, 0), binv(i, 0), ..., binv(i, n-1)) / col(i)
// is lexicographically smallest.
// * First component: rows tie when the step would leave both basic values within
//   tie_tolerance * max|x| of zero. If `preferred_row` (>= 0; Lemke: z0's row) ties, it is
//   returned at once (z0 leaves as soon as it may, which ends the method).
// * Later components: two entries are equal when they differ by at most tie_tolerance times the
//   scale of their rows, s_i = row_norm(i) / col(i) with row_norm(i) = max_k |binv(i, k)|:
//   entries that are zero in exact arithmetic come out as rounding noise of either sign, and
//   letting noise decide breaks the lexicographic invariant (Lemke then cycles; seen on
//   Siconos's lcp_tobenna before this rule).
// * unit_row[k] = p >= 0 says column k of binv is exactly e_p (Lemke: w_k basic in row p); such
//   columns are compared in O(1). Empty span: every column is read.
// largest_pivot_among_ties: skip the comparison of B^-1 rows and return the first-component tie
// with the largest col(i) (numerically the best pivot; no anti-cycling guarantee by itself).
// If rows still tie after all n components (numerically singular basis only), the one with the
// largest col(i) wins. ws.ties[0..ws.num_ties) receives the first-component ties.
// Precondition: candidates non-empty; ws.Resize(rows) done.
int LexicoMinRatio(const Eigen::VectorXd& x, const Eigen::MatrixXd& binv,
                   const Eigen::VectorXd& col, const Eigen::VectorXd& row_norm,
                   std::span<const int> unit_row, std::span<const int> candidates,
                   int preferred_row, double tie_tolerance, LexicoWorkspace& ws,
                   bool largest_pivot_among_ties = false);

}  // namespace roughvib::sim::internal
