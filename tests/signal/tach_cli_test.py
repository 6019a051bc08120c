#!/usr/bin/python3
"""A lab's tachometer beside the vibration, found and used by `roughvib peaks` and `analyze`.

usage: tach_cli_test.py ROUGHVIB CHECK
  csv-rpm     CSV `time [s],accel [m/s^2],tach [rpm]`: mains at 50/150/250 Hz, spindle orders
              1-3 at 3594 rpm, a 733 Hz line. spindle_rpm (peaks --json; summary.json with its
              statement in filled_from_file) is the tach column's mean (numpy), and the peaks at
              k * rpm / 60 are labelled order-k while the mains lines are not orders.
  mat-pulses  MAT file whose first variable is a once-per-rev pulse train `tach` (no unit), then
              `accel`: the pulse train gives the speed (pulse times computed here), `accel` is
              analysed, and the record's warning names the skipped tachometer and `channel`.
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

roughvib, check = sys.argv[1], sys.argv[2]
tmp = tempfile.mkdtemp(prefix="roughvib_tach_cli_")
FS, T, RPM = 10000.0, 4.0, 3594.0
F1 = RPM / 60.0  # 59.9 Hz


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def run(args, cwd=None):
    p = subprocess.run([roughvib] + args, capture_output=True, text=True, timeout=300, cwd=cwd)
    if p.returncode != 0:
        fail(f"{args} exited {p.returncode}: {p.stderr}")
    return p.stdout


def accel(t, rng):
    """Mains stronger than everything, spindle orders 1-3, a 733 Hz line, white noise [m/s^2]."""
    x = 2.0 * np.sin(2 * np.pi * 50 * t) + 0.8 * np.sin(2 * np.pi * 150 * t + 0.3) + 0.6 * np.sin(2 * np.pi * 250 * t + 1)
    for k, a in ((1, 0.3), (2, 0.2), (3, 0.15)):
        x += a * np.sin(2 * np.pi * k * F1 * t + 0.7 * k)
    return x + 0.5 * np.sin(2 * np.pi * 733 * t) + 0.01 * rng.standard_normal(t.size)


def check_orders(rec, rpm):
    """Each order k = 1..3 is a peak at k rpm / 60 labelled order-k; no mains line is an order."""
    f_rot = rpm / 60.0
    for k in (1, 2, 3):
        # Within the order tolerance (OrderOptions: 0.02 orders = 1.2 Hz); a 4 s record's lines
        # are refined far below its 0.25 Hz bins, 0.1 Hz tells a right speed from a wrong one.
        near = [p for p in rec["peaks"] if abs(p["frequency_Hz"] - k * f_rot) < 0.1]
        if not near or near[0]["label"] != f"order-{k}":
            fail(f"order {k} at {k * f_rot:.3f} Hz: {near}")
    for f in (50, 150, 250):
        for p in rec["peaks"]:
            if abs(p["frequency_Hz"] - f) < 0.5 and p["label"].startswith("order"):
                fail(f"mains line {f} Hz labelled {p['label']}")


rng = np.random.default_rng(27)
t = np.arange(int(FS * T)) / FS
if check == "csv-rpm":
    tach = RPM + 2.0 * rng.standard_normal(t.size)  # a DAQ's rpm column with its jitter
    tach_written = np.array([float("%.6f" % v) for v in tach])
    path = os.path.join(tmp, "run-1.csv")
    with open(path, "w") as f:
        f.write("# load_N: 0.45\n# speed_m_s: 16\n")
        f.write("time [s],accel [m/s^2],tach [rpm]\n")
        np.savetxt(f, np.column_stack([t, accel(t, rng), tach_written]), delimiter=",", fmt=["%.8g", "%.9g", "%.6f"])
    expected = float(np.mean(tach_written))
    rec = json.loads(run(["peaks", path, "--json", "--band", "20:2000"]))["records"][0]
    if rec["channel"] != "accel":
        fail(f"channel {rec['channel']}")
    # The mean of 40000 values in double through rpm -> 1/s -> rpm: rounding only (1e-9).
    if rec["spindle_rpm"] is None or abs(rec["spindle_rpm"] / expected - 1) > 1e-9:
        fail(f"spindle_rpm {rec['spindle_rpm']}, the tach column's mean is {expected}")
    check_orders(rec, expected)
    # analyze: a manifest listing only the file and the slider; the speed comes from the tach.
    with open(os.path.join(tmp, "campaign.json"), "w") as f:
        json.dump({"name": "tach", "recordings": [{"file": "run-1.csv"}],
                   "slider": {"kl": 0.2, "kr": 0.25, "mass_kg": 0.002, "width_m": 0.0109},
                   "analysis": {"band_lo_Hz": 20, "band_hi_Hz": 2000}}, f)
    run(["analyze", tmp, "--no-cache"])
    summary = json.load(open(os.path.join(tmp, "analysis", "summary.json")))
    r = summary["records"][0]
    if r["spindle_rpm"] is None or abs(r["spindle_rpm"] / expected - 1) > 1e-9:
        fail(f"summary.json spindle_rpm {r['spindle_rpm']}")
    stated = [s for s in r["filled_from_file"] if s.startswith("spindle_rpm")]
    if stated != [f'spindle_rpm = {float("%.6g" % expected):g} rpm from channel "tach" (rpm column)']:
        fail(f"filled_from_file {r['filled_from_file']}")
    if any("analysed channel" in w for w in r["warnings"]):
        fail(f"a warning for the only vibration channel: {r['warnings']}")
    print("spindle:", stated[0])
elif check == "mat-pulses":
    import scipy.io
    # Once per revolution: high for 10 % of each revolution, from 0.3 of the first one.
    rev = (t * F1 + 0.7) % 1.0
    tach = np.where(rev < 0.1, 5.0, 0.0)
    path = os.path.join(tmp, "run-2.mat")
    scipy.io.savemat(path, {"tach": tach, "accel": accel(t, rng), "fs": FS}, oned_as="column")
    # The rising edges: rev wraps to 0 at t_j = (j - 0.7) / F1; each sampled as a hard step,
    # found half-way between samples. The mean over the pulses: (n - 1) periods over their span.
    edges = np.flatnonzero((tach[1:] > 2.5) & (tach[:-1] < 2.5))
    times = (edges + 0.5) / FS
    expected = 60.0 * (times.size - 1) / (times[-1] - times[0])
    rec = json.loads(run(["peaks", path, "--json", "--band", "20:2000"]))["records"][0]
    if rec["channel"] != "accel":
        fail(f"channel {rec['channel']}: the tachometer stored first was analysed")
    # The same interpolation as computed here (to rounding); and the true 3594 rpm within the
    # half-sample edge error over ~238 periods: 1e-4 s / 3.97 s = 2.5e-5.
    if rec["spindle_rpm"] is None or abs(rec["spindle_rpm"] / expected - 1) > 1e-9:
        fail(f"spindle_rpm {rec['spindle_rpm']}, pulses give {expected}")
    if abs(rec["spindle_rpm"] / RPM - 1) > 2.5e-5:
        fail(f"spindle_rpm {rec['spindle_rpm']}, generated at {RPM}")
    check_orders(rec, rec["spindle_rpm"])
    with open(os.path.join(tmp, "campaign.json"), "w") as f:
        json.dump({"name": "tach", "recordings": [{"file": "run-2.mat", "load_N": 0.45, "speed_m_s": 16}],
                   "slider": {"kl": 0.2, "kr": 0.25, "mass_kg": 0.002, "width_m": 0.0109},
                   "analysis": {"band_lo_Hz": 20, "band_hi_Hz": 2000}}, f)
    run(["analyze", tmp, "--no-cache"])
    r = json.load(open(os.path.join(tmp, "analysis", "summary.json")))["records"][0]
    stated = [s for s in r["filled_from_file"] if s.startswith("spindle_rpm")]
    if len(stated) != 1 or f"(pulse train, 1 pulse/rev, {times.size} pulses)" not in stated[0]:
        fail(f"filled_from_file {r['filled_from_file']}")
    warned = [w for w in r["warnings"] if "analysed channel \"accel\"" in w]
    if len(warned) != 1 or "skipped \"tach\" (tachometer" not in warned[0] or "\"channel\"" not in warned[0]:
        fail(f"warnings {r['warnings']}")
    print("spindle:", stated[0])
    print("warning:", warned[0])
else:
    fail("unknown check " + check)
print("PASS", check)
