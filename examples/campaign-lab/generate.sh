#!/usr/bin/env bash
# Regenerates this SYNTHETIC lab-style campaign (recordings, campaign.json, truth.json): see
# README.md here for what it holds and src/campaign/synth.h for how each step is made. Run from
# anywhere; the same command (the same -o) gives the same bytes.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$top"
build/bin/roughvib synth -o examples/campaign-lab --name campaign-lab --sensor acceleration \
  --format mixed --daq-rate-Hz 10000 --tach pulse --mains-Hz 50 --mode-Hz 330 \
  --loads-N 0.3 0.37 0.45 0.55 0.65 --seed 27
