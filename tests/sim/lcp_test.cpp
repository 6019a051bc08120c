// Lemke's method (src/sim/lcp.h): acceptance check, options, termination modes, and the
// degenerate impact problems it serves (rank-2 Delassus matrices of a flat slider).
#include "sim/lcp.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/errors.h"
#include "sim/internal/lexico_ratio.h"

namespace roughvib::sim {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using ::testing::HasSubstr;

// The acceptance tolerance of every solved case below: the solver's default.
const double kTol = LcpOptions{}.tolerance;

// z >= 0 exactly (the solver clamps), w = Mz + q >= -tol*|q| and the shared acceptance check.
void ExpectSolution(const MatrixXd& M, const VectorXd& q, const LcpResult& r) {
  ASSERT_EQ(r.status, LcpStatus::kSolved) << r.message;
  ASSERT_EQ(r.z.size(), q.size());
  EXPECT_GE(r.z.minCoeff(), 0.0);
  EXPECT_TRUE(IsLcpSolution(M, q, r.z, kTol)) << "residual " << r.residual;
  EXPECT_DOUBLE_EQ(r.residual, LcpResidual(M, q, r.z));
  // w is M z + q evaluated from the returned z (not read off the basis): equal up to the
  // rounding of that sum, n eps (|M| |z| + |q|).
  const double scale = (M.cwiseAbs() * r.z.cwiseAbs() + q.cwiseAbs()).maxCoeff();
  EXPECT_LE((r.w - (M * r.z + q)).lpNorm<Eigen::Infinity>(),
            (q.size() + 1) * std::numeric_limits<double>::epsilon() * scale);
  EXPECT_GE(r.w.minCoeff(), -kTol * q.norm());
}

TEST(LcpResidual, ZeroExactlyForComplementarySolutions) {
  const MatrixXd M = (MatrixXd(2, 2) << 2, 1, 1, 2).finished();
  const VectorXd q = (VectorXd(2) << -5, -6).finished();
  const VectorXd z = (VectorXd(2) << 4.0 / 3, 7.0 / 3).finished();
  EXPECT_LT(LcpResidual(M, q, z), 1e-15);
  EXPECT_TRUE(IsLcpSolution(M, q, z, 1e-12));
}

TEST(LcpResidual, CountsNegativeZNegativeWAndNonComplementaryPairs) {
  const MatrixXd M = MatrixXd::Identity(2, 2);
  const VectorXd q = (VectorXd(2) << 3, 4).finished();  // |q| = 5
  // z = (-1, 0): w = (2, 4); min(z, w) = (-1, 0) -> 1/5.
  EXPECT_DOUBLE_EQ(LcpResidual(M, q, (VectorXd(2) << -1, 0).finished()), 0.2);
  // z = (1, 0): w = (4, 4), both z0 and w0 positive: min = (1, 0) -> 1/5.
  EXPECT_DOUBLE_EQ(LcpResidual(M, q, (VectorXd(2) << 1, 0).finished()), 0.2);
  // q = (-3, -4), z = 0: w = q < 0: min = (-3, -4) -> 1.
  EXPECT_DOUBLE_EQ(LcpResidual(M, -q, VectorXd::Zero(2)), 1.0);
  EXPECT_FALSE(IsLcpSolution(M, -q, VectorXd::Zero(2), 0.5));
}

TEST(LcpResidual, InfiniteForWrongSizeOrNonFiniteZ) {
  const MatrixXd M = MatrixXd::Identity(2, 2);
  const VectorXd q = VectorXd::Ones(2);
  EXPECT_TRUE(std::isinf(LcpResidual(M, q, VectorXd::Zero(3))));
  EXPECT_TRUE(std::isinf(LcpResidual(M, q, (VectorXd(2) << NAN, 0).finished())));
  EXPECT_FALSE(IsLcpSolution(M, q, (VectorXd(2) << NAN, 0).finished(), 1e300));
}

TEST(LcpResidual, AbsoluteWhenQIsZero) {
  const MatrixXd M = MatrixXd::Identity(1, 1);
  EXPECT_DOUBLE_EQ(LcpResidual(M, VectorXd::Zero(1), VectorXd::Constant(1, 0.5)), 0.5);
}

TEST(LcpStatusName, NamesAreTheJsonContract) {
  EXPECT_EQ(LcpStatusName(LcpStatus::kSolved), "solved");
  EXPECT_EQ(LcpStatusName(LcpStatus::kRay), "ray");
  EXPECT_EQ(LcpStatusName(LcpStatus::kMaxPivots), "max-pivots");
  EXPECT_EQ(LcpStatusName(LcpStatus::kInaccurate), "inaccurate");
}

TEST(LcpOptions, DefaultsAreValid) { EXPECT_EQ(LcpOptions{}.Validate(3), ""); }

TEST(LcpOptions, EveryRuleNamesFieldAndValue) {
  auto msg = [](auto set) {
    LcpOptions o;
    set(o);
    return o.Validate(2);
  };
  EXPECT_EQ(msg([](LcpOptions& o) { o.max_pivots = 0; }),
            "LcpOptions.max_pivots = 0 must be >= 1 (absent: 50 n + 100)");
  EXPECT_EQ(msg([](LcpOptions& o) { o.tolerance = 0; }),
            "LcpOptions.tolerance = 0 must be finite and > 0");
  EXPECT_EQ(msg([](LcpOptions& o) { o.tolerance = INFINITY; }),
            "LcpOptions.tolerance = inf must be finite and > 0");
  EXPECT_EQ(msg([](LcpOptions& o) { o.pivot_tolerance = 0.1; }),
            "LcpOptions.pivot_tolerance = 0.1 must lie in (0, 1e-3]");
  EXPECT_EQ(msg([](LcpOptions& o) { o.tie_tolerance = -1; }),
            "LcpOptions.tie_tolerance = -1 must lie in (0, 1e-3]");
  EXPECT_EQ(msg([](LcpOptions& o) { o.drift_tolerance = 0; }),
            "LcpOptions.drift_tolerance = 0 must lie in (0, 1e-3]");
  EXPECT_EQ(msg([](LcpOptions& o) { o.refactorization_interval = 0; }),
            "LcpOptions.refactorization_interval = 0 must be >= 1 (absent: 20)");
  EXPECT_EQ(msg([](LcpOptions& o) { o.covering = VectorXd::Ones(3); }),
            "LcpOptions.covering has 3 entries, the problem has n = 2");
  EXPECT_EQ(msg([](LcpOptions& o) { o.covering = (VectorXd(2) << 1, 0).finished(); }),
            "LcpOptions.covering[1] = 0 must be finite and > 0");
}

TEST(SolveLcp, ThrowsOnBadInput) {
  const VectorXd q = -VectorXd::Ones(2);
  EXPECT_THROW(
      {
        try {
          SolveLcp(MatrixXd::Identity(2, 3), q);
        } catch (const Error& e) {
          EXPECT_THAT(e.what(), HasSubstr("M is 2 x 3, expected 2 x 2"));
          throw;
        }
      },
      Error);
  MatrixXd bad = MatrixXd::Identity(2, 2);
  bad(1, 0) = NAN;
  EXPECT_THROW(SolveLcp(bad, q), Error);
  LcpOptions o;
  o.tolerance = -1;
  EXPECT_THROW(
      {
        try {
          SolveLcp(MatrixXd::Identity(2, 2), q, o);
        } catch (const Error& e) {
          EXPECT_THAT(e.what(), HasSubstr("LcpOptions.tolerance = -1"));
          throw;
        }
      },
      Error);
}

TEST(SolveLcp, NonNegativeQGivesZeroWithoutPivots) {
  const MatrixXd M = -MatrixXd::Ones(3, 3);  // even a hopeless M: z = 0 solves it
  const VectorXd q = (VectorXd(3) << 0, 1, 2).finished();
  const LcpResult r = SolveLcp(M, q);
  EXPECT_EQ(r.status, LcpStatus::kSolved);
  EXPECT_EQ(r.pivots, 0);
  EXPECT_TRUE(r.z.isZero(0));
  EXPECT_EQ(r.w, q);
  EXPECT_EQ(r.residual, 0);
}

TEST(SolveLcp, EmptyProblemIsSolved) {
  const LcpResult r = SolveLcp(MatrixXd(0, 0), VectorXd(0));
  EXPECT_EQ(r.status, LcpStatus::kSolved);
  EXPECT_EQ(r.z.size(), 0);
}

TEST(SolveLcp, MurtyTwoByTwo) {  // Murty (1988) p. 2: z = (4/3, 7/3)
  const MatrixXd M = (MatrixXd(2, 2) << 2, 1, 1, 2).finished();
  const VectorXd q = (VectorXd(2) << -5, -6).finished();
  const LcpResult r = SolveLcp(M, q);
  ExpectSolution(M, q, r);
  EXPECT_NEAR(r.z(0), 4.0 / 3, 1e-14);
  EXPECT_NEAR(r.z(1), 7.0 / 3, 1e-14);
  EXPECT_EQ(r.pivots, 3);  // z0 in, z1 in, z0 out via z0 (Siconos: 2 after the first)
  EXPECT_EQ(LcpPivotRuleName(LcpOptions{}.pivot_rule), "largest-pivot");
}

TEST(SolveLcp, InfeasibleProblemEndsOnARay) {
  // w = -1 + 0 z can never be >= 0.
  const LcpResult r = SolveLcp(MatrixXd::Zero(1, 1), -VectorXd::Ones(1));
  EXPECT_EQ(r.status, LcpStatus::kRay);
  EXPECT_THAT(r.message, HasSubstr("secondary ray"));
  EXPECT_FALSE(IsLcpSolution(MatrixXd::Zero(1, 1), -VectorXd::Ones(1), r.z, kTol));
  // w1 = -z2 - 1 < 0 for all z >= 0 (M copositive-plus, so the ray proves infeasibility).
  const MatrixXd M = (MatrixXd(2, 2) << 1, 0, 0, 0).finished();
  const MatrixXd M2 = (MatrixXd(2, 2) << 0, -1, 1, 0).finished();
  EXPECT_EQ(SolveLcp(M2 + M, (VectorXd(2) << -1, -1).finished()).status, LcpStatus::kSolved);
  const MatrixXd Mi = (MatrixXd(2, 2) << 0, -1, 0, 0).finished();
  EXPECT_EQ(SolveLcp(Mi, (VectorXd(2) << -1, 1).finished()).status, LcpStatus::kRay);
}

// Murty's exponential example: M upper triangular, 1 on the diagonal, 2 above;
// q_i = -(2^(n+1) - 2^(i+1)). Lemke needs 2^n - 1 pivots after the first (Siconos: 63 for n = 6).
void Murty(int n, MatrixXd* M, VectorXd* q) {
  *M = MatrixXd::Zero(n, n);
  *q = VectorXd(n);
  for (int i = 0; i < n; ++i) {
    (*M)(i, i) = 1;
    for (int j = i + 1; j < n; ++j) (*M)(i, j) = 2;
    (*q)(i) = -(std::ldexp(1.0, n + 1) - std::ldexp(1.0, i + 1));
  }
}

TEST(SolveLcp, MurtyExponentialExampleTakesTwoToTheNPivots) {
  MatrixXd M;
  VectorXd q;
  Murty(10, &M, &q);
  LcpOptions o;
  o.max_pivots = 5000;
  const LcpResult r = SolveLcp(M, q, o);
  ExpectSolution(M, q, r);
  EXPECT_EQ(r.pivots, 1 << 10);
  EXPECT_DOUBLE_EQ(r.z(9), std::ldexp(1.0, 10));
}

TEST(SolveLcp, MaxPivotsStopsTheExponentialExample) {
  MatrixXd M;
  VectorXd q;
  Murty(10, &M, &q);
  LcpOptions o;
  o.max_pivots = 100;
  const LcpResult r = SolveLcp(M, q, o);
  EXPECT_EQ(r.status, LcpStatus::kMaxPivots);
  EXPECT_EQ(r.pivots, 100);
  EXPECT_THAT(r.message, HasSubstr("max_pivots = 100"));
  // The automatic bound 50 n + 100 = 300 < 2^8: also stopped, never an endless loop.
  Murty(8, &M, &q);  // 256 pivots: within 50 * 8 + 100 = 500
  EXPECT_EQ(SolveLcp(M, q).status, LcpStatus::kSolved);
  Murty(12, &M, &q);  // 4096 > 50 * 12 + 100 = 700
  const LcpResult big = SolveLcp(M, q);
  EXPECT_EQ(big.status, LcpStatus::kMaxPivots);
  EXPECT_EQ(big.pivots, 700);
}

TEST(SolveLcp, CoveringVectorIsUsed) {
  const MatrixXd M = (MatrixXd(2, 2) << 2, 1, 1, 2).finished();
  const VectorXd q = (VectorXd(2) << -5, -6).finished();
  LcpOptions o;
  o.covering = (VectorXd(2) << 1, 100).finished();  // z0 = max(5, 0.06): w1 leaves first
  const LcpResult r = SolveLcp(M, q, o);
  ExpectSolution(M, q, r);
  EXPECT_NEAR(r.z(0), 4.0 / 3, 1e-14);
}

TEST(SolveLcp, ScaleInvariant) {  // (M, s q) -> s z, same pivots, same residual
  const MatrixXd M = (MatrixXd(3, 3) << 1, 2, 0, 0, 1, 2, 2, 0, 1).finished();
  const VectorXd q = (VectorXd(3) << -1, -2, -3).finished();
  const LcpResult ref = SolveLcp(M, q);
  ExpectSolution(M, q, ref);
  for (double s : {1e-12, 1e-6, 1e6, 1e12}) {
    const LcpResult r = SolveLcp(M, s * q);
    ExpectSolution(M, s * q, r);
    EXPECT_EQ(r.pivots, ref.pivots) << s;
    EXPECT_LT((r.z / s - ref.z).norm(), 1e-13 * ref.z.norm()) << s;
    const LcpResult rm = SolveLcp(s * M, q);  // (s M, q) -> z / s
    ExpectSolution(s * M, q, rm);
    EXPECT_LT((rm.z * s - ref.z).norm(), 1e-13 * ref.z.norm()) << s;
  }
}

// Random PSD matrices of deficient rank and random P-matrices (M = A A^T + skew): Lemke
// processes PSD (hence copositive-plus) LCPs and must solve every feasible one. Feasibility is
// built in: q = w* - M z* with complementary z*, w* >= 0 and many exact zeros (degeneracy).
TEST(SolveLcp, RandomFeasibleDegenerateProblemsAreSolved) {
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> u(-1, 1);
  std::bernoulli_distribution coin(0.5);
  int degenerate = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 30;
    const int rank = 1 + static_cast<int>(rng() % n);
    MatrixXd A(n, rank);
    for (auto& a : A.reshaped()) a = u(rng);
    MatrixXd S = MatrixXd::Zero(n, n);
    if (trial % 3 == 0) {  // add a skew part: still positive semidefinite, not symmetric
      MatrixXd K(n, n);
      for (auto& k : K.reshaped()) k = u(rng);
      S = K - K.transpose();
    }
    const MatrixXd M = A * A.transpose() + S;
    VectorXd zs = VectorXd::Zero(n), ws = VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) {
      const int kind = static_cast<int>(rng() % 3);  // 0: z > 0, 1: w > 0, 2: both zero
      if (kind == 0) zs(i) = 1 + u(rng);
      if (kind == 1) ws(i) = 1 + u(rng);
      if (kind == 2) ++degenerate;
    }
    const double scale = coin(rng) ? 1e-5 : 1.0;
    const VectorXd q = scale * (ws - M * zs);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", n = " + std::to_string(n));
    for (const LcpPivotRule rule :
         {LcpPivotRule::kLexicographic, LcpPivotRule::kLargestPivotThenLexicographic}) {
      LcpOptions o;
      o.pivot_rule = rule;
      const LcpResult r = SolveLcp(M, q, o);
      if (q.minCoeff() >= 0) {
        EXPECT_EQ(r.pivots, 0);
        continue;
      }
      ExpectSolution(M, q, r);
      // Symmetric PSD (no skew part): M z, hence w = M z + q, is the same for every solution,
      // so w must equal the w* the problem was built from.
      if (trial % 3 != 0) {
        EXPECT_LT((r.w - scale * ws).norm(), 1e-8 * (q.norm() + (M * r.z).norm()));
      }
    }
  }
  EXPECT_GT(degenerate, 500);  // the set really is degenerate
}

