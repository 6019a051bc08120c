#include "sim/profile.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace roughvib::sim {

namespace {

std::uint64_t SplitMix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

class Xoshiro {
 public:
  explicit Xoshiro(std::uint64_t seed) {
    for (auto& v : s_) v = SplitMix(seed);
  }
  std::uint64_t Next() {
    const std::uint64_t r = Rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return r;
  }
  double Uniform01() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }  // [0, 1)

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

constexpr double kDeg = 180.0 / std::numbers::pi;

}  // namespace

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  std::uint64_t x = seed;
  std::uint64_t h = SplitMix(x);
  x = h ^ (a * 0xD1B54A32D192ED03ULL);
  h = SplitMix(x);
  x = h ^ (b * 0xABC98388FB8FAC03ULL);
  return SplitMix(x);
}

Profile GenerateProfile(const ProfileGeneratorOptions& o, std::uint64_t seed) {
  Profile p;
  p.spacing_m = o.spacing_m;
  p.height_m.resize(static_cast<size_t>(o.points));
  Xoshiro rng(seed);
  const double A = o.half_range_m;
  if (o.kind == ProfileGenerator::kUniform) {
    for (auto& h : p.height_m) h = -A + 2 * A * rng.Uniform01();
    p.origin = "uniform seed=" + std::to_string(seed);
  } else {
    const double dh = std::tan(o.max_slope_deg / kDeg) * o.spacing_m;
    double prev = -A + 2 * A * rng.Uniform01();
    for (size_t k = 0; k < p.height_m.size(); ++k) {
      if (k > 0) {
        const double lo = std::max(-A, prev - dh), hi = std::min(A, prev + dh);
        prev = lo + (hi - lo) * rng.Uniform01();
      }
      p.height_m[k] = prev;
    }
    p.origin = "slope-limited seed=" + std::to_string(seed);
  }
  return p;
}

ProfileStats ComputeProfileStats(const Profile& p, bool periodic, int bins) {
  ProfileStats s;
  const size_t n = p.height_m.size();
  s.points = static_cast<int>(n);
  s.spacing_m = p.spacing_m;
  s.length_m = p.spacing_m * static_cast<double>(periodic ? n : n - 1);
  if (n == 0) return s;
  const auto [mn, mx] = std::minmax_element(p.height_m.begin(), p.height_m.end());
  s.height_min_m = *mn;
  s.height_max_m = *mx;
  double mean = 0;
  for (double h : p.height_m) mean += h;
  mean /= static_cast<double>(n);
  double var = 0;
  for (double h : p.height_m) var += (h - mean) * (h - mean);
  s.height_std_m = n > 1 ? std::sqrt(var / static_cast<double>(n - 1)) : 0.0;
  std::vector<double> ang;
  const size_t segs = periodic ? n : n - 1;
  for (size_t k = 0; k < segs; ++k)
    ang.push_back(std::atan((p.height_m[(k + 1) % n] - p.height_m[k]) / p.spacing_m) * kDeg);
  auto stdev = [](const std::vector<double>& v) {
    if (v.size() < 2) return 0.0;
    double m = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    double q = 0;
    for (double x : v) q += (x - m) * (x - m);
    return std::sqrt(q / static_cast<double>(v.size() - 1));
  };
  s.slope_std_deg = stdev(ang);
  std::vector<double> dang;
  for (size_t k = 1; k < ang.size(); ++k) dang.push_back(ang[k] - ang[k - 1]);
  s.slope_change_std_deg = stdev(dang);
  if (!ang.empty() && bins > 0) {
    const double lim =
        std::max(1e-12, std::max(std::fabs(*std::min_element(ang.begin(), ang.end())),
                                 std::fabs(*std::max_element(ang.begin(), ang.end()))));
    s.histogram_counts.assign(static_cast<size_t>(bins), 0);
    for (int b = 0; b <= bins; ++b) s.histogram_edges_deg.push_back(-lim + 2 * lim * b / bins);
    for (double a : ang) {
      int b = static_cast<int>((a + lim) / (2 * lim) * bins);
      b = std::clamp(b, 0, bins - 1);
      ++s.histogram_counts[static_cast<size_t>(b)];
    }
  }
  return s;
}

nlohmann::json ToJson(const ProfileStats& s) {
  return {{"points", s.points},
          {"spacing_m", s.spacing_m},
          {"length_m", s.length_m},
          {"height_min_m", s.height_min_m},
          {"height_max_m", s.height_max_m},
          {"height_std_m", s.height_std_m},
          {"slope_std_deg", s.slope_std_deg},
          {"slope_change_std_deg", s.slope_change_std_deg},
          {"histogram_edges_deg", s.histogram_edges_deg},
          {"histogram_counts", s.histogram_counts}};
}

}  // namespace roughvib::sim
