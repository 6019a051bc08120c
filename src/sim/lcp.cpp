// Lemke's complementary pivoting method; ties in the ratio test by the largest pivot (default,
// with cycle detection and a lexicographic restart) or by the lexicographic rule.
//
// Unknowns: w (indices 0..n-1), z (n..2n-1) and the artificial z0 (2n), tied by
//   A [w; z; z0] = q   with   A = [I | -M | -d]
// (Siconos's tableau [q | I | -d | -M] reordered). A basis is n of these columns, one of each
// complementary pair (w_i, z_i) except for one "missing" pair, plus z0. We keep the explicit
// inverse B^-1 (dense n x n) and the basic values x = B^-1 q:
//  * each pivot updates B^-1 by the elementary (eta) transformation of the pivot row, O(n^2),
//    and x in O(n);
//  * every `refactorization_interval` pivots the drift ||B^-1 B 1 - 1||_inf is probed (O(n^2));
//    above drift_tolerance, and once more if the final answer fails the acceptance check,
//    B^-1 is recomputed from the basis columns by partial-pivoting LU and x by one solve plus one
//    step of iterative refinement, so update drift stays bounded without paying O(n^3) blindly;
//  * pivot entries must exceed pivot_tolerance * ||B^-1_i||_inf * ||a||_inf (a = entering column),
//    the scale of their rounding and drift error; smaller ones are treated as zero (otherwise a
//    rounding-level entry in a degenerate row, x_i = 0, could be picked and blow B^-1 up).
// Rows that tie in a ratio test are set to exactly 0 after the pivot, so degeneracy stays exact
// and later ties are decided by the rule, not by rounding noise.
// The lexicographic rule (internal/lexico_ratio.h) keeps every row of [x | B^-1] lexico-positive,
// so the lexico-vector of z0 strictly increases and no basis repeats: termination is guaranteed
// (Cottle, Pang & Stone 2009, Sec. 4.4), and max_pivots bounds the exponential
// worst case.
#include "sim/lcp.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <sstream>
#include <unordered_set>
#include <vector>

#include "common/binding.h"
#include "common/errors.h"
#include "common/format.h"
#include "sim/internal/lexico_ratio.h"

namespace roughvib::sim {

namespace {

// w = M z + q summed over the non-zero z_j only: O(n nnz(z)) instead of O(n^2) (impacts
// have few active contacts). The one evaluation used by the solver and by LcpResidual.
Eigen::VectorXd EvaluateW(const Eigen::MatrixXd& M, const Eigen::VectorXd& q,
                          const Eigen::VectorXd& z) {
  Eigen::VectorXd w = q;
  for (Eigen::Index j = 0; j < z.size(); ++j)
    if (z(j) != 0) w += z(j) * M.col(j);
  return w;
}

double ResidualOf(const Eigen::VectorXd& q, const Eigen::VectorXd& z, const Eigen::VectorXd& w) {
  const double num = z.cwiseMin(w).norm();
  const double den = q.norm();
  return den > 0 ? num / den : num;
}

// Work arrays of one solve, kept per thread and reused, so that the many small LCPs of an
// impact sequence (n = 2..16) do not pay a dozen allocations each (they cost more than the
// pivoting there). Resizing to the same n does not reallocate.
struct LemkeBuffers {
  std::vector<int> basis, row_of, candidates;
  Eigen::MatrixXd binv;
  Eigen::VectorXd x, col, pivot_row, row_norm, probe, tmp;
  internal::LexicoWorkspace ws;
};

LemkeBuffers& ThreadBuffers() {
  thread_local LemkeBuffers buffers;
  return buffers;
}

// One solve. Uses the thread's LemkeBuffers: at most one Lemke object per thread at a time.
class Lemke {
 public:
  Lemke(const Eigen::MatrixXd& M, const Eigen::VectorXd& q, const Eigen::VectorXd& d,
        const LcpOptions& o)
      : buf_(ThreadBuffers()), M_(M), q_(q), d_(d), o_(o), n_(static_cast<int>(q.size())) {
    basis_.resize(n_);
    row_of_.assign(2 * n_ + 1, -1);
    for (int i = 0; i < n_; ++i) basis_[i] = row_of_[i] = i;  // w = q: all w basic
    binv_.setIdentity(n_, n_);
    x_ = q_;
    col_.resize(n_);
    pivot_row_.resize(n_);
    row_norm_.resize(n_);
    probe_.resize(n_);
    tmp_.resize(n_);
    candidates_.reserve(n_);
    ws_.Resize(n_);
  }