// --- The impact problems: a flat 2-dof body (x, phi) on n coplanar contacts ---------------
// Contact i at lever y_i: normal velocity W_i^T qdot with W_i = (1, y_i); M = diag(m, J);
// Delassus G = W^T M^-1 W is n x n of rank 2. q = W^T qdot^- < 0 (every contact approaching).
// The inelastic compression LCP  w = G z + q  gives post-impact normal velocities w >= 0.
struct FlatSlider {
  MatrixXd W;     // 2 x n
  MatrixXd Minv;  // 2 x 2
  MatrixXd G;     // n x n, rank 2
  VectorXd q;     // n
  VectorXd qdot;  // pre-impact generalized velocity
};

FlatSlider MakeFlatSlider(int n, double rotation, double m = 4e-5, double half_width = 5e-3) {
  FlatSlider s;
  s.W.resize(2, n);
  for (int i = 0; i < n; ++i) {
    s.W(0, i) = 1;
    s.W(1, i) = n == 1 ? 0 : -half_width + 2 * half_width * i / (n - 1);
  }
  const double J = m * (2 * half_width) * (2 * half_width) / 12;  // uniform bar about its centre
  s.Minv = (Eigen::Vector2d(1 / m, 1 / J)).asDiagonal();
  s.G = s.W.transpose() * s.Minv * s.W;
  // Falling at 0.3 m/s, turning at `rotation` rad/s, every contact still approaching.
  s.qdot = Eigen::Vector2d(-0.3, rotation);
  s.q = s.W.transpose() * s.qdot;
  return s;
}

