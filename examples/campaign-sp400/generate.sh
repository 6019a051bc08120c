#!/usr/bin/env bash
# Regenerates this SYNTHETIC campaign (recordings + campaign.json) from the simulator:
# Section 6's slider (m = 2 g, k_l = 0.2, k_r = 0.25) on a 20 um sawtooth with true eps = 0.1,
# xi = 2 deg (kappa = 0.0426809), gauge +-2.5 mm / 1 um / 40 kHz with 0.4 um RMS noise (the
# bounce is 0.5-2.3 mm peak to peak: the paper's +-50 um ADE 3046 would clip it), spindle
# runout at the 3600 and 5400 rpm harmonics, a run-up 3600 -> 5400 rpm, a lifted-slider record
# without a bounce; seed 400. See src/campaign/synth.h for what each step does.
# Then: scripts/roughvib analyze examples/campaign-sp400
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$top"
build/bin/roughvib synth -o examples/campaign-sp400 --seed 400
