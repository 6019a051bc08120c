// Public header of roughvib_campaign: `roughvib analyze`, a rig campaign end to end. It uses
// study, fit, sim, signal, io and common (order: cli -> report -> campaign -> study -> fit, sim,
// signal -> io -> model -> common); the files `analyze` produces are written by report/ from
// outputs.h, the synthetic campaign's (records and manifest) by synth.h.
//   manifest.h     campaign.json: slider, surface, recordings, analysis, fit and simulate blocks
//   record.h       one recording analysed: imported, its operating point resolved against the
//                  manifest, its peaks (signal/record_peaks.h, the analysis `peaks` also runs)
//   cache.h        per-record results cached by content and settings
//   series.h       frequency-vs-load and -vs-speed series and their closed-form fit
//   predictions.h  closed-form and simulator predictions at every operating point, the
//                  simulator-corrected fit, rough-surface ensembles on request
//   analysis.h     AnalyzeCampaign(): the steps above in order, with progress
//   results.h      the result structs, each with its one description (common/output.h): what
//                  the cache, summary.json, results.h5 and the docs are written from
//   outputs.h      BuildOutputs(): summary.json's blocks and results.h5's tables as typed data
//   synth.h        `roughvib synth`: a synthetic rig campaign with stated true parameters
#pragma once
#include "campaign/analysis.h"
#include "campaign/cache.h"
#include "campaign/manifest.h"
#include "campaign/outputs.h"
#include "campaign/predictions.h"
#include "campaign/record.h"
#include "campaign/results.h"
#include "campaign/series.h"
#include "campaign/synth.h"
