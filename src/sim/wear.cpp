#include "sim/wear.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "common/errors.h"

namespace roughvib::sim {

namespace {

// Least-squares polynomial of degree `deg` in y through (y_k, v_k) for the given indices.
Eigen::VectorXd PolyFit(const std::vector<double>& y, const std::vector<double>& v,
                        const std::vector<size_t>& idx, int deg) {
  Eigen::MatrixXd A(static_cast<Eigen::Index>(idx.size()), deg + 1);
  Eigen::VectorXd b(static_cast<Eigen::Index>(idx.size()));
  for (size_t r = 0; r < idx.size(); ++r) {
    double p = 1;
    for (int c = 0; c <= deg; ++c) {
      A(static_cast<Eigen::Index>(r), c) = p;
      p *= y[idx[r]];
    }
    b(static_cast<Eigen::Index>(r)) = v[idx[r]];
  }
  return A.colPivHouseholderQr().solve(b);
}

// Positions of n points on spacing d, centred on the centre of mass.
std::vector<double> Positions(size_t n, double d) {
  std::vector<double> y(n);
  for (size_t i = 0; i < n; ++i)
    y[i] = (static_cast<double>(i) - 0.5 * static_cast<double>(n - 1)) * d;
  return y;
}

}  // namespace

WearStep ApplyRunInWear(std::vector<double>& h, const std::vector<double>& W, double spacing_m,
                        const WearSpec& wear) {
  const double wmax = *std::max_element(W.begin(), W.end());
  if (!(wmax > 0)) throw RunFailed("no energy dissipated, Eq. (39) has no W_max");
  WearStep step;
  step.recession_m.resize(W.size());
  std::vector<size_t> worn_idx;
  for (size_t i = 0; i < W.size(); ++i) {
    step.recession_m[i] = wear.u_max_m * std::max(W[i], 0.0) / wmax;  // Eq. (39)
    h[i] -= step.recession_m[i];
    if (W[i] > 0) worn_idx.push_back(i);
  }
  double rms = 0;
  if (worn_idx.size() >= 3) {
    const std::vector<double> y = Positions(h.size(), spacing_m);
    const Eigen::VectorXd line = PolyFit(y, step.recession_m, worn_idx, 1);
    for (size_t i : worn_idx) {
      const double e = step.recession_m[i] - (line(0) + line(1) * y[i]);
      rms += e * e;
    }
    rms = std::sqrt(rms / static_cast<double>(worn_idx.size()));
  } else {
    rms = wear.u_max_m;  // one or two worn points: far from a conforming shape
  }
  step.detrended_rms_m = rms;
  step.steady = rms < wear.steady_tolerance * wear.u_max_m;
  return step;
}

double FittedRadius(const std::vector<double>& height_m, double spacing_m) {
  if (height_m.size() < 3) return 0;
  const std::vector<double> y = Positions(height_m.size(), spacing_m);
  std::vector<size_t> idx(height_m.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  const Eigen::VectorXd c = PolyFit(y, height_m, idx, 2);
  return c(2) != 0 ? -1.0 / (2 * c(2)) : std::numeric_limits<double>::infinity();
}

}  // namespace roughvib::sim