// Reference post-impact velocity by the Gauss principle: the inelastic impact of the flat body
// makes the post-impact velocity the M-projection of qdot^- onto {W^T v >= 0}; the extreme
// contacts (first and last) are the only ones that can matter, so enumerate the three active
// sets {first}, {last}, {both} and take the one satisfying its KKT conditions.
Eigen::Vector2d ReferencePostImpactVelocity(const FlatSlider& s) {
  const int n = static_cast<int>(s.W.cols());
  const std::vector<std::vector<int>> sets = {{0}, {n - 1}, {0, n - 1}};
  for (const auto& set : sets) {
    MatrixXd Ws(2, set.size());
    for (std::size_t k = 0; k < set.size(); ++k) Ws.col(k) = s.W.col(set[k]);
    const MatrixXd Gs = Ws.transpose() * s.Minv * Ws;
    const VectorXd lambda = Gs.fullPivLu().solve(-Ws.transpose() * s.qdot);
    const Eigen::Vector2d v = s.qdot + s.Minv * Ws * lambda;
    const VectorXd vn = s.W.transpose() * v;
    if (lambda.minCoeff() >= 0 && vn.minCoeff() >= -1e-12 * s.q.norm()) return v;
  }
  ADD_FAILURE() << "no active set satisfies the KKT conditions";
  return Eigen::Vector2d::Zero();
}

