#include "sim/internal/lexico_ratio.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace roughvib::sim::internal {

int LexicoMinRatio(const Eigen::VectorXd& x, const Eigen::MatrixXd& binv,
                   const Eigen::VectorXd& col, const Eigen::VectorXd& row_norm,
                   std::span<const int> unit_row, std::span<const int> candidates,
                   int preferred_row, double tie_tolerance, LexicoWorkspace& ws,
                   bool largest_pivot_among_ties) {
  assert(!candidates.empty() && ws.set.size() >= candidates.size());
  // First component: the ordinary minimum ratio. Basic values are >= 0 in exact arithmetic;
  // a rounding-level negative one is read as 0 so that it can never give a negative step.
  double theta = INFINITY;
  for (int i : candidates) theta = std::min(theta, std::max(x(i), 0.0) / col(i));
  const double zero_level = tie_tolerance * x.cwiseAbs().maxCoeff();
  std::size_t m = 0;
  bool preferred_ties = false;
  for (int i : candidates) {
    const double xi = std::max(x(i), 0.0);
    // The row attaining theta always qualifies (its new value is 0 up to one rounding).
    if (xi - theta * col(i) <= zero_level || xi / col(i) == theta) {
      preferred_ties = preferred_ties || i == preferred_row;
      ws.ties[m] = i;
      ws.set[m++] = i;
    }
  }
  assert(m > 0);
  ws.num_ties = static_cast<int>(m);
  if (preferred_ties) return preferred_row;
  if (m == 1) return ws.set[0];
  if (largest_pivot_among_ties) {
    int best = ws.set[0];
    for (std::size_t t = 1; t < m; ++t)
      if (col(ws.set[t]) > col(best)) best = ws.set[t];
    return best;
  }

  // Degenerate step (several rows reach zero together): compare rows of B^-1 / col column by
  // column until one row is left. Rows of B^-1 are linearly independent, so in exact arithmetic
  // this ends with a single row, which is what excludes cycling.
  int* set = ws.set.data();
  for (std::size_t t = 0; t < m; ++t) {
    ws.inv_col[t] = 1 / col(set[t]);
    ws.scale[t] = row_norm(set[t]) * ws.inv_col[t];
    ws.in_set[set[t]] = 1;
  }
  const Eigen::Index n = binv.cols();
  for (Eigen::Index k = 0; k < n && m > 1; ++k) {
    const int p = unit_row.empty() ? -1 : unit_row[k];
    if (p >= 0) {
      // Column e_p: every entry is 0 except row p's 1 / col(p) > 0. The minimum 0 belongs to
      // the first other row; p drops out unless 1 / col(p) is within the tie tolerance of 0.
      if (!ws.in_set[p]) continue;
      std::size_t tp = 0;
      while (set[tp] != p) ++tp;
      const double smin = ws.scale[tp == 0 ? 1 : 0];
      if (ws.inv_col[tp] <= tie_tolerance * (ws.scale[tp] + smin)) continue;
      ws.in_set[p] = 0;
      for (std::size_t t = tp + 1; t < m; ++t) {
        set[t - 1] = set[t];
        ws.inv_col[t - 1] = ws.inv_col[t];
        ws.scale[t - 1] = ws.scale[t];
      }
      --m;
      continue;
    }
    const double* column = binv.col(k).data();
    double vmin = INFINITY, smin = 0;
    for (std::size_t t = 0; t < m; ++t) {
      const double v = column[set[t]] * ws.inv_col[t];
      if (v < vmin) {
        vmin = v;
        smin = ws.scale[t];
      }
    }
    std::size_t kept = 0;
    for (std::size_t t = 0; t < m; ++t) {
      if (column[set[t]] * ws.inv_col[t] <= vmin + tie_tolerance * (ws.scale[t] + smin)) {
        set[kept] = set[t];
        ws.inv_col[kept] = ws.inv_col[t];
        ws.scale[kept++] = ws.scale[t];
      } else {
        ws.in_set[set[t]] = 0;
      }
    }
    m = kept;
  }
  int best = set[0];
  for (std::size_t t = 1; t < m; ++t)
    if (col(set[t]) > col(best)) best = set[t];
  for (std::size_t t = 0; t < m; ++t) ws.in_set[set[t]] = 0;
  return best;
}

}  // namespace roughvib::sim::internal
