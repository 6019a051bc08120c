// Rough profiles of Section 4.4: the slider's contact shape and the counter surface, generated
// (seeded) or read from a profilometer trace (io/profile.h), with the statistics Fig. 8 reports.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace roughvib::sim {

// A height profile on a uniform grid: heights h_k at positions k * spacing_m.
struct Profile {
  double spacing_m = 0;
  std::vector<double> height_m;
  std::string origin;  // "uniform seed=...", "slope-limited seed=...", or the file
};

enum class ProfileGenerator {
  // Independent heights, uniform in [-half_range, half_range]. At Section 4.4's spacings the
  // neighbour slope std is about 1.9 deg (slider) and 4.2 deg (counter surface): steeper than
  // Fig. 8's 0.9 / 1.3 deg, but the reading that puts the |Xdot| peak near Fig. 11's 10 kHz
  // (physics notes).
  kUniform,
  // Bounded random walk: each height uniform in [-half_range, half_range] intersected with
  // [h_prev - s d, h_prev + s d], s = tan(max_slope_deg), so the slope between neighbours is
  // uniform-ish in +-max_slope_deg (std ~ max_slope_deg / sqrt 3) and the heights stay uniform
  // over the range (the stationary law of a reflected uniform walk). The paper's words:
  // "the maximum vertical distance between any two contact points was limited ... via the
  // maximum change of slope between two points".
  kSlopeLimited,
};

struct ProfileGeneratorOptions {
  ProfileGenerator kind = ProfileGenerator::kUniform;
  int points = 400;             // Section 4.4: slider 400, counter surface 10 000
  double spacing_m = 25e-6;     // slider 25 um, counter surface 22 um
  double half_range_m = 1e-6;   // heights in [-1, 1] um (slider), [-2, 2] um (counter)
  double max_slope_deg = 1.56;  // slope-limited only: 1.56 -> std ~0.9 deg; 2.25 -> ~1.3 deg
};

// Deterministic for a seed on every platform (SplitMix64 + xoshiro256**, own uniform mapping).
Profile GenerateProfile(const ProfileGeneratorOptions& options, std::uint64_t seed);

// Derives an independent stream seed from a base seed and stream indices (SplitMix64 mixing):
// realisation r's slider is DeriveSeed(seed, r, 0), its counter surface DeriveSeed(seed, r, 1).
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b);

struct ProfileStats {
  int points = 0;
  double spacing_m = 0, length_m = 0;
  double height_min_m = 0, height_max_m = 0, height_std_m = 0;
  double slope_std_deg = 0;         // std of the neighbour slope angle atan(dh/d)
  double slope_change_std_deg = 0;  // std of the change of slope angle between segments
  // Histogram of the slope angles (Fig. 8): bin edges in degrees and counts.
  std::vector<double> histogram_edges_deg;
  std::vector<long> histogram_counts;
};
// `periodic`: the last point connects to the first (counter surface).
ProfileStats ComputeProfileStats(const Profile& p, bool periodic, int bins = 31);
nlohmann::json ToJson(const ProfileStats& s);

}  // namespace roughvib::sim
