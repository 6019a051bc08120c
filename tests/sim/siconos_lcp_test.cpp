// The Siconos LCP test collection (../shared/data/peers/siconos-lcp/, Apache-2.0, INRIA): one
// test per file against expected.json, plus the reader of Siconos's .dat layout.
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "sim/lcp.h"
#include "sim/siconos_dat.h"

namespace roughvib::sim {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const fs::path kDir = fs::path(ROUGHVIB_SHARED_DIR) / "data" / "peers" / "siconos-lcp";

// The whole upstream collection (README: "all 20 files"); listed here so that a missing one
// is noticed rather than silently not tested.
const char* const kFiles[] = {
    "lcp_CPS_1.dat",
    "lcp_CPS_2.dat",
    "lcp_CPS_3.dat",
    "lcp_CPS_4.dat",
    "lcp_CPS_4bis.dat",
    "lcp_CPS_5.dat",
    "lcp_Pang_isolated_sol.dat",
    "lcp_Pang_isolated_sol_perturbed.dat",
    "lcp_deudeu.dat",
    "lcp_deudeu_block.dat",
    "lcp_enum_fails.dat",
    "lcp_exp_murty.dat",
    "lcp_exp_murty2.dat",
    "lcp_inf_sol_perturbed.dat",
    "lcp_mmc.dat",
    "lcp_ortiz.dat",
    "lcp_ortiz_block.dat",
    "lcp_tobenna.dat",
    "lcp_trivial.dat",
    "lcp_trivial_block.dat",
};

// Pivots (first one included) of Lemke's method in exact rational arithmetic with our rules,
// from tests/sim/exact_lemke.py. They equal Siconos's ITER_DONE + 1 on every file except
// CPS_4bis, where Siconos's floating-point lexicographic test takes one exchange more (6).
const std::map<std::string, int> kExactPivots = {
    {"lcp_CPS_1.dat", 2},
    {"lcp_CPS_2.dat", 5},
    {"lcp_CPS_3.dat", 1},
    {"lcp_CPS_4.dat", 5},
    {"lcp_CPS_4bis.dat", 5},
    {"lcp_CPS_5.dat", 2},
    {"lcp_Pang_isolated_sol.dat", 3},
    {"lcp_Pang_isolated_sol_perturbed.dat", 4},
    {"lcp_deudeu.dat", 3},
    {"lcp_deudeu_block.dat", 3},
    {"lcp_enum_fails.dat", 8},
    {"lcp_exp_murty.dat", 2},
    {"lcp_exp_murty2.dat", 64},
    {"lcp_inf_sol_perturbed.dat", 5},
    {"lcp_mmc.dat", 23},
    {"lcp_ortiz.dat", 3},
    {"lcp_ortiz_block.dat", 3},
    {"lcp_tobenna.dat", 127},
    {"lcp_trivial.dat", 10},
    {"lcp_trivial_block.dat", 10},
};

const nlohmann::json* Expected() {
  static const nlohmann::json* j = [] {
    std::ifstream in(kDir / "expected.json");
    if (!in) return static_cast<nlohmann::json*>(nullptr);
    return new nlohmann::json(nlohmann::json::parse(in));
  }();
  return j;
}

class SiconosCollection : public ::testing::TestWithParam<const char*> {};

TEST_P(SiconosCollection, LemkeMatchesExpected) {
  const std::string name = GetParam();
  if (!fs::exists(kDir / name) || Expected() == nullptr)
    GTEST_SKIP() << "Siconos LCP collection not found at " << kDir << " (optional peer data)";
  ASSERT_TRUE(Expected()->contains(name)) << name << " missing from expected.json";
  const nlohmann::json& e = (*Expected())[name];
  const auto p = ReadSiconosLcp((kDir / name).string());
  ASSERT_EQ(p.q.size(), e.at("n").get<int>());
  EXPECT_EQ(std::string(StorageName(p.storage)),
            e.at("storage").get<std::string>() == "dense" ? "dense" : "sparse-block");

  LcpOptions lexicographic;
  lexicographic.pivot_rule = LcpPivotRule::kLexicographic;
  const LcpResult r = SolveLcp(p.M, p.q, lexicographic);
  const double tol = LcpOptions{}.tolerance;
  // The floating-point run follows the exact-arithmetic pivot path (no rounding-decided ties).
  EXPECT_EQ(r.pivots, kExactPivots.at(name));
  // The default rule (largest pivot, lexicographic fallback) ends the same way.
  const LcpResult d = SolveLcp(p.M, p.q);
  EXPECT_EQ(d.status, r.status) << d.message;
  if (d.status == LcpStatus::kSolved) {
    EXPECT_TRUE(IsLcpSolution(p.M, p.q, d.z, tol)) << d.residual;
  }
  // lcp_tobenna makes the largest-pivot rule cycle: the repeated basis is detected and the
  // solve restarted lexicographically (pivots of both runs counted).
  EXPECT_EQ(d.restarted_lexicographic, name == "lcp_tobenna.dat");
  if (d.restarted_lexicographic) {
    EXPECT_GT(d.pivots, r.pivots);
    EXPECT_THAT(d.message, HasSubstr("restarted with the lexicographic rule"));
  }
  if (e.at("solved").get<bool>()) {
    ASSERT_EQ(r.status, LcpStatus::kSolved) << r.message;
    EXPECT_TRUE(IsLcpSolution(p.M, p.q, r.z, tol)) << "residual " << r.residual;
    EXPECT_GE(r.z.minCoeff(), 0.0);
    EXPECT_GE(r.w.minCoeff(), -tol * p.q.norm());
    // Siconos's lcp_lexicolemke (covering vector e, lexicographic rule) counts the pivots after
    // the first; same path except CPS_4bis (see kExactPivots).
    if (name != "lcp_CPS_4bis.dat") {
      EXPECT_EQ(r.pivots, e.at("iterations").get<int>() + 1);
    }
    // Unique solution: z must be Siconos's. 1e-9 relative: the reference has round-off of the
    // order of its own error (up to 3.5e-12 relative, tobenna) times cond(M) for z.
    const Eigen::VectorXd z_ref =
        Eigen::Map<const Eigen::VectorXd>(e.at("z").get<std::vector<double>>().data(), p.q.size());
    if (e.at("unique").is_boolean() && e.at("unique").get<bool>()) {
      EXPECT_LE((r.z - z_ref).norm(), 1e-9 * z_ref.norm()) << "z differs from Siconos's";
    }
    // Non-unique (CPS_1, CPS_5, inf_sol_perturbed) or undecided (tobenna): any valid solution
    // does; ours happens to be Siconos's as well, which we record without demanding it.
    RecordProperty("matches_siconos_z", (r.z - z_ref).norm() <= 1e-9 * z_ref.norm() ? "yes" : "no");
  } else {
    // Lemke is known to fail here (CPS_3: ray on a solvable bimatrix game; Pang perturbed:
    // infeasible). We must say so, never report a non-solution as solved.
    EXPECT_EQ(r.status, LcpStatus::kRay) << r.message;
    EXPECT_FALSE(IsLcpSolution(p.M, p.q, r.z, tol));
    EXPECT_TRUE(e.at("upstream_test_lemke_will_fail").get<bool>());
  }
}

INSTANTIATE_TEST_SUITE_P(Siconos, SiconosCollection, ::testing::ValuesIn(kFiles),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string s = info.param;
                           s = s.substr(4, s.size() - 8);  // lcp_X.dat -> X
                           for (char& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

TEST(SiconosCollectionFiles, ExpectedListsExactlyTheseFiles) {
  if (Expected() == nullptr) GTEST_SKIP() << "Siconos LCP collection not found at " << kDir;
  std::size_t count = 0;
  for (const auto& [key, value] : Expected()->items())
    if (key != "_meta") ++count;
  EXPECT_EQ(count, std::size(kFiles));
}

// --- Reader ---------------------------------------------------------------------------------
TEST(SiconosDat, DenseIsColumnMajor) {
  // Two text lines "1 2" and "3 4" are the two COLUMNS: M = [[1, 3], [2, 4]].
  const auto p = ParseSiconosLcp("2\n0\n2\n2\n2\t2\n1 2\n3 4\n-1 -2\n\ncomment here\n", "t.dat");
  EXPECT_EQ(p.M(0, 0), 1);
  EXPECT_EQ(p.M(1, 0), 2);
  EXPECT_EQ(p.M(0, 1), 3);
  EXPECT_EQ(p.M(1, 1), 4);
  EXPECT_EQ(p.q(1), -2);
  EXPECT_EQ(p.comment, "comment here");
  EXPECT_EQ(p.storage, SiconosLcp::Storage::kDense);
}

TEST(SiconosDat, MurtyFileIsUpperTriangular) {
  if (!fs::exists(kDir / "lcp_exp_murty.dat")) GTEST_SKIP() << "Siconos collection absent";
  const auto p = ReadSiconosLcp((kDir / "lcp_exp_murty.dat").string());
  // README: the file displays a lower-triangular pattern, M is upper triangular.
  EXPECT_EQ(p.M(0, 5), 2);
  EXPECT_EQ(p.M(5, 0), 0);
  EXPECT_EQ(p.comment, "# from Murty (1988) chapter 6");
}

TEST(SiconosDat, SparseBlockTwinsEqualTheirDenseFiles) {
  for (const char* base : {"deudeu", "ortiz", "trivial"}) {
    const fs::path dense = kDir / (std::string("lcp_") + base + ".dat");
    const fs::path block = kDir / (std::string("lcp_") + base + "_block.dat");
    if (!fs::exists(dense) || !fs::exists(block)) GTEST_SKIP() << "Siconos collection absent";
    const auto a = ReadSiconosLcp(dense.string());
    const auto b = ReadSiconosLcp(block.string());
    EXPECT_EQ(b.storage, SiconosLcp::Storage::kSparseBlock);
    EXPECT_EQ(a.M, b.M) << base;
    EXPECT_EQ(a.q, b.q) << base;
  }
}

TEST(SiconosDat, FormatRoundTripsExactly) {
  Eigen::MatrixXd M(3, 3);
  M << 1.0 / 3, -2e-300, 7, 0, 1e300, -0.1, 5, 6, 2.0 / 7;
  const Eigen::VectorXd q = (Eigen::VectorXd(3) << -1.0 / 9, 0, 3.25).finished();
  const auto p = ParseSiconosLcp(FormatSiconosLcp(M, q, "# roughvib impact 3"), "round-trip");
  EXPECT_EQ(p.M, M);
  EXPECT_EQ(p.q, q);
  EXPECT_EQ(p.comment, "# roughvib impact 3");
}

void ExpectParseError(const std::string& text, const std::string& message) {
  try {
    ParseSiconosLcp(text, "bad.dat");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(message));
  }
}

TEST(SiconosDat, ErrorsNameFileLineAndValue) {
  ExpectParseError("2\n0\n2\n2\n2 2\n1 2\n3 x4\n-1 -2\n",
                   "bad.dat:7: expected a finite number for M(1,1) (entry 4 of 4, column-major), "
                   "found 'x4'");
  ExpectParseError("2\n0\n2\n3\n", "bad.dat:4: M is 2 x 3, expected n x n = 2 x 2");
  ExpectParseError("2\n0\n2\n2\n2 3\n",
                   "bad.dat:5: dense matrix header says 2 x 3, expected 2 x 2");
  ExpectParseError("2\n0\n2\n2\n2 2\n1 2\n3 4\n-1\n",
                   "bad.dat: unexpected end of file after line 8: expected q(1) (entry 2 of 2)");
  ExpectParseError("two\n", "bad.dat:1: expected an integer for the problem size n, found 'two'");
  ExpectParseError("0\n",
                   "bad.dat:1: the problem size n = 0 is outside the allowed range 1 .. 10000");
  ExpectParseError("1\n3\n",
                   "bad.dat:2: the storage type (0 dense, 1 sparse block) = 3 is outside");
  ExpectParseError("1\n0\n1\n1\n1 1\nnan\n1\n", "bad.dat:6: expected a finite number for M(0,0)");
  ExpectParseError("1\n0\n1\n1\n1 1\n1\n1e999\n", "bad.dat:7: expected a finite number for q(0)");
  ExpectParseError("", "bad.dat: unexpected end of file after line 1: expected the problem size n");
  // Sparse block: block row ends must reach n, block numbers must be in order.
  ExpectParseError("2\n1\n2\n2\n1\n1\n1\n1\n",
                   "bad.dat:8: blocksize0 ends at 1, expected the matrix size 2");
  ExpectParseError("2\n1\n2\n2\n1\n1\n1\n2\n2\n2\n1\n0 1\n0\n7\n",
                   "bad.dat:14: the block number 0 = 7 is outside the allowed range 0 .. 0");
}

TEST(SiconosDat, MissingFileIsAnError) {
  try {
    ReadSiconosLcp("/nonexistent/x.dat");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/x.dat: cannot open the LCP file"));
  }
}

}  // namespace
}  // namespace roughvib::sim
