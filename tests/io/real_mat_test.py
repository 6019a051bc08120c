#!/usr/bin/env python3
"""The six real MAT recordings of shared/data/real (MANIFEST.md #1-#6) imported by roughvib and
checked against scipy.io.loadmat, plus their three largest spectral lines from `roughvib peaks`
against a numpy/scipy computation written here (run with /usr/bin/python3: numpy, scipy, h5py).

usage: real_mat_test.py ROUGHVIB SHARED_DIR KEY     KEY one of the names in FILES
Skips (exit 77 with a message) when SHARED_DIR/data/real is absent.
"""
import json
import os
import sys
import tempfile

import h5py
import numpy as np
import scipy.io

import real_common
from real_common import fail, need

CWRU = "AaronCosmos-wdcnn_bearning_fault_diagnosis"
MFPT = "Tan-Qiyu-Mechanical_Fault_Diagnosis_Dataset"
# key: (path under data/real, --rate-Hz or None, expected rpm, MFPT struct?). Rates from
# MANIFEST.md: the CWRU files state none (105/130 are the 12 kHz set; 97 and 109 line up only
# at 48 kHz); MFPT states bearing.sr.
FILES = {
    "cwru-97": (f"{CWRU}/normal_0_97.mat", 48000, 1796, False),
    "cwru-105": (f"{CWRU}/12k_Drive_End_IR007_0_105.mat", 12000, 1797, False),
    "cwru-130": (f"{CWRU}/12k_Drive_End_OR007@6_0_130.mat", 12000, 1796, False),
    "cwru-109": ("XiongMeijing-CWRU-1/IR007_0.mat", 48000, 1796, False),
    "mfpt-outer": (f"{MFPT}/OuterRaceFault_vload_1.mat", None, None, True),
    "mfpt-isb": (f"{MFPT}/IntermediateSpeedBearing.mat", None, None, True),
}
# Spectral lines are compared on the drive-end channel of each CWRU file (the bearing under
# test; the fan-end and base channels are imported and checked above) and on bearing.gs, in
# 20 Hz .. 1 kHz: above drift and the lowest shaft orders, below 1 kHz where these records carry
# clean discrete lines (shaft orders, 360 Hz, bearing tones); above it the resonance bands hold
# broad humps and clusters of lines whose "peak" depends on the estimator (differences of 0.03 to
# 0.07 Hz seen at 1.4 and 1.8 kHz).
BAND_HZ = (20.0, 1000.0)
# roughvib fits its own maximum-likelihood model; this test maximises the windowed DTFT. On a
# clean line both agree to a few mHz; 0.02 Hz (0.2 bin at CWRU 12 kHz's 0.099 Hz, 0.1 bin at
# 48 kHz's 0.197 Hz, 0.06 bin at MFPT's 0.33 Hz) leaves room for the noise under real lines.
FREQ_TOL_HZ = 0.02

roughvib, shared, key = sys.argv[1], sys.argv[2], sys.argv[3]
rel, rate, rpm, mfpt = FILES[key]
path = os.path.join(shared, "data", "real", rel)
if not os.path.exists(path):
    print(f"SKIP: {path} absent (shared/data/real not available; set ROUGHVIB_SHARED_DIR)")
    sys.exit(77)  # ctest's SKIP_RETURN_CODE


def run(args):
    return real_common.run(roughvib, args).stdout


def oracle():
    """Channels {name: samples} and scalars {name: value} as scipy reads the file. mat_dtype=True
    gives the MATLAB class (double) instead of the storage type (uint16 for X105RPM, bearing.sr)."""
    m = scipy.io.loadmat(path, mat_dtype=True)
    chans, scalars = {}, {}
    if mfpt:
        b = m["bearing"][0, 0]
        for f in b.dtype.names:
            v = b[f]
            if v.dtype.kind in "US":
                scalars[f"bearing.{f}"] = str(v[0])
            elif v.size == 1:
                scalars[f"bearing.{f}"] = v.item()
            else:
                chans[f"bearing.{f}"] = v.ravel(order="F")
    else:
        for k, v in m.items():
            if k.startswith("__"):
                continue
            if v.size == 1:
                scalars[k] = v.item()
            else:
                chans[k] = v.ravel(order="F")
    return chans, scalars


chans, scalars = oracle()
if rate:
    # Without the one flag it needs, the import says which file, what is missing and how to give it.
    err = real_common.run(roughvib, ["import", path, "-o", os.path.join(tempfile.mkdtemp(), "x.h5")], code=2).stderr
    need(os.path.basename(path) in err and "no time base" in err and "--rate-Hz" in err and '"rate_Hz"' in err,
         f"{key}: without --rate-Hz: {err.strip()[:160]}...")
