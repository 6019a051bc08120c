// Internal to roughvib_fit: the least-squares problem of a fit (Ceres), its profile-likelihood
// intervals and its covariance. Included only by src/fit/*.cpp (Ceres is a private dependency).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "fit/fit.h"

namespace roughvib::fit::internal {

// Internal coordinates (SI: xi in rad). kKappa replaces eps and xi in the kappa fit.
enum Coord { kEps = 0, kXi = 1, kKr = 2, kScale = 3, kKappa = 4, kNumCoords = 5 };
const char* const kCoordNames[kNumCoords] = {"eps", "xi_deg", "kr", "scale", "kappa"};
constexpr double kDeg = std::numbers::pi / 180.0;
// Exclusive bounds are kept by this margin (user units): Ceres' bounds are inclusive.
constexpr double kBoundMargin = 1e-9;

inline double ToUser(int c, double v) { return c == kXi ? v / kDeg : v; }
inline double ToInternal(int c, double v) { return c == kXi ? v * kDeg : v; }

struct CoordSetting {
  bool free = false;
  double value = 0;                 // internal units
  double lo = 0, hi = 0;            // internal units, inclusive (margin applied)
  double lo_user = 0, hi_user = 0;  // the bound as stated (for reports)
  std::optional<Prior> prior;       // user units, as stated
};

// Residual of one frequency: (f_model(F_true, v_true) - f) / sigma_f.
struct FrequencyResidual {
  ModelKind model;
  bool use_kappa;
  double mass_kg, kl, frequency_Hz, sigma_Hz;
  template <typename T>
  bool operator()(const T* eps, const T* xi, const T* kr, const T* scale, const T* kappa,
                  const T* load, const T* speed, T* r) const {
    const T f =
        use_kappa
            ? FrequencyFromKappa(model, load[0], speed[0], mass_kg, kl, kr[0], kappa[0], scale[0])
            : Frequency(model, load[0], speed[0], mass_kg, kl, kr[0], eps[0], xi[0], scale[0]);
    r[0] = (f - frequency_Hz) / sigma_Hz;
    return true;
  }
};

// (x - observed) / sigma: a Gaussian prior, or an observed load/speed (errors in variables).
struct GaussianResidual {
  double observed, sigma, factor;  // factor converts the block value to the observed unit
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = (x[0] * factor - observed) / sigma;
    return true;
  }
};

// Ceres reports through glog (residual blocks that evaluate to inf, invalid steps, rank
// deficiency) on stderr, unasked: roughvib reports every outcome itself (FitResult::message,
// warnings), so glog is set, once per process, to print nothing below FATAL. A FATAL (a Ceres
// CHECK that failed) still prints: it aborts. Called by every Engine.
void QuietCeresLogging();