  // rule == kLargestPivotThenLexicographic: returns std::nullopt when a basis repeats.
  // `already` pivots were spent by an earlier run: they count against max_pivots and in pivots.
  std::optional<LcpResult> Run(LcpPivotRule rule, int already = 0) {
    const bool largest = rule == LcpPivotRule::kLargestPivotThenLexicographic;
    const int max_pivots = o_.PivotBudget(n_);
    const int interval = o_.refactorization_interval.value_or(20);
    LcpResult r;
    // First pivot: z0 enters with column -d. z0 = max_i(-q_i / d_i) makes w = q + d z0 >= 0;
    // the leaving row is the lexico-minimum of (q_i, e_i) / d_i, which after the pivot makes
    // every row of [x | B^-1] lexico-positive. Ties in q_i / d_i go to the largest index (the
    // unit-vector components decide), exactly Siconos's choice.
    {
      int leave = 0;
      double theta = INFINITY;
      for (int i = 0; i < n_; ++i) theta = std::min(theta, q_(i) / d_(i));
      const double zero_level = o_.tie_tolerance * q_.cwiseAbs().maxCoeff();
      ws_.num_ties = 0;
      for (int i = 0; i < n_; ++i)
        if (q_(i) - theta * d_(i) <= zero_level || q_(i) / d_(i) == theta) {
          leave = i;
          ws_.ties[ws_.num_ties++] = i;
        }
      col_ = -d_;
      Pivot(leave, kZ0);
      r.pivots = already + 1;
    }
    int entering = Complement(basis_left_);
    // Zobrist hash of the basis (XOR of one random key per basic variable), O(1) per pivot.
    // Bases are recorded from pivot n + 8 on only: most solves end before (no set is ever
    // allocated), and a cycle that started earlier still repeats a recorded basis one period
    // after recording begins.
    std::uint64_t hash = 0;
    std::unordered_set<std::uint64_t> seen;
    const int record_from = already + n_ + 8;
    if (largest)
      for (int i = 0; i < n_; ++i) hash ^= Key(basis_[i]);
    int since_check = 1;
    for (;;) {
      if (r.pivots >= max_pivots) {
        r.status = LcpStatus::kMaxPivots;
        r.message = "stopped after max_pivots = " + std::to_string(max_pivots) +
                    " pivots without reaching a solution or a ray";
        break;
      }
      EnteringColumn(entering);
      const double a_norm = entering == kZ0 ? d_.cwiseAbs().maxCoeff()
                            : entering < n_ ? 1.0
                                            : M_.col(entering - n_).cwiseAbs().maxCoeff();
      RowNorms();
      candidates_.clear();
      for (int i = 0; i < n_; ++i) {
        if (col_(i) > 0 && col_(i) > o_.pivot_tolerance * row_norm_(i) * a_norm)
          candidates_.push_back(i);
      }
      if (candidates_.empty()) {
        r.status = LcpStatus::kRay;
        r.message = "secondary ray at pivot " + std::to_string(r.pivots + 1) + " (entering " +
                    VarName(entering) +
                    "): no blocking variable; for copositive-plus M this means the LCP is "
                    "infeasible";
        break;
      }
      const int leave = internal::LexicoMinRatio(
          x_, binv_, col_, row_norm_, std::span<const int>(row_of_.data(), n_), candidates_,
          row_of_[kZ0], o_.tie_tolerance, ws_, largest);
      const int leaving = basis_[leave];
      Pivot(leave, entering);
      ++r.pivots;
      if (largest) {
        hash ^= Key(leaving) ^ Key(entering);
        if (r.pivots >= record_from && !seen.insert(hash).second) {  // cycling: caller restarts
          pivots_done_ = r.pivots;
          return std::nullopt;
        }
      }
      if (leaving == kZ0) {
        r.status = LcpStatus::kSolved;
        r.message = "z0 left the basis after " + std::to_string(r.pivots) + " pivots";
        break;
      }
      entering = Complement(leaving);
      if (++since_check >= interval) {
        since_check = 0;
        // A fresh LU inverse of an ill-conditioned basis already has drift ~ eps cond(B):
        // refactorise only when the updates have made it clearly worse than that.
        const double drift = Drift();
        if (drift > o_.drift_tolerance &&
            drift > 1e3 * std::numeric_limits<double>::epsilon() * ConditionEstimate()) {
          Refactorize(/*snap_zeros=*/true);
          ++r.refactorizations;
        }
      }
    }
    Refine();
    Extract(r);
    if (r.status == LcpStatus::kSolved && !(r.residual <= o_.tolerance)) {
      // The updated inverse has drifted: recompute it from the basis and try again.
      Refactorize(/*snap_zeros=*/false);
      ++r.refactorizations;
      Extract(r);
      if (!(r.residual <= o_.tolerance)) {
        r.status = LcpStatus::kInaccurate;
        r.message = "Lemke terminated after " + std::to_string(r.pivots) +
                    " pivots but the residual " + FormatNumber(r.residual) +
                    " exceeds the tolerance " + FormatNumber(o_.tolerance) +
                    " even after refactorising the basis (ill-conditioned)";
      }
    }
    return r;
  }

