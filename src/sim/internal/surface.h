// Counter surfaces as seen by the engine: a height profile S(u) over the surface coordinate u,
// piecewise linear, with its segments. A world point at horizontal position Y sees, at time t,
// the surface point u = Y + v_s t + phase (the surface moves towards -Y at v_s).
#pragma once
#include <cmath>

namespace roughvib::sim::internal {

// Sawtooth of Fig. 3: ramps of slope tan(xi) rising along +u over a period lambda = H / tan(xi),
// each followed by a vertical drop of H (the cliff faces away from the approaching contact).
// Heights are centred: S in [-H/2, H/2).
class Sawtooth {
 public:
  Sawtooth(double xi_rad, double height_m)
      : slope_(std::tan(xi_rad)), height_(height_m), period_(height_m / std::tan(xi_rad)) {}

  double slope() const { return slope_; }
  double period_m() const { return period_; }
  double height_m() const { return height_; }
  // Index of the tooth containing u, [k lambda, (k + 1) lambda).
  double Tooth(double u) const { return std::floor(u / period_); }
  double Height(double u) const {
    const double k = Tooth(u);
    return slope_ * (u - k * period_) - 0.5 * height_;
  }
  // Height on tooth k extended linearly (the smooth piece used between two boundaries).
  double HeightOnTooth(double u, double k) const {
    return slope_ * (u - k * period_) - 0.5 * height_;
  }

 private:
  double slope_, height_, period_;
};

}  // namespace roughvib::sim::internal