class FlatSliderTest : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(FlatSliderTest, RankTwoDelassusLcpIsSolved) {
  const auto [n, rotation] = GetParam();
  const FlatSlider s = MakeFlatSlider(n, rotation);
  ASSERT_EQ(Eigen::FullPivLU<MatrixXd>(s.G).rank(), std::min(n, 2));
  LcpOptions lexicographic;
  lexicographic.pivot_rule = LcpPivotRule::kLexicographic;
  const LcpResult lex = SolveLcp(s.G, s.q, lexicographic);
  ExpectSolution(s.G, s.q, lex);
  // Lemke's lexicographic walk goes through the coplanar contacts: up to n + 1 pivots (measured
  // 11/9/9 for n = 10, 401/357/271 for n = 400; the exact-arithmetic path on the same data
  // takes n + 1 for omega = 0). More would mean wandering or cycling.
  EXPECT_LE(lex.pivots, n + 1) << "n = " << n;
  const LcpResult r = SolveLcp(s.G, s.q);  // default rule: largest pivot among ties
  ExpectSolution(s.G, s.q, r);
  // It jumps to the far edge: 3 pivots (z0 in, one edge, the other edge / z0 out) for every n.
  EXPECT_LE(r.pivots, 3) << "n = " << n;
  EXPECT_FALSE(r.restarted_lexicographic);
  // Post-impact normal velocities: w = G z + q = W^T (qdot + M^-1 W z) >= 0 at every contact.
  const Eigen::Vector2d v = s.qdot + s.Minv * s.W * r.z;
  const VectorXd vn = s.W.transpose() * v;
  EXPECT_GE(vn.minCoeff(), -kTol * s.q.norm());
  // And the same post-impact motion as the independent Gauss-principle reference.
  const Eigen::Vector2d ref = ReferencePostImpactVelocity(s);
  EXPECT_NEAR(v(0), ref(0), 1e-10 * s.qdot.norm());
  EXPECT_NEAR(v(1), ref(1), 1e-10 * std::abs(s.qdot(0)) / 5e-3);
}