  int pivots_done() const { return pivots_done_; }

 private:
  static std::uint64_t Key(int var) {  // splitmix64 of the index
    std::uint64_t x = static_cast<std::uint64_t>(var) + 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
  }
  int Complement(int var) const { return var < n_ ? var + n_ : var - n_; }
  std::string VarName(int var) const {
    if (var == kZ0) return "z0";
    return (var < n_ ? "w[" : "z[") + std::to_string(var < n_ ? var : var - n_) + "]";
  }

  // out = B^-1 a. Column k of B^-1 is the unit vector e_p while w_k is basic in row p
  // (B e_p = e_k), so only the columns of non-basic w's are dense and multiplied. Impacts start
  // from the all-w basis and make few pivots, so this is most of the work saved.
  template <typename Entry>
  void ApplyInverse(Entry a, Eigen::VectorXd& out) const {
    out.setZero();
    for (int k = 0; k < n_; ++k) {
      const double ak = a(k);
      if (ak == 0) continue;
      if (row_of_[k] >= 0)
        out(row_of_[k]) += ak;
      else
        out += ak * binv_.col(k);
    }
  }

  // col_ = B^-1 a for the column a of variable `var` in A = [I | -M | -d].
  void EnteringColumn(int var) {
    if (var < n_)
      col_ = binv_.col(var);
    else if (var == kZ0)
      ApplyInverse([&](int k) { return -d_(k); }, col_);
    else
      ApplyInverse([&](int k) { return -M_(k, var - n_); }, col_);
  }

  // Drift of the updated inverse, ||B^-1 (B 1) - 1||_inf: O(n^2), probed every
  // refactorization_interval pivots.
  double Drift() {
    BasisTimes(Eigen::VectorXd::Ones(n_), tmp_);
    ApplyInverse([&](int k) { return tmp_(k); }, probe_);
    return (probe_.array() - 1).abs().maxCoeff();
  }

  // ||B||_inf ||B^-1||_inf (row sums), O(n^2): the scale of the inherent rounding of B^-1.
  double ConditionEstimate() {
    Eigen::VectorXd b_rows = Eigen::VectorXd::Zero(n_);
    for (int i = 0; i < n_; ++i) {
      const int var = basis_[i];
      if (var < n_)
        b_rows(var) += 1;
      else if (var == kZ0)
        b_rows += d_.cwiseAbs();
      else
        b_rows += M_.col(var - n_).cwiseAbs();
    }
    probe_.setZero();
    for (int k = 0; k < n_; ++k) {
      if (row_of_[k] >= 0)
        probe_(row_of_[k]) += 1;
      else
        probe_ += binv_.col(k).cwiseAbs();
    }
    return b_rows.maxCoeff() * probe_.maxCoeff();
  }

  // row_norm_(i) = max_k |B^-1(i, k)|, over the dense columns plus 1 for a unit column.
  void RowNorms() {
    row_norm_.setZero();
    for (int k = 0; k < n_; ++k) {
      if (row_of_[k] >= 0)
        row_norm_(row_of_[k]) = std::max(row_norm_(row_of_[k]), 1.0);
      else
        row_norm_ = row_norm_.cwiseMax(binv_.col(k).cwiseAbs());
    }
  }

  // Basis column of variable var, written into `out`.
  void ColumnOf(int var, Eigen::Ref<Eigen::VectorXd> out) const {
    if (var < n_) {
      out.setZero();
      out(var) = 1;
    } else if (var == kZ0) {
      out = -d_;
    } else {
      out = -M_.col(var - n_);
    }
  }

