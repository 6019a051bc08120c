#!/usr/bin/env bash
# Regenerates the SYNTHETIC example series of this folder. The paper's Figs. 14 (frequency vs load
# at 16 m/s) and 15 (frequency vs speed at 0.45 N) have no tabulated data, so these series are
# made from the model, Eq. (40), with stated true parameters (eps = 0.1, xi = 2 deg: the paper's
# Section 6 choice; the Section 6 slider m = 2 g, w = 10.9 mm, k_l = 0.2, k_r = 0.25), Gaussian
# noise and fixed seeds. They are NOT measurements; each file says so in its comment.
# usage: examples/series/generate.sh [path/to/roughvib]   (default build/bin/roughvib)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
rv="${1:-$here/../../build/bin/roughvib}"
slider=(--mass-kg 0.002 --width-m 0.0109 --kl 0.2 --kr 0.25)
truth=(--model eq40 --eps 0.1 --xi-deg 2)
# Fig. 14: 11 loads at 16 m/s, sigma_f = 4 Hz, loads known to 0.01 N (errors in variables).
"$rv" synth-series "${truth[@]}" "${slider[@]}" --loads-N 0.2,0.25,0.3,0.35,0.4,0.45,0.5,0.55,0.6,0.65,0.7 \
  --speeds-m-s 16 --sigma-Hz 4 --load-sigma-N 0.01 --seed 14 --name synthetic-fig14-load-16ms \
  --surface SP400 -o "$here/synthetic-fig14-load-16ms.csv"
# Fig. 15: 9 speeds at 0.45 N, sigma_f = 4 Hz, speeds known to 0.1 m/s.
"$rv" synth-series "${truth[@]}" "${slider[@]}" --loads-N 0.45 \
  --speeds-m-s 8,10,12,14,16,18,20,22,24 --sigma-Hz 4 --speed-sigma-m-s 0.1 --seed 15 \
  --name synthetic-fig15-speed-045N --surface SP400 -o "$here/synthetic-fig15-speed-045N.json"
# Benchmark size: 25 loads x 2 speeds = 50 points, no errors in variables.
"$rv" synth-series "${truth[@]}" "${slider[@]}" \
  --loads-N 0.2,0.22,0.24,0.26,0.28,0.3,0.32,0.34,0.36,0.38,0.4,0.42,0.44,0.46,0.48,0.5,0.52,0.54,0.56,0.58,0.6,0.62,0.64,0.66,0.68 \
  --speeds-m-s 12,20 --sigma-Hz 4 --seed 50 --name synthetic-50-points \
  --surface SP400 -o "$here/synthetic-50-points.json"
echo "wrote $here/synthetic-*.{csv,json}"
