// Public header of roughvib_report: the writers of roughvib's output files, and nothing else. It
// uses campaign and everything below it (order: cli -> report -> campaign -> study -> fit, sim,
// signal -> io -> model -> common); every file is written atomically (io/atomic_file.h).
//   campaign_outputs.h  the output set of `analyze`: summary.json, series.csv, peaks.csv,
//                       results.h5, report.html
//   html_report.h       report.html: one self-contained page (inline CSS and SVG)
//   results_h5.h        results.h5, and data_schema/results.md generated from the descriptions
//   run_file.h          RUN.h5 / run.csv of `simulate -o` (data_schema/run.md)
//   sweep_file.h        SWEEP.h5 of `sweep -o` (data_schema/sweep.md)
#pragma once
#include "report/campaign_outputs.h"
#include "report/html_report.h"
#include "report/results_h5.h"
#include "report/run_file.h"
#include "report/sweep_file.h"