  // Exchange: `entering` (column col_ = B^-1 a) replaces the basic variable of row r.
  void Pivot(int r, int entering) {
    const double piv = col_(r);
    // First pivot: x_r = q_r < 0 and piv = -d_r < 0 give the value of z0 > 0. Later pivots:
    // x_r >= 0 up to rounding, read as 0 if negative (as in the ratio test).
    const double theta = (entering == kZ0 && basis_left_ < 0 ? x_(r) : std::max(x_(r), 0.0)) / piv;
    x_ -= theta * col_;
    // Rows that tied in the ratio test reach zero together: keep them exactly zero, so that
    // later degenerate steps (theta = 0) compare exact zeros and the lexicographic order decides,
    // instead of rounding noise of either sign (which lets the method cycle).
    for (int t = 0; t < ws_.num_ties; ++t) x_(ws_.ties[t]) = 0;
    x_(r) = theta;
    // Eta update of B^-1, only over the columns where the pivot row is non-zero (B^-1 stays
    // sparse while few pivots have been made, which is the usual case for impacts).
    pivot_row_ = binv_.row(r).transpose() / piv;
    for (int k = 0; k < n_; ++k) {
      const double p = pivot_row_(k);
      if (p != 0) binv_.col(k) -= p * col_;
    }
    binv_.row(r) = pivot_row_.transpose();
    basis_left_ = basis_[r];
    row_of_[basis_left_] = -1;
    basis_[r] = entering;
    row_of_[entering] = r;
  }

  Eigen::MatrixXd BasisMatrix() const {
    Eigen::MatrixXd B(n_, n_);
    for (int i = 0; i < n_; ++i) ColumnOf(basis_[i], B.col(i));
    return B;
  }

  // B x, without forming B.
  void BasisTimes(const Eigen::VectorXd& v, Eigen::VectorXd& out) const {
    out.setZero(n_);
    for (int i = 0; i < n_; ++i) {
      const int var = basis_[i];
      if (v(i) == 0) continue;
      if (var < n_)
        out(var) += v(i);
      else if (var == kZ0)
        out -= v(i) * d_;
      else
        out -= v(i) * M_.col(var - n_);
    }
  }

  void Refactorize(bool snap_zeros) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(BasisMatrix());
    binv_ = lu.inverse();
    for (int k = 0; k < n_; ++k)  // exact unit columns for basic w's (see EnteringColumn)
      if (row_of_[k] >= 0) binv_.col(k) = Eigen::VectorXd::Unit(n_, row_of_[k]);
    x_ = binv_ * q_;
    Refine();
    if (!snap_zeros) return;
    // Restore exact degeneracy, as after each pivot (values at the rounding level are zero).
    const double zero_level = o_.tie_tolerance * x_.cwiseAbs().maxCoeff();
    for (double& v : x_)
      if (std::abs(v) <= zero_level) v = 0;
  }

  // One step of iterative refinement of x = B^-1 q with the current inverse.
  void Refine() {
    BasisTimes(x_, tmp_);
    tmp_ = q_ - tmp_;
    ApplyInverse([&](int k) { return tmp_(k); }, probe_);
    x_ += probe_;
  }

  void Extract(LcpResult& r) const {
    r.z = Eigen::VectorXd::Zero(n_);
    for (int i = 0; i < n_; ++i)
      if (basis_[i] >= n_ && basis_[i] < kZ0) r.z(basis_[i] - n_) = std::max(x_(i), 0.0);
    r.w = EvaluateW(M_, q_, r.z);
    r.residual = ResidualOf(q_, r.z, r.w);
  }

  LemkeBuffers& buf_;
  const Eigen::MatrixXd& M_;
  const Eigen::VectorXd& q_;
  const Eigen::VectorXd& d_;
  const LcpOptions& o_;
  const int n_;
  const int kZ0 = 2 * n_;                   // index of the artificial variable z0
  std::vector<int>& basis_ = buf_.basis;    // variable in each row
  std::vector<int>& row_of_ = buf_.row_of;  // row of each variable, -1 if non-basic
  int basis_left_ = -1;                     // variable that left at the last pivot
  Eigen::MatrixXd& binv_ = buf_.binv;
  Eigen::VectorXd &x_ = buf_.x, &col_ = buf_.col, &pivot_row_ = buf_.pivot_row,
                  &row_norm_ = buf_.row_norm, &probe_ = buf_.probe, &tmp_ = buf_.tmp;
  std::vector<int>& candidates_ = buf_.candidates;
  internal::LexicoWorkspace& ws_ = buf_.ws;
  int pivots_done_ = 0;
};

}  // namespace

std::string_view LcpStatusName(LcpStatus status) {
  switch (status) {
    case LcpStatus::kSolved:
      return "solved";
    case LcpStatus::kRay:
      return "ray";
    case LcpStatus::kMaxPivots:
      return "max-pivots";
    case LcpStatus::kInaccurate:
      return "inaccurate";
  }
  return "unknown";
}

