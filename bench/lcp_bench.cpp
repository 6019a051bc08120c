// Lemke's method (src/sim/lcp.h) against Siconos's lcp_lexicolemke, in the same process:
//   * flat slider on n coplanar contacts: rank-2 Delassus matrix, n = 10 .. 400
//     (omega = 0: every q_i equal, most degenerate; omega = 20 rad/s: contacts approach unevenly)
//   * frictional flat slider (Glocker/Pfeiffer 2D friction LCP, 4 unknowns per contact)
//   * every Siconos test problem in ../shared/data/peers/siconos-lcp/
// roughvib/ = default rule (largest pivot, lexicographic restart), roughvib_lex/ = lexicographic,
// siconos/ = lcp_lexicolemke with default options (itermax 10000).
// Counters: n, pivots (first pivot included, for both solvers), residual (LcpResidual of the
// returned z: the same acceptance measure for both). bench/lcp_compare.py turns the JSON output
// into time ratios.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/lcp.h"
#include "sim/siconos_dat.h"

#ifdef ROUGHVIB_HAVE_SICONOS
#include <LCP_Solvers.h>
#include <LinearComplementarityProblem.h>
#include <NumericsMatrix.h>
#include <SolverOptions.h>
#include <lcp_cst.h>
#endif

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using roughvib::sim::LcpResidual;
using roughvib::sim::SolveLcp;

struct Problem {
  std::string name;
  MatrixXd M;
  VectorXd q;
};

// n contacts at levers y_i in [-w/2, w/2] on a body (x, phi), m = 4e-5 kg, w = 1 cm:
// G = W^T diag(1/m, 1/J) W (rank 2), q = W^T (-0.3 m/s, omega).
Problem FlatSlider(int n, double omega) {
  const double m = 4e-5, half = 5e-3, J = m * (2 * half) * (2 * half) / 12;
  MatrixXd W(2, n);
  for (int i = 0; i < n; ++i) W.col(i) << 1, -half + 2 * half * i / (n - 1);
  const Eigen::Vector2d minv(1 / m, 1 / J);
  return {"flat_n" + std::to_string(n) + "_omega" + std::to_string(static_cast<int>(omega)),
          W.transpose() * minv.asDiagonal() * W, W.transpose() * Eigen::Vector2d(-0.3, omega)};
}

// k contacts of a slider (x, y, phi) l/2 below the centre of mass, sliding at 10 m/s:
// unknowns (l_N, l_R, l_L, s) per contact as in tests/sim/lcp_test.cpp (FrictionLcp).
Problem FrictionFlat(int k, double mu) {
  const double m = 4e-5, w = 1e-2, l = 2e-3, J = m * (w * w + l * l) / 12;
  MatrixXd Wn(3, k), Wt(3, k);
  for (int i = 0; i < k; ++i) {
    Wn.col(i) << 1, 0, -w / 2 + w * i / (k - 1);
    Wt.col(i) << 0, 1, -l / 2;
  }
  const Eigen::Vector3d minv(1 / m, 1 / m, 1 / J), qdot(-0.3, 10, 0);
  const MatrixXd Gnn = Wn.transpose() * minv.asDiagonal() * Wn,
                 Gnt = Wn.transpose() * minv.asDiagonal() * Wt,
                 Gtn = Wt.transpose() * minv.asDiagonal() * Wn,
                 Gtt = Wt.transpose() * minv.asDiagonal() * Wt, I = MatrixXd::Identity(k, k);
  Problem p{"friction_k" + std::to_string(k) + "_mu" + std::to_string(mu).substr(0, 3),
            MatrixXd::Zero(4 * k, 4 * k), VectorXd::Zero(4 * k)};
  p.M.block(0, 0, k, k) = Gnn;
  p.M.block(0, k, k, k) = Gnt;
  p.M.block(0, 2 * k, k, k) = -Gnt;
  p.M.block(k, 0, k, k) = Gtn;
  p.M.block(k, k, k, k) = Gtt;
  p.M.block(k, 2 * k, k, k) = -Gtt;
  p.M.block(k, 3 * k, k, k) = I;
  p.M.block(2 * k, 0, k, k) = -Gtn;
  p.M.block(2 * k, k, k, k) = -Gtt;
  p.M.block(2 * k, 2 * k, k, k) = Gtt;
  p.M.block(2 * k, 3 * k, k, k) = I;
  p.M.block(3 * k, 0, k, k) = mu * I;
  p.M.block(3 * k, k, k, k) = -I;
  p.M.block(3 * k, 2 * k, k, k) = -I;
  p.q.segment(0, k) = Wn.transpose() * qdot;
  p.q.segment(k, k) = Wt.transpose() * qdot;
  p.q.segment(2 * k, k) = -Wt.transpose() * qdot;
  return p;
}

