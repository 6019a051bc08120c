#include "signal/window.h"

#include "common/binding.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <map>
#include <mutex>
#include <numbers>
#include <span>
#include <utility>

#include "common/errors.h"

namespace roughvib::signal {
namespace {

std::vector<double> Coefficients(WindowType type) {
  switch (type) {
    case WindowType::kRectangular:
      return {1.0};
    case WindowType::kHann:
      return {0.5, 0.5};
    case WindowType::kHamming:
      return {0.54, 0.46};
    case WindowType::kBlackmanHarris:
      return {0.35875, 0.48829, 0.14128, 0.01168};
    case WindowType::kFlatTop:
      return {0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368};
  }
  return {1.0};
}

// |W(delta)| for a frequency offset delta in bins, by direct summation.
double WindowResponse(std::span<const double> w, double delta_bins) {
  const double n = static_cast<double>(w.size());
  double re = 0.0, im = 0.0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const double ph = 2.0 * std::numbers::pi * delta_bins * static_cast<double>(k) / n;
    re += w[k] * std::cos(ph);
    im -= w[k] * std::sin(ph);
  }
  return std::hypot(re, im);
}

}  // namespace

std::vector<double> WindowCoefficients(WindowType type) { return Coefficients(type); }

const config::EnumNames<WindowType>& WindowTypeNames() {
  static const config::EnumNames<WindowType> n{{WindowType::kRectangular, "rectangular"},
                                               {WindowType::kHann, "hann"},
                                               {WindowType::kHamming, "hamming"},
                                               {WindowType::kBlackmanHarris, "blackmanharris"},
                                               {WindowType::kFlatTop, "flattop"}};
  return n;
}

WindowType ParseWindow(std::string_view name) {
  std::string s(name);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  // The spellings other tools use for the same windows.
  if (s == "boxcar" || s == "rect" || s == "none") s = "rectangular";
  if (s == "hanning") s = "hann";
  if (s == "blackman-harris") s = "blackmanharris";
  if (s == "flat-top") s = "flattop";
  try {
    return WindowTypeNames().Parse(s, "window");
  } catch (const Error&) {
    throw Error("window = \"" + std::string(name) + "\" is not a known window; expected one of " +
                WindowTypeNames().Joined());
  }
}

std::string WindowName(WindowType type) { return WindowTypeNames().Name(type); }

std::vector<double> MakeWindow(WindowType type, std::size_t n, WindowSymmetry symmetry) {
  if (n == 0) throw Error("window length = 0 samples; expected at least 1");
  std::vector<double> w(n);
  if (n == 1) {
    w[0] = 1.0;
    return w;
  }
  if (symmetry == WindowSymmetry::kPeriodic) {
    WindowSamples(type, n, 0, n, w.data());
    return w;
  }
  // Symmetric: denominator N - 1 (periodic: N, the N+1-point symmetric window truncated).
  const std::vector<double> a = Coefficients(type);
  const double denom = static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double fac = 2.0 * std::numbers::pi * static_cast<double>(i) / denom;
    double v = a[0], sign = -1.0;  // cos(0 * fac) = 1 exactly
    for (std::size_t k = 1; k < a.size(); ++k) {
      v += sign * a[k] * std::cos(static_cast<double>(k) * fac);
      sign = -sign;
    }
    w[i] = v;
  }
  return w;
}

namespace {

WindowProperties ComputeWindowPropertiesUncached(WindowType type, std::size_t n) {
  if (n <= kExactWindowMax) return ComputeWindowProperties(type, MakeWindow(type, n));
  WindowProperties p = ComputeWindowProperties(type, MakeWindow(type, kExactWindowMax));
  const std::vector<double> a = Coefficients(type);
  const double N = static_cast<double>(n);
  double q = a[0] * a[0];
  for (std::size_t k = 1; k < a.size(); ++k) q += 0.5 * a[k] * a[k];
  p.length = n;
  p.sum = N * a[0];
  p.sum_squares = N * q;
  p.coherent_gain = a[0];
  p.enbw_bins = q / (a[0] * a[0]);
  return p;
}

}  // namespace

