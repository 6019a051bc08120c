// Section 4.4.1's run-in wear, Eq. (39): after a cycle of duration_s the slider point i recedes
// by u_i = u_max W_i / W_max, W_i the mechanical energy it dissipated in the cycle's impacts
// (SimulationResult::point_energy_J; derivation in sim/rough.h) and W_max the largest W_i.
// Steady shape: a cycle's recession u, over the points that dissipated energy, minus its
// least-squares line (a uniform recession or a tilt keeps the contact shape), has an rms below
// WearSpec::steady_tolerance x u_max.
// Local radius of curvature of a shape: the least-squares parabola h(y) = c0 + c1 y + c2 y^2
// through it; R = -1 / (2 c2) (positive: crowned, as Fig. 9 after wear; the paper: about 2-3 m).
#pragma once
#include <cstddef>
#include <vector>

#include "sim/scene.h"

namespace roughvib::sim {

struct WearStep {
  std::vector<double> recession_m;  // u_i of Eq. (39)
  double detrended_rms_m = 0;       // the steady-shape criterion's value (u_max if < 3 points wore)
  bool steady = false;              // detrended_rms_m < steady_tolerance x u_max
};

// Applies Eq. (39) to the slider heights `height_m` (spacing `spacing_m`, centred on the centre
// of mass) for the energies `energy_J` of one cycle. Throws roughvib::RunFailed when no point
// dissipated energy (Eq. (39) has no W_max then).
WearStep ApplyRunInWear(std::vector<double>& height_m, const std::vector<double>& energy_J,
                        double spacing_m, const WearSpec& wear);

// The fitted local radius of curvature [m] of a shape on spacing d (above); 0 for fewer than 3
// points, infinite for a straight one.
double FittedRadius(const std::vector<double>& height_m, double spacing_m);

}  // namespace roughvib::sim