void Roughvib(benchmark::State& state, const Problem& p, roughvib::sim::LcpPivotRule rule) {
  roughvib::sim::LcpOptions options;
  options.pivot_rule = rule;
  roughvib::sim::LcpResult r;
  for (auto _ : state) {
    r = SolveLcp(p.M, p.q, options);
    benchmark::DoNotOptimize(r.z.data());
  }
  state.counters["n"] = static_cast<double>(p.q.size());
  state.counters["pivots"] = r.pivots;
  state.counters["residual"] = r.residual;
  state.counters["solved"] = r.status == roughvib::sim::LcpStatus::kSolved;
  state.counters["restarted"] = r.restarted_lexicographic;
}

#ifdef ROUGHVIB_HAVE_SICONOS
void Siconos(benchmark::State& state, const Problem& p) {
  const int n = static_cast<int>(p.q.size());
  MatrixXd M = p.M;  // Siconos's dense storage is column-major, as Eigen's
  VectorXd q = p.q, z(n), w(n);
  NumericsMatrix* nm = NM_create_from_data(NM_DENSE, n, n, M.data());
  LinearComplementarityProblem lcp{n, nm, q.data()};
  SolverOptions* options = solver_options_create(SICONOS_LCP_LEMKE);
  int info = 0;
  for (auto _ : state) {
    lcp_lexicolemke(&lcp, z.data(), w.data(), &info, options);
    benchmark::DoNotOptimize(z.data());
  }
  state.counters["n"] = n;
  state.counters["pivots"] = options->iparam[SICONOS_IPARAM_ITER_DONE] + 1;
  state.counters["residual"] = LcpResidual(p.M, p.q, z);
  state.counters["solved"] = LcpResidual(p.M, p.q, z) <= 1e-10;
  solver_options_delete(options);
  nm->matrix0 = nullptr;  // owned by M
  NM_free(nm);
}
#endif

}  // namespace

int main(int argc, char** argv) {
  static std::vector<Problem> problems;
  for (int n : {10, 25, 50, 100, 200, 400})
    for (double omega : {0.0, 20.0}) problems.push_back(FlatSlider(n, omega));
  for (int k : {2, 10, 50})
    for (double mu : {0.1, 0.5}) problems.push_back(FrictionFlat(k, mu));
  const std::filesystem::path dir =
      std::filesystem::path(ROUGHVIB_SHARED_DIR) / "data" / "peers" / "siconos-lcp";
  if (std::filesystem::is_directory(dir)) {
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".dat") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      const auto lcp = roughvib::sim::ReadSiconosLcp(f.string());
      problems.push_back({"siconos_" + f.stem().string(), lcp.M, lcp.q});
    }
  }
  for (const Problem& p : problems) {
    benchmark::RegisterBenchmark(("roughvib/" + p.name).c_str(), Roughvib, p,
                                 roughvib::sim::LcpPivotRule::kLargestPivotThenLexicographic)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("roughvib_lex/" + p.name).c_str(), Roughvib, p,
                                 roughvib::sim::LcpPivotRule::kLexicographic)
        ->Unit(benchmark::kMicrosecond);
#ifdef ROUGHVIB_HAVE_SICONOS
    benchmark::RegisterBenchmark(("siconos/" + p.name).c_str(), Siconos, p)
        ->Unit(benchmark::kMicrosecond);
#endif
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