// One least-squares problem over all series. Not movable: Ceres holds pointers into it.
class Engine {
 public:
  Engine(const std::vector<Series>& series, ModelKind model, bool use_kappa,
         const std::array<CoordSetting, kNumCoords>& coords, bool kr_shared, const Loss& loss,
         bool eiv)
      : coords_(coords) {
    QuietCeresLogging();
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_ = std::make_unique<ceres::Problem>(po);
    switch (loss.kind) {
      case LossKind::kSquared:
        break;
      case LossKind::kHuber:
        loss_ = std::make_unique<ceres::HuberLoss>(loss.scale);
        break;
      case LossKind::kCauchy:
        loss_ = std::make_unique<ceres::CauchyLoss>(loss.scale);
        break;
    }
    size_t n = 0;
    for (const auto& s : series) n += s.points.size();
    // Every parameter block in one allocation, in a fixed order: the coordinates, each series'
    // k_r, the true loads, the true speeds. ceres::Covariance orders the blocks by address, so
    // with separate allocations the heap's layout (randomised per run) decided the order in which
    // the covariance sums, and its last bits changed from run to run.
    blocks_.assign(kNumCoords + series.size() + 2 * n, 0.0);
    theta_ = blocks_.data();
    kr_series_ = theta_ + kNumCoords;
    load_ = kr_series_ + series.size();
    speed_ = load_ + n;
    for (int c = 0; c < kNumCoords; ++c) theta_[c] = coords[c].value;
    for (int c = 0; c < kNumCoords; ++c) problem_->AddParameterBlock(&theta_[c], 1);
    size_t k = 0;  // the point's index over all series
    for (size_t si = 0; si < series.size(); ++si) {
      const auto& s = series[si];
      kr_series_[si] = *s.slider.kr;
      double* kr = kr_shared ? &theta_[kKr] : &kr_series_[si];
      if (!kr_shared) {
        problem_->AddParameterBlock(kr, 1);
        problem_->SetParameterBlockConstant(kr);
      }
      for (const auto& p : s.points) {
        load_[k] = p.load_N;
        speed_[k] = p.speed_m_s;
        double* F = &load_[k];
        double* v = &speed_[k];
        ++k;
        auto* cost = new ceres::AutoDiffCostFunction<FrequencyResidual, 1, 1, 1, 1, 1, 1, 1, 1>(
            new FrequencyResidual{model, use_kappa, *s.slider.mass_kg, *s.slider.kl, p.frequency_Hz,
                                  p.frequency_sigma_Hz});
        data_ids_.push_back(problem_->AddResidualBlock(cost, loss_.get(), &theta_[kEps],
                                                       &theta_[kXi], kr, &theta_[kScale],
                                                       &theta_[kKappa], F, v));
        auto observe = [&](double* x, const std::optional<double>& sigma, double observed) {
          if (eiv && sigma) {
            other_ids_.push_back(
                problem_->AddResidualBlock(new ceres::AutoDiffCostFunction<GaussianResidual, 1, 1>(
                                               new GaussianResidual{observed, *sigma, 1.0}),
                                           nullptr, x));
            problem_->SetParameterLowerBound(x, 0, observed * 1e-9);  // loads, speeds > 0
            nuisance_.push_back(x);
          } else {
            problem_->SetParameterBlockConstant(x);
          }
        };
        observe(F, p.load_sigma_N, p.load_N);
        observe(v, p.speed_sigma_m_s, p.speed_m_s);
      }
    }
    for (int c = 0; c < kNumCoords; ++c) {
      if (!coords[c].free) {
        problem_->SetParameterBlockConstant(&theta_[c]);
        continue;
      }
      problem_->SetParameterLowerBound(&theta_[c], 0, coords[c].lo);
      problem_->SetParameterUpperBound(&theta_[c], 0, coords[c].hi);
      free_.push_back(c);
      if (coords[c].prior) {
        // The prior is stated in user units: (x_user - mean) / sigma, x_user = x * factor.
        other_ids_.push_back(problem_->AddResidualBlock(
            new ceres::AutoDiffCostFunction<GaussianResidual, 1, 1>(new GaussianResidual{
                coords[c].prior->mean, coords[c].prior->sigma, ToUser(c, 1.0)}),
            nullptr, &theta_[c]));
      }
    }
    // With true loads/speeds as parameters, each appears in its own two residuals only: Schur
    // elimination of them (Ceres finds the independent set) keeps each step small.
    options_.linear_solver_type = nuisance_.empty() ? ceres::DENSE_QR : ceres::DENSE_SCHUR;
    options_.minimizer_type = ceres::TRUST_REGION;
    options_.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options_.function_tolerance = 1e-15;
    options_.gradient_tolerance = 1e-15;
    options_.parameter_tolerance = 1e-13;
    options_.max_num_iterations = 500;
    options_.logging_type = ceres::SILENT;
    options_.minimizer_progress_to_stdout = false;
    options_.num_threads = 1;
  }
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  const std::vector<int>& free() const { return free_; }
  double value(int c) const { return theta_[c]; }
  double* block(int c) { return &theta_[c]; }
  const CoordSetting& setting(int c) const { return coords_[c]; }
  size_t n_nuisance() const { return nuisance_.size(); }
  double load(size_t i) const { return load_[i]; }
  double speed(size_t i) const { return speed_[i]; }
  double kr_of_series(size_t s) const { return kr_series_[s]; }
  ceres::Problem& problem() { return *problem_; }