// rotation 0: every q_i equal, the most degenerate case (all ratios tie at every pivot);
// 20 rad/s: contacts approach at different speeds; -59 rad/s: the left edge almost separating.
INSTANTIATE_TEST_SUITE_P(Contacts, FlatSliderTest,
                         ::testing::Combine(::testing::Values(2, 10, 100, 400),
                                            ::testing::Values(0.0, 20.0, -59.0)),
                         [](const auto& info) {
                           const double w = std::get<1>(info.param);
                           return "n" + std::to_string(std::get<0>(info.param)) + "_omega" +
                                  (w < 0 ? "m" : "") +
                                  std::to_string(static_cast<int>(std::abs(w)));
                         });

TEST(SolveLcp, ExpansionPhaseWithRestitutionOnFlatSlider) {
  // Poisson expansion LCP (Pfeiffer & Glocker): after compression (impulses z_C),
  // w = G z_E + (w_C + eps G z_C): q has zeros (contacts at rest) and is >= 0 unless the
  // compression impulse was shared. Here: eps = 0.5 on the n = 100 flat slider, every entry of
  // the expansion q >= 0 gives z_E = 0 without pivots; the restitution enters via q itself.
  const FlatSlider s = MakeFlatSlider(100, 20.0);
  const LcpResult c = SolveLcp(s.G, s.q);
  ExpectSolution(s.G, s.q, c);
  const VectorXd qe = c.w + 0.5 * s.G * c.z;
  const LcpResult e = SolveLcp(s.G, qe);
  ExpectSolution(s.G, qe, e);
  const VectorXd vn = s.W.transpose() * (s.qdot + s.Minv * s.W * (c.z + e.z));
  EXPECT_GE(vn.minCoeff(), -kTol * s.q.norm());
}

