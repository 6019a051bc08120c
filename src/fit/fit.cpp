#include "fit/fit.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <glog/logging.h>
#include <unsupported/Eigen/SpecialFunctions>

#include "model/errors.h"
#include "model/internal/root_finding.h"

namespace roughvib::fit {

namespace {

// Internal coordinates (SI: xi in rad). kKappa replaces eps and xi in the kappa fit.
enum Coord { kEps = 0, kXi = 1, kKr = 2, kScale = 3, kKappa = 4, kNumCoords = 5 };
const char* const kCoordNames[kNumCoords] = {"eps", "xi_deg", "kr", "scale", "kappa"};
constexpr double kDeg = std::numbers::pi / 180.0;
// Exclusive bounds are kept by this margin (user units): Ceres' bounds are inclusive.
constexpr double kBoundMargin = 1e-9;

double ToUser(int c, double v) { return c == kXi ? v / kDeg : v; }
double ToInternal(int c, double v) { return c == kXi ? v * kDeg : v; }

std::string Fmt(double v, int digits = 6) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

struct CoordSetting {
  bool free = false;
  double value = 0;            // internal units
  double lo = 0, hi = 0;       // internal units, inclusive (margin applied)
  double lo_user = 0, hi_user = 0;  // the bound as stated (for reports)
  std::optional<Prior> prior;  // user units, as stated
};

// Residual of one frequency: (f_model(F_true, v_true) - f) / sigma_f.
struct FrequencyResidual {
  ModelKind model;
  bool use_kappa;
  double mass_kg, kl, frequency_Hz, sigma_Hz;
  template <typename T>
  bool operator()(const T* eps, const T* xi, const T* kr, const T* scale, const T* kappa,
                  const T* load, const T* speed, T* r) const {
    const T f = use_kappa
                    ? FrequencyFromKappa(model, load[0], speed[0], mass_kg, kl, kr[0], kappa[0],
                                         scale[0])
                    : Frequency(model, load[0], speed[0], mass_kg, kl, kr[0], eps[0], xi[0],
                                scale[0]);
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

// One least-squares problem over all series. Not movable: Ceres holds pointers into it.
class Engine {
 public:
  Engine(const std::vector<Series>& series, ModelKind model, bool use_kappa,
         const std::array<CoordSetting, kNumCoords>& coords, bool kr_shared, const Loss& loss,
         bool eiv)
      : coords_(coords) {
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_ = std::make_unique<ceres::Problem>(po);
    switch (loss.kind) {
      case LossKind::kSquared: break;
      case LossKind::kHuber: loss_ = std::make_unique<ceres::HuberLoss>(loss.scale); break;
      case LossKind::kCauchy: loss_ = std::make_unique<ceres::CauchyLoss>(loss.scale); break;
    }
    for (int c = 0; c < kNumCoords; ++c) theta_[c] = coords[c].value;
    size_t n = 0;
    for (const auto& s : series) n += s.points.size();
    load_.reserve(n);
    speed_.reserve(n);
    kr_series_.reserve(series.size());
    for (int c = 0; c < kNumCoords; ++c) problem_->AddParameterBlock(&theta_[c], 1);
    for (size_t si = 0; si < series.size(); ++si) {
      const auto& s = series[si];
      kr_series_.push_back(*s.slider.kr);
      double* kr = kr_shared ? &theta_[kKr] : &kr_series_.back();
      if (!kr_shared) {
        problem_->AddParameterBlock(kr, 1);
        problem_->SetParameterBlockConstant(kr);
      }
      for (const auto& p : s.points) {
        load_.push_back(p.load_N);
        speed_.push_back(p.speed_m_s);
        double* F = &load_.back();
        double* v = &speed_.back();
        auto* cost = new ceres::AutoDiffCostFunction<FrequencyResidual, 1, 1, 1, 1, 1, 1, 1, 1>(
            new FrequencyResidual{model, use_kappa, *s.slider.mass_kg, *s.slider.kl,
                                  p.frequency_Hz, p.frequency_sigma_Hz});
        data_ids_.push_back(problem_->AddResidualBlock(cost, loss_.get(), &theta_[kEps],
                                                       &theta_[kXi], kr, &theta_[kScale],
                                                       &theta_[kKappa], F, v));
        auto observe = [&](double* x, const std::optional<double>& sigma, double observed) {
          if (eiv && sigma) {
            other_ids_.push_back(problem_->AddResidualBlock(
                new ceres::AutoDiffCostFunction<GaussianResidual, 1, 1>(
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
  State Save() const { return {theta_, load_, speed_}; }
  void Restore(const State& s) {
    theta_ = s.theta;
    std::copy(s.load.begin(), s.load.end(), load_.begin());
    std::copy(s.speed.begin(), s.speed.end(), speed_.begin());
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
  std::array<double, kNumCoords> theta_{};
  std::vector<double> load_, speed_, kr_series_;
  std::vector<double*> nuisance_;
  std::vector<int> free_;
  std::vector<ceres::ResidualBlockId> data_ids_, other_ids_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::unique_ptr<ceres::Problem> problem_;
  ceres::Solver::Options options_;
};

// Profile-likelihood interval of coordinate c (internal units): re-optimise the others at each
// fixed value, step outward (doubling) until the objective rises by `threshold`, then find the
// crossing with Brent's method. An end reached at a bound before the rise is open.
Interval ProfileInterval(Engine& e, int c, double objective_min, double threshold, double step,
                         std::vector<std::string>* warnings) {
  Interval out;
  out.method = "profile";
  const auto opt = e.Save();
  const CoordSetting& cs = e.setting(c);
  const double x0 = e.value(c);
  e.problem().SetParameterBlockConstant(e.block(c));
  bool solver_ok = true;
  double lower_seen = objective_min;
  double ends[2] = {0, 0};
  bool open[2] = {false, false};
  for (int side = 0; side < 2; ++side) {
    e.Restore(opt);
    const double dir = side == 0 ? -1.0 : 1.0;
    const double bound = side == 0 ? cs.lo : cs.hi;
    double h = step;
    double a = x0, fa = -threshold;
    bool done = false;
    for (int it = 0; it < 80 && !done; ++it) {
      double x = x0 + dir * h;
      bool at_bound = false;
      if ((side == 0 && x <= bound) || (side == 1 && x >= bound)) {
        x = bound;
        at_bound = true;
      }
      const double S = e.ProfileAt(c, x, &solver_ok);
      lower_seen = std::min(lower_seen, S);
      const double g = S - objective_min - threshold;
      if (g >= 0) {
        auto f = [&](double xx) { return e.ProfileAt(c, xx, &solver_ok) - objective_min - threshold; };
        auto root = model::internal::BrentRoot(f, a, x, fa, g, 1e-10 * (std::abs(x0) + step));
        ends[side] = root.root;
        // An end within round-off of the bound (e.g. xi -> 0 reached with eps -> 1 at the
        // margin) is the bound: open.
        if (std::abs(root.root - bound) <= 1e-6 * std::abs(x0 - bound)) open[side] = true;
        done = true;
      } else if (at_bound || x == a) {
        ends[side] = bound;
        open[side] = true;
        done = true;
      } else {
        a = x;
        fa = g;
        h *= 2;
      }
    }
    if (!done) {
      ends[side] = bound;
      open[side] = true;
    }
  }
  e.Restore(opt);
  e.problem().SetParameterBlockVariable(e.block(c));
  if (lower_seen < objective_min - 1e-8 * std::max(1.0, objective_min))
    warnings->push_back(std::string("profile of ") + kCoordNames[c] +
                        " found a lower objective than the fit (" + Fmt(lower_seen, 10) + " < " +
                        Fmt(objective_min, 10) + "): the fit was not at the global minimum");
  if (!solver_ok)
    warnings->push_back(std::string("profile of ") + kCoordNames[c] +
                        ": the solver failed at some profile points");
  out.valid = true;
  out.lo = ToUser(c, ends[0]);
  out.hi = ToUser(c, ends[1]);
  out.lo_open = open[0];
  out.hi_open = open[1];
  if (open[0]) out.lo = c == kKappa ? out.lo : cs.lo_user;
  if (open[1]) out.hi = c == kKappa ? out.hi : cs.hi_user;
  if (open[0] || open[1])
    out.note = std::string("open: the data do not bound it ") +
               (open[0] && open[1] ? "on either side" : open[0] ? "below" : "above") +
               " within the parameter bounds";
  return out;
}

struct CovarianceOutcome {
  bool computed = false;
  std::string message;
  Eigen::MatrixXd cov;  // internal units, free coordinates
};

CovarianceOutcome ComputeCovariance(Engine& e) {
  CovarianceOutcome out;
  const auto& fr = e.free();
  if (fr.empty()) {
    out.computed = true;
    out.message = "no free parameters";
    return out;
  }
  ceres::Covariance::Options co;
  // DENSE_SVD: small problems, and it detects rank deficiency (min/max singular value of J below
  // sqrt(min_reciprocal_condition_number) = 1e-7) instead of returning a meaningless inverse.
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = 0;
  co.num_threads = 1;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (size_t i = 0; i < fr.size(); ++i)
    for (size_t j = i; j < fr.size(); ++j) blocks.emplace_back(e.block(fr[i]), e.block(fr[j]));
  // Ceres logs its rank-deficiency diagnosis through glog at ERROR level; we report it ourselves
  // (below and in the fit report), so glog is quietened for this call only.
  const int saved_level = FLAGS_minloglevel;
  FLAGS_minloglevel = google::GLOG_FATAL;
  const bool computed = cov.Compute(blocks, &e.problem());
  FLAGS_minloglevel = saved_level;
  if (!computed) {
    out.message =
        "ceres::Covariance::Compute() (DENSE_SVD) returned false: the Jacobian is rank-deficient "
        "or nearly so (min/max singular value < 1e-7); no standard errors";
    return out;
  }
  out.cov.resize(fr.size(), fr.size());
  for (size_t i = 0; i < fr.size(); ++i)
    for (size_t j = i; j < fr.size(); ++j) {
      double v = 0;
      if (!cov.GetCovarianceBlock(e.block(fr[i]), e.block(fr[j]), &v)) {
        out.message = "ceres::Covariance::GetCovarianceBlock() failed";
        return out;
      }
      out.cov(i, j) = out.cov(j, i) = v;
    }
  out.computed = true;
  out.message = "ceres::Covariance (DENSE_SVD), full rank";
  return out;
}

std::array<CoordSetting, kNumCoords> BaseSettings(const FitOptions& o) {
  std::array<CoordSetting, kNumCoords> cs;
  for (int c = 0; c < 4; ++c) {
    const std::string n = kCoordNames[c];
    Range r = PhysicalRange(n);
    double lo = r.lower, hi = r.upper;
    bool lo_ex = r.lower_exclusive, hi_ex = r.upper_exclusive;
    if (auto it = o.bounds.find(n); it != o.bounds.end()) {
      if (it->second.first > lo) {
        lo = it->second.first;
        lo_ex = false;
      }
      if (it->second.second < hi) {
        hi = it->second.second;
        hi_ex = false;
      }
    }
    if (!std::isfinite(hi)) hi = 1e12;
    cs[c].lo_user = lo;
    cs[c].hi_user = hi;
    cs[c].lo = ToInternal(c, lo_ex ? lo + kBoundMargin : lo);
    cs[c].hi = ToInternal(c, hi_ex ? hi - kBoundMargin : hi);
    cs[c].free = std::find(o.free.begin(), o.free.end(), n) != o.free.end() || o.priors.count(n);
    if (auto it = o.priors.find(n); it != o.priors.end()) cs[c].prior = it->second;
  }
  return cs;
}

double Clamp(double x, const CoordSetting& s) { return std::min(std::max(x, s.lo), s.hi); }

bool AtBound(double x, const CoordSetting& s) {
  const double tol = 1e-7 * (s.hi - s.lo);
  return x <= s.lo + tol || x >= s.hi - tol;
}

}  // namespace

double ChiSquareSurvival(double x, int dof) {
  if (dof <= 0) return NAN;
  if (!(x > 0)) return 1.0;
  Eigen::ArrayXd a(1), xx(1);
  a << dof / 2.0;
  xx << x / 2.0;
  return Eigen::igammac(a, xx)(0);
}

FitResult Fit(const std::vector<Series>& series_in, const FitOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  options.Validate();
  if (series_in.empty()) throw Error("fit: no series given (--series FILE or \"series\" in the spec)");
  std::vector<Series> series = series_in;
  size_t n_points = 0;
  for (auto& s : series) {
    CompleteSlider(s, options.slider);
    ValidatePoints(s);
    n_points += s.points.size();
  }
  auto cs = BaseSettings(options);
  // Fixed, initial and prior values, in internal units.
  auto given = [&](int c) -> std::optional<double> {
    const std::string n = kCoordNames[c];
    if (auto it = options.fixed.find(n); it != options.fixed.end()) return ToInternal(c, it->second);
    if (auto it = options.initial.find(n); it != options.initial.end())
      return ToInternal(c, it->second);
    if (auto it = options.priors.find(n); it != options.priors.end())
      return ToInternal(c, it->second.mean);
    return std::nullopt;
  };
  const bool kr_shared = cs[kKr].free || options.fixed.count("kr");
  std::vector<std::string> free_names;
  size_t n_prior = 0, n_unpinned = 0;
  for (int c = 0; c < 4; ++c)
    if (cs[c].free) {
      free_names.push_back(kCoordNames[c]);
      if (cs[c].prior) ++n_prior;
      else ++n_unpinned;
    }
  if (n_points + n_prior < free_names.size()) {
    std::string names;
    for (const auto& n : free_names) names += (names.empty() ? "" : ", ") + n;
    throw Error("fit: " + std::to_string(n_points) + " point(s)" +
                (n_prior ? " and " + std::to_string(n_prior) + " prior(s)" : "") + " cannot determine " +
                std::to_string(free_names.size()) + " free parameters (" + names +
                "): give more points, fix parameters, or give priors");
  }

  // Starting values: the data pin g = f m v_s / (F K_lr^a / c) = scale / kappa (geometric mean).
  double log_g = 0;
  for (const auto& s : series)
    for (const auto& p : s.points)
      log_g += std::log(p.frequency_Hz * *s.slider.mass_kg * p.speed_m_s /
                        (p.load_N * PinnedFactor(options.model,
                                                 KLrT(*s.slider.kl, given(kKr).value_or(*s.slider.kr)))));
  const double scale0 = given(kScale).value_or(1.0);
  const double kappa0 = scale0 / std::exp(log_g / n_points);
  cs[kScale].value = Clamp(scale0, cs[kScale]);
  cs[kKr].value = Clamp(given(kKr).value_or(*series.front().slider.kr), cs[kKr]);
  if (given(kEps)) {
    cs[kEps].value = Clamp(*given(kEps), cs[kEps]);
  } else if (given(kXi)) {
    const double K = std::tan(*given(kXi)) / kappa0;
    cs[kEps].value = Clamp((1 - K) / (1 + K), cs[kEps]);
  } else {
    cs[kEps].value = Clamp(0.5, cs[kEps]);
  }
  cs[kXi].value = Clamp(given(kXi).value_or(std::atan(kappa0 * KEpsT(cs[kEps].value))), cs[kXi]);
  cs[kKappa].value = kappa0;
  cs[kKappa].free = false;

  FitResult R;
  R.name = options.name;
  R.model = options.model;
  R.options = options;
  R.n_points = n_points;
  for (const auto& s : series) R.series_names.push_back(s.name);

  Engine eng(series, options.model, false, cs, kr_shared, options.loss, options.errors_in_variables);
  const auto summary = eng.Solve();
  R.solver_termination = ceres::TerminationTypeToString(summary.termination_type);
  R.solver_iterations = static_cast<int>(summary.iterations.size());
  R.initial_cost = summary.initial_cost;
  R.final_cost = summary.final_cost;
  R.solver_brief = summary.BriefReport();
  R.objective = eng.Objective();
  eng.Chi2(&R.chi2_data, &R.chi2);
  R.n_residuals = eng.n_residuals();
  R.n_parameters = eng.free().size() + eng.n_nuisance();
  R.dof = static_cast<int>(R.n_residuals) - static_cast<int>(R.n_parameters);
  if (R.dof > 0) {
    R.reduced_chi2 = R.chi2 / R.dof;
    R.p_value = ChiSquareSurvival(R.chi2, R.dof);
  }
  R.aic = R.chi2 + 2.0 * R.n_parameters;
  R.bic = R.chi2 + R.n_parameters * std::log(static_cast<double>(R.n_residuals));
  R.status = FitResult::Status::kConverged;
  R.message = "converged";
  if (summary.termination_type != ceres::CONVERGENCE &&
      summary.termination_type != ceres::USER_SUCCESS) {
    R.status = FitResult::Status::kFailed;
    R.message = "the solver did not converge: " + summary.message;
  }
  if (!std::isfinite(R.objective)) {
    R.status = FitResult::Status::kFailed;
    R.message = "the objective is not finite at the solution";
  }
  if (options.sigma_mode == SigmaMode::kScaled && R.dof <= 0)
    throw Error("fit: sigma_mode \"scaled\" needs more residuals than parameters (dof = " +
                std::to_string(R.dof) + ")");
  const double var_scale =
      options.sigma_mode == SigmaMode::kScaled ? R.chi2 / R.dof : 1.0;  // reduced chi-square
  const double threshold = options.confidence_threshold * var_scale;

  // Identifiability: structural (the closed forms see eps, xi, kr, scale only through one
  // combination) and numerical (singular values of the column-scaled Jacobian).
  R.identifiable = n_unpinned <= 1;
  {
    Eigen::MatrixXd J = eng.Jacobian();
    R.jacobian_columns = static_cast<int>(J.cols());
    if (J.cols() > 0) {
      Eigen::VectorXd norms = J.colwise().norm();
      for (int k = 0; k < J.cols(); ++k)
        if (norms(k) > 0) J.col(k) /= norms(k);
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
      const auto& sv = svd.singularValues();
      for (int k = 0; k < sv.size(); ++k) R.singular_values.push_back(sv(k));
      R.jacobian_rank = 0;
      for (int k = 0; k < sv.size(); ++k)
        if (sv(k) > 1e-7 * sv(0)) ++R.jacobian_rank;
      if (J.rows() < J.cols()) R.jacobian_rank = std::min<int>(R.jacobian_rank, J.rows());
      if (R.jacobian_rank < J.cols()) {
        const Eigen::VectorXd v = svd.matrixV().col(J.cols() - 1);
        for (size_t k = 0; k < eng.free().size(); ++k)
          R.null_direction.emplace_back(kCoordNames[eng.free()[k]], v(k));
        if (R.identifiable)
          R.warnings.push_back("the Jacobian is numerically rank-deficient (rank " +
                               std::to_string(R.jacobian_rank) + " of " +
                               std::to_string(J.cols()) + ") although the model is structurally "
                               "identifiable: the data do not constrain the fit");
        R.identifiable = false;
      }
    }
  }
  std::string unpinned_names;
  for (int c = 0; c < 4; ++c)
    if (cs[c].free && !cs[c].prior) unpinned_names += (unpinned_names.empty() ? "" : ", ") + std::string(kCoordNames[c]);
  std::string conditional;
  for (int c = 0; c < 4; ++c) {
    const std::string n = kCoordNames[c];
    if (c == kKr && !cs[c].free && !options.fixed.count("kr")) continue;
    if (c == kScale && !cs[c].free && !options.fixed.count("scale")) continue;
    if (!cs[c].free)
      conditional += (conditional.empty() ? "" : "; ") + n + " fixed at " +
                     Fmt(ToUser(c, cs[c].value), 10) + (UnitOf(n).empty() ? "" : " " + UnitOf(n));
    else if (cs[c].prior)
      conditional += (conditional.empty() ? "" : "; ") + n + " prior " + Fmt(cs[c].prior->mean) +
                     " +- " + Fmt(cs[c].prior->sigma);
  }
  if (!R.identifiable && n_unpinned > 1) {
    R.identifiability =
        "NOT IDENTIFIABLE: " + unpinned_names +
        " are free together, but in Eqs. (8), (28), (40) eps and xi enter only through kappa = "
        "tan(xi)/K_eps (and k_r, scale only through K_lr * scale): the Jacobian is rank-deficient "
        "(rank " + std::to_string(R.jacobian_rank) + " of " + std::to_string(R.jacobian_columns) +
        "). A frequency series pins one number, f m v_s / F = scale K_lr^a / (c kappa) (Eq. 40: "
        "K_lr / (4 kappa)). Reported: kappa with its interval and the eps-xi curve of equal fit; "
        "no standard errors for the confounded parameters. Fix one of them or give it a prior to "
        "report the other conditional on that choice.";
  } else if (R.identifiable) {
    R.identifiability = "identifiable" + (conditional.empty() ? std::string() : ", conditional on: " + conditional) +
                        " (eps and xi enter the model only through kappa = tan(xi)/K_eps)";
  } else {
    R.identifiability = "not identifiable numerically: see warnings";
  }

  // Covariance (always checked) and standard errors.
  CovarianceOutcome cov = ComputeCovariance(eng);
  R.covariance_computed = cov.computed && R.identifiable;
  R.covariance_message = cov.message;
  if (cov.computed && !R.identifiable) {
    R.covariance_message +=
        "; discarded: the parameters are structurally not identifiable, so the numbers would be "
        "round-off";
  }
  const auto& fr = eng.free();
  if (R.covariance_computed && !fr.empty()) {
    Eigen::MatrixXd C = cov.cov * var_scale;
    for (size_t i = 0; i < fr.size(); ++i)
      for (size_t j = 0; j < fr.size(); ++j) C(i, j) = ToUser(fr[i], ToUser(fr[j], C(i, j)));
    for (size_t i = 0; i < fr.size(); ++i) {
      R.covariance_names.push_back(kCoordNames[fr[i]]);
      std::vector<double> crow, rrow;
      for (size_t j = 0; j < fr.size(); ++j) {
        crow.push_back(C(i, j));
        rrow.push_back(C(i, j) / std::sqrt(C(i, i) * C(j, j)));
      }
      R.covariance.push_back(crow);
      R.correlation.push_back(rrow);
    }
  }

  // Parameter table.
  std::vector<std::string> warnings;
  for (int c = 0; c < 4; ++c) {
    ParameterEstimate p;
    p.name = kCoordNames[c];
    p.unit = UnitOf(p.name);
    p.role = !cs[c].free ? ParameterEstimate::Role::kFixed
             : cs[c].prior ? ParameterEstimate::Role::kPrior
                           : ParameterEstimate::Role::kFree;
    p.value = ToUser(c, eng.value(c));
    p.lower = cs[c].lo_user;
    p.upper = cs[c].hi_user;
    if (c == kKr && !kr_shared) p.value = *series.front().slider.kr;
    if (!cs[c].free) {
      p.ci95 = {true, p.value, p.value, false, false, "fixed", ""};
      p.ci95_covariance = p.ci95;
      p.stderr_ = 0.0;
      if (c == kKr && !kr_shared) p.ci95.note = "each series' slider value";
      R.parameters.push_back(p);
      continue;
    }
    p.identifiable = R.identifiable || cs[c].prior.has_value();
    if (n_unpinned > 1 && !cs[c].prior) p.identifiable = false;
    p.at_bound = AtBound(eng.value(c), cs[c]);
    p.conditional_on = conditional;
    const auto k = std::find(fr.begin(), fr.end(), c) - fr.begin();
    if (R.covariance_computed) {
      p.stderr_ = std::sqrt(R.covariance[k][k]);
      p.ci95_covariance = {true, p.value - 1.959963984540054 * *p.stderr_,
                           p.value + 1.959963984540054 * *p.stderr_, false, false, "covariance", ""};
    } else {
      p.ci95_covariance.note = "no covariance: " + R.covariance_message;
    }
    if (options.profile) {
      double step = p.stderr_ ? ToInternal(c, *p.stderr_) : 0.02 * (cs[c].hi - cs[c].lo);
      if (!(step > 0) || !std::isfinite(step)) step = 0.02 * (cs[c].hi - cs[c].lo);
      step = std::min(step, 0.25 * (cs[c].hi - cs[c].lo));
      p.ci95 = ProfileInterval(eng, c, R.objective, threshold, step, &warnings);
    } else {
      p.ci95 = p.ci95_covariance;
    }
    if (!p.identifiable)
      p.ci95.note = "not identifiable on its own" +
                    std::string(p.ci95.note.empty() ? "" : "; profile " + p.ci95.note);
    R.parameters.push_back(p);
  }
  // After profiling, the engine is back at the optimum.

  // Residuals per point.
  {
    const auto res = eng.DataResiduals();
    size_t i = 0;
    for (size_t si = 0; si < series.size(); ++si) {
      const auto& s = series[si];
      for (size_t pi = 0; pi < s.points.size(); ++pi, ++i) {
        const auto& p = s.points[pi];
        PointResult q;
        q.series = si;
        q.index = pi;
        q.record = p.record;
        q.load_N = p.load_N;
        q.speed_m_s = p.speed_m_s;
        q.frequency_Hz = p.frequency_Hz;
        q.frequency_sigma_Hz = p.frequency_sigma_Hz;
        q.normalized = -res[i];  // (f - model) / sigma
        q.residual_Hz = q.normalized * p.frequency_sigma_Hz;
        q.model_Hz = p.frequency_Hz - q.residual_Hz;
        if (options.errors_in_variables && p.load_sigma_N) q.load_true_N = eng.load(i);
        if (options.errors_in_variables && p.speed_sigma_m_s) q.speed_true_m_s = eng.speed(i);
        R.residuals.push_back(q);
      }
    }
  }

  // kappa = tan(xi) / K_eps = xdot_E / v_s.
  const bool eps_xi_prior = cs[kEps].prior || cs[kXi].prior;
  const bool eps_xi_fixed = !cs[kEps].free && !cs[kXi].free;
  const double kappa_hat = KappaT(eng.value(kEps), eng.value(kXi));
  // The kappa fit: kappa replaces eps and xi; k_r and scale held at the fitted values. It gives
  // the pinned number (always) and kappa's interval when eps and xi have no priors.
  {
    auto ks = cs;
    ks[kEps].free = ks[kXi].free = false;
    ks[kKr].free = ks[kScale].free = false;
    ks[kKr].prior.reset();
    ks[kScale].prior.reset();
    ks[kEps].value = eng.value(kEps);
    ks[kXi].value = eng.value(kXi);
    ks[kKr].value = eng.value(kKr);
    ks[kScale].value = eng.value(kScale);
    ks[kKappa].free = true;
    if (eps_xi_fixed) {
      ks[kKappa].lo = 1e-12;
      ks[kKappa].hi = 1e12;
    } else {
      const double eps_lo = cs[kEps].free ? cs[kEps].lo : eng.value(kEps);
      const double eps_hi = cs[kEps].free ? cs[kEps].hi : eng.value(kEps);
      const double xi_lo = cs[kXi].free ? cs[kXi].lo : eng.value(kXi);
      const double xi_hi = cs[kXi].free ? cs[kXi].hi : eng.value(kXi);
      ks[kKappa].lo = std::tan(xi_lo) / KEpsT(eps_lo);
      ks[kKappa].hi = std::tan(xi_hi) / KEpsT(eps_hi);
    }
    ks[kKappa].lo_user = ks[kKappa].lo;
    ks[kKappa].hi_user = ks[kKappa].hi;
    ks[kKappa].value = Clamp(eps_xi_fixed ? kappa0 : kappa_hat, ks[kKappa]);
    Engine ke(series, options.model, true, ks, kr_shared, options.loss, options.errors_in_variables);
    const auto ksum = ke.Solve();
    const double kobj = ke.Objective();
    CovarianceOutcome kcov = ComputeCovariance(ke);
    DerivedEstimate kap;
    kap.available = ksum.termination_type == ceres::CONVERGENCE;
    kap.value = ke.value(kKappa);
    if (kcov.computed && kcov.cov.rows() >= 1) kap.stderr_ = std::sqrt(kcov.cov(0, 0) * var_scale);
    double kstep = kap.stderr_ ? *kap.stderr_ : 0.05 * kap.value;
    kap.ci95 = ProfileInterval(ke, kKappa, kobj, threshold, kstep, &warnings);
    if (!kap.available) kap.note = "kappa fit did not converge: " + ksum.message;
    // Pinned number per series: f m v_s / F = scale K_lr^a / (c kappa), monotone in kappa.
    for (size_t si = 0; si < series.size(); ++si) {
      FitResult::Pinned pin;
      pin.series = series[si].name;
      const double klr =
          KLrT(*series[si].slider.kl, kr_shared ? eng.value(kKr) : *series[si].slider.kr);
      const double num = eng.value(kScale) * PinnedFactor(options.model, klr);
      pin.value.available = kap.available;
      pin.value.value = num / kap.value;
      if (kap.stderr_) pin.value.stderr_ = pin.value.value * *kap.stderr_ / kap.value;
      pin.value.ci95 = {true, num / kap.ci95.hi, num / kap.ci95.lo, kap.ci95.hi_open,
                        kap.ci95.lo_open, "profile", ""};
      pin.value.note = std::string("f m v_s / F = ") +
                       (options.model == ModelKind::kEq8 ? "1/(2 kappa)" :
                        options.model == ModelKind::kEq28 ? "K_lr/(2 kappa)" : "K_lr/(4 kappa)") +
                       (eng.value(kScale) != 1.0 ? " times scale" : "") +
                       ", the one number the series pins (data alone, priors not used)";
      R.pinned.push_back(pin);
    }
    const bool kr_scale_confounded = (cs[kKr].free && !cs[kKr].prior) || (cs[kScale].free && !cs[kScale].prior);
    if (eps_xi_fixed) {
      R.kappa.available = true;
      R.kappa.value = kappa_hat;
      R.kappa.stderr_ = 0.0;
      R.kappa.ci95 = {true, kappa_hat, kappa_hat, false, false, "fixed", ""};
      R.kappa.note = "eps and xi both fixed: kappa is fixed";
    } else if (eps_xi_prior) {
      R.kappa.available = true;
      R.kappa.value = kappa_hat;
      // Delta method from the joint covariance (priors included).
      if (R.covariance_computed) {
        const double e = eng.value(kEps), x = eng.value(kXi);
        std::vector<double> grad(fr.size(), 0.0);
        for (size_t i = 0; i < fr.size(); ++i) {
          if (fr[i] == kEps) grad[i] = std::tan(x) * 2.0 / ((1 - e) * (1 - e));
          if (fr[i] == kXi) grad[i] = 1.0 / (std::cos(x) * std::cos(x) * KEpsT(e)) * kDeg;
        }
        double var = 0;
        for (size_t i = 0; i < fr.size(); ++i)
          for (size_t j = 0; j < fr.size(); ++j) var += grad[i] * R.covariance[i][j] * grad[j];
        R.kappa.stderr_ = std::sqrt(var);
        R.kappa.ci95 = {true, kappa_hat - 1.959963984540054 * *R.kappa.stderr_,
                        kappa_hat + 1.959963984540054 * *R.kappa.stderr_, false, false, "delta",
                        "delta method from the covariance (a prior on eps or xi is in the fit)"};
      }
      R.kappa.note = "from the joint fit with priors";
    } else {
      R.kappa = kap;
      R.kappa.note = kap.note.empty() ? "fitted on its own (kappa replaces eps and xi)" : kap.note;
    }
    R.kappa.identifiable = !kr_scale_confounded;
    if (kr_scale_confounded)
      R.kappa.note += "; NOT identifiable: k_r or scale is free as well, so kappa is reported at "
                      "their fitted values and only f m v_s / F is pinned";
    else if (cs[kKr].prior || cs[kScale].prior)
      R.kappa.note += "; conditional on k_r and scale at their fitted values";
    if (std::abs(R.kappa.value - kappa_hat) > 1e-5 * kappa_hat && R.identifiable &&
        !eps_xi_fixed && !eps_xi_prior)
      warnings.push_back("the kappa fit (" + Fmt(R.kappa.value, 10) +
                         ") and tan(xi)/K_eps of the main fit (" + Fmt(kappa_hat, 10) +
                         ") disagree: one of the fits did not reach the minimum");
  }
  if (R.kappa.available && R.kappa.ci95.valid) {
    for (int k = 0; k <= 19; ++k) {
      EpsXiPoint q;
      q.eps = 0.05 * k;
      const double K = KEpsT(q.eps);
      q.xi_deg = std::atan(R.kappa.value * K) / kDeg;
      q.xi_lo_deg = std::atan(R.kappa.ci95.lo * K) / kDeg;
      q.xi_hi_deg = std::atan(R.kappa.ci95.hi * K) / kDeg;
      q.in_range = q.xi_hi_deg < 45.0;
      R.eps_xi_curve.push_back(q);
    }
  }

  // A fit that presses a parameter against its bound and still misses the data: the model
  // cannot reach the data (e.g. frequencies below what xi < 45 deg allows).
  double max_norm = 0;
  for (const auto& q : R.residuals) max_norm = std::max(max_norm, std::abs(q.normalized));
  const bool poor = R.p_value ? *R.p_value < 1e-3 : max_norm > 3.0;
  for (const auto& p : R.parameters) {
    if (!p.at_bound) continue;
    if (poor && R.ok()) {
      R.status = FitResult::Status::kFailed;
      std::ostringstream m;
      m << "the model cannot reach the data: " << p.name << " = " << Fmt(p.value, 8)
        << (p.unit.empty() ? "" : " " + p.unit) << " is pressed against its bound ["
        << Fmt(p.lower) << ", " << Fmt(p.upper) << "] and the fit is poor (chi2 = " << Fmt(R.chi2)
        << ", dof = " << R.dof << ", largest |residual| = " << Fmt(max_norm, 3) << " sigma)";
      R.message = m.str();
    } else {
      warnings.push_back(p.name + " = " + Fmt(p.value, 8) + " is at its bound");
    }
  }
  if (R.ok() && poor)
    warnings.push_back("poor fit: " +
                       (R.p_value ? "chi-square p-value " + Fmt(*R.p_value, 3)
                                  : "largest |residual| " + Fmt(max_norm, 3) + " sigma") +
                       ": the model does not describe the data within the stated sigmas");
  for (auto& w : warnings) R.warnings.push_back(w);
  R.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return R;
}

FitResult FitFiles(const FitOptions& options) {
  std::vector<Series> series;
  for (const auto& f : options.series) series.push_back(ReadSeries(f, options.series_format));
  return Fit(series, options);
}

}  // namespace roughvib::fit
