// Public header of roughvib_sim, the nonsmooth multibody model of the paper's Section 4. It uses
// io, model and common only (order: cli -> report -> campaign -> study -> fit, sim, signal -> io
// -> model -> common) and is a peer of fit and signal, including neither.
//   scene.h        a scene: body, contacts, counter surface, loads, impact laws, numerics; built
//                  into only the machinery it uses
//   scene_values.h a scene at an operating point from typed values, checked by the file's rules
//   paper_scenes.h the paper's scenes of Sections 4.2, 4.3 and 4.4 at a parameter set
//   engine.h       Simulate(): one event loop for every scene (flight, events, Poisson impacts
//                  with Coulomb friction, stop rules); the contact search is what differs
//                  (sim/internal/point_contacts.cpp, sim/internal/profile_contacts.cpp)
//   phases.h       runs of one scene at sawtooth phases, one rule for a failed run
//   lcp.h          Lemke's algorithm for the impact LCPs, Eqs. (35), (36)
//   profile.h      rough profiles: generated (uniform, slope-limited) or read from a file
//   rough.h        Section 4.4's rough scenes and the per-point energy W_i
//   wear.h         Section 4.4.1's run-in wear, Eq. (39)
//   siconos_dat.h  LCPs in Siconos's text layout (tests and `roughvib lcp`)
#pragma once
#include "sim/engine.h"
#include "sim/lcp.h"
#include "sim/paper_scenes.h"
#include "sim/phases.h"
#include "sim/profile.h"
#include "sim/rough.h"
#include "sim/scene.h"
#include "sim/scene_values.h"
#include "sim/siconos_dat.h"
#include "sim/wear.h"