tmp = tempfile.mkdtemp(prefix="roughvib-real-mat-")
h5 = os.path.join(tmp, key + ".h5")
run(["import", path, "-o", h5] + (["--rate-Hz", str(rate)] if rate else []))
fs = rate if rate else scalars["bearing.sr"]
with h5py.File(h5, "r") as f:
    groups = [f["channels"][g] for g in sorted(f["channels"])]
    names = [g.attrs["name"] for g in groups]
    need(names == list(chans), f"{key}: channels {names} are the file's arrays by path, in file order")
    for g in groups:
        name = g.attrs["name"]
        want = chans[name]
        data = g["data"][()]
        need(len(data) == len(want), f"{key}: {name} has {len(want)} samples")
        need(abs(g["starting_time"].attrs["rate"] - fs) < 1e-9 * fs, f"{key}: {name} at {fs} Hz")
        # MAT files state no unit: the importer leaves it empty (data_schema/record.md, MAT).
        need(g.attrs["unit"] == "" and g.attrs["original_unit"] == "", f"{key}: {name} has no unit")
        need(np.array_equal(data[:5], want[:5]) and np.array_equal(data, want), f"{key}: {name} values exact")
    op = f["metadata/operating_point"]
    attrs = json.loads(f.attrs["attributes"])
    variables = attrs["variables"]
    need(set(variables) == set(scalars), f"{key}: every scalar kept in @attributes.variables: {sorted(scalars)}")
    for k, v in scalars.items():
        need(variables[k] == v and type(variables[k]) is type(v), f"{key}: {k} = {v!r}")
    need("load_N" not in op, f"{key}: no load_N invented (the file states no load unit)")
    if mfpt:
        need(attrs["time_base_from"] == "variable bearing.sr [Hz]", f"{key}: rate from bearing.sr")
        want_rpm = 60 * scalars["bearing.rate"]
        need(attrs["spindle_rpm_from"].startswith("variable bearing.rate = "), f"{key}: spindle_rpm from bearing.rate")
    else:
        rpm_var = [k for k in scalars if k.endswith("RPM")]
        need(len(rpm_var) == 1 and scalars[rpm_var[0]] == rpm, f"{key}: oracle {rpm_var} = {rpm}")
        want_rpm = rpm
        need(attrs["spindle_rpm_from"] == f"variable {rpm_var[0]} [rpm]", f"{key}: spindle_rpm from {rpm_var[0]}")
    need(op["spindle_rpm"][()] == want_rpm and op["spindle_rpm"].attrs["units"] == "rpm",
         f"{key}: spindle_rpm = {want_rpm}")

# peaks reads the MAT file itself, with the one flag a user can know (the rate the file lacks),
# and picks the channel: the first vibration channel (CWRU: drive end; MFPT: bearing.gs).
want_channel = next(n for n in chans if n.endswith("_DE_time") or n == "bearing.gs")
j = json.loads(run(["peaks", path, "--json", "--band", f"{BAND_HZ[0]}:{BAND_HZ[1]}"] +
                   (["--rate-Hz", str(rate)] if rate else [])))
rec = j["records"][0]
need(rec["channel"] == want_channel, f"{key}: peaks analyses {want_channel} without --channel")
need(("first of" in rec["channel_choice"] or "only" in rec["channel_choice"]) and "channel" in rec["channel_choice"],
     f"{key}: and says why: {rec['channel_choice']!r}")
want = real_common.lines(chans[want_channel], fs, BAND_HZ)
peaks = sorted(rec["peaks"], key=lambda p: -p["amplitude"])[:3]
got = [p["frequency_Hz"] for p in peaks]
need(len(got) == 3 and all(abs(g - w) <= FREQ_TOL_HZ for g, w in zip(got, want)),
     f"{key}: {want_channel} three largest lines {np.round(got, 4).tolist()} Hz vs numpy {np.round(want, 4).tolist()} Hz")

# The shaft orders over the whole spectrum, with the file's own RPM (no --rpm, no --band): every
# order 1x-3x that stands 30 dB above its local floor (numpy, real_common.order_line) is reported
# and labelled, at numpy's frequency within FREQ_TOL_HZ. The record keeps these orders beside
# kHz lines ~100x stronger (signal/record_peaks.h, step 2). In cwru-105 all three stand 38-52 dB
# up; 30 dB leaves room for floor estimates that differ from ours by a few dB.
if not mfpt:
    j = json.loads(run(["peaks", path, "--json", "--rate-Hz", str(rate)]))
    rec = j["records"][0]
    f_rot = want_rpm / 60.0
    standing = 0
    for K in (1, 2, 3):
        f_np, up_dB = real_common.order_line(chans[want_channel], fs, K * f_rot, 0.02 * f_rot)
        if up_dB < 30:
            print(f"note {key}: order {K} stands only {up_dB:.1f} dB above its floor; not required")
            continue
        standing += 1
        got = [p for p in rec["peaks"] if p["label"] == f"order-{K}" and abs(p["frequency_Hz"] - f_np) <= FREQ_TOL_HZ]
        need(len(got) == 1, f"{key}: order {K} ({up_dB:.0f} dB up) reported at numpy's {f_np:.4f} Hz, labelled order-{K}")
    if key == "cwru-105":
        need(standing == 3, f"{key}: 1x, 2x and 3x all stand 30 dB above the floor (issue 13)")
