// The paper's numerical examples as scenes at a parameter set (a model::Preset, or one varied
// from it as Table 2 does): what `roughvib reproduce` runs under both readings of Table 1, built
// from values (sim/scene_values.h). examples/scenes/ states the same scenes for one reading each
// (ball-sawtooth*, slider-sawtooth*, rough-fig11*.json).
#pragma once
#include "model/parameters.h"
#include "sim/scene.h"

namespace roughvib::sim {

// Section 4.2: the ball (a point mass) on a 1 um sawtooth of angle xi, 0.01 s from the steady
// state of Eq. (4); no series and no impact log (the summary's period and xdot_E are the
// result).
Scene Section42Ball(const model::SliderParameters& p);

// Section 4.3: the two-contact slider on a 4 um sawtooth of angle xi, eps_T = eps, Coulomb
// friction mu, 0.01 s from the closed-form state at 2 MHz (Fig. 6's spectra).
Scene Section43Slider(const model::SliderParameters& p, double mu);

// Section 4.4: the rough slider (ProfileSpec's 400 points at 25 um, heights within +-1 um x
// roughness_scale) on the rough counter surface (Scene::Surface's 10 000 points at 22 um, within
// +-2 um x roughness_scale), eps_T
// = eps, friction mu, 0.01 s per run at 2 MHz, seed 20111, `wear_cycles` cycles of Eq. (39)
// run-in wear (the paper: about 20). Table 2's "S [-0.5, 0.5] um, CS [-1, 1] um" row is
// roughness_scale 0.5.
Scene Section44Rough(const model::SliderParameters& p, double mu, double roughness_scale,
                     int wear_cycles);

}  // namespace roughvib::sim