// --- 2D Coulomb friction (Glocker / Pfeiffer): normal + tangential split in positive parts -----
// Per contact i: unknowns z = (lambda_N, lambda_T+, lambda_T-... ) in the standard form
//   w_N   = G_NN l_N + G_NT (l_R - l_L) + qN          (l_T = l_R - l_L)
//   w_R   = G_TN l_N + G_TT (l_R - l_L) + qT + s      (s: friction saturation, "slip to the right")
//   w_L   = -(G_TN l_N + G_TT (l_R - l_L) + qT) + s
//   w_s   = mu l_N - l_R - l_L                         (friction reserve)
// with z = (l_N, l_R, l_L, s) >= 0 complementary to (w_N, w_R, w_L, w_s) >= 0.
// The matrix is not symmetric and not PSD (copositive-plus-like); Lemke solves it.
void FrictionLcp(const MatrixXd& Gnn, const MatrixXd& Gnt, const MatrixXd& Gtn, const MatrixXd& Gtt,
                 const VectorXd& qn, const VectorXd& qt, double mu, MatrixXd* A, VectorXd* b) {
  const Eigen::Index k = qn.size();
  *A = MatrixXd::Zero(4 * k, 4 * k);
  *b = VectorXd::Zero(4 * k);
  const MatrixXd I = MatrixXd::Identity(k, k);
  A->block(0, 0, k, k) = Gnn;
  A->block(0, k, k, k) = Gnt;
  A->block(0, 2 * k, k, k) = -Gnt;
  A->block(k, 0, k, k) = Gtn;
  A->block(k, k, k, k) = Gtt;
  A->block(k, 2 * k, k, k) = -Gtt;
  A->block(k, 3 * k, k, k) = I;
  A->block(2 * k, 0, k, k) = -Gtn;
  A->block(2 * k, k, k, k) = -Gtt;
  A->block(2 * k, 2 * k, k, k) = Gtt;
  A->block(2 * k, 3 * k, k, k) = I;
  A->block(3 * k, 0, k, k) = mu * I;
  A->block(3 * k, k, k, k) = -I;
  A->block(3 * k, 2 * k, k, k) = -I;
  b->segment(0, k) = qn;
  b->segment(k, k) = qt;
  b->segment(2 * k, k) = -qt;
}