WindowProperties ComputeWindowProperties(WindowType type, std::size_t n) {
  // Remembered per (type, n): a record's spectrum asks once per call, and the answer (a window
  // of n samples, a -3 dB bisection of 50 DTFT evaluations) costs ~0.8 ms at n = 20,000, a
  // tenth of a short simulated run's whole peak analysis. Records of a campaign share a few sizes.
  static std::mutex mutex;
  static std::map<std::pair<WindowType, std::size_t>, WindowProperties> known;
  const auto key = std::make_pair(type, n);
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = known.find(key); it != known.end()) return it->second;
  }
  const WindowProperties p = ComputeWindowPropertiesUncached(type, n);
  std::lock_guard<std::mutex> lock(mutex);
  if (known.size() >= 256) known.clear();  // bounded: a sweep over many lengths
  known.emplace(key, p);
  return p;
}

void WindowSamples(WindowType type, std::size_t n, std::size_t b, std::size_t e, double* out) {
  static const std::vector<double> coeff[] = {
      Coefficients(WindowType::kRectangular), Coefficients(WindowType::kHann),
      Coefficients(WindowType::kHamming), Coefficients(WindowType::kBlackmanHarris),
      Coefficients(WindowType::kFlatTop)};
  const std::vector<double>& a = coeff[static_cast<int>(type)];
  if (n == 1 || type == WindowType::kRectangular) {
    std::fill(out, out + (e - b), 1.0);
    return;
  }
  const double step = 2.0 * std::numbers::pi / static_cast<double>(n);
  if (n <= kExactWindowMax) {
    for (std::size_t i = b; i < e; ++i) {
      // The expression of MakeWindow's symmetric branch (denominator N), in the same order.
      const double fac = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
      double v = a[0], sign = -1.0;  // cos(0 * fac) = 1 exactly
      for (std::size_t k = 1; k < a.size(); ++k) {
        v += sign * a[k] * std::cos(static_cast<double>(k) * fac);
        sign = -sign;
      }
      out[i - b] = v;
    }
    return;
  }
  const std::complex<double> rot = std::polar(1.0, step);
  std::complex<double> ph;
  for (std::size_t i = b; i < e; ++i) {
    if ((i - b) % 32 == 0)
      ph = std::polar(1.0, step * static_cast<double>(i));
    else
      ph *= rot;
    const double c1 = ph.real();
    double cm = 1.0, c = c1, sign = -1.0, v = a[0];
    for (std::size_t k = 1; k < a.size(); ++k) {
      v += sign * a[k] * c;
      const double next = 2.0 * c1 * c - cm;  // cos((k+1) x) = 2 cos x cos(k x) - cos((k-1) x)
      cm = c;
      c = next;
      sign = -sign;
    }
    out[i - b] = v;
  }
}

WindowProperties ComputeWindowProperties(WindowType type, const std::vector<double>& w) {
  WindowProperties p;
  p.type = type;
  p.length = w.size();
  const double n = static_cast<double>(w.size());
  double s1 = 0, s2 = 0, swt2 = 0, sw2t2 = 0, st2 = 0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const double t =
        static_cast<double>(k) - (type == WindowType::kRectangular ? (n - 1) / 2 : n / 2);
    s1 += w[k];
    s2 += w[k] * w[k];
    swt2 += w[k] * t * t;
    sw2t2 += w[k] * w[k] * t * t;
    st2 += t * t;
  }
  p.sum = s1;
  p.sum_squares = s2;
  p.coherent_gain = s1 / n;
  p.enbw_bins = n * s2 / (s1 * s1);
  p.frequency_variance_factor = (swt2 > 0 && st2 > 0) ? sw2t2 * st2 / (swt2 * swt2) : 1.0;
  // -3 dB half width by bisection on |W(delta)| / |W(0)| = 1/sqrt(2) within the main lobe; in
  // bins it hardly depends on N, so long windows use a 1024-point copy (cost O(1024) per step).
  const std::vector<double> short_w =
      w.size() > 1024 ? MakeWindow(type, 1024) : std::vector<double>(w.begin(), w.end());
  const std::span<const double> ws(short_w);
  const double w0 = WindowResponse(ws, 0.0);
  double lo = 0.0, hi = 3.0;
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (WindowResponse(ws, mid) > w0 / std::sqrt(2.0))
      lo = mid;
    else
      hi = mid;
  }
  p.mainlobe_3dB_bins = lo + hi;  // full width = 2 * half width
  return p;
}

}  // namespace roughvib::signal
