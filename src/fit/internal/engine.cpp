#include "fit/internal/engine.h"

#include <glog/logging.h>

#include <mutex>

#include "common/format.h"
#include "common/root_finding.h"

namespace roughvib::fit::internal {

void QuietCeresLogging() {
  static std::once_flag once;
  std::call_once(once, [] { FLAGS_minloglevel = google::GLOG_FATAL; });
}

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
        auto f = [&](double xx) {
          return e.ProfileAt(c, xx, &solver_ok) - objective_min - threshold;
        };
        auto root = BrentRoot(f, a, x, fa, g, 1e-10 * (std::abs(x0) + step));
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
                        " found a lower objective than the fit (" + FormatNumber(lower_seen, 10) +
                        " < " + FormatNumber(objective_min, 10) +
                        "): the fit was not at the global minimum");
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
               (open[0] && open[1] ? "on either side"
                : open[0]          ? "below"
                                   : "above") +
               " within the parameter bounds";
  return out;
}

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
  // (below and in the fit report); glog is quiet (QuietCeresLogging, from the Engine).
  const bool computed = cov.Compute(blocks, &e.problem());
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

}  // namespace roughvib::fit::internal