TEST(SolveLcp, PointMassFrictionSlipsAndSticksAsCoulombSays) {
  // Unit point mass hitting the ground: G_NN = G_TT = 1, G_NT = 0. Normal approach 1 m/s.
  // Tangential velocity 0.2 with mu = 0.5: sticks (needs impulse 0.2 <= mu * 1).
  // Tangential velocity 2: slips, tangential impulse saturates at mu * lambda_N = 0.5.
  const MatrixXd one = MatrixXd::Ones(1, 1), zero = MatrixXd::Zero(1, 1);
  for (const double vt : {0.2, 2.0, -2.0}) {
    MatrixXd A;
    VectorXd b;
    FrictionLcp(one, zero, zero, one, -VectorXd::Ones(1), VectorXd::Constant(1, vt), 0.5, &A, &b);
    const LcpResult r = SolveLcp(A, b);
    ExpectSolution(A, b, r);
    const double ln = r.z(0), lt = r.z(1) - r.z(2);
    EXPECT_NEAR(ln, 1.0, 1e-14);
    EXPECT_NEAR(lt, std::abs(vt) < 0.5 ? -vt : (vt > 0 ? -0.5 : 0.5), 1e-14) << vt;
    EXPECT_LE(std::abs(lt), 0.5 * ln + 1e-14);  // inside the cone
  }
}