  ceres::Solver::Summary Solve() {
    ceres::Solver::Summary summary;
    ceres::Solve(options_, problem_.get(), &summary);
    return summary;
  }
  // 2 * Ceres cost with the loss applied: the objective the profile thresholds refer to.
  double Objective() {
    double cost = 0;
    ceres::Problem::EvaluateOptions eo;
    problem_->Evaluate(eo, &cost, nullptr, nullptr, nullptr);
    return 2.0 * cost;
  }
  // Squared normalised residuals without the loss: data only, and everything.
  void Chi2(double* data, double* all) {
    *data = SumSquares(data_ids_);
    *all = *data + SumSquares(other_ids_);
  }
  std::vector<double> DataResiduals() {
    std::vector<double> r;
    for (auto id : data_ids_) {
      double cost = 0, res = 0;
      problem_->EvaluateResidualBlock(id, false, &cost, &res, nullptr);
      r.push_back(res);
    }
    return r;
  }
  size_t n_residuals() const { return data_ids_.size() + other_ids_.size(); }

  // The Jacobian of all residuals (loss applied, as the covariance sees it) with respect to the
  // free coordinates and then the free true loads/speeds.
  Eigen::MatrixXd Jacobian() {
    ceres::Problem::EvaluateOptions eo;
    for (int c : free_) eo.parameter_blocks.push_back(&theta_[c]);
    for (double* x : nuisance_) eo.parameter_blocks.push_back(x);
    ceres::CRSMatrix crs;
    double cost = 0;
    problem_->Evaluate(eo, &cost, nullptr, nullptr, &crs);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
    for (int r = 0; r < crs.num_rows; ++r)
      for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
    return J;
  }

  struct State {
    std::array<double, kNumCoords> theta;
    std::vector<double> load, speed;
  };
  State Save() const {
    State s;
    std::copy(theta_, theta_ + kNumCoords, s.theta.begin());
    s.load.assign(static_cast<const double*>(load_), static_cast<const double*>(speed_));
    s.speed.assign(static_cast<const double*>(speed_), blocks_.data() + blocks_.size());
    return s;
  }
  void Restore(const State& s) {
    std::copy(s.theta.begin(), s.theta.end(), theta_);
    std::copy(s.load.begin(), s.load.end(), load_);
    std::copy(s.speed.begin(), s.speed.end(), speed_);
  }

  // Objective with coordinate c held at x and everything else re-optimised.
  double ProfileAt(int c, double x, bool* solver_ok) {
    theta_[c] = x;
    if (free_.size() > 1 || !nuisance_.empty()) {
      auto s = Solve();
      if (s.termination_type == ceres::FAILURE) *solver_ok = false;
    }
    return Objective();
  }

 private:
  double SumSquares(const std::vector<ceres::ResidualBlockId>& ids) {
    double sum = 0;
    for (auto id : ids) {
      double cost = 0, res = 0;
      problem_->EvaluateResidualBlock(id, false, &cost, &res, nullptr);
      sum += res * res;
    }
    return sum;
  }

  std::array<CoordSetting, kNumCoords> coords_;
  std::vector<double> blocks_;   // every parameter block (above); the pointers below point into it
  double* theta_ = nullptr;      // kNumCoords coordinates
  double* kr_series_ = nullptr;  // per series (held constant)
  double* load_ = nullptr;       // true load per point
  double* speed_ = nullptr;      // true speed per point
  std::vector<double*> nuisance_;
  std::vector<int> free_;
  std::vector<ceres::ResidualBlockId> data_ids_, other_ids_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::unique_ptr<ceres::Problem> problem_;
  ceres::Solver::Options options_;
};

// Profile-likelihood interval of coordinate c (internal units in, user units out): re-optimise
// the others at each fixed value, step outward from the optimum (doubling `step`) until the
// objective rises by `threshold`, then find the crossing with Brent's method. An end reached at
// a bound before the rise is open. Leaves the engine at its optimum.
Interval ProfileInterval(Engine& e, int c, double objective_min, double threshold, double step,
                         std::vector<std::string>* warnings);

struct CovarianceOutcome {
  bool computed = false;
  std::string message;
  Eigen::MatrixXd cov;  // internal units, free coordinates in Engine::free() order
};
// ceres::Covariance (DENSE_SVD, null_space_rank 0) of the free coordinates; Compute()'s result is
// checked and a rank-deficient Jacobian reported in `message`, never returned as numbers.
CovarianceOutcome ComputeCovariance(Engine& e);

}  // namespace roughvib::fit::internal
