#include "fit/synthetic.h"

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "common/errors.h"
#include "common/format.h"

namespace roughvib::fit {

void SyntheticOptions::Validate() const {
  auto bad = [](const std::string& field, double v, const std::string& rule) {
    throw Error("synthetic series: " + field + " = " + FormatNumber(v, 12) + " " + rule);
  };
  if (!(eps >= 0 && eps < 1)) bad("eps", eps, "is outside 0 <= eps < 1");
  if (!(xi_deg > 0 && xi_deg < 45)) bad("xi_deg", xi_deg, "is outside 0 < xi < 45 deg");
  if (!(scale > 0)) bad("scale", scale, "must be > 0");
  if (!slider.mass_kg || !slider.kl || !slider.kr)
    throw Error("synthetic series: the slider needs mass_kg, kl and kr");
  if (loads_N.empty() || speeds_m_s.empty())
    throw Error("synthetic series: give at least one load and one speed");
  for (double F : loads_N)
    if (!(F > 0) || !std::isfinite(F)) bad("load", F, "N must be > 0");
  for (double v : speeds_m_s)
    if (!(v > 0) || !std::isfinite(v)) bad("speed", v, "m/s must be > 0");
  if (!(frequency_sigma_Hz > 0)) bad("frequency_sigma_Hz", frequency_sigma_Hz, "must be > 0");
  if (!(relative_sigma >= 0)) bad("relative_sigma", relative_sigma, "must be >= 0");
  if (!(load_sigma_N >= 0)) bad("load_sigma_N", load_sigma_N, "must be >= 0");
  if (!(speed_sigma_m_s >= 0)) bad("speed_sigma_m_s", speed_sigma_m_s, "must be >= 0");
}

Series MakeSyntheticSeries(const SyntheticOptions& o) {
  o.Validate();
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Series s;
  s.name = o.name;
  s.surface = o.surface;
  s.source = o.name;
  s.slider = o.slider;
  auto num = [](double v) { return FormatNumber(v, 10); };
  std::ostringstream c;
  c << "SYNTHETIC, not measured: model " << ModelName(o.model) << " with eps = " << num(o.eps)
    << ", xi = " << num(o.xi_deg) << " deg, scale = " << num(o.scale)
    << ", m = " << num(*o.slider.mass_kg) << " kg, k_l = " << num(*o.slider.kl)
    << ", k_r = " << num(*o.slider.kr) << "; Gaussian noise sigma_f = " << num(o.frequency_sigma_Hz)
    << " Hz";
  if (o.relative_sigma > 0) c << " (+) " << num(o.relative_sigma) << " f";
  if (o.load_sigma_N > 0) c << ", sigma_F = " << num(o.load_sigma_N) << " N";
  if (o.speed_sigma_m_s > 0) c << ", sigma_v = " << num(o.speed_sigma_m_s) << " m/s";
  c << "; std::mt19937_64 seed " << o.seed;
  s.comment = c.str();
  const double xi = o.xi_deg * std::numbers::pi / 180.0;
  int k = 0;
  for (double v : o.speeds_m_s) {
    for (double F : o.loads_N) {
      SeriesPoint p;
      const double f = Frequency<double>(o.model, F, v, *o.slider.mass_kg, *o.slider.kl,
                                         *o.slider.kr, o.eps, xi, o.scale);
      const double sigma = std::hypot(o.frequency_sigma_Hz, o.relative_sigma * f);
      p.frequency_Hz = f + sigma * normal(rng);
      p.frequency_sigma_Hz = sigma;
      p.load_N = F;
      p.speed_m_s = v;
      if (o.load_sigma_N > 0) {
        p.load_N = F + o.load_sigma_N * normal(rng);
        p.load_sigma_N = o.load_sigma_N;
      }
      if (o.speed_sigma_m_s > 0) {
        p.speed_m_s = v + o.speed_sigma_m_s * normal(rng);
        p.speed_sigma_m_s = o.speed_sigma_m_s;
      }
      p.record = "synth-" + std::to_string(k++);
      p.location = o.name + ": point " + std::to_string(k);
      s.points.push_back(p);
    }
  }
  return s;
}

}  // namespace roughvib::fit