const config::EnumNames<LcpPivotRule>& LcpPivotRuleNames() {
  static const config::EnumNames<LcpPivotRule> n{
      {LcpPivotRule::kLargestPivotThenLexicographic, "largest-pivot"},
      {LcpPivotRule::kLexicographic, "lexicographic"}};
  return n;
}

std::string_view LcpPivotRuleName(LcpPivotRule rule) { return LcpPivotRuleNames().Name(rule); }

int LcpOptions::PivotBudget(Eigen::Index n) const {
  return max_pivots.value_or(50 * static_cast<int>(n) + 100);
}

std::string LcpOptions::Validate(Eigen::Index n) const {
  if (max_pivots && *max_pivots < 1)
    return "LcpOptions.max_pivots = " + std::to_string(*max_pivots) +
           " must be >= 1 (absent: 50 n + 100)";
  if (!(tolerance > 0) || !std::isfinite(tolerance))
    return "LcpOptions.tolerance = " + FormatNumber(tolerance) + " must be finite and > 0";
  if (!(pivot_tolerance > 0 && pivot_tolerance <= 1e-3))
    return "LcpOptions.pivot_tolerance = " + FormatNumber(pivot_tolerance) +
           " must lie in (0, 1e-3]";
  if (!(tie_tolerance > 0 && tie_tolerance <= 1e-3))
    return "LcpOptions.tie_tolerance = " + FormatNumber(tie_tolerance) + " must lie in (0, 1e-3]";
  if (!(drift_tolerance > 0 && drift_tolerance <= 1e-3))
    return "LcpOptions.drift_tolerance = " + FormatNumber(drift_tolerance) +
           " must lie in (0, 1e-3]";
  if (refactorization_interval && *refactorization_interval < 1)
    return "LcpOptions.refactorization_interval = " + std::to_string(*refactorization_interval) +
           " must be >= 1 (absent: 20)";
  if (covering.size() != 0) {
    if (covering.size() != n)
      return "LcpOptions.covering has " + std::to_string(covering.size()) +
             " entries, the problem has n = " + std::to_string(n);
    for (Eigen::Index i = 0; i < n; ++i)
      if (!(covering(i) > 0) || !std::isfinite(covering(i)))
        return "LcpOptions.covering[" + std::to_string(i) + "] = " + FormatNumber(covering(i)) +
               " must be finite and > 0";
  }
  return {};
}

double LcpResidual(const Eigen::MatrixXd& M, const Eigen::VectorXd& q, const Eigen::VectorXd& z) {
  if (M.rows() != q.size() || M.cols() != z.size() || !z.allFinite())
    return std::numeric_limits<double>::infinity();
  return ResidualOf(q, z, EvaluateW(M, q, z));
}

bool IsLcpSolution(const Eigen::MatrixXd& M, const Eigen::VectorXd& q, const Eigen::VectorXd& z,
                   double tolerance) {
  return LcpResidual(M, q, z) <= tolerance;
}

LcpResult SolveLcp(const Eigen::MatrixXd& M, const Eigen::VectorXd& q, const LcpOptions& options) {
  const Eigen::Index n = q.size();
  if (M.rows() != n || M.cols() != n)
    throw Error("SolveLcp: M is " + std::to_string(M.rows()) + " x " + std::to_string(M.cols()) +
                ", expected " + std::to_string(n) + " x " + std::to_string(n) + " to match q");
  if (!M.allFinite() || !q.allFinite())
    throw Error("SolveLcp: M and q must be finite (found NaN or infinity)");
  if (const std::string e = options.Validate(n); !e.empty()) throw Error("SolveLcp: " + e);
  if (n == 0 || q.minCoeff() >= 0) {
    LcpResult r;
    r.z = Eigen::VectorXd::Zero(n);
    r.w = q;
    r.residual = 0;
    r.message = "q >= 0: z = 0 is a solution, no pivots";
    return r;
  }
  const Eigen::VectorXd d =
      options.covering.size() == n ? options.covering : Eigen::VectorXd::Ones(n).eval();
  if (options.pivot_rule == LcpPivotRule::kLargestPivotThenLexicographic) {
    int spent = 0;
    {
      Lemke first(M, q, d, options);
      if (auto r = first.Run(options.pivot_rule)) return *r;
      spent = first.pivots_done();
    }
    // A basis repeated: restart with the lexicographic rule, which cannot cycle.
    LcpResult r = *Lemke(M, q, d, options).Run(LcpPivotRule::kLexicographic, spent);
    r.restarted_lexicographic = true;
    r.message += " (restarted with the lexicographic rule after a repeated basis)";
    return r;
  }
  return *Lemke(M, q, d, options).Run(LcpPivotRule::kLexicographic);
}

}  // namespace roughvib::sim
