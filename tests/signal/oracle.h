// scipy as an oracle (Debian's /usr/bin/python3 with numpy/scipy): write data to a temporary
// binary file, run a Python snippet on it, read whitespace-separated numbers back.
#pragma once
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace roughvib::signal::testing {

inline bool HaveScipy() {
  static const bool ok =
      std::filesystem::exists("/usr/bin/python3") &&
      std::system("/usr/bin/python3 -c 'import scipy.signal' >/dev/null 2>&1") == 0;
  return ok;
}

// Runs `script` with the variable `x` bound to `data` (float64) and returns what it prints.
inline std::vector<double> RunScipy(const std::vector<double>& data, const std::string& script) {
  static int counter = 0;
  const auto dir = std::filesystem::temp_directory_path();
  const std::string stem =
      "roughvib_signal_oracle_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const auto bin = dir / (stem + ".bin");
  const auto py = dir / (stem + ".py");
  {
    std::ofstream f(bin, std::ios::binary);
    f.write(reinterpret_cast<const char*>(data.data()),
            static_cast<std::streamsize>(data.size() * sizeof(double)));
  }
  {
    std::ofstream f(py);
    f << "import numpy as np, scipy.signal as ss, sys\n"
      << "np.set_printoptions(threshold=sys.maxsize)\n"
      << "x = np.fromfile('" << bin.string() << "', dtype=np.float64)\n"
      << "def out(*arrs):\n"
      << "    for a in arrs:\n"
      << "        for v in np.atleast_1d(np.asarray(a, dtype=float)).ravel(): "
         "print(repr(float(v)))\n"
      << script << "\n";
  }
  std::vector<double> result;
  FILE* p = popen(("/usr/bin/python3 " + py.string()).c_str(), "r");
  if (p) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) result.push_back(std::strtod(buf, nullptr));
    pclose(p);
  }
  std::filesystem::remove(bin);
  std::filesystem::remove(py);
  return result;
}

inline std::vector<double> WhiteNoise(std::size_t n, unsigned seed, double sigma = 1.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = g(rng);
  return x;
}

inline double MaxRelDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0.0, scale = 0.0;
  for (double v : b) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    m = std::max(m, std::abs(a[i] - b[i]) / std::max(std::abs(b[i]), 1e-300 + 1e-12 * scale));
  }
  return m;
}

}  // namespace roughvib::signal::testing
