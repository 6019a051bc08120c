// Public header of the model library: the closed-form models of the paper (Sections 2, 3, 6) and
// their validated parameters. It uses only common (order: cli -> report -> campaign -> study ->
// fit, sim, signal -> io -> model -> common).
//   laws.h         the paper's algebraic laws, one copy each, templated on the scalar (the fits
//                  differentiate them with ceres::Jet): Eqs. (1), (3)-(8), (23), (28), (40)
//   closed_form.h  the steady states of Sections 2-3 and their regimes; Eq. (21) solved exactly
//   parameters.h   SliderParameters, validated, and the paper's presets
#pragma once
#include "model/closed_form.h"
#include "model/laws.h"
#include "model/parameters.h"