TEST(SolveLcp, FrictionalFlatSliderManyContacts) {
  // Flat slider (x, y, phi) sliding at 10 m/s, falling at 0.3 m/s onto 50 coplanar contacts
  // l/2 below the centre of mass: normal W_N = (1, 0, y_i), tangential W_T = (0, 1, -l/2).
  // Rank-3 Delassus blocks for a 200 x 200 LCP, heavily degenerate.
  const int k = 50;
  const double m = 4e-5, w = 1e-2, l = 2e-3, J = m * (w * w + l * l) / 12;
  MatrixXd Wn(3, k), Wt(3, k);
  for (int i = 0; i < k; ++i) {
    const double y = -w / 2 + w * i / (k - 1);
    Wn.col(i) << 1, 0, y;
    Wt.col(i) << 0, 1, -l / 2;
  }
  const Eigen::Vector3d Minv(1 / m, 1 / m, 1 / J);
  const Eigen::Vector3d qdot(-0.3, 10.0, 0.0);
  for (const double mu : {0.0, 0.1, 0.5, 2.0}) {
    MatrixXd A;
    VectorXd b;
    FrictionLcp(Wn.transpose() * Minv.asDiagonal() * Wn, Wn.transpose() * Minv.asDiagonal() * Wt,
                Wt.transpose() * Minv.asDiagonal() * Wn, Wt.transpose() * Minv.asDiagonal() * Wt,
                Wn.transpose() * qdot, Wt.transpose() * qdot, mu, &A, &b);
    const LcpResult r = SolveLcp(A, b);
    SCOPED_TRACE("mu = " + std::to_string(mu));
    ExpectSolution(A, b, r);
    const VectorXd ln = r.z.segment(0, k), lt = r.z.segment(k, k) - r.z.segment(2 * k, k);
    const Eigen::Vector3d v = qdot + Minv.asDiagonal() * (Wn * ln + Wt * lt);
    EXPECT_GE((Wn.transpose() * v).minCoeff(), -kTol * b.norm());  // no contact approaches
    EXPECT_TRUE(((mu * ln - lt.cwiseAbs()).array() >= -1e-12 * ln.norm()).all());  // in the cone
    EXPECT_LE(r.pivots, 4 * k);  // measured 131-151 for the 200 x 200 LCP
  }
}

// --- The lexicographic ratio test on its own -----------------------------------------------
TEST(LexicoMinRatio, TiesInTheRatioAreBrokenByRowsOfTheInverse) {
  const VectorXd x = (VectorXd(3) << 0, 0, 2).finished();
  const VectorXd col = (VectorXd(3) << 1, 2, 1).finished();
  MatrixXd binv = MatrixXd::Identity(3, 3);
  const VectorXd norms = VectorXd::Ones(3);
  const std::vector<int> cand = {0, 1, 2};
  const std::vector<int> unit = {0, 1, 2};  // binv = I: every column is a unit vector
  internal::LexicoWorkspace ws;
  ws.Resize(3);
  auto pick = [&](const VectorXd& xx, int preferred, std::span<const int> u) {
    return internal::LexicoMinRatio(xx, binv, col, norms, u, cand, preferred, 1e-11, ws);
  };
  // Rows 0 and 1 tie at ratio 0; (B^-1 row)/col: (1,0,0) vs (0,0.5,0): row 1 is smaller.
  EXPECT_EQ(pick(x, -1, {}), 1);
  EXPECT_EQ(ws.num_ties, 2);
  EXPECT_EQ(pick(x, -1, unit), 1);  // the O(1) unit-column path agrees
  // Make row 1 lexico-larger in the first column: row 0 wins.
  binv(1, 0) = 3;
  EXPECT_EQ(pick(x, -1, {}), 0);
  // The preferred row (z0) wins any tie in the first component, but not a larger ratio.
  EXPECT_EQ(pick(x, 1, {}), 1);
  EXPECT_EQ(pick(x, 2, {}), 0);
  // A slightly negative basic value (rounding) counts as zero, never as a negative step.
  const VectorXd xn = (VectorXd(3) << 1, -1e-17, 2).finished();
  EXPECT_EQ(pick(xn, -1, {}), 1);
}

TEST(LexicoMinRatio, RoundingNoiseInTheInverseDoesNotDecide) {
  // Rows 0 and 1 tie; column 0 holds noise (+-1e-17, zero in exact arithmetic), column 1 the
  // real difference: row 1 (0.5) < row 0 (0.7). Letting the noise decide would pick row 0.
  const VectorXd x = VectorXd::Zero(2);
  const VectorXd col = VectorXd::Ones(2);
  const MatrixXd binv = (MatrixXd(2, 2) << -1e-17, 0.7, 1e-17, 0.5).finished();
  const VectorXd norms = binv.cwiseAbs().rowwise().maxCoeff();
  internal::LexicoWorkspace ws;
  ws.Resize(2);
  const std::vector<int> cand = {0, 1};
  EXPECT_EQ(internal::LexicoMinRatio(x, binv, col, norms, {}, cand, -1, 1e-11, ws), 1);
}

}  // namespace
}  // namespace roughvib::sim
