// roughvib::signal: spectra of rig and simulation records (FFTW3). It uses io and common (order:
// cli -> report -> campaign -> study -> fit, sim, signal -> io -> model -> common) and is a peer
// of fit and sim, including neither.
//   window.h          windows, coherent gain, ENBW
//   fft_plan.h        FFTW plan cache (plans made once per size; thread-safe)
//   spectrum.h        single-sided amplitude spectrum, velocity from displacement
//   welch.h           Welch PSD with chi-square bounds; streaming WelchAccumulator
//   spectrogram.h     short-time amplitude spectra
//   average.h         mean and standard deviation of spectra across records (Fig. 11)
//   peaks.h           scipy.signal.find_peaks semantics
//   spectral_peaks.h  sub-bin peak frequency, amplitude, sigma from SNR, -3 dB width, Q
//   orders.h          spindle orders, harmonic combs, run-up ridges, main roughness peak
//   record_peaks.h    the one peak analysis of a recording (peaks, analyze and simulate call it)
#pragma once
#include "signal/average.h"
#include "signal/fft_plan.h"
#include "signal/orders.h"
#include "signal/peaks.h"
#include "signal/record_peaks.h"
#include "signal/spectral_peaks.h"
#include "signal/spectrogram.h"
#include "signal/spectrum.h"
#include "signal/welch.h"
#include "signal/window.h"
