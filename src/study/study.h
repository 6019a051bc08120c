// Public header of roughvib_study: what runs the simulator many times and condenses the runs.
// It uses fit's peers sim and signal, io, model and common (order: cli -> report -> campaign ->
// study -> fit, sim, signal -> io -> model -> common); nothing here writes a file.
//   run_summary.h        the summary of one run (`simulate --json`, a sweep's grid point)
//   sim_spectra.h        spectra of simulated velocities averaged over phases (Figs. 6, 11)
//   rough_ensemble.h     Section 4.4's rough-surface ensembles with Eq. (39) wear (Figs. 9-11)
//   sweep.h              grids of scenes on threads or MPI ranks
//   convergence.h        error against run time for every accuracy setting (two-contact scenes)
//   rough_convergence.h  the same on a rough scene
#pragma once
#include "study/convergence.h"
#include "study/rough_convergence.h"
#include "study/rough_ensemble.h"
#include "study/run_summary.h"
#include "study/sim_spectra.h"
#include "study/sweep.h"
