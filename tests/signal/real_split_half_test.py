#!/usr/bin/env python3
"""Calibration of roughvib's peak uncertainty on the real recordings of shared/data/real: each
record is cut in halves, `roughvib peaks` analyses each half on its own, and for the record's top
lines the two estimates must differ by amounts their sigmas explain. The spread (standard
deviation) of z = (f1 - f2) / hypot(sigma1, sigma2) over all lines must lie in [0.5, 2] (1 for
an honest sigma; below 0.5 the sigma would be inflated, above 2 too small). The sigmas that a
Cramer-Rao bound alone gives are printed beside: on these records their spread is ~24.

Also: CWRU 105's 161.69 Hz line has a sigma covering its half-to-half difference (|z| <= 2) and
the UFF record's main line (181.70 Hz) is reported drifting (issue 14).

usage: real_split_half_test.py ROUGHVIB SHARED_DIR     (run with /usr/bin/python3)
Skips (exit 77) when SHARED_DIR/data/real is absent.
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import scipy.io

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "io"))
from real_common import fail, need  # noqa: E402 (the real-recording tests' shared helpers)

roughvib, shared = sys.argv[1], sys.argv[2]
real = os.path.join(shared, "data", "real")
if not os.path.isdir(real):
    print(f"SKIP: {real} absent (shared/data/real not available)")
    sys.exit(77)


def records():
    """(name, samples, rate) read with scipy/numpy, independently of roughvib."""
    cwru = "AaronCosmos-wdcnn_bearning_fault_diagnosis"
    for rel, key, fs in [(f"{cwru}/12k_Drive_End_IR007_0_105.mat", "X105_DE_time", 12000.0),
                         (f"{cwru}/12k_Drive_End_OR007@6_0_130.mat", "X130_DE_time", 12000.0),
                         (f"{cwru}/normal_0_97.mat", "X097_DE_time", 48000.0),
                         ("XiongMeijing-CWRU-1/IR007_0.mat", "X109_DE_time", 48000.0)]:
        yield key, scipy.io.loadmat(os.path.join(real, rel))[key].ravel(), fs
    for f in ["OuterRaceFault_vload_1.mat", "IntermediateSpeedBearing.mat"]:
        b = scipy.io.loadmat(os.path.join(real, "Tan-Qiyu-Mechanical_Fault_Diagnosis_Dataset", f))["bearing"][0, 0]
        yield f, b["gs"].ravel(), float(b["sr"].ravel()[0])
    x = np.loadtxt(os.path.join(real, "Charlie5DH-PredictiveMaintenance-and-Vibration-Resources", "2003.10.22.12.06.24"))
    yield "ims-bearing1x", x[:, 0], 20480.0  # MANIFEST: the BPFO evidence favours 20,480 Hz


tmp = tempfile.mkdtemp(prefix="roughvib-split-half-")


def peaks(x, fs, name):
    path = os.path.join(tmp, name + ".csv")
    with open(path, "w") as f:
        f.write("x\n")
        np.savetxt(f, x, fmt="%.17g")
    p = subprocess.run([roughvib, "peaks", path, "--rate-Hz", repr(fs), "--json"], capture_output=True, text=True,
                       timeout=300)
    if p.returncode != 0:
        fail(f"peaks {name}: exit {p.returncode}: {p.stderr}")
    return json.loads(p.stdout)["records"][0]["peaks"]


# The top lines: the 8 highest-SNR lines of the whole record that were measured in segments,
# above 20 Hz (below, a half holds few periods of a line).
TOP = 8
z, z_bound, table = [], [], []
cwru161 = None
for name, x, fs in records():
    n = len(x) // 2
    whole = [p for p in peaks(x, fs, name) if p["frequency_Hz"] > 20 and p["coherence_p"] is not None]
    top = sorted(whole, key=lambda p: -p["snr_dB"])[:TOP]
    halves = [peaks(x[:n], fs, name + "-1"), peaks(x[n:2 * n], fs, name + "-2")]
    half_bin = fs / n
    for line in top:
        f0 = line["frequency_Hz"]
        match = []
        for h in halves:  # the half's peak nearest the line, within 2 of the half's bins
            near = [p for p in h if abs(p["frequency_Hz"] - f0) <= 2 * half_bin]
            match.append(min(near, key=lambda p: abs(p["frequency_Hz"] - f0)) if near else None)
        if None in match:
            continue
        d = match[0]["frequency_Hz"] - match[1]["frequency_Hz"]
        z.append(d / np.hypot(match[0]["frequency_sigma_Hz"], match[1]["frequency_sigma_Hz"]))
        z_bound.append(d / np.hypot(match[0]["bound_sigma_Hz"], match[1]["bound_sigma_Hz"]))
        table.append(f"{name:28s} {f0:10.3f} Hz  d = {d:+.5f} Hz  z = {z[-1]:+6.2f}  (bound alone {z_bound[-1]:+8.1f})")
        if name == "X105_DE_time" and abs(f0 - 161.69) < 0.05:
            cwru161 = z[-1]
print("\n".join(table))
need(len(z) >= 30, f"{len(z)} lines matched in both halves across the records")
spread, spread_bound = float(np.std(z)), float(np.std(z_bound))
print(f"spread of z: {spread:.2f} with roughvib's sigma, {spread_bound:.1f} with the bound alone")
need(0.5 <= spread <= 2.0, f"spread of z {spread:.2f} in [0.5, 2]")
need(cwru161 is not None and abs(cwru161) <= 2.0,
     f"CWRU 105 161.69 Hz: half-to-half difference within 2 sigma (z = {cwru161})")

uff = os.path.join(real, "ladisk-pyuff", "MPSTD#Set001_2024_10_08_10_27_07.uff")
p = subprocess.run([roughvib, "peaks", uff, "--json"], capture_output=True, text=True, timeout=300)
main = json.loads(p.stdout)["records"][0]["main_peak"]
need(abs(main["frequency_Hz"] - 181.70) < 0.01 and main["drifting"],
     f"UFF main line {main['frequency_Hz']:.4f} Hz reported drifting ({main['drift_Hz_per_s']} Hz/s)")
