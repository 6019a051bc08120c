#!/usr/bin/python3
"""CLI checks of `roughvib spectrum` and `roughvib peaks` on records made here (numpy, fixed seed).

usage: cli_check.py ROUGHVIB CHECK
  peaks-steady     spindle harmonics + 145 Hz peak: labels, main_peak, metadata echo, JSON keys
  peaks-comb       same record without a speed: the comb's fundamental is found (90 Hz)
  peaks-none       white noise: no peak, main_peak null, a message saying so
  spectrum-csv     amplitude spectrum reads the sinusoid's amplitude; Welch bounds; velocity
  peaks-runup      run-up record with an rpm channel: ridges classified, main peak = roughness
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

roughvib, check = sys.argv[1], sys.argv[2]
tmp = tempfile.mkdtemp(prefix="roughvib_signal_cli_")
FS = 10000.0


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def run(args):
    p = subprocess.run([roughvib] + args, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        fail(f"{args} exited {p.returncode}: {p.stderr}")
    return p.stdout


def write_csv(name, x, meta=None):
    path = os.path.join(tmp, name)
    t = np.arange(x.size) / FS
    with open(path, "w") as f:
        for k, v in (meta or {}).items():
            f.write(f"# {k}: {v}\n")
        f.write("time_s,displacement_m\n")
        for a, b in zip(t, x):
            f.write("%.17g,%.17g\n" % (a, b))
    return path


def rig_record(with_speed):
    # Section 6's experiment: 145 Hz roughness-induced peak (Fig. 13), Maxtor spindle 5400 rpm
    # (90 Hz) with three harmonics, gauge noise 0.1 um.
    rng = np.random.default_rng(4)
    t = np.arange(20000) / FS
    x = 20e-6 * np.sin(2 * np.pi * 145.0 * t + 0.3)
    for k, a in ((1, 3e-6), (2, 1.5e-6), (3, 1e-6)):
        x += a * np.sin(2 * np.pi * 90.0 * k * t + k)
    x += 1e-7 * rng.standard_normal(t.size)
    meta = {"load_N": 0.45, "speed_m_s": 16, "surface": "SP400"}
    if with_speed:
        meta["spindle_rpm"] = 5400
    return write_csv("rig%d.csv" % with_speed, x, meta)


REQUIRED_PEAK_KEYS = {"frequency_Hz", "frequency_sigma_Hz", "amplitude", "prominence", "width_Hz", "label"}


def check_contract(rec):
    for key in ("file", "load_N", "speed_m_s", "spindle_rpm", "peaks", "main_peak"):
        if key not in rec:
            fail(f"record lacks key {key}")
    for p in rec["peaks"]:
        missing = REQUIRED_PEAK_KEYS - set(p)
        if missing:
            fail(f"peak lacks {missing}")


def read(path):
    # '#' lines (provenance, parameters) first, then the header row: skip the comment lines
    # (genfromtxt would take the first comment line as the names).
    with open(path) as fh:
        skip = sum(1 for line in fh if line.startswith("#"))
    return np.genfromtxt(path, delimiter=",", skip_header=skip, names=True)


def near(name, got, want, tol):
    if abs(got - want) > tol:
        fail(f"{name} = {got}, expected {want} +- {tol}")


if check in ("peaks-steady", "peaks-comb"):
    f = rig_record(check == "peaks-steady")
    out = json.loads(run(["peaks", f, "--json"]))
    if "provenance" not in out or len(out["records"]) != 1:
        fail("expected provenance and one record")
    rec = out["records"][0]
    check_contract(rec)
    near("load_N", rec["load_N"], 0.45, 1e-12)
    near("speed_m_s", rec["speed_m_s"], 16, 1e-12)
    labels = {round(p["frequency_Hz"]): p["label"] for p in rec["peaks"]}
    want = {90: "order-1", 145: "unknown", 180: "order-2", 270: "order-3"}
    if labels != want:
        fail(f"labels {labels}, expected {want}")
    m = rec["main_peak"]
    # SNR ~ 48 dB: sigma ~ 1e-5 Hz; allow 5 sigma
    near("main_peak.frequency_Hz", m["frequency_Hz"], 145.0, 5 * m["frequency_sigma_Hz"])
    near("main_peak.amplitude", m["amplitude"], 20e-6, 20e-6 * 1e-3)
    for p in rec["peaks"]:
        f0 = round(p["frequency_Hz"] / 5) * 5
        if abs(p["frequency_Hz"] - f0) > 5 * p["frequency_sigma_Hz"]:
            fail(f"peak {p['frequency_Hz']} Hz is more than 5 sigma ({p['frequency_sigma_Hz']}) from {f0}")
    if check == "peaks-steady":
        near("spindle_rpm", rec["spindle_rpm"], 5400, 1e-9)
    else:
        if rec["spindle_rpm"] is not None or rec["comb"] is None:
            fail("without a speed: spindle_rpm null and a comb expected")
        near("comb.fundamental_Hz", rec["comb"]["fundamental_Hz"], 90.0, 1e-3)
    # The human table shows the same.
    text = run(["peaks", f])
    if "main roughness-induced peak: 145" not in text:
        fail("human output lacks the main peak:\n" + text)
elif check == "peaks-none":
    x = 1e-7 * np.random.default_rng(9).standard_normal(8192)
    f = write_csv("noise.csv", x)
    rec = json.loads(run(["peaks", f, "--json"]))["records"][0]
    check_contract(rec)
    if rec["peaks"] or rec["main_peak"] is not None or "no peak above" not in (rec["message"] or ""):
        fail(f"noise: expected no peak and a message, got {rec['peaks']}, {rec['message']}")
elif check == "spectrum-csv":
    t = np.arange(10000) / FS
    x = 5e-6 * np.cos(2 * np.pi * 145.0 * t) + 1e-8 * np.random.default_rng(2).standard_normal(t.size)
    f = write_csv("tone.csv", x)
    o = os.path.join(tmp, "s.csv")
    run(["spectrum", f, "-o", o])
    d = read(o)
    if d.dtype.names != ("frequency_Hz", "amplitude_m"):
        fail(f"columns {d.dtype.names}")
    near("df", d["frequency_Hz"][1], 1.0, 1e-12)
    near("amplitude at 145 Hz", d["amplitude_m"][145], 5e-6, 5e-6 * 1e-3)
    run(["spectrum", f, "--velocity", "-o", o])
    d = read(o)
    near("velocity amplitude", d["amplitude_m_s"][145], 2 * np.pi * 145 * 5e-6, 2 * np.pi * 145 * 5e-9)
    run(["spectrum", f, "--welch", "1000,500", "--confidence", "0.95", "-o", o])
    d = read(o)
    if d.dtype.names != ("frequency_Hz", "psd_m2_Hz", "lower_m2_Hz", "upper_m2_Hz"):
        fail(f"columns {d.dtype.names}")
    import scipy.signal as ss
    _, p = ss.welch(x, fs=FS, nperseg=1000, noverlap=500)
    rel = np.max(np.abs(d["psd_m2_Hz"] - p) / p)
    if rel > 1e-9:
        fail(f"Welch PSD differs from scipy by {rel}")
    if not np.all(d["lower_m2_Hz"] < d["psd_m2_Hz"]) or not np.all(d["upper_m2_Hz"] > d["psd_m2_Hz"]):
        fail("bounds do not bracket the PSD")
elif check == "peaks-runup":
    # Spindle 3000 -> 4500 rpm over 8 s; order 1, order 6, a 700 Hz resonance, and the
    # roughness-induced vibration f = 145 Hz * 3600 / rpm (Eq. (40): f ~ 1 / v_s).
    fs, T = 4096.0, 8.0
    t = np.arange(int(fs * T)) / fs
    rpm = 3000 + 1500 * t / T
    f1, fr = rpm / 60, 145.0 * 3600 / rpm
    ph1, phr = 2 * np.pi * np.cumsum(f1) / fs, 2 * np.pi * np.cumsum(fr) / fs
    x = 1e-6 * (np.sin(ph1) + 0.7 * np.sin(6 * ph1) + 0.5 * np.sin(2 * np.pi * 700 * t) + 0.9 * np.sin(phr))
    x += 1e-7 * np.random.default_rng(5).standard_normal(t.size)
    path = os.path.join(tmp, "runup.csv")
    with open(path, "w") as fh:
        fh.write("# load_N: 0.45\n# rpm_channel: speed\ntime_s,displacement [m],speed [rpm]\n")
        for a, b, c in zip(t, x, rpm):
            fh.write("%.17g,%.17g,%.17g\n" % (a, b, c))
    rec = json.loads(run(["peaks", path, "--json"]))["records"][0]
    check_contract(rec)
    if rec["mode"] != "run-up":
        fail(f"mode {rec['mode']}")
    labels = {r["label"] for r in rec["ridges"][:4]}
    if labels != {"order-1", "order-6", "structural", "roughness"}:
        fail(f"strongest ridges {labels}")
    m = rec["main_peak"]
    if m is None or m["label"] != "roughness" or abs(m["slope"] + 1) > 0.05:
        fail(f"main peak {m}")
    near("main_peak.min_frequency_Hz", m["min_frequency_Hz"], 116.0, 3.0)
    near("main_peak.max_frequency_Hz", m["max_frequency_Hz"], 174.0, 3.0)
    print("ridges:", [(r["label"], round(r["slope"], 3), round(r["mean_frequency_Hz"], 1)) for r in rec["ridges"][:4]])
else:
    fail("unknown check " + check)
print("PASS", check)
