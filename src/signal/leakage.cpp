#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <map>
#include <mutex>
#include <numbers>

#include "signal/internal/leakage.h"

namespace roughvib::signal::internal {
namespace {

constexpr int kPerBin = 8;  // table resolution: 1/8 window bin
constexpr int kMaxBins = 256;

std::vector<double> BuildTable(WindowType window) {
  const std::size_t n = 1024;
  const double N = static_cast<double>(n), pi = std::numbers::pi;
  const std::vector<double> a = WindowCoefficients(window);
  // |sum_k w_k e^{-2 pi j d k / n}| of the n-point periodic window in closed form: w is a sum of
  // cosines (-1)^k a_k cos(2 pi k m / n), so its DTFT is a sum of shifted Dirichlet kernels,
  // sum_k (-1)^k a_k / 2 [G(d - k) + G(d + k)], G(u) = sum_m e^{-2 pi j u m / n} =
  // e^{-j pi u (n - 1) / n} sin(pi u) / sin(pi u / n) (n at u = 0). O(K) per entry instead of
  // an n-term sum: the table cost every process ~5 ms before (more than a ball scene's engine
  // run); leakage rejection with the table now takes 0.6 ms on such a run.
  auto G = [&](double u) {
    const double s = std::sin(pi * u / N);
    const double mag = std::abs(s) < 1e-300 ? N : std::sin(pi * u) / s;
    return std::polar(mag, -pi * u * (N - 1.0) / N);
  };
  auto resp = [&](double d) {
    std::complex<double> s = a[0] * G(d);
    for (std::size_t k = 1; k < a.size(); ++k) {
      const double c = (k % 2 ? -0.5 : 0.5) * a[k];
      s += c * (G(d - static_cast<double>(k)) + G(d + static_cast<double>(k)));
    }
    return std::abs(s);
  };
  const double w0 = resp(0.0);
  std::vector<double> r(kPerBin * kMaxBins + kPerBin + 1);
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = resp(static_cast<double>(i) / kPerBin) / w0;
  std::vector<double> env(kPerBin * kMaxBins + 1);
  for (std::size_t i = 0; i < env.size(); ++i) {
    double m = 0.0;
    const long lo = static_cast<long>(i) - kPerBin / 2, hi = static_cast<long>(i) + kPerBin / 2;
    for (long j = lo; j <= hi; ++j) m = std::max(m, r[static_cast<std::size_t>(std::abs(j))]);
    env[i] = m;
  }
  return env;
}

// The window's table, built on first use (thread-safe; one lock per call, so callers in loops
// fetch it once).
const std::vector<double>& Table(WindowType window) {
  static std::mutex mutex;
  static std::map<WindowType, std::vector<double>> tables;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = tables.find(window);
  if (it == tables.end()) it = tables.emplace(window, BuildTable(window)).first;
  return it->second;  // map nodes are stable: the reference outlives the lock
}

double Lookup(const std::vector<double>& t, double d_bins) {
  const double u = std::abs(d_bins) * kPerBin;
  const std::size_t i = std::min(static_cast<std::size_t>(std::lround(u)), t.size() - 1);
  return t[i];
}

}  // namespace

double LeakageEnvelope(WindowType window, double d_bins) { return Lookup(Table(window), d_bins); }

std::vector<char> LeakageMask(const std::vector<double>& pos, const std::vector<double>& amp,
                              WindowType window, double bins_per_window_bin, double margin_dB) {
  const double margin = std::pow(10.0, margin_dB / 20.0);
  const std::size_t n = pos.size();
  std::vector<char> mask(n, 0);
  const std::vector<double>& table = Table(window);
  auto leaks_into = [&](std::size_t i, std::size_t j) {
    if (j == i || amp[j] <= amp[i]) return false;
    const double d = std::abs(pos[i] - pos[j]) / bins_per_window_bin;
    if (d > kMaxBins && window != WindowType::kRectangular) return false;
    return amp[i] <= margin * amp[j] * Lookup(table, d);
  };
  if (window == WindowType::kRectangular) {  // its sidelobes reach everywhere: every pair
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n && !mask[i]; ++j) mask[i] = leaks_into(i, j);
    return mask;
  }
  // Other windows: only peaks within kMaxBins window bins can leak into each other, so each peak
  // is compared with those in that range of the position-sorted order (O(n log n + n k), not
  // O(n^2): a periodic simulated run has thousands of candidates).
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return pos[a] < pos[b]; });
  std::vector<double> sorted(n);
  for (std::size_t r = 0; r < n; ++r) sorted[r] = pos[order[r]];
  const double reach = kMaxBins * bins_per_window_bin;
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t i = order[r];
    const auto lo = std::lower_bound(sorted.begin(), sorted.end(), pos[i] - reach) - sorted.begin();
    const auto hi = std::upper_bound(sorted.begin(), sorted.end(), pos[i] + reach) - sorted.begin();
    for (auto q = lo; q < hi && !mask[i]; ++q)
      mask[i] = leaks_into(i, order[static_cast<std::size_t>(q)]);
  }
  return mask;
}

}  // namespace roughvib::signal::internal
